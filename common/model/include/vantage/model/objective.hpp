#pragma once
// The planning objectives (docs/model.md §5): a plan's value is J = min_j score(I_j(k+N)),
// the worst target's score of its terminal information, ties broken by sum_j score.
//
// This file is the one home of everything objective-specific: the score of each objective
// (`objective_score`), the one switch that turns a run-time kind into a compile-time one
// (`with_objective`), and the table `kObjectives` of their traits (name, description, what
// the solvers may assume) that the planners, the scenario reader, the command line and the
// printers all read. Adding an objective means adding a case here and a row to the table.

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>

#include "vantage/model/status.hpp"
#include "vantage/model/sym2.hpp"

namespace vantage {

enum class ObjectiveKind { min_eig, logdet, trace_cov };

/// The per-target score each objective maximises the minimum of. Inline: the planners'
/// inner loops call it, and every caller (evaluate_plan included) runs the same operations in
/// the same order, hence the same bits.
template <ObjectiveKind kKind>
[[nodiscard]] double objective_score(const Sym2& m);

/// lambda_min(I), the reference (paper eq. 16).
template <>
[[nodiscard]] inline double objective_score<ObjectiveKind::min_eig>(const Sym2& m) {
  return lambda_min(m);
}

/// log det I.
template <>
[[nodiscard]] inline double objective_score<ObjectiveKind::logdet>(const Sym2& m) {
  return std::log(m.xx * m.yy - m.xy * m.xy);
}

/// -trace(I^-1): maximising it minimises the covariance trace.
template <>
[[nodiscard]] inline double objective_score<ObjectiveKind::trace_cov>(const Sym2& m) {
  return -(m.xx + m.yy) / (m.xx * m.yy - m.xy * m.xy);
}

template <ObjectiveKind kKind>
using ObjectiveConstant = std::integral_constant<ObjectiveKind, kKind>;

/// Calls `f(ObjectiveConstant<kind>{})`: the one switch over the objectives, for code that
/// specialises on the objective at compile time (the joint search's leaf loop) and for
/// target_score. `inline` is not redundant: it is the hint that makes GCC inline this
/// template into the planners' inner loops like any inline function.
template <typename F>
inline decltype(auto) with_objective(ObjectiveKind kind, F&& f) {
  switch (kind) {
    case ObjectiveKind::min_eig:
      return f(ObjectiveConstant<ObjectiveKind::min_eig>{});
    case ObjectiveKind::logdet:
      return f(ObjectiveConstant<ObjectiveKind::logdet>{});
    case ObjectiveKind::trace_cov:
      return f(ObjectiveConstant<ObjectiveKind::trace_cov>{});
  }
  return f(ObjectiveConstant<ObjectiveKind::min_eig>{});  // not reached: no other kinds
}

/// score(I) of objective `kind`.
[[nodiscard]] inline double target_score(ObjectiveKind kind, const Sym2& m) {
  return with_objective(kind, [&](auto k) { return objective_score<decltype(k)::value>(m); });
}

/// What the rest of Vantage knows about one objective: one row of `kObjectives`.
struct ObjectiveTraits {
  ObjectiveKind kind;
  const char* name;              ///< as in scenario files, plan JSON and on the command line
  const char* description;       ///< for people
  double (*score)(const Sym2&);  ///< objective_score<kind>
  /// EETS + SQP refines its plans: the SQP model's constraints encode lambda_min >= t
  /// (common/planning/src/sqp.hpp); for the others the EETS plan is kept.
  bool sqp_supported;
  /// score(M) <= v'Mv for every unit vector v (Rayleigh quotient). The joint branch and
  /// bound's directional bound score(X + sum_r A_r) <= v'Xv + sum_r max_a v'A_r(a)v rests on
  /// it (common/planning/src/joint_search.hpp).
  bool rayleigh_bound;
  /// 0 <= score(M) <= trace(M) for positive semidefinite M: rounding errors of a sum of
  /// scores are then a few ulps of the matrices' size, which the branch and bound's margin on
  /// the tie-break sum is scaled by.
  bool trace_bounded;
};

inline constexpr std::array<ObjectiveTraits, 3> kObjectives{{
    {ObjectiveKind::min_eig, "min_eig",
     "maximise the smallest eigenvalue of the least informed target's information",
     &objective_score<ObjectiveKind::min_eig>, true, true, true},
    {ObjectiveKind::logdet, "logdet",
     "maximise the smallest log-determinant of a target's information",
     &objective_score<ObjectiveKind::logdet>, false, false, false},
    {ObjectiveKind::trace_cov, "trace_cov",
     "minimise the largest trace of a target's covariance (the inverse information)",
     &objective_score<ObjectiveKind::trace_cov>, false, false, false},
}};

static_assert(
    [] {
      for (std::size_t i = 0; i < kObjectives.size(); ++i)
        if (static_cast<std::size_t>(kObjectives[i].kind) != i) return false;
      return true;
    }(),
    "kObjectives must list the objectives in enum order");

/// The row of `kind`.
[[nodiscard]] constexpr const ObjectiveTraits& objective_traits(ObjectiveKind kind) {
  return kObjectives[static_cast<std::size_t>(kind)];
}

/// The name of `kind` in files and on the command line.
[[nodiscard]] const char* to_string(ObjectiveKind kind);

/// The objective a name stands for; an unknown name: invalid_input "expected min_eig, logdet
/// or trace_cov, got '<text>'" (name_lookup.hpp).
[[nodiscard]] Expected<ObjectiveKind> parse_objective(std::string_view text);

/// Every name in table order, joined: (" | ") -> "min_eig | logdet | trace_cov".
[[nodiscard]] std::string objective_names(std::string_view separator);

/// The same with another separator before the last name: (", ", " or ") -> "min_eig,
/// logdet or trace_cov".
[[nodiscard]] std::string objective_names(std::string_view separator,
                                          std::string_view last_separator);

}  // namespace vantage
