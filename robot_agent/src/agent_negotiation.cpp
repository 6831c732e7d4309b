// The coordinated mode of the agent (docs/protocol.md, "Coordinated"): the negotiation of
// a step among the robots the clock names, its turns and its proposals handed on.
#include <algorithm>

#include "step_planning.hpp"
#include "vantage/agent/agent_node.hpp"
#include "vantage/planning/coordination.hpp"
#include "vantage/planning/problem.hpp"

namespace vantage::agent {

void AgentNode::Negotiate::on_proposal(const ProposalMsg& proposal, const Event& event,
                                       Outbox& out) {
  if (proposal.k < node_.k_ || (proposal.k == node_.k_ && node_.step_done()))
    return node_.rejected_.reject(sample_name(event), RejectReason::stale_step);
  // A later step's (a faster agent began it) waits for that step.
  if (proposal.k > node_.k_ + 1)
    return node_.rejected_.reject(sample_name(event), RejectReason::future_step);
  node_.proposals_.push_back(proposal);
  negotiate(out);
}

void AgentNode::Negotiate::on_revision(const ClockMsg& clock, Outbox& out) {
  if (node_.step_done()) return;  // this robot's step is over: its plan stands
  node_.options_.logger.info("step " + std::to_string(node_.k_) + " revised: negotiating among " +
                             std::to_string(clock.live_robots.size()) + " robots");
  for (const auto& id : node_.negotiators_) {
    if (std::find(clock.live_robots.begin(), clock.live_robots.end(), id) !=
        clock.live_robots.end())
      continue;
    std::erase(node_.live_, id);
    node_.fusion_.drop(id);
  }
  node_.negotiators_ = clock.live_robots;
  negotiation_.reset();
  if (node_.last_fused_ >= node_.k_) return begin(out);
  node_.try_fuse(out, false);
}

namespace {

/// How far a negotiation has come: its greedy turns, then its descent moves (a state handed
/// on is never behind the one it replaces).
long progress(const NegotiationState& s, std::size_t robots) {
  return s.round == 1 ? static_cast<long>(s.turn) : static_cast<long>(robots) + s.moves;
}

NegotiationState state_of(const ProposalMsg& m) {
  NegotiationState s;
  s.round = m.round;
  s.turn = static_cast<std::size_t>(m.turn);
  s.finished = m.finished;
  s.warm = m.warm;
  s.improvements = m.improvements;
  s.moves = m.moves;
  auto plans_of = [](const std::vector<TurnRatePlan>& from) {
    std::vector<RobotPlan> to(from.size());
    for (std::size_t i = 0; i < from.size(); ++i) static_cast<TurnRatePlan&>(to[i]) = from[i];
    return to;
  };
  s.alone = plans_of(m.alone);
  s.current = plans_of(m.current);
  s.searched_at = m.searched_at;
  s.changed_at = m.changed_at;
  return s;
}

ProposalMsg proposal_of(const NegotiationState& s, std::string to, std::string from, int k) {
  ProposalMsg m;
  m.to_robot_id = std::move(to);
  m.from_robot_id = std::move(from);
  m.k = k;
  m.negotiators = static_cast<int>(s.current.size());
  m.round = s.round;
  m.turn = static_cast<int>(s.turn);
  m.finished = s.finished;
  m.warm = s.warm;
  m.improvements = s.improvements;
  m.moves = s.moves;
  m.alone.assign(s.alone.begin(), s.alone.end());
  m.current.assign(s.current.begin(), s.current.end());
  m.searched_at = s.searched_at;
  m.changed_at = s.changed_at;
  return m;
}

}  // namespace

void AgentNode::Negotiate::begin(Outbox& out) {
  if (node_.awaiting_ != this || negotiation_) return;
  // The robots of the clock, in scenario order, at the poses their observations reported.
  std::vector<std::size_t> indices;
  std::vector<Pose> poses(node_.scenario_.robots.size());
  for (std::size_t i = 0; i < node_.scenario_.robots.size(); ++i) {
    const std::string& id = node_.scenario_.robots[i].id;
    if (std::find(node_.negotiators_.begin(), node_.negotiators_.end(), id) ==
        node_.negotiators_.end())
      continue;
    const auto pose = node_.poses_.find({id, node_.k_});
    if (pose == node_.poses_.end())
      return;  // lost before it observed: the world's revision will drop it
    if (i == node_.index_) own_turn_index_ = indices.size();
    indices.push_back(i);
    poses[i] = pose->second;
  }
  PlanningProblem problem = make_problem(node_.scenario_, indices, poses, node_.fusion_.state());
  // Warm start: the same robots finished the step before's negotiation, whose plans this
  // robot was handed. Robot 1, who begins the greedy pass, puts them in the state it hands
  // on, so every robot plays the pass the same way (the others take the state as handed).
  std::vector<std::string> ids;
  for (const PlanningRobot& r : problem.robots) ids.push_back(r.spec.id);
  if (node_.k_ > 0 && last_negotiated_.k == node_.k_ - 1 && last_negotiated_.robots == ids)
    problem.warm_start = warm_start_from(last_negotiated_.turn_rates, problem.lookahead);
  negotiation_.emplace(std::move(problem), node_.options_.method,
                       node_.scenario_.planner.coordination_rounds);
  // This robot's plan alone, at once: its greedy turn needs it, and it is the plan it keeps
  // if the negotiation is stopped (real time) before its turn comes.
  own_alone_ = {};
  const PlanResult alone = negotiation_->plan_alone(own_turn_index_, node_.plan_deadline());
  if (!alone.ok()) {
    ++node_.plan_failures_;
    node_.options_.logger.warn("plan alone of step " + std::to_string(node_.k_) +
                               " failed: " + alone.message);
    return node_.hold(out, "its own plan of step " + std::to_string(node_.k_) + " failed");
  }
  negotiation_seconds_ += alone.seconds;
  own_alone_ = alone.robots.at(0);
  if (const Status why = negotiation_->set_alone(own_turn_index_, own_alone_); !why.ok())
    return node_.hold(
        out, "its own plan of step " + std::to_string(node_.k_) + " was refused: " + why.message());
  negotiate(out);
}

void AgentNode::Negotiate::negotiate(Outbox& out) {
  if (node_.awaiting_ != this || !negotiation_) return;
  const std::vector<PlanningRobot>& robots = negotiation_->problem().robots;
  // The negotiation handed to this robot: the states of this negotiation, in order.
  for (auto it = node_.proposals_.begin(); it != node_.proposals_.end();) {
    if (it->k != node_.k_ || it->negotiators != static_cast<int>(robots.size())) {
      ++it;  // a later step's, or of a revision this robot has not seen yet
      continue;
    }
    NegotiationState state = state_of(*it);
    std::string why;
    if (!state.finished &&
        progress(state, robots.size()) < progress(negotiation_->state(), robots.size()))
      why = "behind the negotiation this robot holds";
    if (why.empty() && !state.finished && state.turn != own_turn_index_)
      why = "not this robot's turn";
    if (why.empty()) {
      if (const Status refused = negotiation_->restore(std::move(state)); !refused.ok())
        why = refused.message();
    }
    if (!why.empty()) node_.rejected_.reject(sample_name(*it), {RejectReason::out_of_range, why});
    it = node_.proposals_.erase(it);
  }
  if (negotiation_->finished()) return apply(out);
  if (!negotiation_->awaits(own_turn_index_)) return;  // another robot's turn
  while (negotiation_->awaits(own_turn_index_)) {
    const PlanResult move = negotiation_->propose(own_turn_index_, node_.plan_deadline());
    if (!move.ok()) {
      ++node_.plan_failures_;
      node_.options_.logger.warn("turn of step " + std::to_string(node_.k_) +
                                 " failed: " + move.message);
      return node_.hold(out, "its own turn of step " + std::to_string(node_.k_) + " failed");
    }
    negotiation_seconds_ += move.seconds;
    if (const Status why = negotiation_->accept(own_turn_index_, move.robots.at(0)); !why.ok())
      return node_.hold(out, "its own proposal of step " + std::to_string(node_.k_) +
                                 " was refused: " + why.message());
  }
  // Hand the negotiation on: to the robot whose turn it is, or, finished, to every other robot
  // (one message, readdressed).
  ProposalMsg handed = proposal_of(negotiation_->state(), {}, node_.body_->spec().id, node_.k_);
  for (std::size_t r = 0; r < robots.size(); ++r) {
    if (r == own_turn_index_ || (!negotiation_->finished() && negotiation_->turn() != r)) continue;
    handed.to_robot_id = robots[r].spec.id;
    out.send(handed);
  }
  if (negotiation_->finished()) apply(out);
}

void AgentNode::Negotiate::apply(Outbox& out) {
  const std::vector<RobotPlan> plans = negotiation_->played_plans();
  if (negotiation_->finished()) {
    last_negotiated_ = {node_.k_, {}, {}};
    for (std::size_t i = 0; i < plans.size(); ++i) {
      last_negotiated_.robots.push_back(negotiation_->problem().robots[i].spec.id);
      last_negotiated_.turn_rates.push_back(plans[i].controls);
    }
  }
  std::vector<TurnRatePlan> sequences;
  for (const RobotPlan& p : plans)
    if (!p.controls.empty()) sequences.push_back({p.controls, 1});
  PlanningProblem with_plans = negotiation_->problem();
  std::erase_if(with_plans.robots, [&](const PlanningRobot& r) {
    for (std::size_t i = 0; i < plans.size(); ++i)
      if (negotiation_->problem().robots[i].spec.id == r.spec.id) return plans[i].controls.empty();
    return true;
  });
  const PlanEvaluation ev = evaluate_plan(with_plans, sequences);
  // Stopped before its greedy turn (real time): its plan alone.
  const RobotPlan own =
      plans[own_turn_index_].controls.empty() ? own_alone_ : plans[own_turn_index_];
  const PlanMsg plan{.robot_id = node_.body_->spec().id,
                     .k = node_.k_,
                     .plan = own,
                     .objective = ev.objective,
                     .tiebreak = ev.tiebreak,
                     .seconds = negotiation_seconds_,
                     .source = PlanSource::agent,
                     .cut_short = !negotiation_->finished()};
  negotiation_seconds_ = 0.0;
  negotiation_.reset();
  std::erase_if(node_.proposals_, [&](const ProposalMsg& p) { return p.k <= node_.k_; });
  out.send(plan);
  node_.apply_plan(plan, out);
}

void AgentNode::Negotiate::deadline_passed(Outbox& out) {
  if (negotiation_ && !own_alone_.controls.empty()) apply(out);
  if (node_.awaiting_ == this) StepPlanning::deadline_passed(out);
}

void AgentNode::Negotiate::tick(Outbox& out) {
  if (!negotiation_ || node_.plan_time_left() > 0.0 || own_alone_.controls.empty()) return;
  node_.options_.logger.warn(
      "negotiation of step " + std::to_string(node_.k_) + " stopped at its deadline in round " +
      std::to_string(negotiation_->round()) + "; the best plan so far is applied");
  apply(out);
}

}  // namespace vantage::agent
