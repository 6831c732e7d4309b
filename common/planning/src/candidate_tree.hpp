#pragma once
// The first stage of EETS (docs/model.md §6): every turn-rate sequence of one robot,
// simulated once, with what it adds to each target's information and its clearance from
// the no-go zones. Not part of the public API.
//
// The information a robot's sequence adds does not depend on the other robots, so each
// robot's K^N sequences (K = turn_rate_options, N = lookahead) are simulated once here, not
// K^(N n) times in the joint search. The tree shares every prefix (a node's substeps are
// simulated once for all its descendants) and the heading runs: the unicycle's heading
// evolves on its own (vantage/model/motion.hpp), so the cos/sin of a run of substeps depends
// only on the start heading and the turn rate, and is cached by the start heading's bits.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vantage/model/sym2.hpp"
#include "vantage/planning/plan_result.hpp"
#include "vantage/planning/problem.hpp"

namespace vantage::detail {

/// Every turn-rate sequence of one robot at one step multiplier, in lexicographic order of
/// option indices (sequence s has option (s / K^(N-1-l)) % K at step l).
struct CandidateSet {
  int turn_rate_options = 0;  ///< K = N_omega
  int depth = 0;              ///< N
  int multiplier = 1;         ///< c
  std::size_t targets = 0;
  std::size_t count = 0;                  ///< K^N
  std::vector<Sym2> information;          ///< count * targets: sum over steps of I_ij
  std::vector<double> clearance;          ///< count
  std::vector<std::uint8_t> informative;  ///< count

  [[nodiscard]] int option(std::size_t sequence, int step) const;
};

/// Builds the candidate set of robot `robot` at step multiplier `multiplier`.
[[nodiscard]] CandidateSet build_candidates(const PlanningProblem& problem, std::size_t robot,
                                            int multiplier);

/// build_candidates into `set`, reusing its storage (the planners' per-thread workspaces).
void build_candidates_into(CandidateSet& set, const PlanningProblem& problem, std::size_t robot,
                           int multiplier);

/// Feasibility (docs/model.md §5): the feasible sequences among `among` (all when null) if
/// any, else those with the largest clearance. Ascending order.
[[nodiscard]] std::vector<std::uint32_t> allowed_sequences(
    const CandidateSet& set, const std::vector<std::uint32_t>* among = nullptr);

/// allowed_sequences into `out` (which must not be `among`), reusing its storage.
void allowed_sequences_into(const CandidateSet& set, const std::vector<std::uint32_t>* among,
                            std::vector<std::uint32_t>& out);

/// The plan of sequence `sequence` of `set`: its option indices and turn rates.
[[nodiscard]] RobotPlan plan_of(const CandidateSet& set, std::uint32_t sequence,
                                double max_turn_rate);

/// While alive, the candidate trees built on this thread (the robots of one plan) share the
/// cache of cos/sin by heading and the heading runs; the first scope of a plan starts both
/// empty. Sharing changes only the speed: every cached value is a pure function of its key.
class PlanCacheScope {
 public:
  PlanCacheScope();
  ~PlanCacheScope();
  PlanCacheScope(const PlanCacheScope&) = delete;
  PlanCacheScope& operator=(const PlanCacheScope&) = delete;
};

}  // namespace vantage::detail
