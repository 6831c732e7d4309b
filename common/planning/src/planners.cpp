// The planners behind the Planner interface (docs/model.md §6): centralised EETS, EETS + SQP,
// the decentralised and the coordinated variant of either, and the factory that picks one.
#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "eets.hpp"
#include "sqp.hpp"
#include "vantage/planning/coordination.hpp"
#include "vantage/planning/planner.hpp"

namespace vantage {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Centralised EETS: one exact search over all robots jointly.
class EetsPlanner final : public Planner {
 public:
  explicit EetsPlanner(const PlanningOptions& options) : options_(options) {}
  [[nodiscard]] std::string name() const override { return "eets"; }
  [[nodiscard]] PlanResult plan(const PlanningProblem& problem,
                                const Deadline& deadline) const override {
    return detail::solve_eets(problem, deadline, options_);
  }

 private:
  PlanningOptions options_;
};

/// Centralised EETS + SQP: the EETS plan seeds SLSQP over all N*n turn rates.
class EetsSqpPlanner final : public Planner {
 public:
  explicit EetsSqpPlanner(const PlanningOptions& options) : options_(options) {}
  [[nodiscard]] std::string name() const override { return "eets+sqp"; }
  [[nodiscard]] PlanResult plan(const PlanningProblem& problem,
                                const Deadline& deadline) const override {
    const auto start = std::chrono::steady_clock::now();
    PlanResult r =
        detail::refine_with_sqp(problem, detail::solve_eets(problem, deadline, options_), deadline);
    r.seconds = seconds_since(start);
    return r;
  }

 private:
  PlanningOptions options_;
};

/// Decentralised (paper Table I, last column): every robot plans alone, counting only its own
/// future observations, on the shared target information. The objective reported is J of
/// all robots' plans taken together (docs/plan-json.md).
class DecentralisedPlanner final : public Planner {
 public:
  DecentralisedPlanner(PlanningMethod method, const PlanningOptions& options)
      : method_(method), options_(options) {}
  [[nodiscard]] std::string name() const override {
    return method_ == PlanningMethod::eets ? "decentralised eets" : "decentralised eets+sqp";
  }
  [[nodiscard]] PlanResult plan(const PlanningProblem& problem,
                                const Deadline& deadline) const override {
    const auto start = std::chrono::steady_clock::now();
    if (const Status why = problem.validate(); !why.ok())
      return invalid_problem_result(why.message());
    PlanResult out;
    out.status = PlanStatus::optimal;
    bool any_refined = false;
    double single_bound = 0.0;
    for (std::size_t i = 0; i < problem.robots.size(); ++i) {
      PlanResult own = plan_alone(problem, i, deadline);
      single_bound = own.bound;
      out.evaluations += own.evaluations;
      if (own.status == PlanStatus::stopped) out.status = PlanStatus::stopped;
      if (own.status == PlanStatus::refined) any_refined = true;
      out.robots.push_back(own.robots.at(0));
    }
    if (out.status != PlanStatus::stopped && method_ == PlanningMethod::eets_sqp)
      out.status = any_refined ? PlanStatus::refined : PlanStatus::seed_kept;
    const PlanEvaluation ev = evaluate_plan(problem, out.sequences());
    out.objective = ev.objective;
    out.tiebreak = ev.tiebreak;
    // No joint search was made: with several robots nothing bounds the joint optimum. One
    // robot's own search is the joint one.
    out.bound = problem.robots.size() == 1 ? std::max(single_bound, out.objective)
                                           : std::numeric_limits<double>::infinity();
    out.message = "each robot planned alone on the shared target information";
    out.seconds = seconds_since(start);
    return out;
  }

  /// The plan robot `i` makes for itself. (A decentralised agent gets the same plan from the
  /// centralised planner on its one-robot problem, robot_agent/src/agent_node.cpp.)
  [[nodiscard]] PlanResult plan_alone(const PlanningProblem& problem, std::size_t i,
                                      const Deadline& deadline) const {
    PlanningProblem own = problem;
    own.robots = {problem.robots.at(i)};
    own.warm_start.clear();
    if (!problem.warm_start.empty()) own.warm_start = {problem.warm_start.at(i)};
    PlanResult r = detail::solve_eets(own, deadline, options_);
    if (method_ == PlanningMethod::eets_sqp)
      r = detail::refine_with_sqp(own, std::move(r), deadline);
    return r;
  }

