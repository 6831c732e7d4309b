// Writes one serialized sample (the CDR bytes Fast DDS puts on the wire, encapsulation
// header included) of every ROS 2 type Vantage writes or reads (idl/ros2/), with the values
// it set as JSON next to it, for tests/js-ros2/check_cdr.mjs to decode against the ROS 2
// message definitions (docs/ros2.md, "Wire check").
// The mirror's messages are the ones vantage_world --ros2 writes (vantage/dds/ros2_mirror.hpp).
//   ros2_cdr_samples <out dir> <scenario>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <geometry_msgsPubSubTypes.h>
#include <nav_msgsPubSubTypes.h>
#include <vantage_interfacesPubSubTypes.h>
#include <visualization_msgsPubSubTypes.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "vantage/dds/ros2_mirror.hpp"
#include "vantage/io/scenario.hpp"

namespace {

using Json = nlohmann::json;
namespace geo = geometry_msgs::msg::dds_;

template <class PubSub, class Sample>
void write_sample(const std::string& dir, const std::string& ros_type, Sample sample,
                  const Json& values, const std::string& file_suffix = "") {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("cannot serialize " + ros_type);
  std::string file = ros_type;
  for (char& c : file) c = c == '/' ? '.' : c;
  file += file_suffix;
  std::ofstream(dir + "/" + file + ".cdr", std::ios::binary)
      .write(reinterpret_cast<const char*>(payload.data),
             static_cast<std::streamsize>(payload.length));
  std::ofstream(dir + "/" + file + ".json") << Json{{"type", ros_type}, {"values", values}}.dump();
}

builtin_interfaces::msg::dds_::Time_ time_of(int sec, unsigned nanosec) {
  builtin_interfaces::msg::dds_::Time_ t;
  t.sec_(sec);
  t.nanosec_(nanosec);
  return t;
}

std_msgs::msg::dds_::Header_ header_of(int sec, unsigned nanosec, const std::string& frame) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp_(time_of(sec, nanosec));
  h.frame_id_(frame);
  return h;
}
Json header_json(int sec, unsigned nanosec, const std::string& frame) {
  return {{"stamp", {{"sec", sec}, {"nanosec", nanosec}}}, {"frame_id", frame}};
}

