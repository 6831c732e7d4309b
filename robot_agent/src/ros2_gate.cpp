#include "vantage/agent/ros2_gate.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "vantage/io/scenario.hpp"
#include "vantage/model/angles.hpp"
#include "vantage/protocol/validate.hpp"

namespace vantage::agent {

double yaw_of(double qx, double qy, double qz, double qw) {
  return wrap_angle(std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz)));
}

Ros2Gate::Ros2Gate(const Scenario& scenario, const RobotSpec& robot, Logger logger,
                   std::string odometry_topic, std::string bearings_topic)
    : scenario_(scenario),
      robot_(robot),
      logger_(std::move(logger)),
      odometry_topic_(std::move(odometry_topic)),
      bearings_topic_(std::move(bearings_topic)) {}

void Ros2Gate::reject(const std::string& topic, RejectReason reason, const std::string& why) {
  pending_.add(reason);
  ++total_;
  // Once per topic and reason: a flood of bad samples must not flood the log.
  const std::pair<std::string, RejectReason> key{topic, reason};
  if (std::find(logged_.begin(), logged_.end(), key) != logged_.end()) return;
  logged_.push_back(key);
  logger_.warn("rejected a sample of " + topic + ": " + why +
               " (further ones of this kind are counted, not logged)");
}

std::string Ros2Gate::stamp_problem(double stamp, double now, RejectReason& reason) const {
  const double tau = scenario_.step_duration;
  // A stamp half a step ahead is another clock, not a late delivery; two steps back is
  // older than any step the agent still takes bearings for.
  if (!std::isfinite(stamp)) {
    reason = RejectReason::non_finite;
    return "stamp is not finite";
  }
  if (stamp > now + 0.5 * tau) {
    reason = RejectReason::future_step;
    return "stamped " + std::to_string(stamp - now) + " s in the future";
  }
  if (stamp < now - 2.0 * tau) {
    reason = RejectReason::stale_step;
    return "stamped " + std::to_string(now - stamp) + " s in the past (more than two steps)";
  }
  return "";
}

std::optional<Pose> Ros2Gate::admit(const OdometryReading& r, double now) {
  for (const double v : {r.x, r.y, r.qx, r.qy, r.qz, r.qw}) {
    if (!std::isfinite(v)) {
      reject(odometry_topic_, RejectReason::non_finite, "a position or orientation is not finite");
      return std::nullopt;
    }
  }
  const double norm = std::sqrt(r.qx * r.qx + r.qy * r.qy + r.qz * r.qz + r.qw * r.qw);
  if (std::fabs(norm - 1.0) > 1e-3) {
    reject(odometry_topic_, RejectReason::out_of_range,
           "orientation is not a unit quaternion (norm " + std::to_string(norm) + ")");
    return std::nullopt;
  }
  RejectReason reason{};
  if (const std::string why = stamp_problem(r.stamp, now, reason); !why.empty()) {
    reject(odometry_topic_, reason, why);
    return std::nullopt;
  }
  const Pose pose{r.x, r.y, yaw_of(r.qx, r.qy, r.qz, r.qw)};
  if (last_pose_) {
    if (r.stamp < last_stamp_) {
      reject(odometry_topic_, RejectReason::stale_step,
             "stamped before the odometry already taken");
      return std::nullopt;
    }
    // The farthest the robot can have gone since the last pose, with a margin of a tenth of
    // a step's travel for the noise of real odometry.
    const double reach =
        robot_.speed * ((r.stamp - last_stamp_) * 1.5 + 0.1 * scenario_.step_duration);
    const double moved = std::hypot(pose.x - last_pose_->x, pose.y - last_pose_->y);
    if (moved > reach) {
      reject(odometry_topic_, RejectReason::out_of_range,
             "the pose jumps " + std::to_string(moved) + " m, farther than the robot can move (" +
                 std::to_string(reach) + " m at speed " + std::to_string(robot_.speed) + " m/s)");
      return std::nullopt;
    }
  }
  last_pose_ = pose;
  last_stamp_ = r.stamp;
  return pose;
}

bool Ros2Gate::admit(const ScanReading& r, double now) {
  RejectReason reason{};
  if (const std::string why = stamp_problem(r.stamp, now, reason); !why.empty()) {
    reject(bearings_topic_, reason, why);
    return false;
  }
  if (r.bearings.size() > kMaxSequenceLength) {
    reject(bearings_topic_, RejectReason::oversize,
           std::to_string(r.bearings.size()) + " bearings");
    return false;
  }
  std::set<std::string> seen;
  for (const BearingSample& b : r.bearings) {
    if (!std::isfinite(b.bearing)) {
      reject(bearings_topic_, RejectReason::non_finite,
             "a bearing to '" + b.target_id + "' is not finite");
      return false;
    }
    if (!(b.bearing > -kPi && b.bearing <= kPi)) {
      reject(bearings_topic_, RejectReason::out_of_range, "a bearing outside (-pi, pi]");
      return false;
    }
    if (target_index(scenario_, b.target_id) < 0) {
      reject(bearings_topic_, RejectReason::unknown_id,
             "unknown target id '" + b.target_id.substr(0, 64) + "'");
      return false;
    }
    if (!seen.insert(b.target_id).second) {
      reject(bearings_topic_, RejectReason::duplicate_id, "two bearings to '" + b.target_id + "'");
      return false;
    }
  }
  return true;
}

RejectCounts Ros2Gate::take_rejected() {
  RejectCounts out = pending_;
  pending_ = {};
  return out;
}

}  // namespace vantage::agent
