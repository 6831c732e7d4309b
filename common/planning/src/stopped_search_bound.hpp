#pragma once
// The proven bound of a joint search that stopped early (docs/model.md §6, "anytime
// bounds"; joint_search.hpp, "Stopping early"): an optimistic bound of J over the plans in
// the subtrees the search had not finished. Not part of the public API.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "joint_search.hpp"
#include "vantage/model/objective.hpp"
#include "vantage/model/sym2.hpp"

namespace vantage::detail {

class StoppedSearchBound {
 public:
  /// A new search: the tables are made again when first needed.
  void reset() { ready_ = false; }
  /// The optimistic tables for `robots` (n of them, m targets; `margin`: the search's
  /// rounding margin): per level L and target j, the sum over robots r >= L of max_a trace
  /// A_rj(a) and (Rayleigh objectives) of max_a v_d'A_rj(a)v_d. Once per search.
  void prepare(ObjectiveKind objective, const RobotCandidates* robots, std::size_t n, std::size_t m,
               double margin);
  /// Upper bound of J below the children from..to (of `order`) of the node at `level` with
  /// partial sums `x`; above kOpenChildrenMax children, the node's own bound (coarser, but
  /// a stopped search must return soon).
  [[nodiscard]] double children(const Sym2* x, std::size_t level, const std::uint32_t* order,
                                std::size_t from, std::size_t to);
  void trim_storage();

 private:
  static constexpr std::size_t kOpenChildrenMax = 1u << 16;
  /// score(M) <= this for every positive definite M with trace <= t (and a rounding margin):
  /// lambda_min <= t/2, det <= (t/2)^2, trace(M^-1) >= 4/t.
  [[nodiscard]] double trace_score_bound(double t) const;
  /// Upper bound of J over every plan below the node at `level` with partial sums `x`
  /// (exact J when level == n: a whole plan).
  [[nodiscard]] double node_bound(std::size_t level, const Sym2* x) const;

  ObjectiveKind objective_ = ObjectiveKind::min_eig;
  const RobotCandidates* robots_ = nullptr;
  std::size_t n_ = 0, m_ = 0;
  double margin_ = 0.0;
  bool ready_ = false, rayleigh_ = false;
  std::vector<double> trace_, quad_;  // the tables (prepare)
  std::vector<Sym2> sums_;            // scratch of children
};

}  // namespace vantage::detail
