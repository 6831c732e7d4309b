#include "vantage/model/motion.hpp"

namespace vantage {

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
