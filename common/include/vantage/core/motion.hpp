#pragma once
// Robot motion models (SPEC §2, paper eq. 1).

#include <memory>

#include "vantage/core/types.hpp"

namespace vantage {

/// A kinematic model iterated `substeps` times per planning step with one control.
///
/// Why an interface: the paper's robots are heterogeneous ("f_i depends on the type and the
/// dynamic model of the robot"). The unicycle is the reference; others plug in here without
/// touching the planners, which only ever call `substep`.
class MotionModel {
 public:
  virtual ~MotionModel() = default;
  /// One substep of length `dt` [s] with turn rate `omega` [rad/s].
  [[nodiscard]] virtual Pose substep(const Pose& pose, double omega, double dt) const = 0;
};

/// Constant-speed unicycle, explicit Euler, position first with the old heading (SPEC §2):
///   x += v dt cos(phi);  y += v dt sin(phi);  phi = wrap(phi + omega dt)
class UnicycleModel final : public MotionModel {
 public:
  explicit UnicycleModel(double speed) : speed_(speed) {}
  [[nodiscard]] Pose substep(const Pose& pose, double omega, double dt) const override;
  [[nodiscard]] double speed() const { return speed_; }

 private:
  double speed_;
};

/// The reference unicycle substep as a free function (the planners' hot loops inline it).
[[nodiscard]] Pose unicycle_substep(const Pose& pose, double speed, double omega, double dt);

/// Pose after one planning step: `substeps` substeps of `step_duration / substeps` each.
[[nodiscard]] Pose propagate(const MotionModel& model, const Pose& pose, double omega,
                             double step_duration, int substeps);

/// Same as `propagate` for the unicycle of `robot` (its speed).
[[nodiscard]] Pose propagate_unicycle(const RobotSpec& robot, const Pose& pose, double omega,
                                      double step_duration, int substeps);

/// Turn rate of option `index` of `count` evenly spaced over [-max_rate, max_rate]
/// (index 0 is the most negative; count == 1 means 0). Exactly antisymmetric:
/// option(count-1-i) == -option(i) bit for bit, so mirror-image plans really tie.
[[nodiscard]] double turn_rate_option(int index, int count, double max_rate);

}  // namespace vantage
