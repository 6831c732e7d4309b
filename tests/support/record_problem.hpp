#pragma once
// The planning problem a record line was planned on: its robots' poses and its fused state
// (docs/record.md), for tests and benchmarks that replan recorded steps.

#include <algorithm>
#include <string>
#include <vector>

#include "vantage/core/problem.hpp"
#include "vantage/core/record.hpp"

namespace vantage::testing {

/// The problem of `line`: the robots it lists (or only those of `only`, in scenario order),
/// at their recorded poses, on its recorded fused state.
inline PlanningProblem problem_of(const Scenario& s, const RecordLine& line, const std::vector<std::string>& only = {}) {
  std::vector<std::size_t> robots;
  std::vector<Pose> poses(s.robots.size());
  for (std::size_t i = 0; i < s.robots.size(); ++i)
    for (const auto& r : line.robots)
      if (s.robots[i].id == r.id && (only.empty() || std::find(only.begin(), only.end(), r.id) != only.end())) {
        robots.push_back(i);
        poses[i] = r.pose;
      }
  return make_problem(s, robots, poses, recorded_state(line));
}

}  // namespace vantage::testing
