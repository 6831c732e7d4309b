// vantage_agent: one robot. Wiring only: flags -> AgentNode -> DDS runner.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "src/ros2_robot.hpp"
#include "vantage/agent/agent_node.hpp"
#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/runner/dds_runner.hpp"

namespace {

int run_agent(int argc, char** argv) {
  namespace app = vantage::app;
  namespace runner = vantage::runner;
  CLI::App cli{"Vantage robot agent: moves one robot, takes its bearings, applies its plans"};
  runner::ProcessFlags flags;
  std::string robot;
  runner::add_process_flags(cli, flags, "Seconds to wait for the world of the run to appear");
  cli.add_option("--robot", robot, "Id of the robot this process drives (as in the scenario)")
      ->required();
  std::string robot_io, ros_namespace;
  cli.add_option(
      "--robot-io", robot_io,
      "How the agent reaches its robot: simulated (its own body) or ros2 (a ROS 2 robot over DDS, "
      "real time only; docs/ros2.md); default: the scenario's robots[i].io");
  cli.add_option("--ros-namespace", ros_namespace,
                 "ROS 2 namespace of the robot's topics (default: the scenario's "
                 "robots[i].ros_namespace, else /<id>)");
  if (const auto exit = app::parse_command_line(cli, argc, argv)) return *exit;
  app::setup_logging("agent " + robot, flags.log_level);
  const vantage::Logger log = app::logger();
  try {
    vantage::Scenario scenario = runner::load_for_process(flags);
    const int index = vantage::robot_index(scenario, robot);
    if (index < 0)
      throw std::invalid_argument("--robot: no robot '" + robot + "' in " + scenario.source);
    vantage::RobotSpec& spec = scenario.robots[static_cast<std::size_t>(index)];
    if (!robot_io.empty())
      spec.io = vantage::app::flag_value("--robot-io", vantage::parse_robot_io(robot_io));
    if (!ros_namespace.empty()) {
      if (const vantage::Status why = vantage::ros_namespace_problem(ros_namespace); !why.ok())
        throw std::invalid_argument("--ros-namespace: " + why.message() + ", got '" +
                                    ros_namespace + "'");
      spec.ros_namespace = ros_namespace;
    }
    if (!flags.realtime)
      if (const vantage::Status why = vantage::ros2_lockstep_refusal(scenario); !why.ok())
        throw std::invalid_argument(why.message());
    vantage::agent::AgentOptions options;
    options.mode = scenario.planner.mode;
    options.method = scenario.planner.method;
    options.logger = log;
    options.realtime = flags.realtime;
    // Tests only (docs/failures.md): "ROBOT:K" drops the planner's plan of step K for ROBOT.
    if (const char* ignore = std::getenv("VANTAGE_TEST_IGNORE_PLAN"); ignore && *ignore) {
      const std::string value = ignore;
      const auto colon = value.rfind(':');
      std::size_t used = 0;
      int step = -1;
      try {
        step = std::stoi(value.substr(colon == std::string::npos ? 0 : colon + 1), &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (colon == std::string::npos || used == 0 || colon + 1 + used != value.size() || step < 0)
        throw std::invalid_argument("VANTAGE_TEST_IGNORE_PLAN: expected ROBOT:STEP, got '" + value +
                                    "'");
      if (value.substr(0, colon) == robot) options.ignore_plan_of_step = step;
    }
    runner::install_signal_handlers();
    std::unique_ptr<vantage::agent::RobotIo> body;
    if (spec.io == vantage::RobotIoKind::ros2) {
      vantage::agent::Ros2RobotOptions ros;
      ros.domain = flags.domain;
      ros.profile_file = flags.profile;
      ros.ros_namespace = vantage::ros_namespace_of(spec);
      ros.startup_timeout = flags.startup_timeout;
      ros.logger = log;
      ros.interrupted = [] { return runner::stop_requested().load(); };
      try {
        body = std::make_unique<vantage::agent::Ros2Robot>(scenario,
                                                           static_cast<std::size_t>(index), ros);
      } catch (const vantage::agent::NoOdometryError& e) {
        app::log_lines(log, vantage::LogLevel::error, e.what());
        return runner::stop_requested().load() ? app::exit_code::interrupted
                                               : app::exit_code::failed;
      }
    }
    vantage::agent::AgentNode node(scenario, static_cast<std::size_t>(index), options,
                                   std::move(body));
    return runner::run_over_dds(
        node, runner::run_options(runner::Role::agent, vantage::agent_participant_name(robot),
                                  flags, scenario, robot));
  } catch (const std::exception& e) {
    app::log_lines(log, vantage::LogLevel::error, e.what());
    return app::exit_code::bad_input;
  }
}

}  // namespace

// Every local of run_agent (the DDS participants, the outputs) is gone when it returns.
int main(int argc, char** argv) { vantage::runner::end_process(run_agent(argc, argv)); }
