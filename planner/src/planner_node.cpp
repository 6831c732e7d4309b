#include "vantage/planner/planner_node.hpp"

#include <algorithm>
#include <chrono>

#include "vantage/core/problem.hpp"
#include "vantage/core/scenario.hpp"

namespace vantage::planner {

PlannerNode::PlannerNode(const Scenario& scenario, PlannerOptions options)
    : scenario_(scenario),
      options_(std::move(options)),
      known_(scenario),
      rejected_(options_.logger),
      fusion_(scenario),
      planner_(make_planner(PlanningMode::centralised, options_.method)),
      observations_(scenario, options_.realtime) {}

void PlannerNode::handle(const Event& event, Outbox& out) {
  if (!admit(event, known_, rejected_)) return;
  if (const auto* clock = std::get_if<ClockMsg>(&event)) {
    if (clock->finished) {
      finished_ = true;
      return;
    }
    if (clock->k <= k_) return;  // repeat (transient-local)
    // In lockstep a clock never skips; in real time it may overtake a slow planner.
    if (clock->k != k_ + 1 && !options_.realtime)
      return rejected_.reject(sample_name(event), RejectReason::future_step);
    if (options_.realtime && completed_ < k_) try_step(out, true);  // close the overtaken step
    k_ = clock->k;
    live_ = clock->live_robots;
    observations_.follow_clock(live_);  // robots the world dropped are fused no more
    clock_received_ = options_.now();
    try_step(out, false);
  } else if (const auto* obs = std::get_if<ObservationsMsg>(&event)) {
    observations_.add(*obs, k_, rejected_);
    try_step(out, false);
  } else if (const auto* lost = std::get_if<PeerLost>(&event)) {
    for (auto it = live_.begin(); it != live_.end(); ++it) {
      if (agent_participant_name(*it) == lost->participant_name) {
        live_.erase(it);
        try_step(out, false);
        break;
      }
    }
  }
}

void PlannerNode::tick(Clock::time_point now, Outbox& out) {
  // Step 0 is lockstep in real time too (the world starts the wall clock after it): its
  // samples are only late because discovery is still running.
  if (!options_.realtime || k_ <= 0 || completed_ == k_) return;
  const auto window = std::chrono::duration<double>(options_.fusion_window * scenario_.step_duration);
  if (now - clock_received_ >= window) try_step(out, true);
}

void PlannerNode::try_step(Outbox& out, bool deadline_passed) {
  if (k_ < 0 || completed_ == k_) return;
  if (!observations_.complete(k_, live_) && !deadline_passed) return;  // still waiting
  const std::vector<ObservationsMsg> samples = observations_.take(k_);
  std::vector<std::size_t> indices;
  std::vector<Pose> poses(scenario_.robots.size());
  std::vector<bool> has_pose(scenario_.robots.size(), false);
  for (const auto& s : samples) {  // ascending steps: the newest pose of each robot wins
    const auto i = static_cast<std::size_t>(robot_index(scenario_, s.robot_id));
    poses[i] = s.pose;
    has_pose[i] = true;
  }
  for (const auto& id : live_) {
    const auto i = static_cast<std::size_t>(robot_index(scenario_, id));
    if (has_pose[i]) indices.push_back(i);  // a robot whose step-k sample is late is not planned
  }
  std::sort(indices.begin(), indices.end());
  TargetsMsg targets;
  const std::vector<FusedSample> fused = fusion_.fuse_step(k_, samples, rejected_, options_.realtime);
  completed_ = k_;
  targets = fusion_.targets_msg(kPlannerParticipantName);
  targets.fused = fused;
  out.send(targets);
  if (k_ >= scenario_.steps || indices.empty()) return;
  const PlanningProblem problem = make_problem(scenario_, indices, poses, fusion_.state());
  std::optional<double> budget = options_.plan_budget_seconds;
  if (options_.realtime) {
    const double left = options_.plan_deadline * scenario_.step_duration -
                        std::chrono::duration<double>(options_.now() - clock_received_).count();
    budget = std::max(1e-4, budget ? std::min(*budget, left) : left);
  }
  const Deadline deadline = budget ? Deadline::in(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                         std::chrono::duration<double>(*budget)))
                                   : Deadline::none();
  const PlanResult result = planner_->plan(problem, deadline);
  if (!result.ok()) {
    ++plan_failures_;
    options_.logger.warn("plan of step " + std::to_string(k_) + " failed: " + result.message);
    return;
  }
  for (std::size_t r = 0; r < indices.size(); ++r) {
    const RobotPlan& p = result.robots[r];
    out.send(PlanMsg{scenario_.robots[indices[r]].id, k_, p.omegas, p.step_multiplier,
                     result.objective, result.tiebreak, result.seconds});
  }
}

}  // namespace vantage::planner
