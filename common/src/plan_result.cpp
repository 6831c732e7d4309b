#include "vantage/core/plan_result.hpp"

namespace vantage {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::optimal: return "optimal";
    case PlanStatus::refined: return "refined";
    case PlanStatus::seed_kept: return "seed_kept";
    case PlanStatus::deadline_reached: return "deadline_reached";
    case PlanStatus::invalid_problem: return "invalid_problem";
  }
  return "invalid_problem";
}

PlanResult invalid_problem_result(const std::string& why) {
  PlanResult result;
  result.status = PlanStatus::invalid_problem;
  result.message = "invalid planning problem: " + why;
  return result;
}

std::vector<RobotSequence> PlanResult::sequences() const {
  std::vector<RobotSequence> out;
  for (const auto& r : robots) out.push_back({r.omegas, 1});
  return out;
}

}  // namespace vantage
