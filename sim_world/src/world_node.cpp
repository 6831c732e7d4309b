#include "vantage/world/world_node.hpp"

#include <algorithm>
#include <cmath>

#include "vantage/core/filter.hpp"
#include "vantage/core/problem.hpp"
#include "vantage/core/scenario.hpp"

namespace vantage::world {

namespace {

/// "r1 r2": ids separated by spaces.
std::string joined(const std::vector<std::string>& ids) {
  std::string out;
  for (const auto& id : ids) out += (out.empty() ? "" : " ") + id;
  return out;
}

}  // namespace

WorldNode::WorldNode(const Scenario& scenario, WorldOptions options)
    : scenario_(scenario), options_(std::move(options)), known_(scenario), rejected_(options_.logger) {}

void WorldNode::start(Outbox& out) {
  started_ = now();
  started_clock_ = true;
  for (const auto& t : scenario_.targets) out.send(TruthMsg{t.id, t.position});
}

bool WorldNode::is_live(const std::string& id) const {
  return std::find(live_.begin(), live_.end(), id) != live_.end();
}

void WorldNode::begin_step(int k, Outbox& out) {
  k_ = k;
  StepData& step = steps_[k];
  step.clock_sent = now();
  step.live = live_;
  live_at_[k] = live_;
  options_.logger.debug("step " + std::to_string(k) + " begins; live robots: " + joined(live_));
  out.send(ClockMsg{k, false, live_});
}

void WorldNode::handle(const Event& event, Outbox& out) {
  if (finished_ || !failure_.empty()) return;
  if (!admit(event, known_, rejected_)) return;
  if (const auto* d = std::get_if<RobotSpec>(&event)) {
    announced_.insert(d->id);
    if (k_ < 0 && announced_.size() == scenario_.robots.size()) {
      for (const auto& r : scenario_.robots) live_.push_back(r.id);
      started_ = now();  // real time counts from the first clock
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
      options_.logger.warn("robot '" + *it + "' lost at step " + std::to_string(k_));
      dropped_.push_back(*it + " at step " + std::to_string(k_));
      for (auto& [k, step] : steps_) step.lost.insert(*it);
      live_.erase(it);
      try_complete(out);
      break;
    }
    return;
  }
  // Samples of a step not yet written. The protocol never sends a sample of step k+1
  // before clock(k+1), so a later step is from the future; a step already written is stale
  // (in real time a bearing of a written step may still be fused later, so observations
  // are kept whatever their step).
  const std::string who = sample_name(event);
  auto gate = [&](int k) -> StepData* {
    if (k > k_) return rejected_.reject(who, RejectReason::future_step), nullptr;
    const auto it = steps_.find(k);
    if (it == steps_.end()) return rejected_.reject(who, RejectReason::stale_step), nullptr;
    return &it->second;
  };
  auto member = [&](const StepData& step, const std::string& id) {
    return std::find(step.live.begin(), step.live.end(), id) != step.live.end();
  };
  if (const auto* obs = std::get_if<ObservationsMsg>(&event)) {
    if (obs->k > k_) return rejected_.reject(who, RejectReason::future_step);
    // The world is the authority on liveness: a sample of a step whose clock did not name
    // the robot (it had been dropped) is neither fused nor recorded (docs/protocol.md).
    if (const auto live = live_at_.find(obs->k);
        live != live_at_.end() && std::find(live->second.begin(), live->second.end(), obs->robot_id) == live->second.end())
      return rejected_.reject(who, {RejectReason::unexpected_sender, "not live in that step"});
    if (!observations_.emplace(std::make_pair(obs->robot_id, obs->k), *obs).second)
      return rejected_.reject(who, RejectReason::duplicate_sample);
  } else if (const auto* t = std::get_if<TargetsMsg>(&event)) {
    // The planner's targets arrive in order (reliable, keep last 64): one of step k says it
    // is done with every earlier step, including those it skipped (fused_state_settled).
    if (t->source == kPlannerParticipantName) planner_reported_ = std::max(planner_reported_, t->k);
    StepData* step = gate(t->k);
    if (!step) return;
    const bool expected = options_.mode == PlanningMode::centralised ? t->source == kPlannerParticipantName
                                                                     : member(*step, t->source);
    if (!expected) return rejected_.reject(who, {RejectReason::unexpected_sender, "not the step's fused-state source"});
    if (t->targets.size() != scenario_.targets.size()) return rejected_.reject(who, RejectReason::wrong_target_count);
    if (!step->targets.emplace(t->source, *t).second) return rejected_.reject(who, RejectReason::duplicate_sample);
  } else if (const auto* p = std::get_if<PlanMsg>(&event)) {
    StepData* step = gate(p->k);
    if (!step) return;
    if (!member(*step, p->robot_id)) return rejected_.reject(who, {RejectReason::unexpected_sender, "not a live robot"});
    if (!step->plans.emplace(p->robot_id, *p).second) return rejected_.reject(who, RejectReason::duplicate_sample);
  } else if (const auto* d = std::get_if<DoneMsg>(&event)) {
    StepData* step = gate(d->k);
    if (!step) return;
    if (!member(*step, d->robot_id)) return rejected_.reject(who, {RejectReason::unexpected_sender, "not a live robot"});
    if (!step->done.emplace(d->robot_id, *d).second) return rejected_.reject(who, RejectReason::duplicate_sample);
  } else {
    return;
  }
  try_complete(out);
}

std::string WorldNode::missing(int k) const {
  const auto it = steps_.find(k);
  if (it == steps_.end()) return {};
  const StepData& step = it->second;
  std::string m;
  const bool last = k >= scenario_.steps;
  for (const auto& id : step.live) {
    if (step.lost.count(id)) continue;
    if (!observations_.count({id, k})) m += " observations(" + id + ")";
    if (!last && !step.plans.count(id)) m += " plan(" + id + ")";
    if (!last && !step.done.count(id)) m += " done(" + id + ")";
    if (options_.mode == PlanningMode::decentralised && !step.targets.count(id)) m += " targets(" + id + ")";
  }
  if (options_.mode == PlanningMode::centralised && !step.targets.count(kPlannerParticipantName))
    m += " targets(planner)";
  return m.empty() ? m : "step " + std::to_string(k) + " waits for" + m;
}

std::vector<std::string> WorldNode::unannounced() const {
  std::vector<std::string> ids;
  for (const auto& r : scenario_.robots)
    if (!announced_.count(r.id)) ids.push_back(r.id);
  return ids;
}

std::string WorldNode::missing() const {
  if (k_ < 0) return "robot descriptions from " + joined(unannounced());
  return missing(written_ + 1);
}

bool WorldNode::complete(int k) const { return steps_.count(k) && missing(k).empty(); }

bool WorldNode::fused_state_settled(int k) const {
  if (options_.mode != PlanningMode::centralised) return true;
  if (planner_reported_ < k) return false;
  const auto step = steps_.find(k);
  if (step == steps_.end()) return true;
  const auto targets = step->second.targets.find(kPlannerParticipantName);
  if (targets == step->second.targets.end()) return true;  // the planner skipped step k
  for (const auto& f : targets->second.fused)
    if (!observations_.count({f.robot_id, f.k})) return false;  // on its way (reliable)
  return true;
}

void WorldNode::account_bearings() {
  std::uint64_t received = 0, unfused = 0, unfused_samples = 0, discarded = 0;
  for (const auto& [key, obs] : observations_) {
    received += obs.bearings.size();
    if (key.second == 0 || recorded_.count(key) || obs.bearings.empty()) continue;
    if (!is_live(key.first)) {  // a dropped robot's: nobody fuses them once it is dropped
      discarded += obs.bearings.size();
      continue;
    }
    unfused += obs.bearings.size();
    ++unfused_samples;
  }
  std::string dropped;
  for (const auto& d : dropped_) dropped += (dropped.empty() ? "" : ", ") + d;
  const std::string account = std::to_string(received) + " bearings reached the world, " +
                              std::to_string(bearings_recorded_) + " fused (" + std::to_string(bearings_late_) +
                              " late, at a later step), " + std::to_string(unfused) + " never fused (" +
                              std::to_string(unfused_samples) + " samples), " + std::to_string(discarded) +
                              " of dropped robots not fused; robots dropped: " + (dropped.empty() ? "none" : dropped);
  if (unfused == 0) return options_.logger.info("bearings: " + account);
  options_.logger.warn("bearings: " + account);
  if (unfused > options_.unfused_tolerance)
    failure_ = std::to_string(unfused) + " bearings were never fused (more than --allow-unfused " +
               std::to_string(options_.unfused_tolerance) + ")";
}

void WorldNode::try_complete(Outbox& out) {
  // Lockstep: line k as soon as step k is complete, then clock(k+1). Real time: the clock
  // runs on its own (tick); lines are written in order as their steps complete.
  while (!finished_ && failure_.empty() && written_ < k_ && complete(written_ + 1)) {
    write_line(written_ + 1, out);
    if (!options_.realtime && !finished_ && failure_.empty()) begin_step(k_ + 1, out);
    // Real time: step 0 runs lockstep, so that discovery (tens of ms after the processes
    // start) is not mistaken for late data; the wall clock starts when it is complete.
    if (options_.realtime && written_ == 0 && !finished_ && failure_.empty()) {
      started_ = now() - std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(scenario_.step_duration));
      begin_step(1, out);
    }
  }
}

