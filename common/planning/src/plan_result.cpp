#include "vantage/planning/plan_result.hpp"

namespace vantage {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::optimal:
      return "optimal";
    case PlanStatus::refined:
      return "refined";
    case PlanStatus::seed_kept:
      return "seed_kept";
    case PlanStatus::stopped:
      return "stopped";
    case PlanStatus::invalid_problem:
      return "invalid_problem";
  }
  return "invalid_problem";
}

Status PlanningOptions::validate() const {
  if (threads < 1 || threads > kMaxThreads)
    return Status::invalid_input("threads must be 1.." + std::to_string(kMaxThreads) + ", got " +
                                 std::to_string(threads));
  return {};
}

PlanResult invalid_problem_result(const std::string& why) {
  PlanResult result;
  result.status = PlanStatus::invalid_problem;
  result.message = "invalid planning problem: " + why;
  return result;
}

std::vector<TurnRatePlan> PlanResult::sequences() const {
  std::vector<TurnRatePlan> out;
  for (const auto& r : robots) out.push_back({r.controls, 1});
  return out;
}

}  // namespace vantage
