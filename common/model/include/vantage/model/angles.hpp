#pragma once
// Angle helpers shared by the motion model, the sensor and the filter.

#include <cmath>
#include <numbers>

namespace vantage {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Maps an angle to (-pi, pi] (docs/model.md §2).
///
/// Why not `atan2(sin a, cos a)` or `fmod`-based one-liners: those perturb the last bits of
/// angles that are already in range. Here an in-range angle is returned unchanged, and an
/// angle just outside the range (the only case the models produce: heading plus one small
/// turn, or a difference of two wrapped angles) is shifted by exactly one 2*pi, which is
/// an exact floating-point subtraction by Sterbenz' lemma. Far-out angles go through fmod.
inline double wrap_angle(double a) {
  if (a > kPi) {
    a -= kTwoPi;
    if (a > kPi) a = std::fmod(a + kPi, kTwoPi) - kPi;  // rare: more than one turn out
  } else if (a <= -kPi) {
    a += kTwoPi;
    if (a <= -kPi) a = std::fmod(a - kPi, kTwoPi) + kPi;
  }
  // fmod branches can land on the excluded end point -pi or on +pi+ulp; close the interval.
  if (a <= -kPi) a += kTwoPi;
  if (a > kPi) a -= kTwoPi;
  return a;
}

}  // namespace vantage
