// vantage_agent: one robot. Wiring only: flags -> AgentNode -> DDS runner.
#include <CLI/CLI.hpp>
#include <iostream>

#include "vantage/agent/agent_node.hpp"
#include "vantage/core/scenario.hpp"
#include "vantage/runner/dds_runner.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Vantage robot agent: moves one robot, takes its bearings, applies its plans"};
  vantage::runner::ProcessFlags flags;
  std::string robot;
  vantage::runner::add_process_flags(app, flags);
  app.add_option("--robot", robot, "Id of the robot this process drives (as in the scenario)")->required();
  CLI11_PARSE(app, argc, argv);
  const std::string prefix = "agent " + robot;
  try {
    const vantage::Scenario scenario = vantage::runner::load_for_process(flags);
    const int index = vantage::robot_index(scenario, robot);
    if (index < 0) throw std::invalid_argument("--robot: no robot '" + robot + "' in " + scenario.source);
    vantage::agent::AgentOptions options;
    options.mode = scenario.planner.mode;
    options.method = scenario.planner.method;
    options.logger = [&](const std::string& m) { vantage::runner::log_line(prefix, m); };
    options.realtime = flags.realtime;
    vantage::agent::AgentNode node(scenario, static_cast<std::size_t>(index), options);
    vantage::runner::install_signal_handlers();
    return vantage::runner::run_over_dds(
        node, vantage::runner::run_options(vantage::runner::Role::agent, vantage::agent_participant_name(robot), flags,
                                           scenario, prefix));
  } catch (const std::exception& e) {
    vantage::runner::log_line(prefix, e.what());
    return 2;
  }
}
