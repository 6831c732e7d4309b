// The negotiation of coordinated planning (docs/model.md §6, "Coordinated"). Every decision
// in it is made on evaluate_plan's exact doubles, so every agent that holds the same fused
// state and the same proposals makes the same one.
#include "vantage/core/coordination.hpp"

#include <algorithm>
#include <utility>

#include "vantage/core/detail/eets.hpp"
#include "vantage/core/detail/sqp.hpp"
#include "vantage/core/sym2.hpp"

namespace vantage {

namespace {

/// The plans at the normal horizon: J is that of the turn rates held one planning step each,
/// whatever the zero-information rule's multiplier (docs/model.md §6, PlanResult::objective).
std::vector<RobotSequence> sequences_of(const std::vector<RobotPlan>& plans) {
  std::vector<RobotSequence> out;
  out.reserve(plans.size());
  for (const RobotPlan& p : plans) out.push_back({p.omegas, 1});
  return out;
}

/// Strictly better joint plan: larger J, or equal J and larger tie-break sum (docs/model.md §5).
bool better(const PlanEvaluation& a, const PlanEvaluation& b) {
  return a.objective > b.objective || (a.objective == b.objective && a.tiebreak > b.tiebreak);
}

}  // namespace

Negotiation::Negotiation(PlanningProblem problem, PlanningMethod method, int rounds)
    : problem_(std::move(problem)),
      method_(method),
      rounds_(rounds),
      alone_(problem_.robots.size()),
      current_(problem_.robots.size()),
      searched_at_(problem_.robots.size(), -1),
      changed_at_(problem_.robots.size(), 0) {
  finished_ = problem_.robots.empty();
}

bool Negotiation::complete() const {
  return std::none_of(current_.begin(), current_.end(), [](const RobotPlan& p) { return p.omegas.empty(); });
}

std::vector<std::size_t> Negotiation::awaited() const {
  std::vector<std::size_t> out;
  if (finished_) return out;
  if (round_ > 0) return {turn_};
  for (std::size_t i = 0; i < alone_.size(); ++i)
    if (alone_[i].omegas.empty()) out.push_back(i);
  return out;
}

bool Negotiation::awaits(std::size_t robot) const {
  if (finished_ || robot >= problem_.robots.size()) return false;
  return round_ > 0 ? robot == turn_ : alone_[robot].omegas.empty();
}

PlanningProblem Negotiation::turn_problem(std::size_t robot, const std::vector<RobotPlan>& fixed) const {
  PlanningProblem own = problem_;
  own.robots = {problem_.robots.at(robot)};
  // The others' fixed contributions join the prior, summed in robot order like evaluate_plan.
  std::vector<Sym2> prior;
  for (const auto& t : problem_.targets) prior.push_back(Sym2::from(t.information));
  for (std::size_t l = 0; l < fixed.size(); ++l) {
    if (l == robot || fixed[l].omegas.empty()) continue;
    const SequenceOutcome o = simulate_sequence(problem_, l, {fixed[l].omegas, 1});
    for (std::size_t j = 0; j < prior.size(); ++j) prior[j] += o.information[j];
  }
  for (std::size_t j = 0; j < prior.size(); ++j) own.targets[j].information = prior[j].matrix();
  return own;
}

PlanEvaluation Negotiation::evaluate(const std::vector<RobotPlan>& plans) const {
  return evaluate_plan(problem_, sequences_of(plans));
}

PlanResult Negotiation::propose(std::size_t robot, const Deadline& deadline) const {
  if (!awaits(robot)) return invalid_problem_result("robot " + std::to_string(robot) + " has no turn now");
  // Round 0 plans alone; the greedy pass against the robots before; the descent against all.
  std::vector<RobotPlan> fixed;
  if (round_ == 1) fixed.assign(current_.begin(), current_.begin() + static_cast<std::ptrdiff_t>(robot));
  if (round_ >= 2) fixed = current_;
  const PlanningProblem own = turn_problem(robot, fixed);
  PlanResult r = detail::solve_eets(own, deadline);
  if (method_ == PlanningMethod::eets_sqp && r.ok()) r = detail::refine_with_sqp(own, std::move(r), deadline);
  if (!r.ok() || round_ < 2) return r;
  // Descent: keep the search's plan only if the joint plan strictly improves.
  std::vector<RobotPlan> candidate = current_;
  candidate[robot] = r.robots.at(0);
  if (!better(evaluate(candidate), evaluate(current_))) r.robots.at(0) = current_[robot];
  return r;
}

std::string Negotiation::accept(std::size_t robot, const RobotPlan& proposal) {
  if (!awaits(robot)) return "robot " + std::to_string(robot) + " has no turn in round " + std::to_string(round_);
  if (proposal.omegas.size() != static_cast<std::size_t>(problem_.lookahead))
    return "a proposal has " + std::to_string(proposal.omegas.size()) + " turn rates, the lookahead is " +
           std::to_string(problem_.lookahead);
  if (round_ == 0) {
    alone_[robot] = proposal;
    if (!awaited().empty()) return {};
    current_ = alone_;  // robot 1's greedy plan is its alone plan; the others' are replaced in turn
    round_ = 1;
    turn_ = 0;
    end_of_turn();  // robot 1's greedy turn is already played
    return {};
  }
  if (round_ == 1) {
    current_[robot] = proposal;
    end_of_turn();
    return {};
  }
  ++moves_;
  searched_at_[robot] = moves_;
  if (proposal.omegas != current_[robot].omegas || proposal.step_multiplier != current_[robot].step_multiplier) {
    changed_at_[robot] = moves_;
    ++improvements_;
  }
  current_[robot] = proposal;
  next_descent_turn(robot + 1);
  return {};
}

void Negotiation::end_of_turn() {
  const std::size_t n = problem_.robots.size();
  if (++turn_ < n) return;
  // The greedy pass is over: the descent starts from the better of the greedy and the alone
  // plans. The last robot's greedy search was against all the others' greedy plans, so it
  // is up to date if the descent starts from them.
  const bool from_alone = better(evaluate(alone_), evaluate(current_));
  if (from_alone) current_ = alone_;
  if (!from_alone) searched_at_[n - 1] = 0;
  finished_ = n == 1 || rounds_ == 0;
  round_ = 2;
  next_descent_turn(0);
}

bool Negotiation::up_to_date(std::size_t robot) const {
  if (searched_at_[robot] < 0) return false;
  for (std::size_t l = 0; l < changed_at_.size(); ++l)
    if (l != robot && changed_at_[l] > searched_at_[robot]) return false;
  return true;
}

void Negotiation::next_descent_turn(std::size_t from) {
  const std::size_t n = problem_.robots.size();
  for (std::size_t step = 0; step < n && !finished_; ++step) {
    std::size_t robot = from + step;
    if (robot >= n) {
      robot -= n;
      if (robot == 0 && ++round_ > rounds_ + 1) finished_ = true;  // a new round begins
    }
    if (finished_) break;
    if (!up_to_date(robot)) {
      turn_ = robot;
      return;
    }
  }
  finished_ = true;  // nobody can improve the plan alone
}

}  // namespace vantage
