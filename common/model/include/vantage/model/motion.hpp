#pragma once
// The robots' motion model (docs/model.md §2, paper eq. 1): the constant-speed unicycle,
// explicit Euler with Delta substeps of dt = tau / Delta per planning step, the position
// first with the old heading:
//   x += (v dt) cos(phi);   y += (v dt) sin(phi);   phi = wrap(phi + omega dt)
//
// Why the unicycle plainly, and no virtual MotionModel interface: the planners' speed rests
// on two properties of this model that a virtual substep would hide. The heading evolves
// on its own, so the runs of headings of a candidate tree and their cos/sin are computed
// once and shared by every node that starts from the same heading
// (common/planning/src/candidate_tree.hpp); and a position step is two multiply-adds with that
// cos/sin. A robot with another model would need new fast paths anyway, so an interface would be a
// seam no planner could use. Instead, every path that moves a robot (the reference evaluation, the
// EETS candidate trees, the SQP model and its derivatives, the simulated robots, the record
// checker) calls the functions below, and this file is the one place the model lives. The fast
// paths call its two parts (`unicycle_heading`, `unicycle_advance`) with precomputed cos/sin of the
// same headings, hence the same bits as `unicycle_substep`.

#include <cmath>

#include "vantage/model/angles.hpp"
#include "vantage/model/types.hpp"

namespace vantage {

/// The heading after one substep of length dt [s] with turn rate omega [rad/s].
[[nodiscard]] inline double unicycle_heading(double phi, double omega, double dt) {
  return wrap_angle(phi + omega * dt);
}

/// The position after one substep from (x, y): `step_length` = v dt [m], and `cos_phi`,
/// `sin_phi` those of the heading before the substep.
inline void unicycle_advance(double& x, double& y, double step_length, double cos_phi,
                             double sin_phi) {
  x = x + step_length * cos_phi;
  y = y + step_length * sin_phi;
}

/// One substep at `speed` [m/s]. The operation order (v dt first, then times cos) is part of
/// the definition: every implementation reproduces these poses bit for bit.
[[nodiscard]] inline Pose unicycle_substep(const Pose& pose, double speed, double omega,
                                           double dt) {
  Pose next = pose;
  unicycle_advance(next.x, next.y, speed * dt, std::cos(pose.phi), std::sin(pose.phi));
  next.phi = unicycle_heading(pose.phi, omega, dt);
  return next;
}

/// The pose after one planning step of `robot` (its speed): `substeps` substeps of
/// `step_duration / substeps` each, turn rate `omega` throughout.
[[nodiscard]] Pose propagate_unicycle(const RobotSpec& robot, const Pose& pose, double omega,
                                      double step_duration, int substeps);

/// The derivative d(x, y, phi)/d theta of a pose with respect to one parameter theta.
struct PoseDerivative {
  double x = 0.0;
  double y = 0.0;
  double phi = 0.0;
};

/// Carries the derivative of the pose before a substep through the substep (the chain rule
/// on unicycle_substep): the position moves with the old heading, so
///   dx -= (v dt) sin(phi) dphi,   dy += (v dt) cos(phi) dphi,
/// then dphi += dt * domega, where domega = d omega / d theta for this substep's turn rate
/// (1 when theta is that turn rate, 0 for any other turn rate of the plan).
inline void unicycle_substep_derivative(PoseDerivative& d, double step_length, double cos_phi,
                                        double sin_phi, double dt, double domega) {
  d.x -= step_length * sin_phi * d.phi;
  d.y += step_length * cos_phi * d.phi;
  d.phi += dt * domega;
}

/// Turn rate of option `index` of `count` evenly spaced over [-max_rate, max_rate]
/// (index 0 is the most negative; count == 1 means 0). Exactly antisymmetric:
/// option(count-1-i) == -option(i) bit for bit, so mirror-image plans really tie.
[[nodiscard]] double turn_rate_option(int index, int count, double max_rate);

}  // namespace vantage
