#include "vantage/dds/ros2_mirror.hpp"

#include <geometry_msgsPubSubTypes.h>
#include <nav_msgsPubSubTypes.h>
#include <visualization_msgsPubSubTypes.h>

#include <cmath>

#include "vantage/dds/ros2.hpp"
#include "vantage/estimation/ellipse.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/angles.hpp"

namespace vantage::dds::ros2 {

namespace geo = geometry_msgs::msg::dds_;
namespace viz = visualization_msgs::msg::dds_;
using Stamp = builtin_interfaces::msg::dds_::Time_;

namespace {

std_msgs::msg::dds_::Header_ header_of(const std::string& frame, const Stamp& stamp) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp_(stamp);
  h.frame_id_(frame);
  return h;
}

geo::Point_ point_of(double x, double y) {
  geo::Point_ p;
  p.x_(x);
  p.y_(y);
  return p;
}

viz::Marker_ line_marker(const std::string& ns, int id, std::int32_t type, const std::string& frame,
                         const Stamp& stamp, float r, float g, float b) {
  viz::Marker_ m;
  m.header_(header_of(frame, stamp));
  m.ns_(ns);
  m.id_(id);
  m.type_(type);
  m.action_(0);  // ADD (replaces the marker of the same namespace and id)
  m.pose_().orientation_().w_(1.0);
  m.scale_().x_(0.05);  // line width [m]
  m.color_().r_(r);
  m.color_().g_(g);
  m.color_().b_(b);
  m.color_().a_(1.0F);
  return m;
}

constexpr std::int32_t kLineStrip = 4;
constexpr std::int32_t kLineList = 5;
constexpr int kCirclePoints = 48;

}  // namespace

geo::PoseStamped_ pose_stamped(const Pose& pose, const std::string& frame, const Stamp& stamp) {
  geo::PoseStamped_ out;
  out.header_(header_of(frame, stamp));
  out.pose_().position_(point_of(pose.x, pose.y));
  // A rotation about z by the heading (REP 103).
  out.pose_().orientation_().z_(std::sin(pose.phi / 2.0));
  out.pose_().orientation_().w_(std::cos(pose.phi / 2.0));
  return out;
}

geo::PoseWithCovarianceStamped_ target_estimate(const RecordTarget& target,
                                                const std::string& frame, const Stamp& stamp) {
  geo::PoseWithCovarianceStamped_ out;
  out.header_(header_of(frame, stamp));
  out.pose_().pose_().position_(point_of(target.estimate.x(), target.estimate.y()));
  out.pose_().pose_().orientation_().w_(1.0);
  const double a = target.information[0], b = target.information[1], d = target.information[2];
  const double det = a * d - b * b;
  if (det > 0.0 && std::isfinite(det)) {
    auto& c = out.pose_().covariance_();
    c[0] = d / det;   // xx
    c[1] = -b / det;  // xy
    c[6] = -b / det;  // yx
    c[7] = a / det;   // yy
  }
  return out;
}

viz::MarkerArray_ mission_markers(const Scenario& scenario, const RecordLine& line,
                                  const std::string& frame, const Stamp& stamp) {
  viz::MarkerArray_ out;
  for (std::size_t j = 0; j < line.targets.size(); ++j) {
    const RecordTarget& t = line.targets[j];
    const int id = static_cast<int>(j);
    viz::Marker_ ellipse = line_marker("ellipses", id, kLineStrip, frame, stamp, 0.1F, 0.4F, 1.0F);
    const ConfidenceEllipse e =
        confidence_ellipse_95(t.information[0], t.information[1], t.information[2]);
    viz::Marker_ no_go = line_marker("no_go", id, kLineStrip, frame, stamp, 1.0F, 0.2F, 0.2F);
    for (int i = 0; i <= kCirclePoints; ++i) {
      const double a = kTwoPi * i / kCirclePoints;
      if (e.ok) {
        const double u = e.major * std::cos(a), v = e.minor * std::sin(a);
        ellipse.points_().push_back(
            point_of(t.estimate.x() + u * std::cos(e.angle) - v * std::sin(e.angle),
                     t.estimate.y() + u * std::sin(e.angle) + v * std::cos(e.angle)));
      }
      no_go.points_().push_back(point_of(t.estimate.x() + scenario.no_go_radius * std::cos(a),
                                         t.estimate.y() + scenario.no_go_radius * std::sin(a)));
    }
    out.markers_().push_back(ellipse);
    out.markers_().push_back(no_go);
  }
  viz::Marker_ rays = line_marker("bearings", 0, kLineList, frame, stamp, 0.2F, 0.8F, 0.2F);
  for (const RecordObservation& o : line.observations) {
    std::optional<Pose> from = o.pose;
    for (const RecordRobot& r : line.robots)
      if (!from && r.id == o.robot) from = r.pose;
    const int i = robot_index(scenario, o.robot);
    if (!from || i < 0) continue;
    const double length = scenario.robots[static_cast<std::size_t>(i)].sensor.range;
    const double a = from->phi + o.bearing;
    rays.points_().push_back(point_of(from->x, from->y));
    rays.points_().push_back(
        point_of(from->x + length * std::cos(a), from->y + length * std::sin(a)));
  }
  out.markers_().push_back(rays);
  return out;
}

