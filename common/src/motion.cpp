#include "vantage/core/motion.hpp"

#include <cmath>

#include "vantage/core/angles.hpp"

namespace vantage {

Pose unicycle_substep(const Pose& pose, double speed, double omega, double dt) {
  // The exact operation order of SPEC §2 (v*dt first, then times cos), so that every
  // implementation of the spec reproduces these poses bit for bit.
  const double step = speed * dt;
  return {pose.x + step * std::cos(pose.phi), pose.y + step * std::sin(pose.phi),
          wrap_angle(pose.phi + omega * dt)};
}

Pose UnicycleModel::substep(const Pose& pose, double omega, double dt) const {
  return unicycle_substep(pose, speed_, omega, dt);
}

Pose propagate(const MotionModel& model, const Pose& pose, double omega, double step_duration,
               int substeps) {
  const double dt = step_duration / substeps;
  Pose p = pose;
  for (int s = 0; s < substeps; ++s) p = model.substep(p, omega, dt);
  return p;
}

Pose propagate_unicycle(const RobotSpec& robot, const Pose& pose, double omega,
                        double step_duration, int substeps) {
  const double dt = step_duration / substeps;
  Pose p = pose;
  for (int s = 0; s < substeps; ++s) p = unicycle_substep(p, robot.speed, omega, dt);
  return p;
}

double turn_rate_option(int index, int count, double max_rate) {
  if (count <= 1) return 0.0;
  // (2i - (n-1)) is an exact integer, so the value is antisymmetric in i bit for bit.
  return max_rate * (static_cast<double>(2 * index - (count - 1)) / static_cast<double>(count - 1));
}

}  // namespace vantage
