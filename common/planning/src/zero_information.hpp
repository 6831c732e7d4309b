#pragma once
// The zero-information rule of EETS (docs/model.md §6, paper eq. 17). Not part of the public
// API.

#include <cstdint>
#include <vector>

#include "candidate_tree.hpp"
#include "vantage/model/sym2.hpp"
#include "vantage/planning/plan_result.hpp"
#include "vantage/planning/problem.hpp"

namespace vantage::detail {

/// Applies the rule to the EETS plan `result` of `problem`: a robot whose every allowed
/// sequence adds nothing tries longer prediction steps (multipliers c = 2 ..
/// max_step_multiplier), the others held at their chosen sequences, and failing those turns
/// towards the nearest target estimate. Its candidates are kept to its allowed
/// normal-horizon sequences, all of which add exactly zero there, so the plan's objective
/// (normal horizon) is unchanged bit for bit by the rule.
///
/// `sets` and `allowed` are every robot's normal-horizon candidates and allowed sequences,
/// `chosen` the sequence the joint search chose per robot, `prior` the targets' information
/// I_j(k). Replaces `result.robots[r]` of each silent robot r and counts the evaluations.
void apply_zero_information_rule(const PlanningProblem& problem,
                                 const std::vector<CandidateSet>& sets,
                                 const std::vector<std::vector<std::uint32_t>>& allowed,
                                 const std::vector<std::uint32_t>& chosen,
                                 const std::vector<Sym2>& prior, PlanResult& result);

}  // namespace vantage::detail