void WorldNode::write_line(int k, Outbox& out) {
  StepData step = std::move(steps_.at(k));
  steps_.erase(k);
  written_ = k;
  const TargetsMsg* targets = fused_state(step, k);
  if (targets) last_targets_ = *targets;
  else options_.logger.warn("no fused state arrived for step " + std::to_string(k) + "; recording the previous one");
  const RecordLine line = make_line(k, step, targets);
  if (targets)
    for (const auto& f : targets->fused) recorded_.insert({f.robot_id, f.k});
  for (const auto& o : line.observations) {
    ++bearings_recorded_;
    if (o.taken_at) ++bearings_late_;
  }
  emit(line, out);
}

const TargetsMsg* WorldNode::fused_state(const StepData& step, int k) const {
  // The fused state of step k: the planner's, or (decentralised) the first live agent's;
  // all agents must agree bit for bit (same observations, same EIF).
  const TargetsMsg* targets = nullptr;
  if (options_.mode == PlanningMode::centralised) {
    if (const auto it = step.targets.find(kPlannerParticipantName); it != step.targets.end()) targets = &it->second;
    return targets;
  }
  for (const auto& id : step.live)
    if (const auto it = step.targets.find(id); it != step.targets.end() && !targets) targets = &it->second;
  for (const auto& [source, msg] : step.targets) {
    if (!targets) break;
    bool same = msg.targets.size() == targets->targets.size();
    for (std::size_t j = 0; same && j < msg.targets.size(); ++j)
      same = msg.targets[j].estimate == targets->targets[j].estimate &&
             msg.targets[j].information == targets->targets[j].information;
    if (!same)
      options_.logger.warn("agents disagree on the fused state at step " + std::to_string(k) + ": '" + source +
                           "' vs '" + targets->source + "'");
  }
  return targets;
}

