#include "vantage/agent/agent_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "step_planning.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/angles.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/model/noise.hpp"
#include "vantage/model/sensor.hpp"
#include "vantage/planning/problem.hpp"

namespace vantage::agent {

SimulatedRobot::SimulatedRobot(const Scenario& scenario, std::size_t robot_index)
    : scenario_(scenario), spec_(scenario.robots.at(robot_index)), pose_(spec_.pose) {}

std::vector<BearingSample> simulated_bearings(const Scenario& scenario, const RobotSpec& robot,
                                              const Pose& pose, int k,
                                              const std::vector<Eigen::Vector2d>& truth) {
  std::vector<BearingSample> bearings;
  if (k == 0) return bearings;
  for (std::size_t j = 0; j < truth.size(); ++j) {
    if (!is_visible(robot.sensor, pose, truth[j])) continue;
    const std::string& target = scenario.targets[j].id;
    const double noise =
        robot.sensor.bearing_sigma * standard_normal(scenario.seed, robot.id, k, target);
    bearings.push_back({target, wrap_angle(bearing(pose, truth[j]) + noise)});
  }
  return bearings;
}

ObservationsMsg SimulatedRobot::observe(int k, const std::vector<Eigen::Vector2d>& truth) {
  return {.robot_id = spec_.id,
          .k = k,
          .pose = pose_,
          .bearings = simulated_bearings(scenario_, spec_, pose_, k, truth)};
}

DoneMsg SimulatedRobot::apply(int k, std::vector<double> controls, PlanSource source) {
  const double omega = controls.front();
  pose_ = propagate_unicycle(spec_, pose_, omega, scenario_.step_duration, scenario_.substeps);
  return {.robot_id = spec_.id,
          .k = k,
          .omega = omega,
          .pose = pose_,
          .plan_source = source,
          .controls = std::move(controls)};
}

AgentNode::AgentNode(const Scenario& scenario, std::size_t robot_index, AgentOptions options,
                     std::unique_ptr<RobotIo> robot)
    : scenario_(scenario),
      index_(robot_index),
      options_(std::move(options)),
      body_(robot ? std::move(robot) : std::make_unique<SimulatedRobot>(scenario, robot_index)),
      known_(scenario),
      rejected_(options_.logger),
      truth_(scenario.targets.size()),
      fusion_(scenario, options_.realtime) {
  if (options_.mode == PlanningMode::coordinated) {
    auto negotiate = std::make_unique<Negotiate>(*this);
    negotiate_ = negotiate.get();
    own_planning_ = std::move(negotiate);
  } else {
    own_planning_ = std::make_unique<PlanAlone>(*this);
  }
  if (options_.mode == PlanningMode::centralised)
    follow_planner_ = std::make_unique<FollowPlanner>(*this);
}

AgentNode::~AgentNode() { body_->stop(); }

const RejectCounts& AgentNode::rejected() const {
  robot_rejected_ += body_->take_rejected();
  all_rejected_ = rejected_.counts();
  all_rejected_ += robot_rejected_;
  return all_rejected_;
}

Status AgentNode::status() const {
  if (const std::string fault = body_->fault(); !fault.empty()) return Status::failure(fault);
  return fusion_.status();
}

void AgentNode::start(Outbox& out) {
  RobotSpec description = body_->spec();
  description.pose = body_->pose();
  out.send(description);
}

void AgentNode::handle(const Event& event, Outbox& out) {
  if (!admit(event, known_, rejected_)) return;
  std::visit([&](const auto& message) { on(message, event, out); }, event);
}

void AgentNode::on(const TruthMsg& truth, const Event& event, Outbox& out) {
  const int j = target_index(scenario_, truth.target_id);
  if (j < 0) return rejected_.reject(sample_name(event), RejectReason::unknown_id);
  truth_[static_cast<std::size_t>(j)] = truth.position;
  try_begin_step(out);
}

void AgentNode::on(const PlanMsg& plan, const Event& event, Outbox& out) {
  // Only the planner's plans for this robot: the agents' own go to the world.
  if (options_.mode != PlanningMode::centralised || plan.source != PlanSource::planner ||
      plan.robot_id != body_->spec().id)
    return;
  // Only the planner the clock names (docs/protocol.md, "Planner failover"): one the world
  // took for lost, or a spare, may still send plans.
  if (!named_planner(plan.incarnation))
    return rejected_.reject(sample_name(event),
                            {RejectReason::unexpected_sender, "not the planner the clock names"});
  if (awaiting_ && !awaits_planner() && plan.k == k_)
    return rejected_.reject(sample_name(event), {RejectReason::unexpected_sender,
                                                 "the planner does not plan this step"});
  if (plan.k == options_.ignore_plan_of_step && awaits_planner() && plan.k == k_) {
    options_.ignore_plan_of_step.reset();
    return options_.logger.warn("test (VANTAGE_TEST_IGNORE_PLAN): the planner's plan of step " +
                                std::to_string(plan.k) + " is dropped");
  }
  if (!awaits_planner() || plan.k != k_)
    return rejected_.reject(sample_name(event), plan.k < k_ || step_done()
                                                    ? RejectReason::stale_step
                                                    : RejectReason::future_step);
  apply_plan(plan, out);
}

void AgentNode::on(const ObservationsMsg& obs, const Event& /*event*/, Outbox& out) {
  if (obs.robot_id == body_->spec().id) return;
  if (options_.mode == PlanningMode::coordinated && obs.k >= k_)
    poses_[{obs.robot_id, obs.k}] = obs.pose;
  fusion_.add(obs, rejected_);
  try_fuse(out, false);
}

void AgentNode::on(const ProposalMsg& proposal, const Event& event, Outbox& out) {
  // Over DDS only this robot's own proposal topic is read; in-process every node sees all.
  if (negotiate_ && proposal.to_robot_id == body_->spec().id)
    negotiate_->on_proposal(proposal, event, out);
}

void AgentNode::on(const TargetsMsg& targets, const Event& /*event*/, Outbox& out) {
  // The planner's fused state says which samples it fused: the shadow fuses the same.
  if (options_.mode != PlanningMode::centralised || targets.source != kPlannerParticipantName)
    return;
  if (!named_planner(targets.incarnation))
    return;  // an offer of another planner, or a fenced one's
  fusion_.follow(targets.k, targets.fused);
  try_fuse(out, false);
}

void AgentNode::on(const PeerLost& lost, const Event& /*event*/, Outbox& out) {
  // The planner's loss is the world's to act on (it revises the step's clock), so that
  // every node turns to the agents at the same step.
  const int r = robot_of_participant(scenario_.robots, lost.participant_name);
  if (r < 0) return;
  const std::string& id = scenario_.robots[static_cast<std::size_t>(r)].id;
  if (id == body_->spec().id) return;
  std::erase(live_, id);
  fusion_.drop(id);
  try_fuse(out, false);
}

void AgentNode::on(const ClockMsg& clock, const Event& event, Outbox& out) {
  if (clock.finished) {
    finished_ = true;
    body_->stop();  // a ROS 2 robot: a zero Twist (docs/ros2.md, "Faults")
    // What this robot took, for the run's account of bearings fused and never fused
    // (docs/protocol.md, real time): the world can only count what reached it.
    options_.logger.info("robot '" + body_->spec().id + "' took " +
                         std::to_string(bearings_taken_) + " bearings in " +
                         std::to_string(samples_taken_) + " observation samples");
    return;
  }
  // The first clock of a step after 0: this process joined a run in progress, i.e. it is its
  // robot's agent started again. Its body starts at the initial pose, not where the robot
  // was: it is a new incarnation, which the world never takes into the run (docs/protocol.md,
  // "Liveness"), so it sits the run out instead of reporting poses that are not the robot's.
  if (k_ < 0 && !pending_clock_ && clock.k > 0 && !joined_late_) {
    joined_late_ = true;
    options_.logger.warn(
        "joined the run in progress at step " + std::to_string(clock.k) +
        ": an agent started again is a new body the world does not take back; sitting the run out");
  }
  if (joined_late_) return;
  const int expected = pending_clock_ ? pending_clock_->k : k_;
  const bool expected_planner = pending_clock_ ? pending_clock_->planner_plans : planner_plans_;
  const bool revision = options_.mode == PlanningMode::centralised && clock.k == expected &&
                        expected_planner && !clock.planner_plans &&
                        !(pending_clock_ ? pending_revised_ : revised_);
  // Coordinated: a clock of the same step naming fewer robots (the world lost one).
  const std::size_t expected_live =
      pending_clock_ ? pending_clock_->live_robots.size() : negotiators_.size();
  if (options_.mode == PlanningMode::coordinated && clock.k == expected &&
      clock.live_robots.size() < expected_live) {
    if (pending_clock_) return void(pending_clock_ = clock);
    return negotiate_->on_revision(clock, out);
  }
  if (clock.k < expected || (clock.k == expected && !revision))
    return;  // a repeat (transient-local)
  if (revision) {
    if (!pending_clock_) return on_revision(out);
    pending_revised_ = true;  // begins as a held step
    return;
  }
  if (clock.k != expected + 1 && !options_.realtime)
    return rejected_.reject(sample_name(event), RejectReason::future_step);
  // Real time: the clock does not wait for this robot. Finish step k first.
  if (options_.realtime) {
    try_fuse(out, true);
    if (awaiting_) awaiting_->deadline_passed(out);
  }
  pending_clock_ = clock;
  pending_revised_ = false;
  try_begin_step(out);
}

void AgentNode::on_revision(Outbox& out) {
  revised_ = true;
  fusion_.stop_following(k_);
  if (awaits_planner()) hold(out, "the planner was lost during step " + std::to_string(k_));
  // Every agent publishes its fused state of the step: the world records it.
  if (fusion_.is_open(k_)) {
    fusion_.retag(k_, true);
  } else if (last_fused_ == k_) {
    FusedStep step;
    step.k = k_;
    step.fused = last_fused_samples_;
    out.send(fusion_.targets_msg(body_->spec().id, step));
  }
  try_fuse(out, false);  // a step that waited for the planner's list is fused now
}

void AgentNode::try_begin_step(Outbox& out) {
  if (!pending_clock_) return;
  for (const auto& t : truth_)
    if (!t) return;  // the world's truth (transient-local) may arrive after its clock
  const ClockMsg clock = *pending_clock_;
  pending_clock_.reset();
  k_ = clock.k;
  planner_plans_ = options_.mode == PlanningMode::centralised && clock.planner_plans;
  if (planner_plans_) planner_incarnation_ = clock.planner;
  revised_ = pending_revised_;
  pending_revised_ = false;
  clock_received_ = options_.now();
  live_ = clock.live_robots;
  negotiators_ = clock.live_robots;
  if (negotiate_) negotiate_->begin_step();
  std::erase_if(poses_, [&](const auto& entry) { return entry.first.second < k_; });
  std::erase_if(proposals_, [&](const ProposalMsg& p) { return p.k < k_; });
  const std::string& own = body_->spec().id;
  if (std::find(live_.begin(), live_.end(), own) == live_.end()) {
    awaiting_ = nullptr;  // the world does not count on this robot for step k
    return;
  }
  std::vector<Eigen::Vector2d> truth;
  for (const auto& t : truth_) truth.push_back(*t);
  const ObservationsMsg obs = body_->observe(k_, truth);
  poses_[{own, k_}] = obs.pose;
  ++samples_taken_;
  bearings_taken_ += obs.bearings.size();
  out.send(obs);
  // The agent publishes its fused state when nobody else does (or the world asks for it);
  // in the planner's steps its shadow fuses what the planner fused.
  const bool follows = planner_plans_ && !revised_;
  fusion_.open(k_, live_, !follows, rejected_, follows);
  if (!follows) fusion_.stop_following(k_);
  fusion_.add(obs, rejected_);
  if (k_ >= scenario_.steps) {
    awaiting_ = nullptr;
  } else if (revised_) {
    hold(out, "the planner was lost during step " + std::to_string(k_));
  } else {
    awaiting_ =
        planner_plans_ ? static_cast<StepPlanning*>(follow_planner_.get()) : own_planning_.get();
  }
  try_fuse(out, false);
}

void AgentNode::tick(Clock::time_point now, Outbox& out) {
  if (options_.realtime && awaiting_) awaiting_->tick(out);
  // Steps 0 and T are lockstep (docs/protocol.md): T's samples are fused once all are in.
  if (!options_.realtime || k_ <= 0 || k_ >= scenario_.steps || !fusion_.is_open(k_)) return;
  const auto window =
      std::chrono::duration<double>(options_.fusion_window * scenario_.step_duration);
  if (now - clock_received_ >= window) try_fuse(out, true);
}

void AgentNode::try_fuse(Outbox& out, bool deadline_passed) {
  // Real time: a step is fused at its deadline whatever has arrived; every step before the
  // current one is past it. Step 0 is lockstep.
  const int deadline_through = options_.realtime && k_ > 0 ? (deadline_passed ? k_ : k_ - 1) : -1;
  while (const std::optional<FusedStep> step = fusion_.fuse_next(rejected_, deadline_through)) {
    last_fused_ = step->k;
    last_fused_samples_ = step->fused;
    if (step->tag && !step->history) out.send(fusion_.targets_msg(body_->spec().id, *step));
    if (awaiting_ && step->k == k_) awaiting_->step_fused(out);
  }
}

double AgentNode::plan_time_left() const {
  return options_.plan_deadline * scenario_.step_duration -
         std::chrono::duration<double>(options_.now() - clock_received_).count();
}

Deadline AgentNode::plan_deadline() const {
  if (!options_.realtime) return Deadline::none();
  return Deadline::in(std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(std::max(1e-4, plan_time_left()))));
}

