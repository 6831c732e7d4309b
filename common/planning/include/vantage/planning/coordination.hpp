#pragma once
// Coordinated planning (docs/model.md §6, "Coordinated"): the robots plan in turn, each
// searching only its own controls with the plans the others announced fixed. One state
// machine, `Negotiation`, drives both the core coordinated planner (make_planner) and the
// agents' turns over DDS (robot_agent/, docs/protocol.md), so the two give the same plan bit
// for bit: the planner plays every turn itself, an agent plays its own robot's turns and
// takes the others' from their proposals.

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "vantage/model/status.hpp"
#include "vantage/model/sym2.hpp"
#include "vantage/model/types.hpp"
#include "vantage/planning/plan_result.hpp"
#include "vantage/planning/problem.hpp"

namespace vantage {

/// The whole state of a negotiation between two turns: all the robot whose turn is next
/// needs to play it. The agents pass it from robot to robot over DDS (the turn token of
/// docs/protocol.md, "Coordinated"), so a turn costs one message to one robot, not one to
/// every robot; Negotiation::restore() takes it back, checked.
struct NegotiationState {
  int round = 1;  ///< 1 greedy, 2 .. descent
  /// Warm start: the greedy pass began from the previous step's plans shifted by one (the
  /// problem's warm_start): every robot's `current` is known from the start, and the greedy
  /// turns count as moves. Cold (false): robots not yet played in round 1 have no plan.
  bool warm = false;
  std::size_t turn = 0;  ///< whose turn (problem index) while not finished
  bool finished = false;
  int improvements = 0;            ///< proposals that changed the joint plan in the descent
  long moves = 0;                  ///< descent proposals taken so far
  std::vector<RobotPlan> alone;    ///< per robot its alone plan (empty: not known here yet)
  std::vector<RobotPlan> current;  ///< greedy plans, then the descent's (empty: not played yet)
  std::vector<long> searched_at;   ///< per robot the move of its last full search (-1: none)
  std::vector<long> changed_at;    ///< per robot the move that last changed its plan
};

/// The negotiation of one step among the robots of `problem` (in its order, the turn order).
///
/// Every robot plans alone, as in decentralised mode (plan_alone(): each robot on its own, in
/// parallel, before or while the others take their turns). Round 1, the greedy pass: robot 1's
/// greedy plan is its alone plan; robots 2..n in turn plan against the plans already fixed
/// for the robots before them. With a warm start (`problem.warm_start`: the previous step's
/// negotiated plans shifted by one, what the robots do if they hold course), the robots not
/// yet played in the greedy pass count with those plans instead of being absent, and robot
/// 1 searches too; a robot whose greedy search was against the plans the others end the pass
/// with is up to date. Why: a receding-horizon negotiation changes little from one step to
/// the next, so the pass starts near where the last one ended and the descent has less to
/// do (each turn is a message from robot to robot, docs/model.md §6). The descent then starts
/// from the better (J, then tie-break) of the greedy and the alone plans, the greedy one on a
/// tie, so it is never below decentralised. Rounds 2 .. rounds+1: each robot in turn searches
/// against all the others' current plans and keeps its search's plan only if the joint plan
/// strictly improves (J, then tie-break), else its current one. A robot whose last such search was
/// against the others' current plans has no turn (it would find the same plan: a search depends on
/// the others' plans only). The negotiation ends when no robot has a turn left (no robot alone can
/// improve the plan), after the last round, or with one robot after its greedy turn.
class Negotiation {
 public:
  Negotiation(PlanningProblem problem, PlanningMethod method, int rounds);

  [[nodiscard]] bool finished() const { return state_.finished; }
  /// The round being played (1 greedy, 2.. descent).
  [[nodiscard]] int round() const { return state_.round; }
  /// The robot (problem index) whose turn it is; none when finished.
  [[nodiscard]] std::optional<std::size_t> turn() const;
  [[nodiscard]] bool awaits(std::size_t robot) const;

  /// Robot `robot`'s plan alone (the decentralised one): its own search on the shared
  /// information, nothing else fixed. Any time; the result's one RobotPlan is the plan.
  [[nodiscard]] PlanResult plan_alone(std::size_t robot, const Deadline& deadline) const;
  /// Gives robot `robot`'s alone plan to the negotiation before its greedy turn (a robot
  /// plays that turn only with it). Success, or an invalid_input Status saying why it is
  /// refused (the greedy turn is played, or a wrong number of turn rates).
  [[nodiscard]] Status set_alone(std::size_t robot, const RobotPlan& alone);