RecordLine WorldNode::make_line(int k, const StepData& step, const TargetsMsg* targets) const {
  const bool last = k >= scenario_.steps;
  RecordLine line;
  line.k = k;
  // Robots: those whose observations of step k arrived (the pose they report is x_r(k)).
  std::vector<std::size_t> planned;
  std::vector<Pose> poses(scenario_.robots.size());
  for (std::size_t i = 0; i < scenario_.robots.size(); ++i) {
    const std::string& id = scenario_.robots[i].id;
    const auto obs = observations_.find({id, k});
    if (obs == observations_.end() || std::find(step.live.begin(), step.live.end(), id) == step.live.end()) continue;
    std::optional<double> omega;
    if (!last && step.done.count(id)) omega = step.done.at(id).omega;
    line.robots.push_back({id, obs->second.pose, omega});
    poses[i] = obs->second.pose;
    if (!last && step.plans.count(id)) planned.push_back(i);
  }
  // Observations: exactly the samples fused at step k (lockstep: every robot's of step k).
  if (targets) {
    for (const auto& f : targets->fused) {
      const auto obs = observations_.find({f.robot_id, f.k});
      if (obs == observations_.end()) continue;
      for (const auto& b : obs->second.bearings) {
        RecordObservation ro{f.robot_id, b.target_id, b.bearing, std::nullopt};
        if (f.k != k) ro.taken_at = f.k;
        line.observations.push_back(ro);
      }
    }
  }
  line.targets = recorded_targets();
  if (!last && !planned.empty()) line.plan = recorded_plan(k, step, planned, poses);
  return line;
}

