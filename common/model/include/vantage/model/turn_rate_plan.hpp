#pragma once
// One robot's plan and the two rules for what is left of it one step later (docs/model.md
// §5, §6; docs/protocol.md, "Planner failover"). The planner, the agents, the negotiation,
// the wire conversion and `vantage check` all use these.

#include <cstddef>
#include <vector>

namespace vantage {

/// One robot's plan: its controls, the turn rates omega(k) ... omega(k+N-1), one per
/// prediction step, each held for `step_multiplier` planning steps (1 = normal; > 1 only
/// from the zero-information rule, eq. 17). Only the first is applied (MPC).
struct TurnRatePlan {
  std::vector<double> controls;
  int step_multiplier = 1;
  friend bool operator==(const TurnRatePlan&, const TurnRatePlan&) = default;
};

// Two rules for "the rest of the previous plan", because two different things are asked.
// For controls [a, b, c] with step multiplier 2 (each held two planning steps):
//   held_controls:             [b, c, c]  (entry by entry, the multiplier not applied)
//   warm_start_one_step_later: [a, b, b]  (planning step by planning step)
// With multiplier 1 and N controls they agree.

/// What a robot applies when it holds course (no plan for the step; real time: a plan that
/// missed its step): its last controls one entry on, the last repeated, as many as before;
/// straight ahead (`lookahead` zeros) when it never had a plan. The step multiplier is not
/// applied: the record and the done samples carry the controls without it, and `vantage
/// check` replays the held plan from them.
[[nodiscard]] inline std::vector<double> held_controls(const std::vector<double>& previous,
                                                       int lookahead) {
  if (previous.empty())
    return std::vector<double>(static_cast<std::size_t>(lookahead > 0 ? lookahead : 1), 0.0);
  std::vector<double> held(previous.begin() + 1, previous.end());
  held.push_back(previous.back());
  return held;
}

/// The plan a search starts from (PlanningProblem::warm_start): the rest of `previous` one
/// planning step later, its turn rates per planning step from the second on (the step
/// multiplier applied), the last repeated, as `lookahead` controls of multiplier 1; empty
/// for an empty plan.
[[nodiscard]] TurnRatePlan warm_start_one_step_later(const TurnRatePlan& previous, int lookahead);

}  // namespace vantage