struct MissionMirror::Dds {
  Ros2Participant participant;
  using PoseWriter = Writer<geo::PoseStamped_PubSubType, geo::PoseStamped_>;
  using PathWriter = Writer<nav_msgs::msg::dds_::Path_PubSubType, nav_msgs::msg::dds_::Path_>;
  using EstimateWriter =
      Writer<geo::PoseWithCovarianceStamped_PubSubType, geo::PoseWithCovarianceStamped_>;
  std::map<std::string, std::unique_ptr<PoseWriter>> poses;
  std::map<std::string, std::unique_ptr<PathWriter>> paths;
  std::map<std::string, nav_msgs::msg::dds_::Path_> path_so_far;
  std::map<std::string, std::unique_ptr<EstimateWriter>> estimates;
  Writer<viz::MarkerArray_PubSubType, viz::MarkerArray_> markers;
  Dds(const Scenario& scenario, const MirrorOptions& o)
      : participant({o.domain, o.profile_file, "vantage-ros2/mirror", o.logger}),
        markers(participant, topic_name(kMirrorNamespace, "markers")) {
    const std::string ns = kMirrorNamespace;
    for (const RobotSpec& r : scenario.robots) {
      poses[r.id] =
          std::make_unique<PoseWriter>(participant, topic_name(ns + "/robots/" + r.id, "pose"));
      paths[r.id] =
          std::make_unique<PathWriter>(participant, topic_name(ns + "/robots/" + r.id, "path"));
    }
    for (const TargetSpec& t : scenario.targets)
      estimates[t.id] = std::make_unique<EstimateWriter>(
          participant, topic_name(ns + "/targets/" + t.id, "estimate"));
  }
};

MissionMirror::MissionMirror(const Scenario& scenario, const MirrorOptions& options)
    : scenario_(scenario), frame_(options.frame), dds_(std::make_unique<Dds>(scenario, options)) {
  options.logger.info("mirroring the mission on ROS 2 topics under " +
                      std::string(kMirrorNamespace) + " (frame '" + frame_ + "')");
}

MissionMirror::~MissionMirror() = default;

void MissionMirror::publish(const RecordLine& line) {
  const Stamp stamp = to_stamp(std::chrono::system_clock::now());
  for (const RecordRobot& r : line.robots) {
    if (!dds_->poses.count(r.id)) continue;
    const geo::PoseStamped_ pose = pose_stamped(r.pose, frame_, stamp);
    dds_->poses[r.id]->write(pose);
    nav_msgs::msg::dds_::Path_& path = dds_->path_so_far[r.id];
    path.header_(pose.header_());
    path.poses_().push_back(pose);
    // Bounded like every sequence a reader validates (kMaxSequenceLength): the latest poses.
    if (path.poses_().size() > 4096) path.poses_().erase(path.poses_().begin());
    dds_->paths[r.id]->write(path);
  }
  for (const RecordTarget& t : line.targets)
    if (dds_->estimates.count(t.id))
      dds_->estimates[t.id]->write(target_estimate(t, frame_, stamp));
  dds_->markers.write(mission_markers(scenario_, line, frame_, stamp));
}

}  // namespace vantage::dds::ros2