std::vector<RecordTarget> WorldNode::recorded_targets() const {
  std::vector<RecordTarget> targets;
  if (!last_targets_) return targets;
  for (std::size_t j = 0; j < scenario_.targets.size(); ++j) {
    const TargetBelief& b = last_targets_->targets[j];
    RecordTarget t;
    t.id = scenario_.targets[j].id;
    t.estimate = b.estimate;
    t.information[0] = b.information(0, 0);
    t.information[1] = b.information(0, 1);
    t.information[2] = b.information(1, 1);
    t.truth = scenario_.targets[j].position;
    targets.push_back(t);
  }
  return targets;
}

RecordPlan WorldNode::recorded_plan(int k, const StepData& step, const std::vector<std::size_t>& planned,
                                    const std::vector<Pose>& poses) const {
  RecordPlan plan;
  std::vector<RobotSequence> sequences;
  for (std::size_t i : planned) {
    const PlanMsg& p = step.plans.at(scenario_.robots[i].id);
    plan.controls.emplace_back(p.robot_id, p.omegas);
    sequences.push_back({p.omegas, 1});
    plan.seconds = std::max(plan.seconds, p.seconds);
  }
  if (options_.mode == PlanningMode::centralised) {
    plan.objective = step.plans.at(scenario_.robots[planned.front()].id).objective;
  } else if (last_targets_) {
    // docs/record.md: J of every agent's own plan taken together, on the shared fused state.
    FusedState state;
    state.k = k;
    state.targets = last_targets_->targets;
    plan.objective = evaluate_plan(make_problem(scenario_, planned, poses, state), sequences).objective;
  }
  return plan;
}

void WorldNode::emit(const RecordLine& line, Outbox& out) {
  if (options_.on_record) options_.on_record(line);
  if (line.k >= scenario_.steps) {
    out.send(ClockMsg{line.k + 1, true, live_});
    account_bearings();
    finished_ = failure_.empty();  // else the runner reports the failure (status())
  } else if (live_.empty()) {
    failure_ = "no live robot left at step " + std::to_string(line.k);
  }
}

void WorldNode::tick(Clock::time_point t, Outbox& out) {
  if (finished_ || !failure_.empty() || !started_clock_) return;
  if (k_ < 0) {
    if (t - started_ < options_.startup_timeout) return;
    if (announced_.empty()) {
      failure_ = "no robot announced itself within the startup timeout";
      return;
    }
    const std::vector<std::string> absent = unannounced();
    for (const auto& r : scenario_.robots)
      if (announced_.count(r.id)) live_.push_back(r.id);
    options_.logger.warn("startup timeout: starting without " + joined(absent));
    started_ = t;
    begin_step(0, out);
    return;
  }
  // Real time too: past its grace a line waits only for the fused state (fused_state_settled).
  if (steps_.count(written_ + 1) && t - steps_.at(written_ + 1).clock_sent >= options_.step_timeout) {
    failure_ = "timeout: " + missing();
    return;
  }
  if (options_.realtime) {
    const double tau = scenario_.step_duration;
    const auto at = [&](double steps) {
      return started_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(steps * tau));
    };
    if (written_ < 0) return;  // step 0 is lockstep (see try_complete)
    // The clock: step k+1 starts at start + (k+1) tau, whatever has arrived.
    if (k_ < scenario_.steps && t >= at(k_ + 1)) begin_step(k_ + 1, out);
    // Lines: step j closes `grace` after clock(j+1) (for the last step, after its own end).
    while (!finished_ && failure_.empty() && written_ < k_) {
      const int j = written_ + 1;
      if (!complete(j) && (t < at(j + 1 + options_.grace) || !fused_state_settled(j))) break;
      write_line(j, out);
    }
  }
}

}  // namespace vantage::world
