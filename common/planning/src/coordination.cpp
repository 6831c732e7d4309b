// The negotiation of coordinated planning (docs/model.md §6, "Coordinated"). Every decision
// in it is made on evaluate_plan's exact doubles, so every agent that holds the same fused
// state and the same proposals makes the same one.
#include "vantage/planning/coordination.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "eets.hpp"
#include "sqp.hpp"
#include "vantage/model/sym2.hpp"

namespace vantage {

namespace {

/// Strictly better joint plan: larger J, or equal J and larger tie-break sum (docs/model.md §5).
bool better(const PlanEvaluation& a, const PlanEvaluation& b) {
  return a.objective > b.objective || (a.objective == b.objective && a.tiebreak > b.tiebreak);
}

}  // namespace

Negotiation::Negotiation(PlanningProblem problem, PlanningMethod method, int rounds)
    : problem_(std::move(problem)),
      method_(method),
      rounds_(rounds),
      contributions_(problem_.robots.size()) {
  const std::size_t n = problem_.robots.size();
  state_.alone.resize(n);
  state_.current.resize(n);
  state_.searched_at.assign(n, -1);
  state_.changed_at.assign(n, 0);
  state_.finished = n == 0;
  // A warm start of the wrong size is refused by PlanningProblem::validate(); here it is
  // then simply not used.
  if (n > 0 && problem_.warm_start.size() == n) {
    state_.warm = true;
    for (std::size_t i = 0; i < n; ++i) {
      state_.current[i].controls = problem_.warm_start[i].controls;
      state_.current[i].step_multiplier = problem_.warm_start[i].step_multiplier;
    }
  }
}

std::vector<RobotPlan> Negotiation::played_plans() const {
  std::vector<RobotPlan> plans = state_.current;
  if (state_.round == 1 && !state_.finished)
    for (std::size_t i = state_.turn; i < plans.size(); ++i) plans[i] = {};
  return plans;
}

std::optional<std::size_t> Negotiation::turn() const {
  if (state_.finished) return std::nullopt;
  return state_.turn;
}

bool Negotiation::awaits(std::size_t robot) const {
  return !state_.finished && robot == state_.turn;
}

const Negotiation::CachedContribution& Negotiation::outcome(std::size_t robot,
                                                            const RobotPlan& plan) const {
  std::deque<CachedContribution>& cached = contributions_.at(robot);
  for (const CachedContribution& c : cached)
    if (c.controls == plan.controls) return c;
  SequenceOutcome simulated = simulate_sequence(problem_, robot, {plan.controls, 1});
  cached.push_back({plan.controls, std::move(simulated.information), simulated.clearance});
  return cached.back();
}

const std::vector<Sym2>& Negotiation::contribution(std::size_t robot, const RobotPlan& plan) const {
  return outcome(robot, plan).information;
}

double Negotiation::clearance(std::size_t robot, const RobotPlan& plan) const {
  return outcome(robot, plan).clearance;
}

PlanningProblem Negotiation::turn_problem(std::size_t robot,
                                          const std::vector<RobotPlan>& fixed) const {
  PlanningProblem own = problem_;
  own.robots = {problem_.robots.at(robot)};
  own.warm_start.clear();  // the negotiation's, one per robot: the turn's search starts cold
  // The others' fixed contributions join the prior, summed in robot order like evaluate_plan.
  std::vector<Sym2> prior;
  for (const auto& t : problem_.targets) prior.push_back(Sym2::from(t.information));
  for (std::size_t l = 0; l < fixed.size(); ++l) {
    if (l == robot || fixed[l].controls.empty()) continue;
    const std::vector<Sym2>& information = contribution(l, fixed[l]);
    for (std::size_t j = 0; j < prior.size(); ++j) prior[j] += information[j];
  }
  for (std::size_t j = 0; j < prior.size(); ++j) own.targets[j].information = prior[j].matrix();
  return own;
}

PlanResult Negotiation::search(const PlanningProblem& own, const Deadline& deadline) const {
  PlanResult r = detail::solve_eets(own, deadline);
  if (method_ == PlanningMethod::eets_sqp && r.ok())
    r = detail::refine_with_sqp(own, std::move(r), deadline);
  return r;
}

PlanEvaluation Negotiation::evaluate(const std::vector<RobotPlan>& plans) const {
  // evaluate_plan's sums, in its order: the prior, then robot by robot; then J and the tie-break.
  PlanEvaluation ev;
  const std::size_t m = problem_.targets.size();
  ev.terminal_information.resize(m);
  for (std::size_t j = 0; j < m; ++j)
    ev.terminal_information[j] = Sym2::from(problem_.targets[j].information);
  for (std::size_t i = 0; i < problem_.robots.size(); ++i) {
    const std::vector<Sym2>& information = contribution(i, plans.at(i));
    for (std::size_t j = 0; j < m; ++j) ev.terminal_information[j] += information[j];
  }
  score_terminal_information(problem_.objective, ev);
  return ev;
}

Status Negotiation::plan_problem(const RobotPlan& plan, const char* what) const {
  if (plan.controls.size() != static_cast<std::size_t>(problem_.lookahead))
    return Status::invalid_input(
        std::string(what) + " has " + std::to_string(plan.controls.size()) +
        " turn rates, the lookahead is " + std::to_string(problem_.lookahead));
  if (plan.step_multiplier < 1)
    return Status::invalid_input(std::string(what) + " has step multiplier " +
                                 std::to_string(plan.step_multiplier));
  return {};
}

PlanResult Negotiation::plan_alone(std::size_t robot, const Deadline& deadline) const {
  if (robot >= problem_.robots.size())
    return invalid_problem_result("no robot " + std::to_string(robot));
  return search(turn_problem(robot, {}), deadline);
}

Status Negotiation::set_alone(std::size_t robot, const RobotPlan& alone) {
  if (robot >= problem_.robots.size())
    return Status::invalid_input("no robot " + std::to_string(robot));
  if (state_.finished || state_.round != 1 || robot < state_.turn)
    return Status::invalid_input("robot " + std::to_string(robot) + " has played its greedy turn");
  if (Status why = plan_problem(alone, "an alone plan"); !why.ok()) return why;
  state_.alone[robot] = alone;
  return {};
}

PlanResult Negotiation::propose(std::size_t robot, const Deadline& deadline) const {
  if (!awaits(robot))
    return invalid_problem_result("robot " + std::to_string(robot) + " has no turn now");
  if (state_.round == 1) {
    const RobotPlan& alone = state_.alone[robot];
    if (alone.controls.empty())
      return invalid_problem_result("robot " + std::to_string(robot) +
                                    " plays its greedy turn without its alone plan");
    if (robot == 0 && !state_.warm) {  // robot 1's greedy plan is its alone plan: no search
      PlanResult r;
      r.status = PlanStatus::optimal;
      r.robots = {alone};
      return r;
    }
  }
  // The greedy pass plans against the robots before (and, warm, the others' warm plans; cold,
  // those have no plan yet, so they are absent); the descent against all.
  PlanResult r = search(turn_problem(robot, state_.current), deadline);
  if (!r.ok() || (state_.round < 2 && !state_.warm)) return r;
  if (state_.round < 2) {
    // Warm greedy turn: the warm plan is kept like a descent's current plan, unless it now
    // enters a no-go zone, or the robot sees nothing at the normal horizon (the
    // zero-information rule's plan then steers it; at the normal horizon every plan is equal).
    const RobotPlan& found = r.robots.at(0);
    if (found.step_multiplier > 1 || found.turned_to_nearest) return r;
    if (clearance(robot, state_.current[robot]) < 0.0) return r;
  }
  // Descent (and a warm greedy turn): keep the search's plan only if the joint plan strictly
  // improves.
  std::vector<RobotPlan> candidate = state_.current;
  candidate[robot] = r.robots.at(0);
  if (!better(evaluate(candidate), evaluate(state_.current)))
    r.robots.at(0) = state_.current[robot];
  return r;
}

Status Negotiation::accept(std::size_t robot, const RobotPlan& proposal) {
  if (!awaits(robot))
    return Status::invalid_input("robot " + std::to_string(robot) + " has no turn in round " +
                                 std::to_string(state_.round));
  if (Status why = plan_problem(proposal, "a proposal"); !why.ok()) return why;
  if (state_.round == 1) {
    if (state_.alone[robot].controls.empty())
      return Status::invalid_input("robot " + std::to_string(robot) +
                                   " proposes its greedy plan without its alone plan");
    if (state_.warm) {  // a greedy turn against every other robot's plan: a move like the descent's
      ++state_.moves;
      state_.searched_at[robot] = state_.moves;
      if (proposal.controls != state_.current[robot].controls ||
          proposal.step_multiplier != state_.current[robot].step_multiplier)
        state_.changed_at[robot] = state_.moves;
    }
    state_.current[robot] = proposal;
    end_of_greedy_turn();
    return {};
  }
  ++state_.moves;
  state_.searched_at[robot] = state_.moves;
  if (proposal.controls != state_.current[robot].controls ||
      proposal.step_multiplier != state_.current[robot].step_multiplier) {
    state_.changed_at[robot] = state_.moves;
    ++state_.improvements;
  }
  state_.current[robot] = proposal;
  next_descent_turn(robot + 1);
  return {};
}

void Negotiation::end_of_greedy_turn() {
  const std::size_t n = problem_.robots.size();
  if (++state_.turn < n) return;
  // The greedy pass is over: the descent starts from the better of the greedy and the alone
  // plans. Cold, the last robot's greedy search was against all the others' greedy plans, so
  // it is up to date if the descent starts from them; warm, the greedy moves tell who is.
  // From the alone plans, nobody is.
  const bool from_alone = better(evaluate(state_.alone), evaluate(state_.current));
  if (from_alone) {
    state_.current = state_.alone;
    state_.searched_at.assign(n, -1);
  } else if (!state_.warm) {
    state_.searched_at[n - 1] = 0;
  }
  state_.finished = n == 1 || rounds_ == 0;
  state_.round = 2;
  next_descent_turn(0);
}

bool Negotiation::up_to_date(std::size_t robot) const {
  if (state_.searched_at[robot] < 0) return false;
  for (std::size_t l = 0; l < state_.changed_at.size(); ++l)
    if (l != robot && state_.changed_at[l] > state_.searched_at[robot]) return false;
  return true;
}

void Negotiation::next_descent_turn(std::size_t from) {
  const std::size_t n = problem_.robots.size();
  for (std::size_t step = 0; step < n && !state_.finished; ++step) {
    std::size_t robot = from + step;
    if (robot >= n) {
      robot -= n;
      if (robot == 0 && ++state_.round > rounds_ + 1) state_.finished = true;  // a new round begins
    }
    if (state_.finished) break;
    if (!up_to_date(robot)) {
      state_.turn = robot;
      return;
    }
  }
  state_.finished = true;  // nobody can improve the plan alone
}

Status Negotiation::restore(NegotiationState state) {
  const auto refused = [](std::string why) { return Status::invalid_input(std::move(why)); };
  const std::size_t n = problem_.robots.size();
  const std::string of_n = " (the negotiation has " + std::to_string(n) + " robots)";
  if (state.alone.size() != n || state.current.size() != n || state.searched_at.size() != n ||
      state.changed_at.size() != n)
    return refused("the state has " + std::to_string(state.current.size()) + " plans" + of_n);
  // Round rounds+2 is where a capped descent ends (next_descent_turn).
  if (state.round < 1 || state.round > rounds_ + 2)
    return refused("round " + std::to_string(state.round) + " outside 1.." +
                   std::to_string(rounds_ + 2));
  if (state.finished && n > 0 && state.round < 2)
    return refused("a finished negotiation in round 1");
  if (!state.finished && state.turn >= n)
    return refused("turn " + std::to_string(state.turn) + of_n);
  if (state.moves < 0 || state.improvements < 0 || state.improvements > state.moves)
    return refused("improvements " + std::to_string(state.improvements) + " of " +
                   std::to_string(state.moves) + " moves");
  // Round 1: a warm greedy turn is a move, a cold one is not.
  if (!state.finished && state.round == 1 &&
      state.moves != (state.warm ? static_cast<long>(state.turn) : 0))
    return refused(std::to_string(state.moves) + " moves at greedy turn " +
                   std::to_string(state.turn) +
                   (state.warm ? " (warm: one per turn)" : " (cold: none)"));
  for (std::size_t i = 0; i < n; ++i) {
    if (state.alone[i].controls.empty() && !state_.alone[i].controls.empty())
      state.alone[i] = state_.alone[i];
    const bool played = state.round >= 2 || i < state.turn;
    for (const auto& [plan, what] :
         {std::pair{&state.alone[i], "an alone plan"}, {&state.current[i], "a plan"}}) {
      if (plan->controls.empty()) {
        if (played || (state.warm && plan == &state.current[i]))
          return refused(std::string(what) + " of robot " + std::to_string(i) + " is missing");
        continue;
      }
      if (const Status why = plan_problem(*plan, what); !why.ok())
        return refused(why.message() + " (robot " + std::to_string(i) + ")");
    }
    if (!played && !state.warm && !state.current[i].controls.empty())
      return refused("robot " + std::to_string(i) + " has a plan before its greedy turn (cold)");
    if (state.searched_at[i] < -1 || state.searched_at[i] > state.moves ||
        state.changed_at[i] < 0 || state.changed_at[i] > state.moves)
      return refused("move counters of robot " + std::to_string(i) + " outside 0.." +
                     std::to_string(state.moves));
  }
  state_ = std::move(state);
  return {};
}

std::vector<TurnRatePlan> warm_start_from(
    const std::vector<std::vector<double>>& previous_turn_rates, int lookahead) {
  std::vector<TurnRatePlan> warm;
  warm.reserve(previous_turn_rates.size());
  for (const std::vector<double>& controls : previous_turn_rates)
    warm.push_back(warm_start_one_step_later({controls, 1}, lookahead));
  return warm;
}

}  // namespace vantage
