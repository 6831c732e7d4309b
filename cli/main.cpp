// vantage: the command users type. Thin: parse flags, call the subcommand library, map
// errors to messages and exit codes (0 ok, 1 run failed, 2 bad input).
#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>

#include "vantage/cli/plan_command.hpp"
#include "vantage/core/scenario.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Vantage: trajectory planning for multiple robots in bearing-only target localisation"};
  app.require_subcommand(1);

  vantage::cli::PlannerOverrides plan_overrides;
  std::string plan_scenario;
  std::optional<double> plan_deadline;
  auto* plan = app.add_subcommand("plan", "Plan once at k = 0 of a scenario (no DDS); JSON on stdout");
  plan->add_option("--scenario", plan_scenario, "Scenario file (YAML or JSON)")->required();
  plan->add_option("--mode", plan_overrides.mode, "centralised | decentralised");
  plan->add_option("--method", plan_overrides.method, "eets | eets+sqp");
  plan->add_option("--options", plan_overrides.options, "Turn-rate options per step (N_omega)");
  plan->add_option("--lookahead", plan_overrides.lookahead, "Prediction steps (N)");
  plan->add_option("--objective", plan_overrides.objective, "min_eig | logdet | trace_cov");
  plan->add_option("--deadline", plan_deadline, "Stop the search after this many seconds");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*plan) {
      std::cout << vantage::cli::run_plan(plan_scenario, plan_overrides, plan_deadline) << "\n";
      return 0;
    }
  } catch (const vantage::ScenarioError& e) {
    std::cerr << "vantage: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "vantage: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vantage: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
