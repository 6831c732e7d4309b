#pragma once
// What an agent accepts from a ROS 2 robot (docs/ros2.md, "Faults"): odometry and bearings
// that are finite, of the mission's targets, stamped neither in the future nor far in the
// past, and poses the robot can have reached. Everything else is rejected, counted per
// reason and logged once per reason and topic, never fused. Transport-free: the DDS side
// (robot_agent/src/ros2_robot.cpp) converts the ROS 2 messages to these readings.

#include <optional>
#include <string>
#include <vector>

#include "vantage/model/types.hpp"
#include "vantage/protocol/log.hpp"
#include "vantage/protocol/messages.hpp"
#include "vantage/protocol/reject.hpp"

namespace vantage::agent {

struct OdometryReading {
  double stamp = 0.0;  ///< [s] since the epoch (header.stamp)
  double x = 0.0, y = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;  ///< orientation
};

struct ScanReading {
  double stamp = 0.0;  ///< [s] since the epoch (header.stamp): when the bearings were taken
  std::vector<BearingSample> bearings;
};

/// The heading of a quaternion (rotation about z, ROS's REP 103), in (-pi, pi].
[[nodiscard]] double yaw_of(double qx, double qy, double qz, double qw);

class Ros2Gate {
 public:
  Ros2Gate(const Scenario& scenario, const RobotSpec& robot, Logger logger,
           std::string odometry_topic, std::string bearings_topic);
  /// The pose of an acceptable reading (`now`: [s] since the epoch), else none (rejected).
  std::optional<Pose> admit(const OdometryReading& reading, double now);
  /// Whether the scan is acceptable.
  bool admit(const ScanReading& reading, double now);
  /// Rejections since the last call.
  RejectCounts take_rejected();
  [[nodiscard]] std::uint64_t rejected_total() const { return total_; }

 private:
  void reject(const std::string& topic, RejectReason reason, const std::string& why);
  /// A stamp's problem ("" if fine): in the future, or further back than two steps.
  [[nodiscard]] std::string stamp_problem(double stamp, double now, RejectReason& reason) const;

  const Scenario& scenario_;
  RobotSpec robot_;
  Logger logger_;
  std::string odometry_topic_, bearings_topic_;
  std::optional<Pose> last_pose_;
  double last_stamp_ = 0.0;
  RejectCounts pending_;
  std::uint64_t total_ = 0;
  std::vector<std::pair<std::string, RejectReason>> logged_;
};

}  // namespace vantage::agent
