#pragma once
// The second stage of EETS (docs/model.md §6): the exact branch and bound over the robots'
// candidate sequences. Not part of the public API.
//
// Exactness. A leaf (one allowed sequence per robot) has J = min_j s_j and tie-break sum
// s_1 + ... + s_m (target order), s_j = score(I_j), I_j = ((X_j + A_0j) + A_1j) + ... exactly
// as evaluate_plan sums it. The ranking is decided by one comparison (J, then the tie-break
// sum, then lexicographic positions); everything else only skips leaves that provably lose
// against the best plan found so far, even on exact ties:
//  - a target no remaining robot sees ("none") gets only exact zeros added, so its s_j is
//    score(X_j) whatever the remaining robots do (x + 0.0 == x; score only reads values);
//  - a target exactly one remaining robot q sees ("single") has s_j = score(X_j + A_qj(a))
//    for q's choice a, also exact; these are computed once per X_j ("memo", keyed by the
//    bits of X_j) over all of q's candidates. If a target's best possible s_j is below the
//    best J, every leaf below loses (J <= s_j < best J); a candidate of q that puts one of
//    its single targets below the best J can never be part of a winner ("not viable");
//  - a target several remaining robots see ("multi") is bounded, for objectives with the
//    Rayleigh bound (objective.hpp), by the directional bound
//    score(X + sum_r A_r) <= v'Xv + sum_r max_a v'A_r(a)v, minus a rounding margin;
//  - when some none/single target's best possible score equals the best J, no leaf below
//    can have a larger J, so only the tie-break sum can make one win: if an upper bound of
//    the tie-break sum (exact scores, best viable sums per robot, directional bounds) is
//    below the best one by more than a rounding margin, every leaf below loses (objectives
//    whose score is bounded by the trace only: the margin is scaled by the largest trace).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vantage/core/objective.hpp"
#include "vantage/core/plan_result.hpp"
#include "vantage/core/sym2.hpp"

namespace vantage::detail {

/// One robot's allowed candidate sequences, as the joint search sees them.
struct RobotCandidates {
  std::size_t count = 0;              ///< allowed sequences (ascending, lexicographic)
  const Sym2* information = nullptr;  ///< count * m: position a, target j at a * m + j
};

/// What the joint search found.
struct JointSearchResult {
  bool complete = true;     ///< false: the deadline stopped it (the best plan so far is kept)
  double objective = 0.0;   ///< J of the best plan
  double tiebreak = 0.0;    ///< its tie-break sum
  std::vector<std::size_t> positions;  ///< per robot: the chosen position in its candidates
  std::uint64_t evaluations = 0;       ///< leaf plans whose objective was computed
};

/// Searches for the best plan over `robots` (each restricted to its allowed sequences) on
/// the prior information `prior` (one per target). Keeps its storage between calls (per
/// thread).
[[nodiscard]] JointSearchResult joint_search(ObjectiveKind objective, const std::vector<Sym2>& prior,
                                             const std::vector<RobotCandidates>& robots,
                                             const Deadline& deadline);

}  // namespace vantage::detail
