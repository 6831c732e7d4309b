#include "vantage/planner/planner_node.hpp"

#include <chrono>

#include "vantage/core/problem.hpp"
#include "vantage/core/scenario.hpp"

namespace vantage::planner {

PlannerNode::PlannerNode(const Scenario& scenario, PlannerOptions options)
    : scenario_(scenario),
      options_(std::move(options)),
      rejected_(options_.logger),
      fusion_(scenario),
      planner_(make_planner(PlanningMode::centralised, options_.method)) {}

void PlannerNode::handle(const Event& event, Outbox& out) {
  if (const auto* clock = std::get_if<ClockMsg>(&event)) {
    if (clock->finished) {
      finished_ = true;
      return;
    }
    if (clock->k <= k_) return;  // repeat (transient-local)
    if (clock->k != k_ + 1) return rejected_.reject("future step", "clock k=" + std::to_string(clock->k));
    k_ = clock->k;
    live_ = clock->live_robots;
    try_step(out);
  } else if (const auto* obs = std::get_if<ObservationsMsg>(&event)) {
    const std::string who = "observations of '" + obs->robot_id + "' at k=" + std::to_string(obs->k);
    if (robot_index(scenario_, obs->robot_id) < 0) return rejected_.reject("unknown robot id", who);
    if (obs->k <= completed_) return rejected_.reject("stale step", who);
    if (obs->k > k_ + 1) return rejected_.reject("future step", who);
    if (!all_finite(*obs)) return rejected_.reject("non-finite value", who);
    auto& slot = observations_[obs->k];
    if (slot.count(obs->robot_id)) return rejected_.reject("duplicate sample", who);
    slot.emplace(obs->robot_id, *obs);
    try_step(out);
  } else if (const auto* lost = std::get_if<PeerLost>(&event)) {
    for (auto it = live_.begin(); it != live_.end(); ++it) {
      if (agent_participant_name(*it) == lost->participant_name) {
        live_.erase(it);
        try_step(out);
        break;
      }
    }
  }
}

void PlannerNode::try_step(Outbox& out) {
  if (k_ < 0 || completed_ == k_) return;
  auto& slot = observations_[k_];
  std::vector<ObservationsMsg> samples;
  std::vector<std::size_t> indices;
  std::vector<Pose> poses(scenario_.robots.size());
  for (const auto& id : live_) {
    const auto it = slot.find(id);
    if (it == slot.end()) return;  // still waiting for a live robot
    samples.push_back(it->second);
    const auto i = static_cast<std::size_t>(robot_index(scenario_, id));
    indices.push_back(i);
    poses[i] = it->second.pose;
  }
  fusion_.fuse_step(k_, samples, rejected_);
  completed_ = k_;
  observations_.erase(observations_.begin(), observations_.upper_bound(k_));
  out.send(fusion_.targets_msg(kPlannerParticipantName));
  if (k_ >= scenario_.steps || indices.empty()) return;
  const PlanningProblem problem = make_problem(scenario_, indices, poses, fusion_.state());
  const Deadline deadline =
      options_.plan_budget_seconds
          ? Deadline::in(std::chrono::duration_cast<std::chrono::nanoseconds>(
                std::chrono::duration<double>(*options_.plan_budget_seconds)))
          : Deadline::none();
  const PlanResult result = planner_->plan(problem, deadline);
  if (!result.ok()) return rejected_.reject("planning failed", result.message);
  for (std::size_t r = 0; r < indices.size(); ++r) {
    const RobotPlan& p = result.robots[r];
    out.send(PlanMsg{scenario_.robots[indices[r]].id, k_, p.omegas, p.step_multiplier,
                     result.objective, result.tiebreak, result.seconds});
  }
}

}  // namespace vantage::planner
