#pragma once
// The N-step planning problem (docs/model.md §5, paper eq. 13-16) and its reference evaluation.
//
// Under Assumption I (zero innovations) the target estimates stay fixed over the horizon,
// so a plan (one turn-rate sequence per robot) determines the terminal information
//   I_j(k+N) = I_j(k) + sum_i sum_s I_ij(k+s)
// exactly. `evaluate_plan` is the single reference for that computation: the planners'
// fast paths are required (and tested) to reproduce it bit for bit.
//
// Floating-point order (documented because ties are decided on exactly equal doubles):
// each robot's contribution is summed over its prediction steps first, in step order; the
// terminal information is then I_j(k) + A_1j + A_2j + ... left to right in robot order.

#include <cmath>
#include <string>
#include <vector>

#include "vantage/estimation/filter.hpp"
#include "vantage/model/objective.hpp"
#include "vantage/model/sensor.hpp"
#include "vantage/model/status.hpp"
#include "vantage/model/turn_rate_plan.hpp"
#include "vantage/model/types.hpp"

namespace vantage {

struct PlanningRobot {
  RobotSpec spec;  ///< speed, turn-rate bound, sensor (spec.pose is ignored)
  Pose pose;       ///< current pose x_r(k)
};

/// Everything a planner needs at one step. Built from a scenario plus the current poses and
/// fused state (`make_problem`), or by hand in tests.
struct PlanningProblem {
  std::vector<PlanningRobot> robots;
  std::vector<TargetBelief> targets;  ///< x_j(k), I_j(k)
  int lookahead = 3;                  ///< N
  int turn_rate_options = 3;          ///< N_omega
  int substeps = 10;                  ///< Delta
  double step_duration = 1.0;         ///< tau
  double no_go_radius = 0.0;
  int max_step_multiplier = 4;
  ObjectiveKind objective = ObjectiveKind::min_eig;
  /// Empty, or one sequence per robot (`lookahead` turn rates, step_multiplier 1): the plan
  /// the exact search starts from, usually the previous step's shifted by one
  /// (warm_start_one_step_later), so that a stopped search is never worse than holding course. It
  /// changes no result of a complete search (docs/model.md §6).
  std::vector<TurnRatePlan> warm_start;

  /// Success when the problem is well-formed, else an invalid_input Status naming the broken
  /// constraint (e.g. "lookahead must be >= 1, got 0"). Planners refuse invalid problems.
  [[nodiscard]] Status validate() const;
};

/// The problem at step k of a scenario, for the given current poses and fused state.
[[nodiscard]] PlanningProblem make_problem(const Scenario& scenario, const std::vector<Pose>& poses,
                                           const FusedState& state);

/// Same, for a subset of robots (decentralised agents plan for themselves only).
[[nodiscard]] PlanningProblem make_problem(const Scenario& scenario,
                                           const std::vector<std::size_t>& robot_indices,
                                           const std::vector<Pose>& poses, const FusedState& state);

// --- Reference evaluation of a plan ---------------------------------------------------

/// What one robot's sequence does, independent of the other robots.
struct SequenceOutcome {
  std::vector<Sym2> information;  ///< per target: sum over prediction steps of I_ij
  double clearance = 0.0;         ///< min over substeps (start excluded), targets of d - r
  bool informative = false;       ///< some target visible at some prediction step
  std::vector<Pose> poses;        ///< every substep pose, start excluded
};

[[nodiscard]] SequenceOutcome simulate_sequence(const PlanningProblem& problem, std::size_t robot,
                                                const TurnRatePlan& sequence);

struct PlanEvaluation {
  double objective = 0.0;                  ///< J = min_j score(I_j(k+N))
  double tiebreak = 0.0;                   ///< sum_j score(I_j(k+N)) in target order
  std::vector<Sym2> terminal_information;  ///< I_j(k+N) per target
  std::vector<SequenceOutcome> robots;
  [[nodiscard]] bool feasible() const;  ///< every robot's clearance >= 0
};

/// Sets ev.objective (J, the min over targets of the score of terminal_information) and
/// ev.tiebreak (the scores' sum in target order): evaluate_plan's last step, shared with
/// coordinated planning's cached evaluation so that both give the same doubles.
void score_terminal_information(ObjectiveKind kind, PlanEvaluation& ev);
/// Reference evaluation of a whole plan (one sequence per robot of `problem`).
[[nodiscard]] PlanEvaluation evaluate_plan(const PlanningProblem& problem,
                                           const std::vector<TurnRatePlan>& plan);

}  // namespace vantage
