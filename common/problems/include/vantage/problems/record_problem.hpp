#pragma once
// The planning problem a record line was planned on: its robots' poses and its fused state
// (docs/record.md), for tests and benchmarks that replan recorded steps.

#include <algorithm>
#include <string>
#include <vector>

#include "vantage/io/record.hpp"
#include "vantage/planning/coordination.hpp"
#include "vantage/planning/problem.hpp"

namespace vantage::testing {

/// The problem of `line`: the robots it lists (or only those of `only`, in scenario order),
/// at their recorded poses, on its recorded fused state.
inline PlanningProblem problem_of(const Scenario& s, const RecordLine& line,
                                  const std::vector<std::string>& only = {}) {
  std::vector<std::size_t> robots;
  std::vector<Pose> poses(s.robots.size());
  for (std::size_t i = 0; i < s.robots.size(); ++i)
    for (const auto& r : line.robots)
      if (s.robots[i].id == r.id &&
          (only.empty() || std::find(only.begin(), only.end(), r.id) != only.end())) {
        robots.push_back(i);
        poses[i] = r.pose;
      }
  return make_problem(s, robots, poses, recorded_state(line));
}

/// Coordinated: `problem` (of the line after `previous`) with the warm start its agents
/// negotiate from when the same robots negotiated `previous` (docs/model.md §6): each robot's
/// controls of `previous`, shifted by one. Unchanged when some robot has no controls there.
inline PlanningProblem with_warm_start(PlanningProblem problem, const RecordLine& previous) {
  if (!previous.plan) return problem;
  std::vector<std::vector<double>> turn_rates;
  for (const PlanningRobot& r : problem.robots) {
    const auto& controls = previous.plan->controls;
    const auto it = std::find_if(controls.begin(), controls.end(),
                                 [&](const auto& c) { return c.first == r.spec.id; });
    if (it == controls.end()) return problem;
    turn_rates.push_back(it->second);
  }
  problem.warm_start = warm_start_from(turn_rates, problem.lookahead);
  return problem;
}

}  // namespace vantage::testing
