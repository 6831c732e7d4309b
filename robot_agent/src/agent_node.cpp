#include "vantage/agent/agent_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "vantage/core/angles.hpp"
#include "vantage/core/motion.hpp"
#include "vantage/core/noise.hpp"
#include "vantage/core/problem.hpp"
#include "vantage/core/scenario.hpp"
#include "vantage/core/sensor.hpp"

namespace vantage::agent {

RobotBody::RobotBody(const Scenario& scenario, std::size_t robot_index)
    : scenario_(scenario), spec_(scenario.robots.at(robot_index)), pose_(spec_.pose) {}

ObservationsMsg RobotBody::observe(int k, const std::vector<Eigen::Vector2d>& truth) const {
  ObservationsMsg msg{spec_.id, k, pose_, {}};
  if (k == 0) return msg;
  for (std::size_t j = 0; j < truth.size(); ++j) {
    if (!is_visible(spec_.sensor, pose_, truth[j])) continue;
    const std::string& target = scenario_.targets[j].id;
    const double noise =
        spec_.sensor.bearing_sigma * standard_normal(scenario_.seed, spec_.id, k, target);
    msg.bearings.push_back({target, wrap_angle(bearing(pose_, truth[j]) + noise)});
  }
  return msg;
}

DoneMsg RobotBody::apply(int k, double omega) {
  pose_ = propagate_unicycle(spec_, pose_, omega, scenario_.step_duration, scenario_.substeps);
  return {spec_.id, k, omega, pose_};
}

AgentNode::AgentNode(const Scenario& scenario, std::size_t robot_index, AgentOptions options)
    : scenario_(scenario),
      index_(robot_index),
      options_(std::move(options)),
      body_(scenario, robot_index),
      known_(scenario),
      rejected_(options_.logger),
      truth_(scenario.targets.size()),
      observations_(scenario, options_.realtime) {
  if (options_.mode == PlanningMode::decentralised) {
    fusion_ = std::make_unique<FusionCenter>(scenario);
    // Alone on its own robot, the centralised search is exactly the decentralised plan.
    planner_ = make_planner(PlanningMode::centralised, options_.method);
  }
}

void AgentNode::start(Outbox& out) {
  RobotSpec description = body_.spec();
  description.pose = body_.pose();
  out.send(description);
}

void AgentNode::handle(const Event& event, Outbox& out) {
  if (!admit(event, known_, rejected_)) return;
  const std::string& own = body_.spec().id;
  if (const auto* truth = std::get_if<TruthMsg>(&event)) {
    const int j = target_index(scenario_, truth->target_id);
    if (j < 0) return rejected_.reject(sample_name(event), RejectReason::unknown_id);
    truth_[static_cast<std::size_t>(j)] = truth->position;
    try_begin_step(out);
  } else if (const auto* clock = std::get_if<ClockMsg>(&event)) {
    if (clock->finished) {
      finished_ = true;
      // What this robot took, for the run's account of bearings fused and never fused
      // (docs/protocol.md, real time): the world can only count what reached it.
      options_.logger.info("robot '" + own + "' took " + std::to_string(bearings_taken_) + " bearings in " +
                           std::to_string(samples_taken_) + " observation samples");
      return;
    }
    const int expected = pending_clock_ ? pending_clock_->k : k_;
    if (clock->k <= expected) return;  // a repeat of a clock already seen (transient-local)
    if (clock->k != expected + 1 && !options_.realtime)
      return rejected_.reject(sample_name(event), RejectReason::future_step);
    // Real time: the clock does not wait for this robot. Finish step k first.
    if (options_.realtime && phase_ == Phase::awaiting_observations) try_fuse_and_plan(out, true);
    if (options_.realtime && phase_ == Phase::awaiting_plan) apply_fallback(out);
    pending_clock_ = *clock;
    try_begin_step(out);
  } else if (const auto* plan = std::get_if<PlanMsg>(&event)) {
    if (options_.mode != PlanningMode::centralised || plan->robot_id != own) return;  // not ours
    if (phase_ != Phase::awaiting_plan || plan->k != k_)
      return rejected_.reject(sample_name(event), plan->k < k_ || phase_ == Phase::done_step
                                                      ? RejectReason::stale_step
                                                      : RejectReason::future_step);
    apply_plan(*plan, out);
  } else if (const auto* obs = std::get_if<ObservationsMsg>(&event)) {
    if (options_.mode != PlanningMode::decentralised || obs->robot_id == own) return;
    observations_.add(*obs, k_, rejected_);
    try_fuse_and_plan(out, false);
  } else if (const auto* lost = std::get_if<PeerLost>(&event)) {
    for (auto it = live_.begin(); it != live_.end(); ++it) {
      if (*it != own && agent_participant_name(*it) == lost->participant_name) {
        live_.erase(it);
        try_fuse_and_plan(out, false);
        break;
      }
    }
  }
}

void AgentNode::try_begin_step(Outbox& out) {
  if (!pending_clock_) return;
  for (const auto& t : truth_)
    if (!t) return;  // the world's truth (transient-local) may arrive after its clock
  const ClockMsg clock = *pending_clock_;
  pending_clock_.reset();
  k_ = clock.k;
  clock_received_ = options_.now();
  live_ = clock.live_robots;
  observations_.follow_clock(live_);  // decentralised: robots the world dropped are fused no more
  const std::string& own = body_.spec().id;
  if (std::find(live_.begin(), live_.end(), own) == live_.end()) {
    phase_ = Phase::done_step;  // the world does not count on this robot for step k
    return;
  }
  std::vector<Eigen::Vector2d> truth;
  for (const auto& t : truth_) truth.push_back(*t);
  ObservationsMsg obs = body_.observe(k_, truth);
  ++samples_taken_;
  bearings_taken_ += obs.bearings.size();
  out.send(obs);
  if (options_.mode == PlanningMode::decentralised) {
    observations_.add(obs, k_, rejected_);
    phase_ = Phase::awaiting_observations;
    try_fuse_and_plan(out, false);
  } else {
    phase_ = k_ < scenario_.steps ? Phase::awaiting_plan : Phase::done_step;
  }
}

void AgentNode::tick(Clock::time_point now, Outbox& out) {
  if (!options_.realtime || k_ <= 0 || phase_ != Phase::awaiting_observations) return;  // step 0: lockstep
  const auto window = std::chrono::duration<double>(options_.fusion_window * scenario_.step_duration);
  if (now - clock_received_ >= window) try_fuse_and_plan(out, true);
}

void AgentNode::try_fuse_and_plan(Outbox& out, bool deadline_passed) {
  if (phase_ != Phase::awaiting_observations) return;
  if (!observations_.complete(k_, live_) && !deadline_passed) return;  // still waiting
  const std::vector<ObservationsMsg> samples = observations_.take(k_);
  TargetsMsg targets;
  const std::vector<FusedSample> fused = fusion_->fuse_step(k_, samples, rejected_, options_.realtime);
  targets = fusion_->targets_msg(body_.spec().id);
  targets.fused = fused;
  out.send(targets);
  if (k_ >= scenario_.steps) {
    phase_ = Phase::done_step;
    return;
  }
  std::vector<Pose> poses(scenario_.robots.size());
  poses[index_] = body_.pose();
  const PlanningProblem problem = make_problem(scenario_, {index_}, poses, fusion_->state());
  Deadline deadline = Deadline::none();
  if (options_.realtime) {
    const double left = options_.plan_deadline * scenario_.step_duration -
                        std::chrono::duration<double>(options_.now() - clock_received_).count();
    deadline = Deadline::in(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(std::max(1e-4, left))));
  }
  const PlanResult result = planner_->plan(problem, deadline);
  if (!result.ok()) {
    ++plan_failures_;
    options_.logger.warn("plan of step " + std::to_string(k_) + " failed: " + result.message);
    phase_ = Phase::awaiting_plan;
    apply_fallback(out);
    return;
  }
  const RobotPlan& own = result.robots.at(0);
  PlanMsg plan{body_.spec().id, k_, own.omegas, own.step_multiplier, result.objective, result.tiebreak, result.seconds};
  out.send(plan);
  apply_plan(plan, out);
}

void AgentNode::apply_fallback(Outbox& out) {
  // The turn rate the last plan foresaw for step k, else straight ahead.
  double omega = 0.0;
  if (last_plan_) {
    const auto ahead = static_cast<std::size_t>(k_ - last_plan_->k);
    omega = ahead < last_plan_->omegas.size() ? last_plan_->omegas[ahead] : last_plan_->omegas.back();
  }
  options_.logger.warn("no plan for step " + std::to_string(k_) + " by its deadline; keeping to the last plan");
  out.send(body_.apply(k_, omega));
  phase_ = Phase::done_step;
}

void AgentNode::apply_plan(const PlanMsg& plan, Outbox& out) {
  // validate() saw to a non-empty, finite control sequence; the bound is this robot's own.
  const double omega = plan.omegas.front();
  if (std::fabs(omega) > body_.spec().max_turn_rate) {
    return rejected_.reject(sample_name(plan), {RejectReason::out_of_range,
                                                "turn rate " + std::to_string(omega) + " beyond max_turn_rate " +
                                                    std::to_string(body_.spec().max_turn_rate)});
  }
  out.send(body_.apply(k_, omega));
  last_plan_ = plan;
  phase_ = Phase::done_step;
}

}  // namespace vantage::agent