 private:
  PlanningMethod method_;
  PlanningOptions options_;
};

/// Coordinated: the robots plan in turn (sequential greedy, then coordinate-descent rounds),
/// each searching only its own controls with the others' plans fixed; every turn is played
/// here, in one process, exactly as the agents play them over DDS (coordination.hpp).
class CoordinatedPlanner final : public Planner {
 public:
  CoordinatedPlanner(PlanningMethod method, int rounds) : method_(method), rounds_(rounds) {}
  [[nodiscard]] std::string name() const override {
    return method_ == PlanningMethod::eets ? "coordinated eets" : "coordinated eets+sqp";
  }
  [[nodiscard]] PlanResult plan(const PlanningProblem& problem,
                                const Deadline& deadline) const override {
    const auto start = std::chrono::steady_clock::now();
    if (const Status why = problem.validate(); !why.ok())
      return invalid_problem_result(why.message());
    Negotiation negotiation(problem, method_, rounds_);
    PlanResult out;
    out.status = method_ == PlanningMethod::eets ? PlanStatus::optimal : PlanStatus::seed_kept;
    int turns = 0;
    auto take = [&](const PlanResult& move) {
      out.evaluations += move.evaluations;
      if (move.status == PlanStatus::stopped) out.status = PlanStatus::stopped;
      if (move.status == PlanStatus::refined && out.status == PlanStatus::seed_kept)
        out.status = PlanStatus::refined;
    };
    // Every robot plans alone first, whatever the deadline, so that every robot has a plan.
    std::vector<RobotPlan> alone;
    for (std::size_t robot = 0; robot < problem.robots.size(); ++robot) {
      const PlanResult move = negotiation.plan_alone(robot, deadline);
      if (!move.ok())
        return move;  // cannot happen on a valid problem: its turn problem is valid too
      take(move);
      alone.push_back(move.robots.at(0));
      if (const Status why = negotiation.set_alone(robot, alone.back()); !why.ok())
        return invalid_problem_result("internal: " + why.message());
      ++turns;
    }
    // Robot 1's cold greedy turn is its alone plan: played whatever the deadline, like the
    // alone plans. Warm, it is a search like the others'.
    const bool warm = negotiation.state().warm;
    auto robot_1_greedy = [&] {
      return !warm && negotiation.round() == 1 && negotiation.turn() == std::size_t{0};
    };
    while (!negotiation.finished() && (robot_1_greedy() || !deadline.expired())) {
      const std::size_t robot = *negotiation.turn();
      const bool searches =
          warm || negotiation.round() > 1 || robot > 0;  // robot 1's cold greedy turn is no search
      const PlanResult move = negotiation.propose(robot, deadline);
      if (!move.ok()) return move;
      take(move);
      if (const Status why = negotiation.accept(robot, move.robots.at(0)); !why.ok())
        return invalid_problem_result("internal: " + why.message());
      if (searches) ++turns;
    }
    if (!negotiation.finished()) out.status = PlanStatus::stopped;
    out.robots = negotiation.played_plans();
    for (std::size_t robot = 0; robot < out.robots.size(); ++robot)  // stopped in the greedy pass
      if (out.robots[robot].controls.empty()) out.robots[robot] = alone[robot];
    const PlanEvaluation ev = evaluate_plan(problem, out.sequences());
    out.objective = ev.objective;
    out.tiebreak = ev.tiebreak;
    // No joint search was made: no bound on the joint optimum is known (docs/model.md §6).
    out.bound = problem.robots.size() == 1 && out.status == PlanStatus::optimal
                    ? out.objective
                    : std::numeric_limits<double>::infinity();
    out.message = "the robots planned in turn: " + std::to_string(turns) + " turns, " +
                  std::to_string(negotiation.improvements()) + " improvements in the descent" +
                  (negotiation.finished() ? "" : "; stopped by the deadline");
    out.seconds = seconds_since(start);
    return out;
  }

 private:
  PlanningMethod method_;
  int rounds_;
};

}  // namespace

std::unique_ptr<Planner> make_planner(PlanningMode mode, PlanningMethod method,
                                      int coordination_rounds, const PlanningOptions& options) {
  if (const Status why = options.validate(); !why.ok())
    throw std::invalid_argument("planning options: " + why.message());
  if (mode == PlanningMode::decentralised)
    return std::make_unique<DecentralisedPlanner>(method, options);
  if (mode == PlanningMode::coordinated)
    return std::make_unique<CoordinatedPlanner>(method, coordination_rounds);
  if (method == PlanningMethod::eets_sqp) return std::make_unique<EetsSqpPlanner>(options);
  return std::make_unique<EetsPlanner>(options);
}

std::unique_ptr<Planner> make_planner(PlanningMode mode, PlanningMethod method,
                                      const PlanningOptions& options) {
  return make_planner(mode, method, kDefaultCoordinationRounds, options);
}

}  // namespace vantage
