#include "vantage/core/sensor.hpp"

#include <cmath>

#include "vantage/core/angles.hpp"

namespace vantage {

double bearing(const Pose& robot, const Eigen::Vector2d& target) {
  return wrap_angle(std::atan2(target.y() - robot.y, target.x() - robot.x) - robot.phi);
}

Eigen::RowVector2d bearing_jacobian(const Pose& robot, const Eigen::Vector2d& target) {
  const double dx = target.x() - robot.x;
  const double dy = target.y() - robot.y;
  const double r2 = dx * dx + dy * dy;
  return {-dy / r2, dx / r2};
}

bool is_visible(const SensorSpec& sensor, const Pose& robot, const Eigen::Vector2d& target) {
  const double dx = target.x() - robot.x;
  const double dy = target.y() - robot.y;
  const double r = std::sqrt(dx * dx + dy * dy);
  if (!(r > 0.0) || r > sensor.range) return false;
  return std::fabs(wrap_angle(std::atan2(dy, dx) - robot.phi)) <= 0.5 * sensor.fov;
}

Sym2 observation_information(const SensorSpec& sensor, const Pose& robot,
                             const Eigen::Vector2d& target) {
  Sym2 info;
  accumulate_information(robot.x, robot.y, robot.phi, target.x(), target.y(), 0.5 * sensor.fov,
                         sensor.range, sensor.bearing_sigma, info);
  return info;
}

}  // namespace vantage
