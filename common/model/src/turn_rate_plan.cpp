#include "vantage/model/turn_rate_plan.hpp"

#include <algorithm>

namespace vantage {

TurnRatePlan warm_start_one_step_later(const TurnRatePlan& previous, int lookahead) {
  TurnRatePlan out;
  if (previous.controls.empty()) return out;
  const auto hold = static_cast<std::size_t>(std::max(previous.step_multiplier, 1));
  const std::size_t planned_steps =
      previous.controls.size() * hold;  // planning steps the plan covers
  for (std::size_t k = 1; k <= static_cast<std::size_t>(lookahead); ++k)
    out.controls.push_back(previous.controls[std::min(k, planned_steps - 1) / hold]);
  return out;
}

}  // namespace vantage
