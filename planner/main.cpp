// vantage_planner: the central planner. Wiring only: flags -> PlannerNode -> DDS runner.
#include <CLI/CLI.hpp>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/planner/planner_node.hpp"
#include "vantage/planning/search_size.hpp"
#include "vantage/runner/dds_runner.hpp"

namespace {

int run_planner(int argc, char** argv) {
  namespace app = vantage::app;
  namespace runner = vantage::runner;
  CLI::App cli{
      "Vantage central planner: fuses every robot's bearings (EIF) and plans all robots "
      "(EETS[+SQP])"};
  runner::ProcessFlags flags;
  std::optional<double> budget;
  runner::add_process_flags(cli, flags, "Seconds to wait for the world of the run to appear");
  cli.add_option("--plan-budget", budget,
                 "Seconds allowed per plan (default: unlimited, exact; needed in lockstep when the "
                 "exact search is "
                 "too large, docs/model.md section 6)");
  vantage::PlanningOptions planning;
  cli.add_option("--threads", planning.threads,
                 "Threads of the exact search (the same plan as one thread)")
      ->check(CLI::Range(1, vantage::PlanningOptions::kMaxThreads))
      ->capture_default_str();
  cli.add_option("--node-budget", planning.node_budget,
                 "Stop the exact search after this many nodes and leaves (best plan so far, with a "
                 "proven bound)")
      ->check(CLI::PositiveNumber);
  if (const auto exit = app::parse_command_line(cli, argc, argv)) return *exit;
  app::setup_logging(vantage::kPlannerParticipantName, flags.log_level);
  const vantage::Logger log = app::logger();
  try {
    const vantage::Scenario scenario = runner::load_for_process(flags);
    if (scenario.planner.mode != vantage::PlanningMode::centralised)
      throw std::invalid_argument(
          "the scenario is decentralised: no planner process runs (each agent plans itself)");
    // Lockstep without a plan budget: every plan runs to its proven optimum, and the world
    // would time the run out on a search that cannot finish. Refused before DDS starts.
    if (!budget && planning.node_budget == 0 && !flags.realtime)
      if (const vantage::Status why = vantage::exact_search_refusal(scenario); !why.ok())
        throw std::invalid_argument(why.message());
    vantage::planner::PlannerOptions options;
    options.method = scenario.planner.method;
    options.plan_budget_seconds = budget;
    options.planning = planning;
    options.logger = log;
    options.realtime = flags.realtime;
    const runner::RunOptions run = runner::run_options(
        runner::Role::planner, vantage::kPlannerParticipantName, flags, scenario);
    options.incarnation = run.incarnation;
    vantage::planner::PlannerNode node(scenario, options);
    runner::install_signal_handlers();
    return runner::run_over_dds(node, run);
  } catch (const std::exception& e) {
    app::log_lines(log, vantage::LogLevel::error, e.what());
    return app::exit_code::bad_input;
  }
}

}  // namespace

// Every local of run_planner (the DDS participants, the outputs) is gone when it returns.
int main(int argc, char** argv) { vantage::runner::end_process(run_planner(argc, argv)); }
