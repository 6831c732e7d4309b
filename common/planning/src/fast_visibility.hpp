#pragma once
// The candidate trees' exact fast field-of-view test (docs/model.md §3 and §6). Not part of
// the public API.

#include <cmath>

#include "vantage/model/angles.hpp"
#include "vantage/model/sensor.hpp"

namespace vantage::detail {

/// The field-of-view half angle of one sensor, prepared for `accumulate_information_fast`.
struct FieldOfView {
  double half = 0.0;        ///< fov / 2
  double cos_half = 1.0;    ///< cos(fov / 2)
  double sin_half = 0.0;    ///< sin(fov / 2)
  bool everything = false;  ///< fov / 2 >= pi: |wrap(.)| <= pi <= fov / 2 always holds

  FieldOfView() = default;
  explicit FieldOfView(double fov_half)
      : half(fov_half),
        cos_half(std::cos(fov_half)),
        sin_half(std::sin(fov_half)),
        everything(fov_half >= kPi) {}
};

/// Relative half-width of the band around the field-of-view boundary in which the fast test
/// defers to the reference expression. See `accumulate_information_fast`.
inline constexpr double kFovBand = 1e-9;

/// Bit-for-bit the same as `accumulate_information(rx, ry, rphi, tx, ty, fov.half, range,
/// sigma, acc)` (same visibility decision, same information expression), provided (ch, sh)
/// are cos(rphi), sin(rphi) to within 1e-14 (the planners pass the libm values).
///
/// Why it is exact: with d = (dx, dy), r = |d| and theta the true angle between the heading
/// and d, g = cos(a)|cross| - sin(a) dot = r sin(|theta| - a) for a = fov/2 in (0, pi), and
/// the computed g is within about 1.2e-14 r of it (errors of cos/sin, three products and two
/// sums, all relative to r). The reference computes |wrap(atan2(dy, dx) - rphi)| within about
/// 1.2e-15 of |theta| (atan2, one subtraction, kTwoPi vs 2 pi). So g < -kFovBand r implies
/// |theta| < a - 9.9e-10, where the reference says visible, and g > kFovBand r implies
/// |theta| > a + 9.9e-10, where it says not visible. In the band between, and for tiny r where
/// the relative error bounds do not hold (subnormal products), the reference expression
/// itself decides.
inline bool accumulate_information_fast(double rx, double ry, double rphi, double ch, double sh,
                                        double tx, double ty, const FieldOfView& fov, double range,
                                        double sigma, Sym2& acc) {
  const double dx = tx - rx;
  const double dy = ty - ry;
  const double r2 = dx * dx + dy * dy;
  const double r = std::sqrt(r2);
  if (outside_range(r, range)) return false;
  if (!fov.everything) {
    bool reference = !(r > 1e-100);
    if (!reference) {
      const double cross = ch * dy - sh * dx;  // r sin(theta)
      const double dot = ch * dx + sh * dy;    // r cos(theta)
      const double g = fov.cos_half * std::fabs(cross) - fov.sin_half * dot;
      const double band = kFovBand * r;
      if (g > band) return false;
      reference = !(g < -band);  // also when g is NaN
    }
    if (reference && outside_field_of_view(dx, dy, rphi, fov.half)) return false;
  }
  add_bearing_information(dx, dy, r2, sigma, acc);  // the reference expression
  return true;
}

}  // namespace vantage::detail
