#pragma once
// The directions v_d of the joint search's directional bounds (docs/model.md §6): v'Mv for
// kDirections unit vectors over half a turn. Not part of the public API.

#include <array>
#include <cmath>

#include "vantage/model/angles.hpp"
#include "vantage/model/sym2.hpp"

namespace vantage::detail {

constexpr int kDirections = 16;  // a power of two (directions are indexed modulo it)
static_assert((kDirections & (kDirections - 1)) == 0);

struct Directions {
  std::array<double, kDirections> cos2{}, two_cos_sin{}, sin2{};  // cos^2, 2 cos sin, sin^2
  Directions() {
    for (int d = 0; d < kDirections; ++d) {
      const double t = kPi * d / kDirections;
      cos2[d] = std::cos(t) * std::cos(t);
      two_cos_sin[d] = 2.0 * std::cos(t) * std::sin(t);
      sin2[d] = std::sin(t) * std::sin(t);
    }
  }
  [[nodiscard]] double quad(int d, const Sym2& m) const {
    return cos2[d] * m.xx + two_cos_sin[d] * m.xy + sin2[d] * m.yy;
  }
};

inline const Directions& directions() {
  static const Directions dirs;
  return dirs;
}

}  // namespace vantage::detail
