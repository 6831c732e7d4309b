#pragma once
// The seam between an agent and its robot (docs/ros2.md): where the pose and the bearings
// of a step come from and where the turn rate goes. SimulatedRobot is the body the agent
// simulates itself (unicycle + bearing sensor, the default); the ROS 2 robot, which needs
// DDS, lives with the vantage_agent process (robot_agent/src/ros2_robot.hpp).

#include <string>
#include <vector>

#include "vantage/model/types.hpp"
#include "vantage/protocol/messages.hpp"
#include "vantage/protocol/reject.hpp"

namespace vantage::agent {

class RobotIo {
 public:
  virtual ~RobotIo() = default;
  [[nodiscard]] virtual const RobotSpec& spec() const = 0;
  /// The pose of the step in progress, x_r(k) (before the first step: the pose to announce).
  [[nodiscard]] virtual const Pose& pose() const = 0;
  /// The pose and bearings of step k (`truth` in scenario target order; only a simulated
  /// robot looks at it). None at k = 0 (docs/model.md §1).
  [[nodiscard]] virtual ObservationsMsg observe(int k,
                                                const std::vector<Eigen::Vector2d>& truth) = 0;
  /// Applies the first of `controls` (a plan made by `source`) from step k on and reports
  /// it with pose(k+1) (a ROS 2 robot: the pose it is predicted to reach; the next step's
  /// observations carry the measured one).
  virtual DoneMsg apply(int k, std::vector<double> controls, PlanSource source) = 0;
  /// Stops the robot: the agent plans no more (finished, failed, interrupted).
  virtual void stop() {}
  /// "" while the robot can be driven, else why not (the agent fails with it).
  [[nodiscard]] virtual std::string fault() const { return ""; }
  /// Samples of the robot refused since the last call (counted into the agent's).
  virtual RejectCounts take_rejected() { return {}; }
};

/// The robot's body: kinematics and the simulated sensor. Noise is a pure function of
/// (scenario seed, robot id, k, target id), see vantage/model/noise.hpp.
class SimulatedRobot final : public RobotIo {
 public:
  SimulatedRobot(const Scenario& scenario, std::size_t robot_index);
  [[nodiscard]] const RobotSpec& spec() const override { return spec_; }
  [[nodiscard]] const Pose& pose() const override { return pose_; }
  [[nodiscard]] ObservationsMsg observe(int k, const std::vector<Eigen::Vector2d>& truth) override;
  DoneMsg apply(int k, std::vector<double> controls, PlanSource source) override;

 private:
  const Scenario& scenario_;
  RobotSpec spec_;
  Pose pose_;
};

/// The bearings the simulated sensor of `robot` takes at `pose` in step k of `scenario`
/// (shared with vantage_ros2_sim, which plays the same sensor for ROS 2 robots).
[[nodiscard]] std::vector<BearingSample> simulated_bearings(
    const Scenario& scenario, const RobotSpec& robot, const Pose& pose, int k,
    const std::vector<Eigen::Vector2d>& truth);

}  // namespace vantage::agent
