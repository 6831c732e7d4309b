// vantage_planner: the central planner. Wiring only: flags -> PlannerNode -> DDS runner.
#include <CLI/CLI.hpp>
#include <optional>

#include "vantage/core/scenario.hpp"
#include "vantage/planner/planner_node.hpp"
#include "vantage/runner/dds_runner.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Vantage central planner: fuses every robot's bearings (EIF) and plans all robots (EETS[+SQP])"};
  vantage::runner::ProcessFlags flags;
  std::optional<double> budget;
  vantage::runner::add_process_flags(app, flags);
  app.add_option("--plan-budget", budget, "Seconds allowed per plan (default: unlimited, exact)");
  CLI11_PARSE(app, argc, argv);
  const std::string prefix = "planner";
  try {
    const vantage::Scenario scenario = vantage::runner::load_for_process(flags);
    if (scenario.planner.mode != vantage::PlanningMode::centralised)
      throw std::invalid_argument("the scenario is decentralised: no planner process runs (agents plan alone)");
    vantage::planner::PlannerOptions options;
    options.method = scenario.planner.method;
    options.plan_budget_seconds = budget;
    options.logger = [&](const std::string& m) { vantage::runner::log_line(prefix, m); };
    options.realtime = flags.realtime;
    vantage::planner::PlannerNode node(scenario, options);
    vantage::runner::install_signal_handlers();
    return vantage::runner::run_over_dds(
        node, vantage::runner::run_options(vantage::runner::Role::planner, vantage::kPlannerParticipantName, flags,
                                           scenario, prefix));
  } catch (const std::exception& e) {
    vantage::runner::log_line(prefix, e.what());
    return 2;
  }
}
