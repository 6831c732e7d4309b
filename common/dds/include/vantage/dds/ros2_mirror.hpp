#pragma once
// The mission seen from ROS 2 (docs/ros2.md, "The mission seen from ROS 2"): the world's
// record lines mirrored on ROS 2 topics under /vantage, for `ros2 topic echo` and RViz2:
//   /vantage/robots/<id>/pose       geometry_msgs/PoseStamped
//   /vantage/robots/<id>/path       nav_msgs/Path (every pose so far)
//   /vantage/targets/<id>/estimate  geometry_msgs/PoseWithCovarianceStamped (inv(I) in x, y)
//   /vantage/markers                visualization_msgs/MarkerArray (95 % ellipses, no-go
//                                   circles, the line's bearings)
// in frame `frame` (default "map"), stamped with the wall clock when the line is written.

#include <geometry_msgs.h>
#include <visualization_msgs.h>

#include <map>
#include <memory>
#include <string>

#include "vantage/io/record.hpp"
#include "vantage/model/types.hpp"
#include "vantage/protocol/log.hpp"

namespace vantage::dds::ros2 {

/// The ROS 2 namespace of the mirror's topics.
inline constexpr const char* kMirrorNamespace = "/vantage";

[[nodiscard]] geometry_msgs::msg::dds_::PoseStamped_ pose_stamped(
    const Pose& pose, const std::string& frame, const builtin_interfaces::msg::dds_::Time_& stamp);
/// A target's estimate and the covariance inv(I) in the x, y block of the 6 x 6 (row-major,
/// x y z rotX rotY rotZ); the rest 0. A singular I (never after a valid prior) gives 0.
[[nodiscard]] geometry_msgs::msg::dds_::PoseWithCovarianceStamped_ target_estimate(
    const RecordTarget& target, const std::string& frame,
    const builtin_interfaces::msg::dds_::Time_& stamp);
/// The markers of one record line: per target its 95 % ellipse and no-go circle (LINE_STRIP,
/// namespaces "ellipses" and "no_go", id = target index), and the line's bearings as rays of
/// the sensor's range from the pose they were taken at (LINE_LIST, namespace "bearings").
[[nodiscard]] visualization_msgs::msg::dds_::MarkerArray_ mission_markers(
    const Scenario& scenario, const RecordLine& line, const std::string& frame,
    const builtin_interfaces::msg::dds_::Time_& stamp);

struct MirrorOptions {
  int domain = 0;
  std::string profile_file;
  std::string frame = "map";
  Logger logger;
};

class MissionMirror {
 public:
  MissionMirror(const Scenario& scenario, const MirrorOptions& options);
  ~MissionMirror();
  MissionMirror(const MissionMirror&) = delete;
  MissionMirror& operator=(const MissionMirror&) = delete;
  /// Publishes one record line.
  void publish(const RecordLine& line);

 private:
  struct Dds;
  const Scenario& scenario_;
  std::string frame_;
  std::unique_ptr<Dds> dds_;
};

}  // namespace vantage::dds::ros2
