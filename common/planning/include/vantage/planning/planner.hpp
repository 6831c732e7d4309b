#pragma once
// One abstract planner interface (OMPL style) and the factory of the planners. The result
// types are in plan_result.hpp.

#include <memory>
#include <string>

#include "vantage/model/types.hpp"
#include "vantage/planning/coordination.hpp"
#include "vantage/planning/plan_result.hpp"

namespace vantage {

/// Every planner (EETS, EETS + SQP, decentralised, ...) implements this and passes the one
/// conformance suite in tests/unit/test_planner_conformance.cpp.
class Planner {
 public:
  virtual ~Planner() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual PlanResult plan(const PlanningProblem& problem,
                                        const Deadline& deadline) const = 0;
};

/// The planner for a mode and method: centralised EETS, centralised EETS + SQP, or the
/// decentralised (every robot alone on the shared target information) or coordinated (the
/// robots in turn, at most `coordination_rounds` descent rounds) variant of either.
/// Throws std::invalid_argument when `options` fail their validate().
[[nodiscard]] std::unique_ptr<Planner> make_planner(PlanningMode mode, PlanningMethod method,
                                                    int coordination_rounds,
                                                    const PlanningOptions& options = {});
/// The same with the default coordination rounds.
[[nodiscard]] std::unique_ptr<Planner> make_planner(PlanningMode mode, PlanningMethod method,
                                                    const PlanningOptions& options = {});

}  // namespace vantage