geo::Pose_ pose_of(double x, double y, double qz, double qw) {
  geo::Pose_ p;
  p.position_().x_(x);
  p.position_().y_(y);
  p.position_().z_(0.25);
  p.orientation_().z_(qz);
  p.orientation_().w_(qw);
  return p;
}
Json pose_json(double x, double y, double qz, double qw) {
  return {{"position", {{"x", x}, {"y", y}, {"z", 0.25}}},
          {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", qz}, {"w", qw}}}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: ros2_cdr_samples <out dir> <scenario>\n";
    return 2;
  }
  const std::string dir = argv[1];
  try {
    geo::Twist_ twist;
    twist.linear_().x_(1.5);
    twist.angular_().z_(-0.6);
    write_sample<geo::Twist_PubSubType>(dir, "geometry_msgs/Twist", twist,
                                        {{"linear", {{"x", 1.5}, {"y", 0.0}, {"z", 0.0}}},
                                         {"angular", {{"x", 0.0}, {"y", 0.0}, {"z", -0.6}}}});

    nav_msgs::msg::dds_::Odometry_ odom;
    odom.header_(header_of(1700000000, 123456789, "odom"));
    odom.child_frame_id_("r1/base_link");
    odom.pose_().pose_(pose_of(3.5, -2.25, 0.5, 0.8660254037844386));
    Json covariance = Json::array();
    for (int i = 0; i < 36; ++i) {
      odom.pose_().covariance_()[static_cast<std::size_t>(i)] = i * 0.5;
      covariance.push_back(i * 0.5);
    }
    odom.twist_().twist_().linear_().x_(1.0);
    odom.twist_().twist_().angular_().z_(0.3);
    Json zeros = Json::array();
    for (int i = 0; i < 36; ++i) zeros.push_back(0.0);
    write_sample<nav_msgs::msg::dds_::Odometry_PubSubType>(
        dir, "nav_msgs/Odometry", odom,
        {{"header", header_json(1700000000, 123456789, "odom")},
         {"child_frame_id", "r1/base_link"},
         {"pose",
          {{"pose", pose_json(3.5, -2.25, 0.5, 0.8660254037844386)}, {"covariance", covariance}}},
         {"twist",
          {{"twist",
            {{"linear", {{"x", 1.0}, {"y", 0.0}, {"z", 0.0}}},
             {"angular", {{"x", 0.0}, {"y", 0.0}, {"z", 0.3}}}}},
           {"covariance", zeros}}}});

    vantage_interfaces::msg::dds_::BearingArray_ scan;
    scan.header_(header_of(1700000001, 5, "r2/base_link"));
    Json bearings = Json::array();
    for (const auto& [id, z] :
         std::vector<std::pair<std::string, double>>{{"t1", 0.5119415593073419}, {"t22", -3.0}}) {
      vantage_interfaces::msg::dds_::Bearing_ b;
      b.target_id_(id);
      b.bearing_(z);
      scan.bearings_().push_back(b);
      bearings.push_back({{"target_id", id}, {"bearing", z}});
    }
    write_sample<vantage_interfaces::msg::dds_::BearingArray_PubSubType>(
        dir, "vantage_interfaces/BearingArray", scan,
        {{"header", header_json(1700000001, 5, "r2/base_link")}, {"bearings", bearings}});

    geo::PoseStamped_ stamped;
    stamped.header_(header_of(7, 8, "map"));
    stamped.pose_(pose_of(1.0, 2.0, 0.0, 1.0));
    write_sample<geo::PoseStamped_PubSubType>(
        dir, "geometry_msgs/PoseStamped", stamped,
        {{"header", header_json(7, 8, "map")}, {"pose", pose_json(1.0, 2.0, 0.0, 1.0)}});

    nav_msgs::msg::dds_::Path_ path;
    path.header_(header_of(9, 10, "map"));
    Json poses = Json::array();
    for (int i = 0; i < 3; ++i) {
      geo::PoseStamped_ p;
      p.header_(header_of(9, static_cast<unsigned>(i), "map"));
      p.pose_(pose_of(i, -i, 0.0, 1.0));
      path.poses_().push_back(p);
      poses.push_back({{"header", header_json(9, static_cast<unsigned>(i), "map")},
                       {"pose", pose_json(i, -i, 0.0, 1.0)}});
    }
    write_sample<nav_msgs::msg::dds_::Path_PubSubType>(
        dir, "nav_msgs/Path", path, {{"header", header_json(9, 10, "map")}, {"poses", poses}});

    geo::PoseWithCovarianceStamped_ estimate;
    estimate.header_(header_of(11, 12, "map"));
    estimate.pose_().pose_(pose_of(10.0, 5.0, 0.0, 1.0));
    Json cov = Json::array();
    for (int i = 0; i < 36; ++i) {
      const double v = i == 0 ? 0.5 : i == 1 || i == 6 ? -0.1 : i == 7 ? 0.25 : 0.0;
      estimate.pose_().covariance_()[static_cast<std::size_t>(i)] = v;
      cov.push_back(v);
    }
    write_sample<geo::PoseWithCovarianceStamped_PubSubType>(
        dir, "geometry_msgs/PoseWithCovarianceStamped", estimate,
        {{"header", header_json(11, 12, "map")},
         {"pose", {{"pose", pose_json(10.0, 5.0, 0.0, 1.0)}, {"covariance", cov}}}});

    // The mirror of one record line (two robots, a bearing, two targets).
    const vantage::Scenario scenario = vantage::load_scenario(argv[2]);
    vantage::RecordLine line;
    line.k = 4;
    line.robots = {{"r1", {1.0, 2.0, 0.5}, 0.6}, {"r2", {0.0, 15.0, -0.3}, 0.0}};
    line.observations = {{"r1", "t1", 0.25, std::nullopt, std::nullopt}};
    for (const auto& t : scenario.targets) {
      vantage::RecordTarget target;
      target.id = t.id;
      target.estimate = t.estimate;
      target.information[0] = t.information(0, 0);
      target.information[1] = t.information(0, 1);
      target.information[2] = t.information(1, 1);
      target.truth = t.position;
      line.targets.push_back(target);
    }
    namespace mirror = vantage::dds::ros2;
    write_sample<visualization_msgs::msg::dds_::MarkerArray_PubSubType>(
        dir, "visualization_msgs/MarkerArray",
        mirror::mission_markers(scenario, line, "map", time_of(13, 14)),
        {{"markers",
          {{"0",
            {{"header", header_json(13, 14, "map")},
             {"ns", "ellipses"},
             {"id", 0},
             {"type", 4},
             {"action", 0}}},
           {"1", {{"ns", "no_go"}, {"id", 0}, {"type", 4}}},
           {"4",
            {{"ns", "bearings"},
             {"type", 5},
             {"points", {{"0", {{"x", 1.0}, {"y", 2.0}, {"z", 0.0}}}}}}}}}});
    write_sample<geo::PoseWithCovarianceStamped_PubSubType>(
        dir, "geometry_msgs/PoseWithCovarianceStamped",
        mirror::target_estimate(line.targets[1], "map", time_of(1, 2)),
        {{"header", header_json(1, 2, "map")},
         {"pose",
          {{"pose", {{"position", {{"x", 19.0}, {"y", 11.0}}}}},
           {"covariance", {{"0", 4.0 / 3.0}, {"1", -1.0 / 3.0}, {"7", 1.0 / 3.0}}}}}},
        ".mirror");
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
