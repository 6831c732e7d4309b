#pragma once
// The k = 0 planning problems of the shipped scenarios (scenarios/*.yaml): tests and
// benchmarks read the files instead of rebuilding their contents by hand, so the scenario
// file is the one source of the reference layouts. VANTAGE_SOURCE_DIR (the source tree) is a
// compile definition of the test and benchmark targets.

#include <string>
#include <vector>

#include "vantage/estimation/filter.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/planning/problem.hpp"

namespace vantage::testing {

/// The problem at k = 0 of scenarios/`file`: initial poses, prior target information.
inline PlanningProblem scenario_problem(const std::string& file) {
  const Scenario scenario = load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/" + file);
  std::vector<Pose> poses;
  for (const auto& r : scenario.robots) poses.push_back(r.pose);
  return make_problem(scenario, poses, initial_state(scenario));
}

/// scenarios/default.yaml at k = 0: two robots, two targets, the paper's priors.
inline PlanningProblem default_problem() { return scenario_problem("default.yaml"); }

}  // namespace vantage::testing