bool AgentNode::awaits_planner() const {
  return awaiting_ != nullptr && awaiting_ == follow_planner_.get();
}

void AgentNode::StepPlanning::deadline_passed(Outbox& out) {
  node_.hold(out, "no plan for step " + std::to_string(node_.k_) + " by its deadline");
}

AgentNode::PlanAlone::PlanAlone(AgentNode& node)
    : StepPlanning(node),
      // Alone on its own robot, the centralised search is exactly the decentralised plan.
      planner_(make_planner(PlanningMode::centralised, node.options_.method)) {}

void AgentNode::PlanAlone::step_fused(Outbox& out) {
  const Scenario& scenario = node_.scenario_;
  const int k = node_.k_;
  std::vector<Pose> poses(scenario.robots.size());
  poses[node_.index_] = node_.body_->pose();
  const PlanningProblem problem =
      make_problem(scenario, {node_.index_}, poses, node_.fusion_.state());
  const PlanResult result = planner_->plan(problem, node_.plan_deadline());
  if (!result.ok()) {
    ++node_.plan_failures_;
    node_.options_.logger.warn("plan of step " + std::to_string(k) + " failed: " + result.message);
    node_.hold(out, "its own plan of step " + std::to_string(k) + " failed");
    return;
  }
  const RobotPlan& own = result.robots.at(0);
  const PlanMsg plan{.robot_id = node_.body_->spec().id,
                     .k = k,
                     .plan = own,
                     .objective = result.objective,
                     .tiebreak = result.tiebreak,
                     .seconds = result.seconds,
                     .source = PlanSource::agent,
                     .bound = result.bound};
  out.send(plan);
  node_.apply_plan(plan, out);
}

void AgentNode::hold(Outbox& out, const std::string& why) {
  const std::vector<double> controls = held_controls(last_controls_, scenario_.planner.lookahead);
  options_.logger.warn(why + "; keeping to the last plan");
  out.send(body_->apply(k_, controls, PlanSource::held));
  last_controls_ = controls;
  awaiting_ = nullptr;
}

void AgentNode::apply_plan(const PlanMsg& plan, Outbox& out) {
  // validate() saw to a non-empty, finite control sequence; the bound is this robot's own.
  const double omega = plan.plan.controls.front();
  if (std::fabs(omega) > body_->spec().max_turn_rate) {
    return rejected_.reject(sample_name(plan),
                            {RejectReason::out_of_range,
                             "turn rate " + std::to_string(omega) + " beyond max_turn_rate " +
                                 std::to_string(body_->spec().max_turn_rate)});
  }
  out.send(body_->apply(k_, plan.plan.controls, plan.source));
  last_controls_ = plan.plan.controls;
  awaiting_ = nullptr;
}

}  // namespace vantage::agent
