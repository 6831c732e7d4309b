#pragma once
// The EETS planner (docs/model.md §6): the entry point shared by the centralised, EETS + SQP
// and decentralised planners. Not part of the public API. Its stages are in
// candidate_tree.hpp, joint_search.hpp and zero_information.hpp.

#include "vantage/planning/plan_result.hpp"
#include "vantage/planning/problem.hpp"

namespace vantage::detail {

/// The EETS search proper: exact centralised search over all robots of `problem` (on
/// `options.threads` threads, stopped by `deadline` or `options.node_budget`, seeded with
/// `problem.warm_start`), then the zero-information rule per robot. `status` is optimal or
/// stopped (or invalid_problem).
[[nodiscard]] PlanResult solve_eets(const PlanningProblem& problem, const Deadline& deadline,
                                    const PlanningOptions& options = {});

}  // namespace vantage::detail
