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
//
// The pruning compares against a reference plan: any plan found so far, by this thread or
// (parallel search) another one, or the warm start. Every skip is a strict loss against a
// real plan (J below it, or J not above it and the tie-break sum below it by more than the
// margin), so the plan that wins the total order over all plans is never skipped, whichever
// reference is used. Each thread keeps its own best plan by that order; the winner among
// them is chosen by the same order. So warm start and threads change only the work done.
//
// Stopping early. Every skipped plan loses against a plan found, so J of a skipped plan is
// at most the best J found. The plans not yet visited lie in the subtrees the search had not
// finished: the remaining siblings of each node on the current path. Their J is at most an
// optimistic bound of each (per target: the directional bound where it applies, and for
// every objective a bound by the trace of X + sum_r max_a A_r(a), since score <= f(trace)
// for a positive definite matrix), plus the rounding margin. The larger of the two is the
// proven bound.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vantage/model/objective.hpp"
#include "vantage/model/sym2.hpp"
#include "vantage/planning/plan_result.hpp"

namespace vantage::detail {

/// One robot's allowed candidate sequences, as the joint search sees them.
struct RobotCandidates {
  std::size_t count = 0;              ///< allowed sequences (ascending, lexicographic)
  const Sym2* information = nullptr;  ///< count * m: position a, target j at a * m + j
};

/// When and how the joint search may stop early, and how many threads it uses.
struct JointSearchControl {
  const Deadline* deadline = nullptr;  ///< null: none
  /// Nodes and leaves visited at most (0: no budget). Counted only once a first plan is
  /// known, so a stopped search always has one. Deterministic with one thread.
  std::uint64_t node_budget = 0;
  /// Threads (>= 1). The result is the same plan bit for bit whatever the count (see the
  /// header comment); only `evaluations` and the time differ.
  int threads = 1;
  /// With threads > 1: nodes and leaves searched on one thread first (PlanningOptions).
  std::uint64_t work_before_threads = 0;
  /// Per robot: a position in its candidates to start from (the previous plan shifted by one
  /// step), or empty. Only a first incumbent: a complete search returns the same plan.
  std::vector<std::size_t> warm_start;
};

/// Why the search stopped early.
enum class SearchStop : std::uint8_t { none, deadline, node_budget };

/// What the joint search found.
struct JointSearchResult {
  bool complete = true;  ///< false: stopped early (the best plan so far is kept)
  SearchStop stopped_by = SearchStop::none;
  double objective = 0.0;  ///< J of the best plan
  double tiebreak = 0.0;   ///< its tie-break sum
  /// A proven upper bound on the optimal J over every plan (== objective when complete):
  /// the best J, or the optimistic bound of a subtree the search did not finish.
  double bound = 0.0;
  std::vector<std::size_t> positions;  ///< per robot: the chosen position in its candidates
  std::uint64_t evaluations = 0;       ///< leaf plans whose objective was computed
};

/// Searches for the best plan over `robots` (each restricted to its allowed sequences) on
/// the prior information `prior` (one per target). Keeps its storage between calls (per
/// thread).
[[nodiscard]] JointSearchResult joint_search(ObjectiveKind objective,
                                             const std::vector<Sym2>& prior,
                                             const std::vector<RobotCandidates>& robots,
                                             const JointSearchControl& control);

}  // namespace vantage::detail
