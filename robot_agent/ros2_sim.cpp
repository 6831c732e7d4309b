// vantage_ros2_sim: plays the scenario's robots as ROS 2 robots (docs/ros2.md), speaking
// only ROS 2 types: for each robot it subscribes <ns>/cmd_vel (geometry_msgs/Twist),
// integrates the scenario's motion model one substep (step_duration / substeps) at a time
// with the latest command, and publishes <ns>/odom (nav_msgs/Odometry) and the simulated
// sensor's bearings of the true targets on <ns>/bearings (vantage_interfaces/BearingArray),
// the same sensor model and noise as the agent's simulated body. Until a robot's first
// command it stands still. Runs until SIGINT/SIGTERM (or --seconds).
//
// Faults for the tests (docs/ros2.md, "Faults"), from the first SIGUSR1 on: --mute R stops
// robot R's odometry and bearings (a robot whose driver died); --flood R adds bad odometry
// of robot R after every good one (NaN, a jump, a stamp in the future, in turn).
#include <geometry_msgsPubSubTypes.h>
#include <nav_msgsPubSubTypes.h>
#include <vantage_interfacesPubSubTypes.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <mutex>
#include <thread>

#include "vantage/agent/robot_io.hpp"
#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/dds/ros2.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/runner/dds_runner.hpp"

namespace {

namespace r2 = vantage::dds::ros2;
using OdometryMsg = nav_msgs::msg::dds_::Odometry_;
using BearingArrayMsg = vantage_interfaces::msg::dds_::BearingArray_;
using TwistMsg = geometry_msgs::msg::dds_::Twist_;

struct SimulatedRos2Robot {
  vantage::RobotSpec spec;
  std::string ns;
  vantage::Pose pose;
  std::mutex mutex;  // the command, written on a Fast DDS thread
  double speed = 0.0, omega = 0.0;
  std::uint64_t commands = 0;
  bool muted = false, flooded = false;
  std::unique_ptr<r2::Writer<nav_msgs::msg::dds_::Odometry_PubSubType, OdometryMsg>> odom;
  std::unique_ptr<
      r2::Writer<vantage_interfaces::msg::dds_::BearingArray_PubSubType, BearingArrayMsg>>
      bearings;
  std::unique_ptr<r2::Reader<geometry_msgs::msg::dds_::Twist_PubSubType, TwistMsg>> cmd;
};

OdometryMsg odometry_of(const SimulatedRos2Robot& robot,
                        const builtin_interfaces::msg::dds_::Time_& stamp) {
  OdometryMsg m;
  m.header_().stamp_(stamp);
  m.header_().frame_id_("odom");
  m.child_frame_id_(robot.spec.id + "/base_link");
  auto& pose = m.pose_().pose_();
  pose.position_().x_(robot.pose.x);
  pose.position_().y_(robot.pose.y);
  // A rotation about z by the heading (REP 103).
  pose.orientation_().z_(std::sin(robot.pose.phi / 2.0));
  pose.orientation_().w_(std::cos(robot.pose.phi / 2.0));
  m.twist_().twist_().linear_().x_(robot.speed);
  m.twist_().twist_().angular_().z_(robot.omega);
  return m;
}

std::atomic<bool> faults_on{false};
extern "C" void on_usr1(int) { faults_on.store(true); }

}  // namespace

