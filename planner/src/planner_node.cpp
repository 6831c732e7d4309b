#include "vantage/planner/planner_node.hpp"

#include <algorithm>
#include <chrono>

#include "vantage/io/scenario.hpp"
#include "vantage/planning/problem.hpp"

namespace vantage::planner {

namespace {
/// The agents' targets a planner keeps per agent: what the topic keeps (transient-local, last
/// 64 per source, docs/protocol.md "QoS").
constexpr std::size_t kTargetsKept = 64;
}  // namespace

PlannerNode::PlannerNode(const Scenario& scenario, PlannerOptions options)
    : scenario_(scenario),
      options_(std::move(options)),
      known_(scenario),
      rejected_(options_.logger),
      fusion_(scenario, options_.realtime),
      planner_(make_planner(PlanningMode::centralised, options_.method, options_.planning)),
      last_plans_(scenario.robots.size()) {}

void PlannerNode::handle(const Event& event, Outbox& out) {
  if (!admit(event, known_, rejected_)) return;
  if (const auto* clock = std::get_if<ClockMsg>(&event)) {
    on_clock(*clock, event, out);
  } else if (const auto* obs = std::get_if<ObservationsMsg>(&event)) {
    fusion_.add(*obs, rejected_);
    try_step(out, false);
  } else if (const auto* targets = std::get_if<TargetsMsg>(&event)) {
    on_agents_state(*targets, event, out);
  } else if (const auto* lost = std::get_if<PeerLost>(&event)) {
    if (const int r = robot_of_participant(scenario_.robots, lost->participant_name); r >= 0) {
      fusion_.drop(scenario_.robots[static_cast<std::size_t>(r)].id);
      try_step(out, false);
    }
  }
}

void PlannerNode::on_clock(const ClockMsg& clock, const Event& event, Outbox& out) {
  if (clock.finished) {
    finished_ = true;
    return;
  }
  // The world turning the current step over to the agents: it took this planner for lost.
  const bool revision = clock.k == k_ && planner_plans_ && !clock.planner_plans;
  // The clock names the planner that plans the step (0: not bound yet, the first to plan
  // step 0 is it); a clock naming another incarnation is not this planner's to plan.
  const bool names_us =
      clock.planner_plans && (clock.planner == 0 || clock.planner == options_.incarnation);
  if (clock.k < k_ || (clock.k == k_ && !revision)) return;  // repeat (transient-local)
  // In lockstep a clock never skips a step the planner plans; in real time it may overtake
  // a slow planner, and a planner that does not plan may miss clocks (the topic keeps the
  // latest). No clock is beyond the mission.
  const bool skips = k_ >= 0 && clock.k > k_ + 1;
  if (clock.k > scenario_.steps ||
      (skips && standing_ == PlannerStanding::active && !options_.realtime))
    return rejected_.reject(sample_name(event), RejectReason::future_step);
  if (options_.realtime && k_ >= 0 && !revision) try_step(out, true);  // close the overtaken step
  const std::string at = " at step " + std::to_string(clock.k);
  switch (standing_) {
    case PlannerStanding::starting:
      // The first clock: from the start of the run, or joining one in progress.
      standing_ = !clock.planner_plans       ? PlannerStanding::following
                  : clock.k == 0 && names_us ? PlannerStanding::active
                                             : PlannerStanding::waiting;
      if (standing_ != PlannerStanding::active) {
        options_.logger.info("joined the run" + at + ": starting from the agents' fused state" +
                             (clock.planner_plans
                                  ? "; the world has not yet noticed the previous planner's loss"
                                  : ""));
        joined_at_ = clock.k;
        fusion_.await_state();
      }
      break;
    case PlannerStanding::active:
      if (!clock.planner_plans) {
        standing_ = PlannerStanding::following;
        options_.logger.warn(
            "the world no longer counts on this planner" + at +
            " (it was taken for lost): following the agents and offering to take over");
        // Real time: what it fused since may not be what the agents did; it starts again from
        // their state, as a restarted planner does.
        if (options_.realtime) {
          joined_at_ = clock.k;
          fusion_.await_state();
        }
      } else if (!names_us) {
        standing_ = PlannerStanding::waiting;
        options_.logger.warn("the clock" + at + " names another planner: this one no longer plans");
      }
      break;
    case PlannerStanding::following:
      // The world names a planner again only after accepting an offer: ours if it names us.
      if (clock.planner_plans) {
        standing_ = offered_ && names_us ? PlannerStanding::active : PlannerStanding::waiting;
        if (standing_ == PlannerStanding::active)
          options_.logger.info("the world accepted the fused state offered: planning again" + at);
        else if (offered_)
          options_.logger.info("the world accepted another planner's offer" + at +
                               ": this one waits");
      }
      break;
    case PlannerStanding::waiting:
      if (!clock.planner_plans) standing_ = PlannerStanding::following;
      break;
  }
  k_ = clock.k;
  planner_plans_ = clock.planner_plans;
  clock_received_ = options_.now();
  // The world records the first live robot's chain and keeps to it while that robot is live.
  if (!clock.live_robots.empty() && std::find(clock.live_robots.begin(), clock.live_robots.end(),
                                              leader_) == clock.live_robots.end())
    leader_ = clock.live_robots.front();
  const bool plans = standing_ == PlannerStanding::active && clock.planner_plans;
  if (revision) {
    revised_ = k_;
    fusion_.retag(k_, false);
  } else {
    fusion_.open(k_, clock.live_robots, plans, rejected_, options_.realtime && !plans);
  }
  try_restore();
  follow_leader();
  try_step(out, false);
}

void PlannerNode::on_agents_state(const TargetsMsg& targets, const Event& event, Outbox& out) {
  // Its own come back too (the Bus reads the topic). A planner that joined the run starts
  // from an agent's state; in real time it follows that agent's lists while it does not plan.
  const bool wanted = standing_ == PlannerStanding::starting || fusion_.awaiting_state() ||
                      (options_.realtime && standing_ != PlannerStanding::active);
  if (targets.source == kPlannerParticipantName || !wanted) return;
  if (targets.targets.size() != scenario_.targets.size())
    return rejected_.reject(sample_name(event), RejectReason::wrong_target_count);
  for (std::size_t j = 0; j < targets.targets.size(); ++j)
    if (targets.targets[j].id != scenario_.targets[j].id)
      return rejected_.reject(sample_name(event),
                              {RejectReason::out_of_range, "targets not in scenario order"});
  // Steps already fused are of no use; a robot id outside the scenario never got here (admit).
  if (!fusion_.awaiting_state() && targets.k <= fusion_.state().k) return;
  auto& kept = agents_targets_[targets.source];
  kept[targets.k] = targets;
  while (kept.size() > kTargetsKept) kept.erase(kept.begin());
  try_restore();
  follow_leader();
  try_step(out, false);
}

void PlannerNode::try_restore() {
  if (!fusion_.awaiting_state() || leader_.empty()) return;
  const auto kept = agents_targets_.find(leader_);
  if (kept == agents_targets_.end() || kept->second.empty()) return;
  // An older state (of an earlier failover) would need observations the history has dropped.
  const auto& [k, newest] = *kept->second.rbegin();
  if (k < joined_at_ - 1) return;
  options_.logger.info("starting from the agents' fused state of step " + std::to_string(k) +
                       " and the observations since");
  fusion_.restore(FusedState{k, newest.targets}, options_.realtime);
}

void PlannerNode::follow_leader() {
  if (!options_.realtime || fusion_.awaiting_state()) return;
  const int fused_through = fusion_.state().k;
  for (auto& [source, kept] : agents_targets_)
    kept.erase(kept.begin(), kept.upper_bound(fused_through));
  const auto kept = agents_targets_.find(leader_);
  if (kept == agents_targets_.end() || kept->second.empty()) return;
  const int newest = kept->second.rbegin()->first;
  for (int k = fused_through + 1; k <= newest; ++k) {
    const auto listed = kept->second.find(k);
    // Its targets arrive in order (reliable): one of a later step says it skipped step k (a
    // clock it missed), which it fused empty.
    fusion_.follow(
        k, listed != kept->second.end() ? listed->second.fused : std::vector<FusedSample>{});
  }
}

void PlannerNode::tick(Clock::time_point now, Outbox& out) {
  // Step 0 is lockstep in real time too (the world starts the wall clock after it): its
  // samples are only late because discovery is still running. So is the last step: nothing
  // is planned at T, and no later step could fuse a late sample (docs/protocol.md).
  if (!options_.realtime || k_ <= 0 || k_ >= scenario_.steps) return;
  const auto window =
      std::chrono::duration<double>(options_.fusion_window * scenario_.step_duration);
  if (now - clock_received_ >= window) try_step(out, true);
}

void PlannerNode::try_step(Outbox& out, bool deadline_passed) {
  // Real time: a step is fused at its deadline whatever has arrived; every step before the
  // current one is past it.
  const int deadline_through = options_.realtime && k_ > 0 ? (deadline_passed ? k_ : k_ - 1) : -1;
  while (const std::optional<FusedStep> step = fusion_.fuse_next(rejected_, deadline_through)) {
    if (step->history) continue;  // rebuilt only: the step was planned and recorded long ago
    if (standing_ == PlannerStanding::active && step->tag) {
      out.send(targets_msg(*step));
      plan(*step, out);
    } else if (standing_ == PlannerStanding::following && step->k != revised_) {
      // The offer: the world compares it with the agents' state of the step.
      out.send(targets_msg(*step));
      offered_ = true;
    }
  }
}

TargetsMsg PlannerNode::targets_msg(const FusedStep& step) const {
  TargetsMsg msg = fusion_.targets_msg(kPlannerParticipantName, step);
  msg.incarnation = options_.incarnation;
  return msg;
}

void PlannerNode::plan(const FusedStep& step, Outbox& out) {
  if (step.k >= scenario_.steps) return;
  std::vector<std::size_t> indices;
  std::vector<Pose> poses(scenario_.robots.size());
  std::vector<bool> has_pose(scenario_.robots.size(), false);
  for (const auto& s : step.samples) {  // ascending steps: the newest pose of each robot wins
    const auto i = static_cast<std::size_t>(robot_index(scenario_, s.robot_id));
    poses[i] = s.pose;
    has_pose[i] = true;
  }
  for (const auto& id : step.live) {
    const auto i = static_cast<std::size_t>(robot_index(scenario_, id));
    if (has_pose[i]) indices.push_back(i);  // a robot whose step-k sample is late is not planned
  }
  std::sort(indices.begin(), indices.end());
  if (indices.empty()) return;
  PlanningProblem problem = make_problem(scenario_, indices, poses, fusion_.state());
  // Warm start: the plans of the step before, shifted by one, when this planner made them for
  // every robot planned now. Changes no plan of a complete search, only how soon a stopped
  // one has a good plan (never worse than holding course).
  const bool warm = step.k > 0 && std::all_of(indices.begin(), indices.end(), [&](std::size_t i) {
                      return last_plans_[i].k == step.k - 1;
                    });
  if (warm)
    for (const std::size_t i : indices)
      problem.warm_start.push_back(
          warm_start_one_step_later(last_plans_[i].sequence, problem.lookahead));
  std::optional<double> budget = options_.plan_budget_seconds;
  if (options_.realtime) {
    const double left = options_.plan_deadline * scenario_.step_duration -
                        std::chrono::duration<double>(options_.now() - clock_received_).count();
    budget = std::max(1e-4, budget ? std::min(*budget, left) : left);
  }
  const Deadline deadline = budget
                                ? Deadline::in(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                      std::chrono::duration<double>(*budget)))
                                : Deadline::none();
  const PlanResult result = planner_->plan(problem, deadline);
  if (!result.ok()) {
    ++plan_failures_;
    options_.logger.warn("plan of step " + std::to_string(step.k) + " failed: " + result.message);
    return;
  }
  for (std::size_t r = 0; r < indices.size(); ++r) {
    const RobotPlan& p = result.robots[r];
    last_plans_[indices[r]] = {step.k, p};
    out.send(PlanMsg{.robot_id = scenario_.robots[indices[r]].id,
                     .k = step.k,
                     .plan = p,
                     .objective = result.objective,
                     .tiebreak = result.tiebreak,
                     .seconds = result.seconds,
                     .source = PlanSource::planner,
                     .bound = result.bound,
                     .incarnation = options_.incarnation});
  }
}

}  // namespace vantage::planner
