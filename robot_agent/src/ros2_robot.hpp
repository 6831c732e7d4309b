#pragma once
// A ROS 2 robot behind the agent's seam (RobotIo, docs/ros2.md): subscribes <ns>/odom
// (nav_msgs/Odometry) and <ns>/bearings (vantage_interfaces/BearingArray), publishes
// <ns>/cmd_vel (geometry_msgs/Twist) at every substep's rate. The pose of step k is the
// latest odometry at clock(k); its bearings the latest scan stamped within the step before
// clock(k). A zero Twist whenever the agent stops planning (stop(), a fault, destruction).

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "vantage/agent/robot_io.hpp"
#include "vantage/agent/ros2_gate.hpp"
#include "vantage/protocol/log.hpp"

namespace vantage::agent {

struct Ros2RobotOptions {
  int domain = 0;
  std::string profile_file;       ///< the process's DDS profile (empty: built-in localhost-only)
  std::string ros_namespace;      ///< "/r1"
  double startup_timeout = 30.0;  ///< [s] for the first odometry
  Logger logger;
  /// Whether the process was asked to stop (SIGINT/SIGTERM): ends the wait for odometry.
  std::function<bool()> interrupted = [] { return false; };
};

/// No odometry within the startup timeout (the message names the topic), or interrupted.
struct NoOdometryError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Ros2Robot final : public RobotIo {
 public:
  /// Waits for the first acceptable odometry (throws NoOdometryError after the startup timeout).
  Ros2Robot(const Scenario& scenario, std::size_t robot_index, const Ros2RobotOptions& options);
  ~Ros2Robot() override;
  [[nodiscard]] const RobotSpec& spec() const override { return spec_; }
  [[nodiscard]] const Pose& pose() const override { return step_pose_; }
  [[nodiscard]] ObservationsMsg observe(int k, const std::vector<Eigen::Vector2d>& truth) override;
  DoneMsg apply(int k, std::vector<double> controls, PlanSource source) override;
  void stop() override;
  [[nodiscard]] std::string fault() const override;
  RejectCounts take_rejected() override;

 private:
  struct Dds;  // the participant and endpoints (ros2_robot.cpp)
  void on_odometry(const OdometryReading& reading);
  void on_scan(ScanReading reading);
  void command_loop();
  /// stop(), then ends the command thread and deletes the DDS entities.
  void shut_down();
  void publish_command(double speed, double omega);

  const Scenario& scenario_;
  RobotSpec spec_;
  std::string odom_topic_, bearings_topic_, cmd_topic_;
  Logger logger_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  Ros2Gate gate_;
  std::optional<Pose> latest_pose_;
  std::chrono::steady_clock::time_point latest_arrival_{};
  std::deque<ScanReading> scans_;  // the latest accepted, newest last
  Pose step_pose_;
  bool driving_ = false;  // a plan was applied: cmd_vel carries it
  double omega_ = 0.0;
  bool stopped_ = false;
  bool quit_ = false;
  std::string fault_;
  std::unique_ptr<Dds> dds_;
  std::thread commands_;
};

}  // namespace vantage::agent