  /// Robot `robot`'s move in the current round (its turn; in round 1 with its alone plan
  /// set): its own search on the shared information plus the others' fixed contributions,
  /// and the plan it proposes. The result's one RobotPlan is the proposal; status,
  /// evaluations and seconds are the search's (none for robot 1's greedy turn, which is its
  /// alone plan).
  [[nodiscard]] PlanResult propose(std::size_t robot, const Deadline& deadline) const;

  /// Takes robot `robot`'s proposal of the current round. Success, or an invalid_input Status
  /// saying why it is refused (not its turn, or a wrong number of turn rates); the
  /// negotiation is unchanged then.
  [[nodiscard]] Status accept(std::size_t robot, const RobotPlan& proposal);

  /// The current plan of every robot (the result once finished). Robots whose greedy turn
  /// is not played yet have an empty RobotPlan, or with a warm start their warm plan.
  [[nodiscard]] const std::vector<RobotPlan>& plans() const { return state_.current; }
  /// The plans of the robots that have played their greedy turn; an empty RobotPlan for the
  /// others (a negotiation stopped in round 1 gives those their alone plans). The same as
  /// plans() once round 1 is over.
  [[nodiscard]] std::vector<RobotPlan> played_plans() const;
  [[nodiscard]] const PlanningProblem& problem() const { return problem_; }
  /// Proposals that changed the joint plan in the descent rounds (for the message).
  [[nodiscard]] int improvements() const { return state_.improvements; }

  /// The state to hand on with the turn.
  [[nodiscard]] const NegotiationState& state() const { return state_; }
  /// Takes a state handed on by another robot of the same negotiation (same problem, method
  /// and rounds). On failure an invalid_input Status saying what is inconsistent in it (sizes,
  /// turn rates, the round or turn, the move counters); the negotiation is unchanged then. An
  /// alone plan known here and absent from `state` is kept.
  Status restore(NegotiationState state);

 private:
  /// The one-robot problem robot `robot` solves against `fixed` (one plan per robot of the
  /// problem; empty controls = absent, and `robot`'s own entry is ignored).
  [[nodiscard]] PlanningProblem turn_problem(std::size_t robot,
                                             const std::vector<RobotPlan>& fixed) const;
  [[nodiscard]] PlanResult search(const PlanningProblem& own, const Deadline& deadline) const;
  /// J and tie-break of the joint plan, exactly as evaluate_plan computes them (the same sums
  /// in the same order), from the cached contributions.
  [[nodiscard]] PlanEvaluation evaluate(const std::vector<RobotPlan>& plans) const;
  /// Robot `robot`'s information contribution per target with `plan` at the normal horizon
  /// (simulate_sequence). Cached: a negotiation asks for the same few plans of each robot
  /// again and again (every turn problem and every evaluation), and an agent keeps its
  /// Negotiation, so its cache, through the step's turns.
  [[nodiscard]] const std::vector<Sym2>& contribution(std::size_t robot,
                                                      const RobotPlan& plan) const;
  /// The clearance of robot `robot`'s `plan` (simulate_sequence), from the same cache.
  [[nodiscard]] double clearance(std::size_t robot, const RobotPlan& plan) const;
  /// Why `plan` cannot be a plan of this negotiation (wrong number of turn rates), if so.
  [[nodiscard]] Status plan_problem(const RobotPlan& plan, const char* what) const;
  void end_of_greedy_turn();
  /// Descent: moves the turn to the next robot, in order from `from`, whose last search is
  /// out of date, counting rounds; finishes the negotiation when there is none or the
  /// round cap is reached.
  void next_descent_turn(std::size_t from);
  /// Whether robot `robot` last searched against the others' current plans.
  [[nodiscard]] bool up_to_date(std::size_t robot) const;

  PlanningProblem problem_;
  PlanningMethod method_;
  int rounds_;
  NegotiationState state_;
  struct CachedContribution {
    std::vector<double> controls;
    std::vector<Sym2> information;
    double clearance = 0.0;
  };
  [[nodiscard]] const CachedContribution& outcome(std::size_t robot, const RobotPlan& plan) const;
  mutable std::vector<std::deque<CachedContribution>>
      contributions_;  ///< per robot (deque: stable references)
};

/// The warm start of a negotiation (problem.warm_start) from the turn rates the last
/// negotiation of the same robots ended with, in its robot order: each shifted by one step
/// (warm_start_one_step_later), the step multiplier left out as the record leaves it out. The one
/// rule for the agents and for `vantage check`, so that both start from the same plans.
[[nodiscard]] std::vector<TurnRatePlan> warm_start_from(
    const std::vector<std::vector<double>>& previous_turn_rates, int lookahead);

/// Bounds of `planner.coordination_rounds` (docs/scenario.md).
inline constexpr int kMinCoordinationRounds = 0;
inline constexpr int kMaxCoordinationRounds = 100;
inline constexpr int kDefaultCoordinationRounds = 4;

}  // namespace vantage
