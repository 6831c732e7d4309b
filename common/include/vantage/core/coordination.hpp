#pragma once
// Coordinated planning (docs/model.md §6, "Coordinated"): the robots plan in turn, each
// searching only its own controls with the plans the others announced fixed. One state
// machine, `Negotiation`, drives both the core coordinated planner (make_planner) and the
// agents' turns over DDS (robot_agent/, docs/protocol.md), so the two give the same plan bit
// for bit: the planner plays every turn itself, an agent plays its own robot's turns and
// takes the others' from their proposals.

#include <cstddef>
#include <string>
#include <vector>

#include "vantage/core/plan_result.hpp"
#include "vantage/core/problem.hpp"
#include "vantage/core/types.hpp"

namespace vantage {

/// The negotiation of one step among the robots of `problem` (in its order, the turn order).
///
/// Round 0: every robot plans alone, as in decentralised mode (all at once). Round 1, the
/// greedy pass: robots 2..n in turn plan against the plans already fixed for the robots
/// before them (robot 1's greedy plan is its alone plan). The descent then starts from the
/// better (J, then tie-break) of the greedy and the alone plans, the greedy one on a tie, so
/// it is never below decentralised. Rounds 2 .. rounds+1: each robot in turn searches
/// against all the others' current plans and keeps its search's plan only if the joint plan
/// strictly improves (J, then tie-break), else its current one. A robot whose last such
/// search was against the others' current plans has no turn (it would find the same plan:
/// a search depends on the others' plans only). The negotiation ends when no robot has a
/// turn left (no robot alone can improve the plan), after the last round, or with one
/// robot after round 0.
class Negotiation {
 public:
  Negotiation(PlanningProblem problem, PlanningMethod method, int rounds);

  [[nodiscard]] bool finished() const { return finished_; }
  /// The round being played (0 alone, 1 greedy, 2.. descent).
  [[nodiscard]] int round() const { return round_; }
  /// The robots (problem indices) whose proposal the negotiation waits for now: in round 0
  /// those that have not proposed yet, later the one whose turn it is. Empty when finished.
  [[nodiscard]] std::vector<std::size_t> awaited() const;
  [[nodiscard]] bool awaits(std::size_t robot) const;

  /// Robot `robot`'s move in the current round (it must be awaited): its own search on the
  /// shared information plus the others' fixed contributions, and the plan it proposes. The
  /// result's one RobotPlan is the proposal; status, evaluations and seconds are the search's.
  [[nodiscard]] PlanResult propose(std::size_t robot, const Deadline& deadline) const;

  /// Takes robot `robot`'s proposal of the current round. Empty on success, else why it is
  /// refused (not awaited, or a wrong number of turn rates); the negotiation is unchanged then.
  [[nodiscard]] std::string accept(std::size_t robot, const RobotPlan& proposal);

  /// The current plan of every robot (the result once finished). Robots without one yet
  /// (round 0 not complete) have an empty RobotPlan.
  [[nodiscard]] const std::vector<RobotPlan>& plans() const { return current_; }
  [[nodiscard]] bool complete() const;  ///< every robot has a current plan
  [[nodiscard]] const PlanningProblem& problem() const { return problem_; }
  /// Proposals that changed the joint plan in the descent rounds (for the message).
  [[nodiscard]] int improvements() const { return improvements_; }

 private:
  /// The one-robot problem robot `robot` solves against `fixed` (one plan per robot of the
  /// problem; empty omegas = absent, and `robot`'s own entry is ignored).
  [[nodiscard]] PlanningProblem turn_problem(std::size_t robot, const std::vector<RobotPlan>& fixed) const;
  [[nodiscard]] PlanEvaluation evaluate(const std::vector<RobotPlan>& plans) const;
  void end_of_turn();
  /// Descent: moves the turn to the next robot, in order from `from`, whose last search is
  /// out of date, counting rounds; finishes the negotiation when there is none or the
  /// round cap is reached.
  void next_descent_turn(std::size_t from);
  /// Whether robot `robot` last searched against the others' current plans.
  [[nodiscard]] bool up_to_date(std::size_t robot) const;

  PlanningProblem problem_;
  PlanningMethod method_;
  int rounds_;
  int round_ = 0;
  std::size_t turn_ = 0;  ///< whose turn in rounds >= 1
  bool finished_ = false;
  int improvements_ = 0;
  std::vector<RobotPlan> alone_;    ///< round 0's plans
  std::vector<RobotPlan> current_;  ///< greedy (round 1), then the descent's plans
  long moves_ = 0;                 ///< descent proposals taken so far
  std::vector<long> searched_at_;  ///< per robot: the move of its last full search (-1: none)
  std::vector<long> changed_at_;   ///< per robot: the move that last changed its plan
};

/// Bounds of `planner.coordination_rounds` (docs/scenario.md).
inline constexpr int kMinCoordinationRounds = 0;
inline constexpr int kMaxCoordinationRounds = 100;
inline constexpr int kDefaultCoordinationRounds = 4;

}  // namespace vantage