int main(int argc, char** argv) {
  namespace app = vantage::app;
  namespace runner = vantage::runner;
  CLI::App cli{
      "Vantage ROS 2 robot simulator: plays the scenario's robots as ROS 2 robots (odom, bearings, "
      "cmd_vel)"};
  std::string scenario_file, profile;
  int domain = 0;
  std::vector<std::string> only;
  double seconds = 0.0;
  std::vector<std::string> muted, flooded;
  vantage::LogLevel level = vantage::LogLevel::info;
  cli.add_option("--scenario", scenario_file, "Scenario file (YAML or JSON)")->required();
  cli.add_option("--domain", domain, "DDS domain id")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  cli.add_option("--dds-profile", profile,
                 "Fast DDS XML profile file (default: the built-in localhost-only profile)");
  cli.add_option("--robot", only,
                 "Play only these robots (repeatable; default: every robot of the scenario)");
  cli.add_option("--mute", muted,
                 "Fault from the first SIGUSR1 on: stop publishing this robot's odometry and "
                 "bearings (repeatable)");
  cli.add_option("--flood", flooded,
                 "Fault from the first SIGUSR1 on: publish bad odometry of this robot besides the "
                 "good (repeatable)");
  cli.add_option("--seconds", seconds,
                 "Stop after this many seconds (default: run until SIGINT/SIGTERM)");
  cli.add_option("--log-level", level, "Log level")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, vantage::LogLevel>{{"debug", vantage::LogLevel::debug},
                                                   {"info", vantage::LogLevel::info},
                                                   {"warn", vantage::LogLevel::warn},
                                                   {"error", vantage::LogLevel::error}}));
  if (const auto exit = app::parse_command_line(cli, argc, argv)) return *exit;
  app::setup_logging("ros2 sim", level);
  const vantage::Logger log = app::logger();
  try {
    const vantage::Scenario scenario = vantage::load_scenario(scenario_file);
    for (const std::vector<std::string>* ids : {&only, &muted, &flooded})
      for (const std::string& id : *ids)
        if (vantage::robot_index(scenario, id) < 0)
          throw std::invalid_argument("--robot: no robot '" + id + "' in " + scenario.source);
    runner::install_signal_handlers();
    std::signal(SIGUSR1, on_usr1);
    r2::Ros2Participant participant({domain, profile, "vantage_ros2_sim", log});
    std::vector<std::unique_ptr<SimulatedRos2Robot>> robots;
    for (const vantage::RobotSpec& spec : scenario.robots) {
      if (!only.empty() && std::find(only.begin(), only.end(), spec.id) == only.end()) continue;
      auto robot = std::make_unique<SimulatedRos2Robot>();
      robot->spec = spec;
      robot->ns = vantage::ros_namespace_of(spec);
      robot->pose = spec.pose;
      robot->muted = std::find(muted.begin(), muted.end(), spec.id) != muted.end();
      robot->flooded = std::find(flooded.begin(), flooded.end(), spec.id) != flooded.end();
      robot->odom = std::make_unique<decltype(robot->odom)::element_type>(
          participant, r2::topic_name(robot->ns, "odom"));
      robot->bearings = std::make_unique<decltype(robot->bearings)::element_type>(
          participant, r2::topic_name(robot->ns, "bearings"));
      SimulatedRos2Robot* self = robot.get();
      robot->cmd = std::make_unique<decltype(robot->cmd)::element_type>(
          participant, r2::topic_name(robot->ns, "cmd_vel"), [self](const TwistMsg& t) {
            std::lock_guard lock(self->mutex);
            // Only finite commands move the robot; anything else stops it.
            const bool finite = std::isfinite(t.linear_().x_()) && std::isfinite(t.angular_().z_());
            self->speed = finite ? t.linear_().x_() : 0.0;
            self->omega = finite ? t.angular_().z_() : 0.0;
            ++self->commands;
          });
      log.info("playing robot '" + spec.id + "' under " + robot->ns);
      robots.push_back(std::move(robot));
    }
    std::vector<Eigen::Vector2d> truth;
    for (const auto& t : scenario.targets) truth.push_back(t.position);
    const double dt = scenario.step_duration / scenario.substeps;
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(dt));
    const auto begin = std::chrono::steady_clock::now();
    auto next = begin;
    int scan = 0;  // the noise's step index: one scan per substep
    while (!runner::stop_requested().load()) {
      if (seconds > 0.0 &&
          std::chrono::steady_clock::now() - begin > std::chrono::duration<double>(seconds))
        break;
      const auto stamp = r2::to_stamp(std::chrono::system_clock::now());
      ++scan;
      for (auto& robot : robots) {
        double speed = 0.0, omega = 0.0;
        {
          std::lock_guard lock(robot->mutex);
          speed = robot->speed;
          omega = robot->omega;
        }
        const bool faulty = faults_on.load();
        const bool silent = robot->muted && faulty;
        if (!silent) robot->odom->write(odometry_of(*robot, stamp));
        if (robot->flooded && faulty) {
          OdometryMsg bad = odometry_of(*robot, stamp);
          switch (scan % 3) {
            case 0:
              bad.pose_().pose_().position_().x_(std::nan(""));
              break;
            case 1:
              bad.pose_().pose_().position_().y_(robot->pose.y + 1000.0);
              break;  // farther than it can move
            default:
              bad.header_().stamp_().sec_(bad.header_().stamp_().sec_() + 60);  // a minute ahead
          }
          robot->odom->write(bad);
        }
        BearingArrayMsg bearings;
        bearings.header_().stamp_(stamp);
        bearings.header_().frame_id_(robot->spec.id + "/base_link");
        for (const vantage::BearingSample& b :
             vantage::agent::simulated_bearings(scenario, robot->spec, robot->pose, scan, truth)) {
          vantage_interfaces::msg::dds_::Bearing_ out;
          out.target_id_(b.target_id);
          out.bearing_(b.bearing);
          bearings.bearings_().push_back(out);
        }
        if (!silent) robot->bearings->write(bearings);
        // One substep of the scenario's motion model with the latest command.
        vantage::RobotSpec moving = robot->spec;
        moving.speed = speed;
        robot->pose = vantage::propagate_unicycle(moving, robot->pose, omega, dt, 1);
      }
      next += period;
      std::this_thread::sleep_until(next);
    }
    for (const auto& robot : robots) {
      std::lock_guard lock(robot->mutex);
      log.info("robot '" + robot->spec.id + "': " + std::to_string(robot->commands) +
               " commands received, the last: linear.x " + std::to_string(robot->speed) +
               ", angular.z " + std::to_string(robot->omega));
    }
    return app::exit_code::ok;
  } catch (const std::exception& e) {
    app::log_lines(log, vantage::LogLevel::error, e.what());
    return app::exit_code::bad_input;
  }
}
