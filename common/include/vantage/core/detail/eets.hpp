#pragma once
// Internals of the EETS planner shared with the SQP and decentralised planners. Not part of
// the public API.

#include <cstdint>
#include <vector>

#include "vantage/core/planner.hpp"

namespace vantage::detail {

/// Every turn-rate sequence of one robot at one step multiplier, in lexicographic order of
/// option indices (sequence s has option (s / K^(N-1-l)) % K at step l).
struct CandidateSet {
  int options = 0;     ///< K = N_omega
  int depth = 0;       ///< N
  int multiplier = 1;  ///< c
  std::size_t targets = 0;
  std::size_t count = 0;           ///< K^N
  std::vector<Sym2> information;   ///< count * targets: sum over steps of I_ij
  std::vector<double> clearance;   ///< count
  std::vector<std::uint8_t> informative;  ///< count

  [[nodiscard]] int option(std::size_t sequence, int step) const;
};

/// Builds the candidate set of robot `robot`, sharing every prefix of the tree (a node's
/// substeps are simulated once for all its descendants) and the heading runs (the cos/sin of
/// a run of substeps depends only on the start heading and the turn rate).
[[nodiscard]] CandidateSet build_candidates(const PlanningProblem& problem, std::size_t robot,
                                            int multiplier);

/// SPEC §5 feasibility: the feasible sequences among `among` (all when null) if any,
/// else those with the largest clearance. Ascending order.
[[nodiscard]] std::vector<std::uint32_t> allowed_sequences(
    const CandidateSet& set, const std::vector<std::uint32_t>* among = nullptr);

/// The EETS search proper: exact centralised search over all robots of `problem`, then the
/// zero-information rule per robot. `status` is optimal or deadline_reached.
[[nodiscard]] PlanResult solve_eets(const PlanningProblem& problem, const Deadline& deadline);

}  // namespace vantage::detail
