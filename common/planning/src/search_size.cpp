#include "vantage/planning/search_size.hpp"

#include <cmath>
#include <cstdio>

namespace vantage {

namespace {

/// "7.9e+22": the size of numbers that no one reads digit by digit.
std::string scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2g", value);
  return text;
}

}  // namespace

double exact_joint_plans(int turn_rate_options, int lookahead, std::size_t robots) {
  return std::pow(static_cast<double>(turn_rate_options),
                  static_cast<double>(lookahead) * static_cast<double>(robots));
}

bool within_exact_search_budget(double joint_plans) { return joint_plans <= kExactSearchBudget; }

Status exact_search_refusal(const Scenario& scenario) {
  if (scenario.planner.mode != PlanningMode::centralised) return {};
  const int options = scenario.planner.turn_rate_options, lookahead = scenario.planner.lookahead;
  const std::size_t robots = scenario.robots.size();
  const double joint_plans = exact_joint_plans(options, lookahead, robots);
  if (within_exact_search_budget(joint_plans)) return {};
  return Status::invalid_input(
      "the exact centralised search of '" + scenario.name + "' has " + std::to_string(options) +
      "^(" + std::to_string(lookahead) + "*" + std::to_string(robots) +
      ") = " + scientific(joint_plans) + " joint plans per step, beyond the budget of " +
      scientific(kExactSearchBudget) +
      " for an exact search without a time limit (docs/model.md §6, \"Search size\"); one plan "
      "may take minutes or hours. "
      "Give each plan a time budget and take the best plan found in it: --deadline SECONDS "
      "(vantage plan) or "
      "--plan-budget SECONDS (vantage run, vantage_planner), or a budget of search nodes per "
      "plan, --node-budget "
      "NODES; or plan robot by robot: mode: coordinated "
      "(--mode coordinated) or mode: decentralised (--mode decentralised)");
}

}  // namespace vantage
