#pragma once
// `vantage plan` (docs/plan-json.md): one-shot plan at k = 0 of a scenario, in-process, JSON out.

#include <optional>
#include <string>

#include "vantage/model/types.hpp"
#include "vantage/planning/planner.hpp"

namespace vantage::cli {

/// Command-line overrides of a scenario's planner settings.
struct PlannerOverrides {
  std::optional<std::string> mode;
  std::optional<std::string> method;
  std::optional<int> turn_rate_options;  ///< N_omega (flag --options)
  std::optional<int> lookahead;          ///< N
  std::optional<std::string> objective;
};

/// Applies overrides and re-validates; throws std::invalid_argument naming the flag.
void apply_overrides(Scenario& scenario, const PlannerOverrides& overrides);

/// The docs/plan-json.md JSON object for a result (one line, no newline). Throws
/// std::runtime_error when the objective or the tie-break is not finite (JSON cannot say so).
[[nodiscard]] std::string plan_json(const Scenario& scenario, const PlanningProblem& problem,
                                    const PlanResult& result);

/// Runs the command: loads, overrides, plans (with `planning`: threads, node budget),
/// returns the JSON line.
[[nodiscard]] std::string run_plan(const std::string& scenario_path,
                                   const PlannerOverrides& overrides,
                                   std::optional<double> deadline_seconds,
                                   const PlanningOptions& planning = {});

/// The command-line flags of the exact search's options, `--threads` and `--node-budget`
/// (vantage plan, vantage run, vantage_planner: one wording everywhere).
struct SearchFlagTexts {
  static constexpr const char* threads =
      "Threads of the centralised exact search (the same plan as one thread)";
  static constexpr const char* node_budget =
      "Stop the exact search after this many nodes and leaves (best plan so far, with a proven "
      "bound)";
};

}  // namespace vantage::cli
