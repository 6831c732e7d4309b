#include "vantage/cli/plan_command.hpp"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "vantage/app/command_line.hpp"
#include "vantage/estimation/filter.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/planning/search_size.hpp"

namespace vantage::cli {

void apply_overrides(Scenario& scenario, const PlannerOverrides& o) {
  if (o.mode) scenario.planner.mode = app::flag_value("--mode", parse_mode(*o.mode));
  if (o.method) scenario.planner.method = app::flag_value("--method", parse_method(*o.method));
  if (o.objective)
    scenario.planner.objective = app::flag_value("--objective", parse_objective(*o.objective));
  if (o.turn_rate_options) {
    if (*o.turn_rate_options < 1)
      throw std::invalid_argument("--options: must be >= 1, got " +
                                  std::to_string(*o.turn_rate_options));
    scenario.planner.turn_rate_options = *o.turn_rate_options;
  }
  if (o.lookahead) {
    if (*o.lookahead < 1)
      throw std::invalid_argument("--lookahead: must be >= 1, got " + std::to_string(*o.lookahead));
    scenario.planner.lookahead = *o.lookahead;
  }
  // The overridden scenario must keep the loader's bounds (docs/scenario.md), which depend
  // on these values (sequences per robot, the information and distance budgets).
  if (o.turn_rate_options || o.lookahead) {
    if (const Status problems = validate_scenario(scenario); !problems.ok()) {
      throw std::invalid_argument("--options / --lookahead: " + problems.message());
    }
  }
}

std::string plan_json(const Scenario& scenario, const PlanningProblem& problem,
                      const PlanResult& result) {
  // JSON has no NaN or infinity: nlohmann would write null next to status "optimal".
  if (!std::isfinite(result.objective) || !std::isfinite(result.tiebreak)) {
    throw std::runtime_error("plan: the objective of the plan is not finite (objective " +
                             std::to_string(result.objective) + ", tiebreak " +
                             std::to_string(result.tiebreak) +
                             "): the information lost its precision; see the bounds in "
                             "docs/scenario.md");
  }
  nlohmann::ordered_json j;
  j["objective"] = result.objective;
  j["tiebreak"] = result.tiebreak;
  j["mode"] = to_string(scenario.planner.mode);
  j["method"] = to_string(scenario.planner.method);
  nlohmann::ordered_json controls = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < problem.robots.size(); ++i)
    controls[problem.robots[i].spec.id] = result.robots[i].controls;
  j["controls"] = controls;
  j["evaluations"] = result.evaluations;
  j["seconds"] = result.seconds;
  j["status"] = to_string(result.status);
  // +infinity (no bound known: decentralised with several robots) has no JSON number: null.
  if (std::isfinite(result.bound)) {
    j["bound"] = result.bound;
    j["gap"] = result.gap();
  } else {
    j["bound"] = nullptr;
    j["gap"] = nullptr;
  }
  return j.dump();
}

std::string run_plan(const std::string& scenario_path, const PlannerOverrides& overrides,
                     std::optional<double> deadline_seconds, const PlanningOptions& planning) {
  Scenario scenario = load_scenario(scenario_path);
  apply_overrides(scenario, overrides);
  // Without a deadline the search runs to its proven optimum, however long that takes.
  if (!deadline_seconds && planning.node_budget == 0)
    if (const Status why = exact_search_refusal(scenario); !why.ok())
      throw std::invalid_argument("plan: " + why.message());
  std::vector<Pose> poses;
  for (const auto& r : scenario.robots) poses.push_back(r.pose);
  const PlanningProblem problem = make_problem(scenario, poses, initial_state(scenario));
  if (const Status why = problem.validate(); !why.ok()) throw std::invalid_argument(why.message());
  const auto planner = make_planner(scenario.planner.mode, scenario.planner.method,
                                    scenario.planner.coordination_rounds, planning);
  const Deadline deadline = deadline_seconds
                                ? Deadline::in(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                      std::chrono::duration<double>(*deadline_seconds)))
                                : Deadline::none();
  const PlanResult result = planner->plan(problem, deadline);
  if (!result.ok()) throw std::runtime_error(result.message);
  return plan_json(scenario, problem, result);
}

}  // namespace vantage::cli
