#pragma once
// How large the exact centralised search of a problem is, and the budget beyond which
// Vantage does not start it without a time limit (docs/model.md §6, "Search size").
//
// The estimate is the number of joint leaf plans, (N_omega^N)^n for n robots: the space over
// which the branch and bound must prove its plan optimal. Its pruning makes the real work
// far smaller, but by an amount no cheap test predicts (it depends on which robots see which
// targets); the budget is therefore set where the measured work stays short on every step
// of a mission, not only at k = 0 (the numbers are in docs/model.md §6).

#include <cstddef>
#include <string>

#include "vantage/model/status.hpp"
#include "vantage/model/types.hpp"

namespace vantage {

/// At most this many joint leaf plans are solved exactly without a time limit: 6 robots at
/// N_omega = 3, N = 3 (27^6 = 3.9e8) fit, 7 (27^7 = 1.0e10) do not.
inline constexpr double kExactSearchBudget = 1.0e9;

/// Joint leaf plans of the exact search over `robots` robots, each with N_omega^N sequences:
/// N_omega^(N * robots), as a double (it overflows every integer type at 16 robots). The
/// zero-information rule (eq. 17) searches one robot at a time and adds at most
/// (max_step_multiplier - 1) * N_omega^N evaluations per robot: a sum, not a factor, so it
/// is left out.
[[nodiscard]] double exact_joint_plans(int turn_rate_options, int lookahead, std::size_t robots);

/// Whether a search of `joint_plans` leaves may run without a time limit.
[[nodiscard]] bool within_exact_search_budget(double joint_plans);

/// Success when the scenario's planning fits the budget: a mode that plans per robot always
/// does (each agent searches its own N_omega^N sequences); centralised mode does when the
/// joint search over all its robots does. Otherwise an invalid_input Status saying why not,
/// and what to do instead: a time budget (`vantage plan --deadline`, `vantage run
/// --plan-budget`) or a mode that plans per robot.
[[nodiscard]] Status exact_search_refusal(const Scenario& scenario);

}  // namespace vantage
