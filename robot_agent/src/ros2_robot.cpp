#include "ros2_robot.hpp"

#include <geometry_msgsPubSubTypes.h>
#include <nav_msgsPubSubTypes.h>
#include <vantage_interfacesPubSubTypes.h>

#include <cmath>

#include "vantage/dds/ros2.hpp"
#include "vantage/model/motion.hpp"

namespace vantage::agent {

namespace r2 = vantage::dds::ros2;
using OdometryMsg = nav_msgs::msg::dds_::Odometry_;
using BearingArrayMsg = vantage_interfaces::msg::dds_::BearingArray_;
using TwistMsg = geometry_msgs::msg::dds_::Twist_;

namespace {
double seconds_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
double seconds_of(const builtin_interfaces::msg::dds_::Time_& t) {
  return static_cast<double>(t.sec_()) + 1e-9 * static_cast<double>(t.nanosec_());
}
}  // namespace

struct Ros2Robot::Dds {
  r2::Ros2Participant participant;
  r2::Writer<geometry_msgs::msg::dds_::Twist_PubSubType, TwistMsg> cmd;
  r2::Reader<nav_msgs::msg::dds_::Odometry_PubSubType, OdometryMsg> odom;
  r2::Reader<vantage_interfaces::msg::dds_::BearingArray_PubSubType, BearingArrayMsg> bearings;
  Dds(const r2::ParticipantOptions& po, Ros2Robot& robot)
      : participant(po),
        cmd(participant, robot.cmd_topic_),
        odom(participant, robot.odom_topic_,
             [&robot](const OdometryMsg& m) {
               const auto& p = m.pose_().pose_();
               robot.on_odometry({seconds_of(m.header_().stamp_()), p.position_().x_(),
                                  p.position_().y_(), p.orientation_().x_(), p.orientation_().y_(),
                                  p.orientation_().z_(), p.orientation_().w_()});
             }),
        bearings(participant, robot.bearings_topic_, [&robot](const BearingArrayMsg& m) {
          ScanReading scan;
          scan.stamp = seconds_of(m.header_().stamp_());
          for (const auto& b : m.bearings_())
            scan.bearings.push_back({b.target_id_(), b.bearing_()});
          robot.on_scan(std::move(scan));
        }) {}
};

Ros2Robot::Ros2Robot(const Scenario& scenario, std::size_t robot_index,
                     const Ros2RobotOptions& options)
    : scenario_(scenario),
      spec_(scenario.robots.at(robot_index)),
      odom_topic_(r2::topic_name(options.ros_namespace, "odom")),
      bearings_topic_(r2::topic_name(options.ros_namespace, "bearings")),
      cmd_topic_(r2::topic_name(options.ros_namespace, "cmd_vel")),
      logger_(options.logger),
      gate_(scenario, spec_, options.logger, odom_topic_, bearings_topic_) {
  spec_.io = RobotIoKind::ros2;
  spec_.ros_namespace = options.ros_namespace;
  dds_ = std::make_unique<Dds>(r2::ParticipantOptions{options.domain, options.profile_file,
                                                      "vantage-ros2/agent/" + spec_.id, logger_},
                               *this);
  commands_ = std::thread([this] { command_loop(); });
  std::unique_lock lock(mutex_);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(options.startup_timeout));
  bool interrupted = false;
  while (!latest_pose_ && std::chrono::steady_clock::now() < deadline &&
         !(interrupted = options.interrupted()))
    changed_.wait_for(lock, std::chrono::milliseconds(100));
  if (!latest_pose_) {
    lock.unlock();
    shut_down();  // no destructor runs for a constructor that throws
    if (interrupted)
      throw NoOdometryError("interrupted while waiting for the odometry on " + odom_topic_);
    throw NoOdometryError("no odometry of robot '" + spec_.id + "' on DDS topic " + odom_topic_ +
                          " (ROS 2 topic " + options.ros_namespace +
                          "/odom) within the startup timeout of " +
                          std::to_string(static_cast<int>(options.startup_timeout)) + " s");
  }
  step_pose_ = *latest_pose_;
  logger_.info("ROS 2 robot '" + spec_.id + "': odometry on " + odom_topic_ + ", bearings on " +
               bearings_topic_ + ", commands on " + cmd_topic_);
}

Ros2Robot::~Ros2Robot() { shut_down(); }

void Ros2Robot::shut_down() {
  stop();
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  changed_.notify_all();
  if (commands_.joinable()) commands_.join();
  dds_.reset();
}

