#include "vantage/world/world_node.hpp"

#include <algorithm>
#include <cmath>

#include "vantage/core/filter.hpp"
#include "vantage/core/problem.hpp"
#include "vantage/core/scenario.hpp"

namespace vantage::world {

WorldNode::WorldNode(const Scenario& scenario, WorldOptions options)
    : scenario_(scenario), options_(std::move(options)), rejected_(options_.logger) {}

void WorldNode::start(Outbox& out) {
  started_ = Clock::now();
  started_clock_ = true;
  for (const auto& t : scenario_.targets) out.send(TruthMsg{t.id, t.position});
}

bool WorldNode::is_live(const std::string& id) const {
  return std::find(live_.begin(), live_.end(), id) != live_.end();
}

void WorldNode::begin_step(int k, Outbox& out) {
  k_ = k;
  step_started_ = Clock::now();
  observations_.clear();
  targets_.clear();
  plans_.clear();
  done_.clear();
  lost_this_step_.clear();
  out.send(ClockMsg{k, false, live_});
}

void WorldNode::handle(const Event& event, Outbox& out) {
  if (finished_ || !failure_.empty()) return;
  if (const auto* d = std::get_if<RobotSpec>(&event)) {
    if (robot_index(scenario_, d->id) < 0) return rejected_.reject("unknown robot id", "description of '" + d->id + "'");
    announced_.insert(d->id);
    if (k_ < 0 && announced_.size() == scenario_.robots.size()) {
      for (const auto& r : scenario_.robots) live_.push_back(r.id);
      begin_step(0, out);
    }
    return;
  }
  if (const auto* lost = std::get_if<PeerLost>(&event)) {
    if (lost->participant_name == kPlannerParticipantName && options_.mode == PlanningMode::centralised &&
        k_ >= 0) {
      failure_ = "the planner left at step " + std::to_string(k_);
      return;
    }
    for (auto it = live_.begin(); it != live_.end(); ++it) {
      if (agent_participant_name(*it) != lost->participant_name) continue;
      if (observations_.count(*it)) lost_this_step_.push_back(*it);  // keep what it reported
      if (options_.logger) options_.logger("robot '" + *it + "' lost at step " + std::to_string(k_));
      live_.erase(it);
      try_complete(out);
      break;
    }
    return;
  }
  // Samples of the step in progress. The protocol never sends a sample of step k+1 before
  // clock(k+1), so anything not of step k is stale or from the future.
  auto gate = [&](const std::string& robot, int k, const std::string& what) {
    const std::string who = what + " of '" + robot + "' at k=" + std::to_string(k);
    if (k < k_) return rejected_.reject("stale step", who), false;
    if (k > k_) return rejected_.reject("future step", who), false;
    return true;
  };
  if (const auto* obs = std::get_if<ObservationsMsg>(&event)) {
    if (!is_live(obs->robot_id)) return rejected_.reject("not a live robot", "observations of '" + obs->robot_id + "'");
    if (!gate(obs->robot_id, obs->k, "observations")) return;
    if (!observations_.emplace(obs->robot_id, *obs).second)
      return rejected_.reject("duplicate sample", "observations of '" + obs->robot_id + "'");
  } else if (const auto* t = std::get_if<TargetsMsg>(&event)) {
    const bool expected = options_.mode == PlanningMode::centralised ? t->source == kPlannerParticipantName
                                                                     : is_live(t->source);
    if (!expected) return rejected_.reject("unexpected source", "targets from '" + t->source + "'");
    if (!gate(t->source, t->k, "targets")) return;
    if (t->targets.size() != scenario_.targets.size())
      return rejected_.reject("wrong number of targets", "targets from '" + t->source + "'");
    if (!targets_.emplace(t->source, *t).second)
      return rejected_.reject("duplicate sample", "targets from '" + t->source + "'");
  } else if (const auto* p = std::get_if<PlanMsg>(&event)) {
    if (!is_live(p->robot_id)) return rejected_.reject("not a live robot", "plan for '" + p->robot_id + "'");
    if (!gate(p->robot_id, p->k, "plan")) return;
    if (!plans_.emplace(p->robot_id, *p).second)
      return rejected_.reject("duplicate sample", "plan for '" + p->robot_id + "'");
  } else if (const auto* d = std::get_if<DoneMsg>(&event)) {
    if (!is_live(d->robot_id)) return rejected_.reject("not a live robot", "done of '" + d->robot_id + "'");
    if (!gate(d->robot_id, d->k, "done")) return;
    if (!done_.emplace(d->robot_id, *d).second)
      return rejected_.reject("duplicate sample", "done of '" + d->robot_id + "'");
  } else {
    return;
  }
  try_complete(out);
}

std::string WorldNode::missing() const {
  if (k_ < 0) {
    std::string m = "robot descriptions from";
    for (const auto& r : scenario_.robots)
      if (!announced_.count(r.id)) m += " " + r.id;
    return m;
  }
  std::string m;
  const bool last = k_ >= scenario_.steps;
  for (const auto& id : live_) {
    if (!observations_.count(id)) m += " observations(" + id + ")";
    if (!last && !plans_.count(id)) m += " plan(" + id + ")";
    if (!last && !done_.count(id)) m += " done(" + id + ")";
    if (options_.mode == PlanningMode::decentralised && !targets_.count(id)) m += " targets(" + id + ")";
  }
  if (options_.mode == PlanningMode::centralised && !targets_.count(kPlannerParticipantName)) m += " targets(planner)";
  return m.empty() ? m : "step " + std::to_string(k_) + " waits for" + m;
}

void WorldNode::try_complete(Outbox& out) {
  if (k_ < 0 || !missing().empty()) return;
  const bool last = k_ >= scenario_.steps;
  RecordLine line;
  line.k = k_;
  // Robots that reported this step: the live ones plus those lost after reporting.
  std::vector<std::string> reporting;
  for (const auto& r : scenario_.robots)
    if (is_live(r.id) || std::count(lost_this_step_.begin(), lost_this_step_.end(), r.id)) reporting.push_back(r.id);
  for (const auto& id : reporting) {
    const ObservationsMsg& obs = observations_.at(id);
    std::optional<double> omega;
    if (!last && done_.count(id)) omega = done_.at(id).omega;
    line.robots.push_back({id, obs.pose, omega});
    for (const auto& b : obs.bearings) line.observations.push_back({id, b.target_id, b.bearing});
  }
  const std::string source = options_.mode == PlanningMode::centralised ? std::string(kPlannerParticipantName)
                                                                        : (live_.empty() ? std::string() : live_.front());
  if (const auto it = targets_.find(source); it != targets_.end()) {
    for (const auto& [other, msg] : targets_) {
      bool same = msg.targets.size() == it->second.targets.size();
      for (std::size_t j = 0; same && j < msg.targets.size(); ++j)
        same = msg.targets[j].estimate == it->second.targets[j].estimate &&
               msg.targets[j].information == it->second.targets[j].information;
      if (!same && options_.logger) options_.logger("agents disagree on the fused state at step " + std::to_string(k_) + ": '" + other + "' vs '" + source + "'");
    }
    for (std::size_t j = 0; j < scenario_.targets.size(); ++j) {
      const TargetBelief& b = it->second.targets[j];
      RecordTarget t;
      t.id = scenario_.targets[j].id;
      t.estimate = b.estimate;
      t.information[0] = b.information(0, 0);
      t.information[1] = b.information(0, 1);
      t.information[2] = b.information(1, 1);
      t.truth = scenario_.targets[j].position;
      line.targets.push_back(t);
    }
  }
  if (!last && !live_.empty()) {
    RecordPlan plan;
    std::vector<std::size_t> indices;
    std::vector<Pose> poses(scenario_.robots.size());
    std::vector<RobotSequence> sequences;
    for (const auto& id : live_) {
      const PlanMsg& p = plans_.at(id);
      plan.controls.emplace_back(id, p.omegas);
      const auto i = static_cast<std::size_t>(robot_index(scenario_, id));
      indices.push_back(i);
      poses[i] = observations_.at(id).pose;
      sequences.push_back({p.omegas, 1});
      plan.seconds = std::max(plan.seconds, p.seconds);
    }
    if (options_.mode == PlanningMode::centralised) {
      plan.objective = plans_.at(live_.front()).objective;
    } else {
      // SPEC §9: J of every agent's own plan taken together, on the shared fused state.
      FusedState state;
      state.k = k_;
      state.targets = targets_.at(source).targets;
      plan.objective = evaluate_plan(make_problem(scenario_, indices, poses, state), sequences).objective;
    }
    line.plan = plan;
  }
  if (options_.on_record) options_.on_record(line);
  if (last) {
    out.send(ClockMsg{k_ + 1, true, live_});
    finished_ = true;
  } else if (live_.empty()) {
    failure_ = "no live robot left at step " + std::to_string(k_);
  } else {
    begin_step(k_ + 1, out);
  }
}

void WorldNode::tick(Clock::time_point now, Outbox& out) {
  if (finished_ || !failure_.empty() || !started_clock_) return;
  if (k_ < 0) {
    if (now - started_ < options_.startup_timeout) return;
    if (announced_.empty()) {
      failure_ = "no robot announced itself within the startup timeout";
      return;
    }
    const std::string absent = missing();
    for (const auto& r : scenario_.robots)
      if (announced_.count(r.id)) live_.push_back(r.id);
    if (options_.logger) options_.logger("startup timeout: starting without " + absent);
    begin_step(0, out);
    return;
  }
  if (now - step_started_ >= options_.step_timeout) failure_ = "timeout: " + missing();
}

}  // namespace vantage::world
