#include "vantage/world/world_node.hpp"

#include <algorithm>
#include <cmath>

#include "vantage/estimation/filter.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/planning/problem.hpp"
#include "vantage/world/run_output.hpp"

namespace vantage::world {

namespace {

/// Lines whose recorded state a late offer is judged against: as many as the agents' targets
/// the topic keeps (docs/protocol.md, "QoS").
constexpr std::size_t kTargetsLinesKept = 64;

/// "r1 r2": ids separated by spaces.
std::string joined(const std::vector<std::string>& ids) {
  std::string out;
  for (const auto& id : ids) out += (out.empty() ? "" : " ") + id;
  return out;
}

/// The first target on which two fused states differ (estimate or information, bit for
/// bit), or "" when they are the same.
std::string first_difference(const TargetsMsg& a, const TargetsMsg& b, bool samples = true) {
  if (a.targets.size() != b.targets.size()) return "the number of targets";
  for (std::size_t j = 0; j < a.targets.size(); ++j)
    if (a.targets[j].estimate != b.targets[j].estimate ||
        a.targets[j].information != b.targets[j].information)
      return "target '" + a.targets[j].id + "'";
  if (samples && !(a.fused == b.fused)) return "the samples fused";
  return {};
}

}  // namespace

WorldNode::WorldNode(const Scenario& scenario, WorldOptions options)
    : scenario_(scenario),
      options_(std::move(options)),
      known_(scenario),
      rejected_(options_.logger),
      planner_active_(options_.mode == PlanningMode::centralised),
      planning_runs_(options_.mode) {}

void WorldNode::start(Outbox& out) {
  started_ = now();
  started_clock_ = true;
  for (const auto& t : scenario_.targets)
    out.send(TruthMsg{.target_id = t.id, .position = t.position});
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
  step.planning = planner_active_ ? Planning::planner : Planning::agents;
  options_.logger.debug("step " + std::to_string(k) + " begins; live robots: " + joined(live_) +
                        (planner_active_ ? "" : "; the agents plan"));
  out.send(ClockMsg{.k = k,
                    .finished = false,
                    .live_robots = live_,
                    .planner_plans = planner_active_,
                    .planner = planner_active_ ? planner_incarnation_ : 0});
}

void WorldNode::on_planner_lost(const PeerLost& lost, Outbox& out) {
  // Which planner left: the one the world counts on (by its incarnation, once a sample bound
  // it), or another one: a planner that had offered to take over, or a spare
  // (docs/protocol.md, "Planner failover"). Unknown incarnations (in memory) are the one.
  auto is = [&](std::uint64_t incarnation) {
    return incarnation == 0 || lost.incarnation == 0 || lost.incarnation == incarnation;
  };
  if (!planner_active_ || !is(planner_incarnation_)) {
    const bool offerer = is(offer_incarnation_);
    if (!planner_active_ && offerer) {
      if (offer_waited_ || offer_refused_)
        options_.logger.info("the planner that offered to take over left");
      offer_waited_ = offer_refused_ = false;
      offer_incarnation_ = 0;
    }
    try_complete(out);
    return;
  }
  planner_active_ = false;
  planner_lost_at_ = k_;
  // Fenced: whatever that planner sends from now on (it may only have been stalled) is
  // dropped, but for offers to take over again (docs/protocol.md, "Planner failover").
  if (planner_incarnation_ != 0) fenced_.insert(planner_incarnation_);
  planner_incarnation_ = 0;
  if (k_ < 0) {
    options_.logger.warn("planner lost before step 0: the agents plan every step");
    return;
  }
  options_.logger.warn(
      "planner lost at step " + std::to_string(k_) +
      ": robots without their plan keep to their previous one; the agents plan from step " +
      std::to_string(k_ + 1));
  // Real time: the steps before k_ not yet written whose fused state the planner never
  // reported are written without one (the agents' shadows fuse them empty too, and their
  // bearings late); the current step is revised: the agents still waiting for their plan
  // hold, and every agent reports its fused state.
  for (auto& [k, step] : steps_) {
    if (step.planning != Planning::planner) continue;
    if (k < k_ && step.targets.count(kPlannerParticipantName))
      continue;  // reported: recorded as it was
    step.planning = Planning::planner_lost;
  }
  if (const auto it = steps_.find(k_);
      it != steps_.end() && it->second.planning == Planning::planner_lost)
    out.send(ClockMsg{
        .k = k_, .finished = false, .live_robots = live_, .planner_plans = false, .planner = 0});
  try_complete(out);
}

std::optional<std::string> WorldNode::planner_sample_problem(std::uint64_t incarnation,
                                                             const StepData& step,
                                                             bool offer) const {
  if (incarnation != 0 && fenced_.count(incarnation) && !offer)
    return "of a planner the world took for lost (fenced)";
  if (step.planning == Planning::planner && planner_incarnation_ != 0 &&
      incarnation != planner_incarnation_)
    return "not of the planner that plans this step";
  return std::nullopt;
}

void WorldNode::handle(const Event& event, Outbox& out) {
  if (finished_ || !failure_.empty()) return;
  if (!admit(event, known_, rejected_)) return;
  std::visit([&](const auto& message) { on(message, event, out); }, event);
}

void WorldNode::on(const RobotSpec& robot, const Event& /*event*/, Outbox& out) {
  announced_.insert(robot.id);
  if (robot.io == RobotIoKind::ros2) measured_.insert(robot.id);
  if (k_ < 0 && !awaiting_planner_ && announced_.size() == scenario_.robots.size()) {
    for (const auto& r : scenario_.robots) live_.push_back(r.id);
    begin_mission(now(), out);
  }
}

void WorldNode::on(const PeerLost& lost, const Event& /*event*/, Outbox& out) {
  if (lost.participant_name == kPlannerParticipantName &&
      options_.mode == PlanningMode::centralised)
    return on_planner_lost(lost, out);
  if (k_ < 0) {
    // Before step 0 an agent that leaves is no robot of the mission: it counts as never
    // announced, so the mission starts without it after the startup timeout, or fails when
    // none is left (a world restarted as the agents of a dying run leave: it waited for them).
    for (const auto& r : scenario_.robots) {
      if (agent_participant_name(r.id) != lost.participant_name || !announced_.erase(r.id))
        continue;
      std::erase(live_, r.id);
      options_.logger.warn("the agent of '" + r.id + "' left before step 0");
    }
    return;
  }
  for (auto it = live_.begin(); it != live_.end(); ++it) {
    if (agent_participant_name(*it) != lost.participant_name) continue;
    options_.logger.warn(robot_lost_message(*it, k_));
    dropped_.push_back(*it + " at step " + std::to_string(k_));
    for (auto& [k, step] : steps_) step.lost.insert(*it);
    live_.erase(it);
    // Coordinated: the agents negotiate step k among the robots its clock names, so a
    // loss during the step revises it; they negotiate again among the rest (docs/protocol.md).
    if (options_.mode == PlanningMode::coordinated && k_ > written_ && k_ >= 0)
      out.send(ClockMsg{.k = k_, .finished = false, .live_robots = live_, .planner_plans = false});
    try_complete(out);
    break;
  }
}

// Samples of a step not yet written. The protocol never sends a sample of step k+1 before
// clock(k+1), so a later step is from the future; a step already written is stale (in real
// time a bearing of a written step may still be fused later, so observations are kept
// whatever their step).
WorldNode::StepData* WorldNode::unwritten_step(int k, const std::string& who) {
  if (k > k_) return rejected_.reject(who, RejectReason::future_step), nullptr;
  const auto it = steps_.find(k);
  if (it == steps_.end()) return rejected_.reject(who, RejectReason::stale_step), nullptr;
  return &it->second;
}

namespace {

bool names(const std::vector<std::string>& live, const std::string& id) {
  return std::find(live.begin(), live.end(), id) != live.end();
}

}  // namespace

void WorldNode::on(const ObservationsMsg& obs, const Event& event, Outbox& out) {
  const std::string who = sample_name(event);
  if (obs.k > k_) return rejected_.reject(who, RejectReason::future_step);
  // Only the last steps are kept (write_line): a sample further back is stale, and in real
  // time its bearings count as never fused.
  if (obs.k < written_ - kObservationStepsKept) {
    if (options_.realtime) bearings_too_late_ += obs.bearings.size();
    return rejected_.reject(who, RejectReason::stale_step);
  }
  // The world is the authority on liveness: a sample of a step whose clock did not name
  // the robot (it had been dropped) is neither fused nor recorded (docs/protocol.md).
  if (const auto live = live_at_.find(obs.k);
      live != live_at_.end() && !names(live->second, obs.robot_id))
    return rejected_.reject(who, {RejectReason::unexpected_sender, "not live in that step"});
  if (!observations_.emplace(std::make_pair(obs.robot_id, obs.k), obs).second)
    return rejected_.reject(who, RejectReason::duplicate_sample);
  bearings_received_ += obs.bearings.size();
  try_complete(out);
}

void WorldNode::on(const TargetsMsg& t, const Event& event, Outbox& out) {
  const std::string who = sample_name(event);
  const bool from_planner = t.source == kPlannerParticipantName;
  // The offer of a planner that joins again: its fused state of a step the agents plan.
  const bool offer = from_planner && options_.mode == PlanningMode::centralised &&
                     !planner_active_ && t.k > planner_lost_at_;
  if (offer) {
    // One planner's offers at a time: the first to offer (another may offer once it left).
    if (offer_incarnation_ != 0 && t.incarnation != offer_incarnation_)
      return options_.logger.debug(who + ": an offer of a second planner while another offers");
    if (offer_refused_)
      return options_.logger.debug(who + ": an offer of a planner already refused");
    offer_waited_ = true;  // from now on each step waits for it, so that it catches up
    offer_incarnation_ = t.incarnation;
    if (t.k <= written_) {
      const auto line = agents_lines_.find(t.k);
      if (line == agents_lines_.end())
        return options_.logger.debug(who + ": an offer for a step already written");
      return judge_offer(t.k, t, line->second);
    }
  }
  // The rest of the catch-up of a planner whose late offer was accepted (real time).
  if (from_planner && planner_active_ && t.k <= written_ && t.incarnation == planner_incarnation_ &&
      agents_lines_.count(t.k))
    return options_.logger.debug(who + ": an offer after the one accepted");
  StepData* step = unwritten_step(t.k, who);
  if (!step) return;
  if (from_planner) {
    if (auto why = planner_sample_problem(t.incarnation, *step, offer))
      return rejected_.reject(who, {RejectReason::unexpected_sender, *why});
    // The planner's targets arrive in order (reliable, keep last 64): one of step k says it
    // is done with every earlier step, including those it skipped (fused_state_settled).
    if (!offer) note_reported(kPlannerParticipantName, t.k);
    bind_planner(t.incarnation, *step);
  }
  const bool expected = options_.mode != PlanningMode::centralised ? names(step->live, t.source)
                        : step->planning == Planning::planner
                            ? from_planner
                            : from_planner || names(step->live, t.source);
  if (!expected)
    return rejected_.reject(who,
                            {RejectReason::unexpected_sender, "not the step's fused-state source"});
  if (t.targets.size() != scenario_.targets.size())
    return rejected_.reject(who, RejectReason::wrong_target_count);
  if (!step->targets.emplace(t.source, t).second)
    return rejected_.reject(who, RejectReason::duplicate_sample);
  if (!from_planner) note_reported(t.source, t.k);
  try_complete(out);
}

WorldNode::StepData* WorldNode::robot_sample_step(int k, const std::string& robot_id,
                                                  PlanSource source, const std::string& who) {
  StepData* step = unwritten_step(k, who);
  if (!step) return nullptr;
  if (!names(step->live, robot_id))
    return rejected_.reject(who, {RejectReason::unexpected_sender, "not a live robot"}), nullptr;
  if (auto why = wrong_maker(source, step->planning))
    return rejected_.reject(who, {RejectReason::unexpected_sender, *why}), nullptr;
  return step;
}

void WorldNode::on(const PlanMsg& p, const Event& event, Outbox& out) {
  const std::string who = sample_name(event);
  StepData* step = robot_sample_step(p.k, p.robot_id, p.source, who);
  if (!step) return;
  if (p.source == PlanSource::planner) {
    if (auto why = planner_sample_problem(p.incarnation, *step, false))
      return rejected_.reject(who, {RejectReason::unexpected_sender, *why});
    bind_planner(p.incarnation, *step);
  }
  if (!step->plans.emplace(p.robot_id, p).second)
    return rejected_.reject(who, RejectReason::duplicate_sample);
  try_complete(out);
}

void WorldNode::on(const DoneMsg& d, const Event& event, Outbox& out) {
  const std::string who = sample_name(event);
  StepData* step = robot_sample_step(d.k, d.robot_id, d.plan_source, who);
  if (!step) return;
  if (!step->done.emplace(d.robot_id, d).second)
    return rejected_.reject(who, RejectReason::duplicate_sample);
  try_complete(out);
}

std::string WorldNode::missing(int k) const {
  const auto it = steps_.find(k);
  if (it == steps_.end()) return {};
  const StepData& step = it->second;
  std::string m;
  const bool last = k >= scenario_.steps;
  const bool planner_state = step.planning == Planning::planner;  // else every live agent's
  for (const auto& id : step.live) {
    if (step.lost.count(id)) continue;
    if (!observations_.count({id, k})) m += " observations(" + id + ")";
    if (!last && !step.plans.count(id) && plan_needed(step, id)) m += " plan(" + id + ")";
    if (!last && !step.done.count(id)) m += " done(" + id + ")";
    if (!planner_state && !step.targets.count(id)) m += " targets(" + id + ")";
  }
  const bool offer_due = step.planning == Planning::agents &&
                         options_.mode == PlanningMode::centralised && offer_waited_ &&
                         !offer_refused_;
  if ((planner_state || offer_due) && !step.targets.count(kPlannerParticipantName))
    m += " targets(planner)";
  return m.empty() ? m : "step " + std::to_string(k) + " waits for" + m;
}

std::optional<std::string> WorldNode::wrong_maker(PlanSource source, Planning planning) {
  if (source == PlanSource::planner && planning == Planning::agents)
    return "the planner does not plan this step";
  if (source == PlanSource::agent && planning == Planning::planner)
    return "the agents do not plan this step";
  return std::nullopt;
}

void WorldNode::note_reported(const std::string& source, int k) {
  int& latest = reported_.try_emplace(source, -1).first->second;
  latest = std::max(latest, k);
}

void WorldNode::bind_planner(std::uint64_t incarnation, const StepData& step) {
  // The first sample of the planner the clock named without an incarnation (step 0, or in
  // memory) binds it: the next clocks name it.
  if (planner_incarnation_ == 0 && planner_active_ && step.planning == Planning::planner)
    planner_incarnation_ = incarnation;
}

bool WorldNode::plan_needed(const StepData& step, const std::string& id) const {
  const auto done = step.done.find(id);
  if (done == step.done.end()) return step.planning != Planning::planner_lost;  // its done will say
  // A held plan is not sent; a robot that applied the planner's plan in the step the
  // planner was lost reports it in its done (the plan may never reach the world).
  if (done->second.plan_source == PlanSource::held) return false;
  return !(step.planning == Planning::planner_lost &&
           done->second.plan_source == PlanSource::planner);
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
  const auto step = steps_.find(k);
  const bool by_planner = options_.mode == PlanningMode::centralised &&
                          (step == steps_.end() || step->second.planning == Planning::planner);
  // The source whose chain of fused states the record follows: the planner, or the agent
  // recorded so far while it is live (a line from another agent's state could fuse a sample
  // twice or never: their states may differ in real time). Its targets arrive in order
  // (reliable, keep last 64): one of a later step says it is done with step k, including a
  // step it skipped.
  std::string source = kPlannerParticipantName;
  if (!by_planner) {
    if (recorded_agent_.empty() || !is_live(recorded_agent_))
      return true;  // the first live agent's, as it is
    source = recorded_agent_;
  }
  const auto reported = reported_.find(source);
  if (reported == reported_.end() || reported->second < k) return false;
  if (step == steps_.end()) return true;
  const auto targets = step->second.targets.find(source);
  if (targets == step->second.targets.end()) return true;  // the source skipped step k
  for (const auto& f : targets->second.fused)
    if (!observations_.count({f.robot_id, f.k}) && is_live(f.robot_id))
      return false;  // on its way (reliable)
  return true;       // (a dropped robot's missing sample never comes: write_line rebases the line)
}

void WorldNode::account_bearings() {
  const std::uint64_t received = bearings_received_ + bearings_too_late_;
  std::uint64_t unfused = bearings_too_late_, unfused_samples = 0, discarded = 0;
  for (const auto& [key, obs] : observations_) {  // every sample not yet recorded is still here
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
  const std::string account =
      std::to_string(received) + " bearings reached the world, " +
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
  // Real time: the record turns to another agent's chain (the one it followed was dropped);
  // if that agent's state of the step before is not the recorded one, the line says so.
  std::optional<std::string> rebased;
  if (options_.realtime && targets && targets->source != kPlannerParticipantName &&
      !recorded_agent_.empty() && targets->source != recorded_agent_ && last_targets_) {
    const auto before = agent_states_.find(targets->source);
    const bool same = before != agent_states_.end() && before->second.k == k - 1 &&
                      first_difference(before->second, *last_targets_, false).empty();
    if (!same) {
      rebased = targets->source;
      options_.logger.warn(
          "line " + std::to_string(k) + " follows agent '" + targets->source +
          "' (the agent recorded so far was dropped), whose fused state differs: rebased");
    }
  }
  // A sample the recorded state holds but the world never received: its robot died before a
  // lost packet of it was repaired (its writer went with it), though it reached the fusing
  // node. The record cannot hold its bearings, so the line says its state is the fusing
  // node's as it is (docs/record.md, "rebased").
  if (targets && !rebased)
    for (const auto& f : targets->fused)
      if (!observations_.count({f.robot_id, f.k}) && !recorded_.count({f.robot_id, f.k})) {
        rebased = targets->source;
        options_.logger.warn(
            "line " + std::to_string(k) + ": the fused state of '" + targets->source +
            "' holds bearings of '" + f.robot_id + "' (step " + std::to_string(f.k) +
            ") that never reached the world (the robot died before they were repaired): rebased");
        break;
      }
  // Real time: the lines since the last fused state that arrived recorded the one before
  // (its targets of those steps were lost, e.g. with a planner killed while they were on
  // their way, while it went on fusing): the next state that arrives starts its chain anew.
  if (options_.realtime && targets && !rebased && state_unrecorded_) {
    rebased = targets->source;
    options_.logger.warn("line " + std::to_string(k) + " follows the fused state of '" +
                         targets->source +
                         "' after lines recorded without one (their states never arrived): "
                         "rebased");
  }
  if (options_.realtime) state_unrecorded_ = targets == nullptr;
  if (targets && targets->source != kPlannerParticipantName) recorded_agent_ = targets->source;
  if (options_.realtime)  // only a real-time record turns to another agent's chain (above)
    for (const auto& [source, msg] : step.targets)
      if (source != kPlannerParticipantName) agent_states_[source] = msg;
  if (targets)
    last_targets_ = *targets;
  else
    options_.logger.warn("no fused state arrived for step " + std::to_string(k) +
                         "; recording the previous one");
  if (options_.mode == PlanningMode::centralised && step.planning == Planning::agents &&
      last_targets_) {
    if (const auto offer = step.targets.find(kPlannerParticipantName); offer != step.targets.end())
      judge_offer(k, offer->second, *last_targets_);
    if (options_.realtime) {
      agents_lines_.insert_or_assign(k, *last_targets_);
      while (agents_lines_.size() > kTargetsLinesKept) agents_lines_.erase(agents_lines_.begin());
    }
  }
  RecordLine line = make_line(k, step, targets);
  line.rebased = rebased;
  if (targets)
    for (const auto& f : targets->fused) recorded_.insert({f.robot_id, f.k});
  for (const auto& o : line.observations) {
    ++bearings_recorded_;
    if (o.taken_at) ++bearings_late_;
  }
  // Memory bounded by the steps a late sample may still be fused from (docs/protocol.md, "QoS").
  const int keep_from = k - kObservationStepsKept;
  std::erase_if(observations_, [&](const auto& o) {
    return o.first.second < keep_from && recorded_.count(o.first);
  });
  std::erase_if(recorded_, [&](const auto& key) { return key.second < keep_from; });
  live_at_.erase(live_at_.begin(), live_at_.lower_bound(keep_from));
  planning_runs_.add(line);
  emit(line, out);
}

void WorldNode::judge_offer(int k, const TargetsMsg& offer, const TargetsMsg& recorded) {
  if (offer_refused_ || planner_active_) return;
  offer_waited_ = false;
  const std::string difference = first_difference(offer, recorded);
  if (difference.empty()) {
    planner_active_ = true;
    planner_incarnation_ = offer_incarnation_;  // the clocks from k+1 on name it
    offer_incarnation_ = 0;
    // From the next clock: in real time the lines run behind the clock.
    options_.logger.info("the planner's fused state of step " + std::to_string(k) +
                         " equals the agents': it plans again from step " + std::to_string(k_ + 1));
  } else {
    offer_refused_ = true;
    options_.logger.warn("the planner's fused state of step " + std::to_string(k) +
                         " differs from the agents' (" + difference + "): it does not take over");
  }
}

const TargetsMsg* WorldNode::fused_state(const StepData& step, int k) const {
  // The fused state of step k: the planner's, or (decentralised) the first live agent's;
  // all agents must agree bit for bit (same observations, same EIF).
  // In a step the world revised (the planner was lost during it) the agents' state is
  // recorded: the steps after it build on it. The planner's, if it arrived, must be the same.
  const TargetsMsg* targets = nullptr;
  const auto planner = step.targets.find(kPlannerParticipantName);
  if (step.planning == Planning::planner)
    return planner != step.targets.end() ? &planner->second : nullptr;
  // The agent recorded so far, while it is live; else the first live agent that reported.
  if (const auto it = step.targets.find(recorded_agent_);
      it != step.targets.end() && is_live(recorded_agent_))
    targets = &it->second;
  for (const auto& id : step.live)
    if (const auto it = step.targets.find(id); it != step.targets.end() && !targets)
      targets = &it->second;
  if (targets && step.planning == Planning::planner_lost && planner != step.targets.end()) {
    if (const std::string difference = first_difference(planner->second, *targets);
        !difference.empty())
      options_.logger.warn("the agents' fused state of step " + std::to_string(k) +
                           " differs from the lost planner's (" + difference + ")");
  }
  return targets;
}

std::vector<std::string> WorldNode::agents_apart(const StepData& step, int k,
                                                 const TargetsMsg* targets) const {
  // Lockstep agents fuse the same samples and agree bit for bit; in real time a sample may
  // reach one agent before its fusion deadline and another after it (docs/protocol.md).
  std::vector<std::string> apart;
  if (!targets) return apart;
  for (const auto& [source, msg] : step.targets) {
    if (source == kPlannerParticipantName || source == targets->source)
      continue;  // an offer: judge_offer
    if (first_difference(msg, *targets).empty()) continue;
    options_.logger.warn(
        "agents disagree on the fused state at step " + std::to_string(k) + ": '" + source +
        "' vs '" + targets->source + "'" +
        (options_.realtime ? " (real time: a sample reached them at different times)" : ""));
    apart.push_back(source);
  }
  return apart;
}

RecordLine WorldNode::make_line(int k, const StepData& step, const TargetsMsg* targets) const {
  const bool last = k >= scenario_.steps;
  RecordLine line;
  line.k = k;
  // Robots: those whose observations of step k arrived (the pose they report is x_r(k)).
  std::vector<std::size_t> planned;
  std::vector<Applied> applied_plans;  // of the robots planned
  std::vector<Pose> poses(scenario_.robots.size());
  for (std::size_t i = 0; i < scenario_.robots.size(); ++i) {
    const std::string& id = scenario_.robots[i].id;
    const auto obs = observations_.find({id, k});
    if (obs == observations_.end() ||
        std::find(step.live.begin(), step.live.end(), id) == step.live.end())
      continue;
    std::optional<double> omega;
    if (!last && step.done.count(id)) omega = step.done.at(id).omega;
    line.robots.push_back({id, obs->second.pose, omega, measured_.count(id) > 0});
    poses[i] = obs->second.pose;
    if (std::optional<Applied> a = applied(step, id, last)) {
      planned.push_back(i);
      applied_plans.push_back(std::move(*a));
    }
  }
  // Observations: exactly the samples fused at step k (lockstep: every robot's of step k).
  if (targets) {
    for (const auto& f : targets->fused) {
      const auto obs = observations_.find({f.robot_id, f.k});
      if (obs == observations_.end()) continue;
      for (const auto& b : obs->second.bearings) {
        RecordObservation ro{f.robot_id, b.target_id, b.bearing, std::nullopt, std::nullopt};
        if (f.k != k) {
          ro.taken_at = f.k;
          ro.pose = obs->second.pose;  // line f.k may lack it (the sample missed that line)
        }
        line.observations.push_back(ro);
      }
    }
  }
  line.targets = recorded_targets();
  const std::vector<std::string> apart =
      planned.empty() ? std::vector<std::string>{} : agents_apart(step, k, targets);
  if (!options_.realtime) {
    // Lockstep agents agree but for one lost during the step that fused a sample the others
    // never got (its packet lost, its writer gone with it): that robot's plan, made on its own
    // state and applied by nobody known, is left out of the line (a lost robot may have none).
    for (std::size_t r = planned.size(); r-- > 0;) {
      const std::string& id = scenario_.robots[planned[r]].id;
      if (step.lost.count(id) && !step.done.count(id) &&
          std::find(apart.begin(), apart.end(), id) != apart.end()) {
        planned.erase(planned.begin() + static_cast<std::ptrdiff_t>(r));
        applied_plans.erase(applied_plans.begin() + static_cast<std::ptrdiff_t>(r));
      }
    }
  }
  if (!planned.empty()) {
    // The planner's J is of the robots it planned, on their poses and its fused state: the
    // line's plan is that joint plan only if it is the plan of exactly the line's planner
    // robots, else J is evaluated for the line's robots (docs/record.md). Real time: a plan
    // that reached its robot too late leaves the robot out, and such robots are marked
    // partial. Lockstep: only a robot lost during the step whose sample reached the planner,
    // never the world, is left out; the line is rebased on the planner's state and says so.
    const bool whole = options_.realtime ? whole_planner_plan(step, k, planned, applied_plans)
                                         : !planned_a_lost_robot_left_out(step, planned);
    line.plan = recorded_plan(k, planned, applied_plans, poses, whole);
    // docs/record.md: the robots that planned on a fused state other than the recorded one.
    for (std::size_t r = 0; r < planned.size(); ++r) {
      const std::string& id = scenario_.robots[planned[r]].id;
      if (applied_plans[r].source == PlanSource::agent &&
          std::find(apart.begin(), apart.end(), id) != apart.end())
        line.plan->own_state.push_back(id);
      if (applied_plans[r].plan != nullptr && applied_plans[r].plan->cut_short)
        line.plan->cut_short.push_back(id);
      if (!whole && options_.realtime && applied_plans[r].source == PlanSource::planner)
        line.plan->partial.push_back(id);
    }
  }
  return line;
}

bool WorldNode::planned_a_lost_robot_left_out(const StepData& step,
                                              const std::vector<std::size_t>& planned) const {
  for (const auto& [id, plan] : step.plans) {
    if (plan.source != PlanSource::planner || !step.lost.count(id)) continue;
    bool in_line = false;
    for (const std::size_t i : planned) in_line = in_line || scenario_.robots[i].id == id;
    if (!in_line) return true;
  }
  return false;
}

bool WorldNode::whole_planner_plan(const StepData& step, int k,
                                   const std::vector<std::size_t>& planned,
                                   const std::vector<Applied>& applied_plans) const {
  // The planner plans the live robots of which it fused a sample, each from its newest one
  // (planner_node.cpp): its joint plan is the line's if those are the line's planner robots,
  // each fused at step k (the line's pose), on the line's fused state.
  const auto planner = step.targets.find(kPlannerParticipantName);
  if (planner == step.targets.end() || !last_targets_ ||
      !first_difference(planner->second, *last_targets_, false).empty())
    return false;
  for (const auto& id : step.live) {
    int newest = -1;
    for (const auto& f : planner->second.fused)
      if (f.robot_id == id) newest = std::max(newest, f.k);
    bool in_line = false;
    for (std::size_t r = 0; r < planned.size(); ++r)
      in_line = in_line || (scenario_.robots[planned[r]].id == id &&
                            applied_plans[r].source == PlanSource::planner);
    if (in_line != (newest >= 0) || (in_line && newest != k)) return false;
  }
  return true;
}

std::optional<WorldNode::Applied> WorldNode::applied(const StepData& step, const std::string& id,
                                                     bool last) const {
  if (last) return std::nullopt;
  const auto p = step.plans.find(id);
  const PlanMsg* plan = p != step.plans.end() ? &p->second : nullptr;
  const auto d = step.done.find(id);
  if (d ==
      step.done.end()) {  // lost during the step, or (real time) late: what it planned, if known
    if (plan) return Applied{plan->plan.controls, plan->source, plan};
    return std::nullopt;
  }
  const DoneMsg& done = d->second;
  // Real time: a robot whose plan missed its step is left out of the plan (docs/record.md).
  if (done.plan_source == PlanSource::held) {
    if (options_.realtime) return std::nullopt;
    return Applied{done.controls, PlanSource::held, nullptr};
  }
  if (plan && plan->source == done.plan_source)
    return Applied{plan->plan.controls, plan->source, plan};
  // The planner's plan reached the robot but not the world before the planner was lost; or
  // the robot died before its own plan sample was repaired (packet loss), though its done,
  // which carries the plan it applied, arrived.
  if ((step.planning == Planning::planner_lost || step.lost.count(id)) && !options_.realtime)
    return Applied{done.controls, done.plan_source, nullptr};
  return std::nullopt;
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

RecordPlan WorldNode::recorded_plan(int k, const std::vector<std::size_t>& planned,
                                    const std::vector<Applied>& applied,
                                    const std::vector<Pose>& poses, bool whole_planner_plan) const {
  RecordPlan plan;
  std::vector<TurnRatePlan> sequences;
  const PlanSource own =
      options_.mode == PlanningMode::centralised ? PlanSource::planner : PlanSource::agent;
  bool as_the_mode_plans = true,
       joint = options_.mode == PlanningMode::centralised && whole_planner_plan;
  for (std::size_t r = 0; r < planned.size(); ++r) {
    const std::string& id = scenario_.robots[planned[r]].id;
    const Applied& a = applied[r];
    plan.controls.emplace_back(id, a.controls);
    plan.by.emplace_back(id, a.source);
    sequences.push_back({a.controls, 1});
    if (a.plan) plan.seconds = std::max(plan.seconds, a.plan->seconds);
    if (a.plan && a.source != PlanSource::held && a.plan->plan.step_multiplier != 1)
      plan.step_multiplier.emplace_back(id, a.plan->plan.step_multiplier);
    as_the_mode_plans = as_the_mode_plans && a.source == own;
    joint = joint && a.source == PlanSource::planner && a.plan;
  }
  if (as_the_mode_plans) plan.by.clear();  // docs/record.md: "by" only when someone else planned
  if (joint) {
    plan.objective = applied.front().plan->objective;
    // docs/record.md: the bound only when the planner's search stopped short of the optimum.
    if (const double bound = applied.front().plan->bound;
        bound > plan.objective && std::isfinite(bound))
      plan.bound = bound;
  } else if (last_targets_) {
    // docs/record.md: J of the robots' plans taken together, on the recorded fused state.
    FusedState state;
    state.k = k;
    state.targets = last_targets_->targets;
    plan.objective =
        evaluate_plan(make_problem(scenario_, planned, poses, state), sequences).objective;
  }
  return plan;
}

void WorldNode::emit(const RecordLine& line, Outbox& out) {
  if (options_.on_record) options_.on_record(line);
  if (line.k >= scenario_.steps) {
    out.send(ClockMsg{.k = line.k + 1, .finished = true, .live_robots = live_});
    account_bearings();
    finished_ = failure_.empty();  // else the runner reports the failure (status())
    if (!planning_runs_.as_the_mode_plans())
      options_.logger.info("planned by step: " + planning_runs_.describe());
  } else if (live_.empty()) {
    failure_ = "no live robot left at step " + std::to_string(line.k);
  }
}

void WorldNode::begin_mission(Clock::time_point t, Outbox& out) {
  const bool planner_expected =
      options_.mode == PlanningMode::centralised && planner_active_ && peers_;
  if (planner_expected && !peers_(kPlannerParticipantName)) {
    if (!awaiting_planner_) {
      awaiting_planner_ = true;
      planner_wait_from_ = t;
      options_.logger.info("every robot announced itself; step 0 waits for the planner");
    }
    if (t - planner_wait_from_ < options_.startup_timeout) return;
    planner_active_ = false;
    options_.logger.warn(
        "no planner appeared within the startup timeout of " +
        std::to_string(
            std::chrono::duration_cast<std::chrono::seconds>(options_.startup_timeout).count()) +
        " s: the agents plan every step");
  }
  awaiting_planner_ = false;
  if (live_.empty()) {
    failure_ = "every robot's agent left before step 0";
    return;
  }
  started_ = t;  // real time counts from the first clock
  begin_step(0, out);
}

void WorldNode::tick(Clock::time_point t, Outbox& out) {
  if (finished_ || !failure_.empty() || !started_clock_) return;
  if (awaiting_planner_) return begin_mission(t, out);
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
    begin_mission(t, out);
    return;
  }
  // Real time too: past its grace a line waits only for the fused state (fused_state_settled).
  if (steps_.count(written_ + 1) &&
      t - steps_.at(written_ + 1).clock_sent >= options_.step_timeout) {
    failure_ = "timeout: " + missing();
    return;
  }
  if (options_.realtime) {
    const double tau = scenario_.step_duration;
    const auto at = [&](double steps) {
      return started_ + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(steps * tau));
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