void Ros2Robot::on_odometry(const OdometryReading& reading) {
  {
    std::lock_guard lock(mutex_);
    const std::optional<Pose> pose = gate_.admit(reading, seconds_now());
    if (!pose) return;
    latest_pose_ = pose;
    latest_arrival_ = std::chrono::steady_clock::now();
  }
  changed_.notify_all();
}

void Ros2Robot::on_scan(ScanReading reading) {
  std::lock_guard lock(mutex_);
  if (!gate_.admit(reading, seconds_now())) return;
  scans_.push_back(std::move(reading));
  while (scans_.size() > 64) scans_.pop_front();
}

ObservationsMsg Ros2Robot::observe(int k, const std::vector<Eigen::Vector2d>& /*truth*/) {
  std::lock_guard lock(mutex_);
  step_pose_ = *latest_pose_;
  ObservationsMsg msg{.robot_id = spec_.id, .k = k, .pose = step_pose_, .bearings = {}};
  if (k == 0) return msg;  // the prior stands at step 0 (docs/model.md §1)
  // The latest scan taken within the step that ends now; older ones were another step's.
  const double now = seconds_now();
  for (auto it = scans_.rbegin(); it != scans_.rend(); ++it) {
    if (it->stamp <= now - scenario_.step_duration) break;
    if (it->stamp > now) continue;
    msg.bearings = it->bearings;
    break;
  }
  scans_.clear();
  return msg;
}

DoneMsg Ros2Robot::apply(int k, std::vector<double> controls, PlanSource source) {
  const double omega = controls.front();
  {
    std::lock_guard lock(mutex_);
    if (!stopped_ && fault_.empty()) {
      driving_ = true;
      omega_ = omega;
    }
  }
  publish_command(spec_.speed, omega);  // at once; the loop repeats it every substep
  // The pose it should reach; the next step's observations carry the measured one.
  const Pose predicted =
      propagate_unicycle(spec_, step_pose_, omega, scenario_.step_duration, scenario_.substeps);
  return {.robot_id = spec_.id,
          .k = k,
          .omega = omega,
          .pose = predicted,
          .plan_source = source,
          .controls = std::move(controls)};
}

void Ros2Robot::publish_command(double speed, double omega) {
  {
    std::lock_guard lock(mutex_);
    if (stopped_ || !fault_.empty()) speed = omega = 0.0;
  }
  TwistMsg twist;
  twist.linear_().x_(speed);
  twist.angular_().z_(omega);
  dds_->cmd.write(twist);
}

void Ros2Robot::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopped_) return;
    stopped_ = true;
    driving_ = false;
  }
  if (!dds_) return;
  publish_command(0.0, 0.0);
  dds_->cmd.wait_acknowledged(std::chrono::milliseconds(300));
  logger_.info("ROS 2 robot '" + spec_.id + "' stopped: zero Twist on " + cmd_topic_);
}

std::string Ros2Robot::fault() const {
  std::lock_guard lock(mutex_);
  return fault_;
}

RejectCounts Ros2Robot::take_rejected() {
  std::lock_guard lock(mutex_);
  return gate_.take_rejected();
}

void Ros2Robot::command_loop() {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(scenario_.step_duration / scenario_.substeps));
  const auto stale_after = std::chrono::duration<double>(2.0 * scenario_.step_duration);
  auto next = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  while (!quit_) {
    next += period;
    if (changed_.wait_until(lock, next, [this] { return quit_; })) break;
    // Odometry stale for more than two steps: the robot cannot be planned for (docs/ros2.md).
    if (latest_pose_ && fault_.empty() && !stopped_ &&
        std::chrono::steady_clock::now() - latest_arrival_ > stale_after) {
      fault_ = "odometry on " + odom_topic_ + " stale for more than two steps (" +
               std::to_string(2.0 * scenario_.step_duration) + " s): robot '" + spec_.id +
               "' stopped";
      driving_ = false;
    }
    const bool drive = driving_ && !stopped_ && fault_.empty();
    const double omega = omega_;
    if (!latest_pose_) continue;  // before the first odometry nobody is listening yet
    lock.unlock();
    TwistMsg twist;
    if (drive) {
      twist.linear_().x_(spec_.speed);
      twist.angular_().z_(omega);
    }
    dds_->cmd.write(twist);
    lock.lock();
  }
}

}  // namespace vantage::agent
