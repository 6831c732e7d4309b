#pragma once
// The 95 % confidence ellipse of a target belief (docs/model.md §4): the one computation
// behind the run summary, the plot and its insets.

namespace vantage {

/// 95 % ellipse of the covariance inv(I), in world units. `ok` is false when I is not
/// positive definite (the covariance is unbounded in some direction) or not finite.
struct ConfidenceEllipse {
  bool ok = false;
  double major = 0.0, minor = 0.0;  ///< semi-axes [m], major >= minor
  double angle = 0.0;  ///< direction of the major axis from +x, counter-clockwise [rad]
  double half_w = 0.0, half_h = 0.0;  ///< half extents of the axis-aligned bounding box [m]
};

/// From the information matrix [[ixx, ixy], [ixy, iyy]] (closed form, no eigen solver).
[[nodiscard]] ConfidenceEllipse confidence_ellipse_95(double ixx, double ixy, double iyy);

}  // namespace vantage
