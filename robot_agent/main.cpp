// vantage_agent: one robot. Wiring only: flags -> AgentNode -> DDS runner.
#include <CLI/CLI.hpp>
#include <exception>
#include <stdexcept>

#include "vantage/agent/agent_node.hpp"
#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/runner/dds_runner.hpp"

int main(int argc, char** argv) {
  namespace app = vantage::app;
  namespace runner = vantage::runner;
  CLI::App cli{"Vantage robot agent: moves one robot, takes its bearings, applies its plans"};
  runner::ProcessFlags flags;
  std::string robot;
  runner::add_process_flags(cli, flags, "Seconds to wait for the world of the run to appear");
  cli.add_option("--robot", robot, "Id of the robot this process drives (as in the scenario)")->required();
  if (const auto exit = app::parse_command_line(cli, argc, argv)) return *exit;
  app::setup_logging("agent " + robot, flags.log_level);
  const vantage::Logger log = app::logger();
  try {
    const vantage::Scenario scenario = runner::load_for_process(flags);
    const int index = vantage::robot_index(scenario, robot);
    if (index < 0) throw std::invalid_argument("--robot: no robot '" + robot + "' in " + scenario.source);
    vantage::agent::AgentOptions options;
    options.mode = scenario.planner.mode;
    options.method = scenario.planner.method;
    options.logger = log;
    options.realtime = flags.realtime;
    vantage::agent::AgentNode node(scenario, static_cast<std::size_t>(index), options);
    runner::install_signal_handlers();
    return runner::run_over_dds(
        node, runner::run_options(runner::Role::agent, vantage::agent_participant_name(robot), flags, scenario, robot));
  } catch (const std::exception& e) {
    app::log_lines(log, vantage::LogLevel::error, e.what());
    return app::exit_code::bad_input;
  }
}
