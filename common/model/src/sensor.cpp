#include "vantage/model/sensor.hpp"

#include <cmath>

namespace vantage {

double bearing(const Pose& robot, const Eigen::Vector2d& target) {
  return relative_bearing(target.x() - robot.x, target.y() - robot.y, robot.phi);
}

Eigen::RowVector2d bearing_jacobian(const Pose& robot, const Eigen::Vector2d& target) {
  const double dx = target.x() - robot.x;
  const double dy = target.y() - robot.y;
  const BearingJacobian h = bearing_jacobian(dx, dy, dx * dx + dy * dy);
  return {h.x, h.y};
}

bool is_visible(const SensorSpec& sensor, const Pose& robot, const Eigen::Vector2d& target) {
  const double dx = target.x() - robot.x;
  const double dy = target.y() - robot.y;
  if (outside_range(std::sqrt(dx * dx + dy * dy), sensor.range)) return false;
  return !outside_field_of_view(dx, dy, robot.phi, 0.5 * sensor.fov);
}

Sym2 observation_information(const SensorSpec& sensor, const Pose& robot,
                             const Eigen::Vector2d& target) {
  Sym2 info;
  accumulate_information(robot.x, robot.y, robot.phi, target.x(), target.y(), 0.5 * sensor.fov,
                         sensor.range, sensor.bearing_sigma, info);
  return info;
}

}  // namespace vantage
