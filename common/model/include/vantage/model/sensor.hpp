#pragma once
// Bearing-only sensor (docs/model.md §3, paper eq. 2-4): the one definition of the bearing h,
// its Jacobian H, the visibility rule, a bearing's information H^T H / sigma^2 and the
// derivatives of these with respect to the robot's pose (the SQP model's gradients).
//
// The model is written once, for the offset (dx, dy) = target - robot with r2 = dx^2 + dy^2,
// in inline functions: the filter, the reference evaluation, the planners' fast paths and
// the SQP model all call them, so they agree to the last bit and the planners' inner loops
// inline them. The Pose/vector functions below are conveniences over the same definitions.

#include <Eigen/Core>
#include <cmath>

#include "vantage/model/angles.hpp"
#include "vantage/model/sym2.hpp"
#include "vantage/model/types.hpp"

namespace vantage {

// --- The model, for an offset (dx, dy) = target - robot ---------------------------------

/// h = wrap(atan2(dy, dx) - phi): the bearing relative to the robot's heading phi.
[[nodiscard]] inline double relative_bearing(double dx, double dy, double robot_phi) {
  return wrap_angle(std::atan2(dy, dx) - robot_phi);
}

/// H = dh/dx_f, the derivative of the bearing with respect to the target position.
struct BearingJacobian {
  double x = 0.0;  ///< dh/dx_f = -dy / r^2
  double y = 0.0;  ///< dh/dy_f =  dx / r^2
};

/// H = (-dy, dx) / r^2. Undefined (division by zero) at r = 0; callers check visibility
/// first, which excludes r = 0.
[[nodiscard]] inline BearingJacobian bearing_jacobian(double dx, double dy, double r2) {
  return {-dy / r2, dx / r2};
}

/// The derivative of H with respect to the robot position p (H depends on p through the
/// offset d = x_f - p, so dH/dp = -dH/dd): entry `x_py` is d(H.x)/d(p.y), and so on.
struct BearingJacobianDerivative {
  double x_px = 0.0, x_py = 0.0;
  double y_px = 0.0, y_py = 0.0;
};

/// dH/dp = [[-2 dx dy, r^2 - 2 dy^2], [2 dx^2 - r^2, 2 dx dy]] / r^4, as four quotients.
[[nodiscard]] inline BearingJacobianDerivative bearing_jacobian_wrt_robot(double dx, double dy,
                                                                          double r2) {
  const double r4 = r2 * r2;
  return {-2.0 * dx * dy / r4, 1.0 / r2 - 2.0 * dy * dy / r4,  //
          -1.0 / r2 + 2.0 * dx * dx / r4, 2.0 * dx * dy / r4};
}

/// dh/dtheta for a parameter theta that moves the robot by (px, py) and turns it by dphi per
/// unit theta, the target fixed: dh/dp = -H and dh/dphi = -1, so -H.(px, py) - dphi.
[[nodiscard]] inline double bearing_derivative(const BearingJacobian& h, double px, double py,
                                               double dphi) {
  return (-h.x) * px - h.y * py - dphi;
}

/// Out of range: not 0 < r <= range (r = 0 is never visible: there is no bearing).
[[nodiscard]] inline bool outside_range(double r, double range) { return !(r > 0.0) || r > range; }

/// Outside the field of view: |h| > fov/2 (`fov_half` is fov/2).
[[nodiscard]] inline bool outside_field_of_view(double dx, double dy, double robot_phi,
                                                double fov_half) {
  return std::fabs(relative_bearing(dx, dy, robot_phi)) > fov_half;
}

/// Adds H^T H / sigma^2 for the offset (dx, dy), r2 > 0: the one expression of a bearing's
/// information (the filter, the planners and their fast paths all call it, so they agree to
/// the last bit).
inline void add_bearing_information(double dx, double dy, double r2, double sigma, Sym2& acc) {
  const BearingJacobian h = bearing_jacobian(dx, dy, r2);
  const double s2 = sigma * sigma;
  acc.xx += (h.x * h.x) / s2;
  acc.xy += (h.x * h.y) / s2;
  acc.yy += (h.y * h.y) / s2;
}

/// d/dtheta of H^T H / sigma^2 for a parameter theta that moves the robot by (px, py) per
/// unit theta (the target fixed), with H and dH/dp at the offset: the product rule on the
/// three entries of add_bearing_information.
[[nodiscard]] inline Sym2 bearing_information_derivative(const BearingJacobian& h,
                                                         const BearingJacobianDerivative& dh,
                                                         double sigma, double px, double py) {
  const double dhx = dh.x_px * px + dh.x_py * py;
  const double dhy = dh.y_px * px + dh.y_py * py;
  const double s2 = sigma * sigma;
  return {2.0 * h.x * dhx / s2, (h.x * dhy + h.y * dhx) / s2, 2.0 * h.y * dhy / s2};
}

/// Adds H^T H / sigma^2 to `acc` and returns true when the target at (tx, ty) is visible
/// from (rx, ry, rphi); returns false and leaves `acc` alone otherwise. `fov_half` is
/// fov/2. Explicit coordinates so that the planners' inner loops inline it.
inline bool accumulate_information(double rx, double ry, double rphi, double tx, double ty,
                                   double fov_half, double range, double sigma, Sym2& acc) {
  const double dx = tx - rx;
  const double dy = ty - ry;
  const double r2 = dx * dx + dy * dy;
  if (outside_range(std::sqrt(r2), range)) return false;
  if (outside_field_of_view(dx, dy, rphi, fov_half)) return false;
  add_bearing_information(dx, dy, r2, sigma, acc);
  return true;
}

// --- The same, for a robot pose and a target position -------------------------------------

/// h(x_r, x_f) = wrap(atan2(y_f - y_r, x_f - x_r) - phi_r).
[[nodiscard]] double bearing(const Pose& robot, const Eigen::Vector2d& target);

/// H = dh/dx_f = [-(y_f - y_r)/r^2, (x_f - x_r)/r^2] (undefined at r = 0).
[[nodiscard]] Eigen::RowVector2d bearing_jacobian(const Pose& robot, const Eigen::Vector2d& target);

/// Visible when 0 < r <= range and |h| <= fov/2.
[[nodiscard]] bool is_visible(const SensorSpec& sensor, const Pose& robot,
                              const Eigen::Vector2d& target);

/// Information of one bearing, H^T H / sigma^2, or zero when the target is not visible.
[[nodiscard]] Sym2 observation_information(const SensorSpec& sensor, const Pose& robot,
                                           const Eigen::Vector2d& target);

}  // namespace vantage
