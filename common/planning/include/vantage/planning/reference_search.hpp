#pragma once
// The naive reference solver: docs/model.md §5 applied literally, every combination re-simulated
// from scratch with evaluate_plan. Exponentially slow and deliberately simple: it exists so that
// EETS (tests) and recorded runs (`vantage check`) can be checked against code that shares
// nothing with the fast search but the reference evaluation.

#include <cstdint>
#include <vector>

#include "vantage/planning/problem.hpp"

namespace vantage {

struct ReferenceResult {
  double objective = 0.0;
  double tiebreak = 0.0;
  std::vector<std::vector<int>> options;  ///< per robot: option index per step
  std::uint64_t ties = 0;                 ///< plans with exactly the optimal (J, tiebreak)
  std::uint64_t plans = 0;                ///< combinations evaluated
};

/// Every normal-horizon option sequence of one robot, in lexicographic order.
[[nodiscard]] std::vector<std::vector<int>> all_option_sequences(int turn_rate_options, int depth);

/// Exhaustive search (centralised: all robots of `problem` jointly), with the per-robot
/// feasible set, the least-violation fallback and the tie-breaking of docs/model.md §5. Does not
/// apply the zero-information rule (it never changes the objective).
[[nodiscard]] ReferenceResult reference_search(const PlanningProblem& problem);

}  // namespace vantage
