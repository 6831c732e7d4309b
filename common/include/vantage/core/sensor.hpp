#pragma once
// Bearing-only sensor (SPEC §3, paper eq. 2-4).

#include <Eigen/Core>
#include <cmath>

#include "vantage/core/angles.hpp"
#include "vantage/core/types.hpp"

namespace vantage {

/// Symmetric 2x2 matrix stored as its three distinct entries. Used for information
/// matrices in the planners' hot loops, where Eigen's general 2x2 would carry a redundant
/// fourth entry.
struct Sym2 {
  double xx = 0.0;
  double xy = 0.0;
  double yy = 0.0;
  Sym2& operator+=(const Sym2& o) {
    xx += o.xx;
    xy += o.xy;
    yy += o.yy;
    return *this;
  }
  friend Sym2 operator+(Sym2 a, const Sym2& b) { return a += b; }
  friend bool operator==(const Sym2&, const Sym2&) = default;
  [[nodiscard]] bool is_zero() const { return xx == 0.0 && xy == 0.0 && yy == 0.0; }
  [[nodiscard]] Eigen::Matrix2d matrix() const {
    Eigen::Matrix2d m;
    m << xx, xy, xy, yy;
    return m;
  }
  /// Reads the upper triangle (callers validate symmetry first).
  static Sym2 from(const Eigen::Matrix2d& m) { return {m(0, 0), m(0, 1), m(1, 1)}; }
};

/// h(x_r, x_f) = wrap(atan2(y_f - y_r, x_f - x_r) - phi_r): bearing relative to the heading.
[[nodiscard]] double bearing(const Pose& robot, const Eigen::Vector2d& target);

/// H = dh/dx_f = [-(y_f - y_r)/r^2, (x_f - x_r)/r^2]. Undefined (division by zero) at r = 0;
/// callers check visibility first, which excludes r = 0.
[[nodiscard]] Eigen::RowVector2d bearing_jacobian(const Pose& robot, const Eigen::Vector2d& target);

/// Visible when 0 < r <= range and |h| <= fov/2 (SPEC §3).
[[nodiscard]] bool is_visible(const SensorSpec& sensor, const Pose& robot,
                              const Eigen::Vector2d& target);

/// Information of one bearing, H^T H / sigma^2, or zero when the target is not visible.
/// This is the single definition the filter, the planners and the checkers all share.
[[nodiscard]] Sym2 observation_information(const SensorSpec& sensor, const Pose& robot,
                                           const Eigen::Vector2d& target);

/// Adds H^T H / sigma^2 for the offset (dx, dy) = target - robot, r2 = dx^2 + dy^2 > 0: the
/// one expression of a bearing's information (the filter, the planners and their fast
/// paths all call it, so they agree to the last bit).
inline void add_bearing_information(double dx, double dy, double r2, double sigma, Sym2& acc) {
  const double hx = -dy / r2;
  const double hy = dx / r2;
  const double s2 = sigma * sigma;
  acc.xx += (hx * hx) / s2;
  acc.xy += (hx * hy) / s2;
  acc.yy += (hy * hy) / s2;
}

/// The one definition of a bearing's information, with explicit coordinates so that the
/// planners' inner loops inline it. Adds H^T H / sigma^2 to `acc` and returns true when the
/// target is visible; returns false and leaves `acc` alone otherwise. `fov_half` is fov/2.
inline bool accumulate_information(double rx, double ry, double rphi, double tx, double ty,
                                   double fov_half, double range, double sigma, Sym2& acc) {
  const double dx = tx - rx;
  const double dy = ty - ry;
  const double r2 = dx * dx + dy * dy;
  const double r = std::sqrt(r2);
  if (!(r > 0.0) || r > range) return false;
  if (std::fabs(wrap_angle(std::atan2(dy, dx) - rphi)) > fov_half) return false;
  add_bearing_information(dx, dy, r2, sigma, acc);
  return true;
}

}  // namespace vantage
