#include "vantage/estimation/fusion_center.hpp"

#include <algorithm>
#include <iterator>
#include <set>

#include "vantage/model/types.hpp"  // robot_index, target_index

namespace vantage {

FusionCenter::FusionCenter(const Scenario& scenario)
    : scenario_(scenario), state_(initial_state(scenario)) {}

std::vector<FusedSample> FusionCenter::fuse_step(int k, const std::vector<ObservationsMsg>& samples,
                                                 RejectTally& tally, bool allow_late) {
  std::vector<FusionInput> inputs;
  std::vector<FusedSample> fused;
  std::set<std::pair<int, int>> seen;  // (robot, step)
  for (const auto& msg : samples) {
    const std::string who = "observations of '" + msg.robot_id + "' at k=" + std::to_string(msg.k);
    const int r = robot_index(scenario_, msg.robot_id);
    if (r < 0) {
      tally.reject(who, RejectReason::unknown_id);
      continue;
    }
    if (msg.k > k || (msg.k < k && !allow_late)) {
      tally.reject(who, msg.k < k ? RejectReason::stale_step : RejectReason::future_step);
      continue;
    }
    if (!seen.insert({r, msg.k}).second) {
      tally.reject(who, RejectReason::duplicate_sample);
      continue;
    }
    for (const auto& b : msg.bearings) {
      const std::string bearing = who + " target '" + b.target_id + "'";
      const int j = target_index(scenario_, b.target_id);
      if (j < 0) {
        tally.reject(bearing, RejectReason::unknown_id);
        continue;
      }
      if (k == 0) {
        tally.reject(who, RejectReason::bearing_at_prior);
        continue;
      }  // docs/model.md §1
      const auto& e = state_.targets[static_cast<std::size_t>(j)].estimate;
      if (e.x() == msg.pose.x && e.y() == msg.pose.y) {  // H undefined at r = 0
        tally.reject(bearing, RejectReason::observer_at_estimate);
        continue;
      }
      inputs.push_back({static_cast<std::size_t>(r), static_cast<std::size_t>(j), msg.pose,
                        scenario_.robots[static_cast<std::size_t>(r)].sensor.bearing_sigma,
                        b.bearing});
    }
    fused.push_back({msg.robot_id, msg.k});
  }
  if (k == 0) return fused;
  // Lockstep fuses every step in turn. Real time may jump several steps (the node missed
  // clock(k) and joins at the next clock it sees, docs/protocol.md): the samples of the
  // skipped steps are among the late ones fused now, each with its own k, and the state of a
  // skipped step is the previous one (fusing nothing changes nothing, filter.hpp), which is
  // what `vantage check --realtime` replays.
  const bool jump_allowed = allow_late && k > state_.k;
  if (k != state_.k + 1 && !jump_allowed) {
    tally.reject("step " + std::to_string(k) + " after " + std::to_string(state_.k),
                 RejectReason::out_of_order_step);
    return {};
  }
  Expected<FusedState> next = fuse(state_, std::move(inputs), k);
  if (!next.ok()) {
    status_ = next.status();
    return {};
  }
  state_ = std::move(next).value();
  return fused;
}

ObservationBuffer::ObservationBuffer(const Scenario& scenario, bool allow_late)
    : scenario_(scenario), allow_late_(allow_late) {}

void ObservationBuffer::add(const ObservationsMsg& msg, int current, RejectTally& tally) {
  const std::string who = "observations of '" + msg.robot_id + "' at k=" + std::to_string(msg.k);
  const int r = robot_index(scenario_, msg.robot_id);
  if (r < 0) return tally.reject(who, RejectReason::unknown_id);
  const std::pair<int, int> key{msg.k, r};
  if (msg.k <= discarded_through_) return;  // before the state the node continues from
  if (current < 0 && msg.k >= 0 && msg.k <= scenario_.steps) {  // gated when the first clock comes
    if (!early_.emplace(key, msg).second) return tally.reject(who, RejectReason::duplicate_sample);
    return;
  }
  // Lockstep: nothing beyond the next step. Real time: a node that missed clocks may receive
  // samples of any later step of the mission before the clock that brings it there; they
  // wait here for their step (rejecting them would lose those bearings for good).
  const int latest = allow_late_ ? scenario_.steps : current + 1;
  if (msg.k < 0 || msg.k > latest) return tally.reject(who, RejectReason::future_step);
  if (too_old(msg.k)) return tally.reject(who, RejectReason::stale_step);  // fused_ no longer knows
  if (fused_.count(key)) return tally.reject(who, RejectReason::duplicate_sample);
  if (!allow_late_ && msg.k <= taken_through_) return tally.reject(who, RejectReason::stale_step);
  if (dropped_.count(r))
    return tally.reject(who, {RejectReason::unexpected_sender, "robot dropped by the world"});
  if (!pending_.emplace(key, msg).second) return tally.reject(who, RejectReason::duplicate_sample);
}

void ObservationBuffer::follow_clock(const std::vector<std::string>& live) {
  for (std::size_t i = 0; i < scenario_.robots.size(); ++i) {
    if (std::find(live.begin(), live.end(), scenario_.robots[i].id) != live.end()) continue;
    const int r = static_cast<int>(i);
    if (!dropped_.insert(r).second) continue;
    for (auto p = pending_.begin(); p != pending_.end();)
      p = p->first.second == r ? pending_.erase(p) : std::next(p);
  }
}

void ObservationBuffer::release(int current, RejectTally& tally) {
  std::map<std::pair<int, int>, ObservationsMsg> early;
  early.swap(early_);
  for (const auto& [key, msg] : early) add(msg, current, tally);
}

bool ObservationBuffer::complete(int k, const std::vector<std::string>& live) const {
  for (const auto& id : live) {
    const int r = robot_index(scenario_, id);
    if (r < 0 || !pending_.count({k, r})) return false;
  }
  return true;
}

std::vector<ObservationsMsg> ObservationBuffer::take(int k) {
  std::vector<ObservationsMsg> out;
  for (auto it = pending_.begin(); it != pending_.end();) {
    const bool wanted = it->first.first == k || (allow_late_ && it->first.first < k);
    if (!wanted) {
      ++it;
      continue;
    }
    fused_.insert(it->first);
    out.push_back(std::move(it->second));
    it = pending_.erase(it);
  }
  taken_through_ = std::max(taken_through_, k);
  forget_old();
  return out;
}

bool ObservationBuffer::has(const std::vector<FusedSample>& listed) const {
  for (const FusedSample& f : listed) {
    const std::pair<int, int> key{f.k, robot_index(scenario_, f.robot_id)};
    if (too_old(f.k) || f.k <= discarded_through_)
      continue;  // fused or refused: nothing to wait for
    if (!pending_.count(key) && !fused_.count(key)) return false;
  }
  return true;
}

std::vector<ObservationsMsg> ObservationBuffer::take(const std::vector<FusedSample>& listed) {
  std::set<std::pair<int, int>> keys;
  for (const FusedSample& f : listed) keys.insert({f.k, robot_index(scenario_, f.robot_id)});
  std::vector<ObservationsMsg> out;
  for (const auto& key : keys) {  // (step, scenario robot order)
    const auto it = pending_.find(key);
    if (it == pending_.end()) continue;
    fused_.insert(key);
    taken_through_ = std::max(taken_through_, key.first);
    out.push_back(std::move(it->second));
    pending_.erase(it);
  }
  forget_old();
  return out;
}

void ObservationBuffer::discard_through(int k) {
  discarded_through_ = std::max(discarded_through_, k);
  const auto before = [&](const auto& entry) { return entry.first.first <= k; };
  std::erase_if(pending_, before);
  std::erase_if(early_, before);
  taken_through_ = std::max(taken_through_, k);
  forget_old();
}

void ObservationBuffer::forget_old() {
  // Ordered by step first: the oldest are at the front.
  while (!fused_.empty() && too_old(fused_.begin()->first)) fused_.erase(fused_.begin());
}

TargetsMsg FusionCenter::targets_msg(const std::string& source) const {
  return {source, state_.k, state_.targets, {}};
}

StepFusion::StepFusion(const Scenario& scenario, bool realtime)
    : scenario_(scenario), realtime_(realtime), fusion_(scenario), buffer_(scenario, realtime) {}

void StepFusion::open(int k, std::vector<std::string> live, bool tag, RejectTally& tally,
                      bool follows) {
  if (k <= newest_) return;
  const bool first = newest_ < 0;
  for (int j = newest_ + 1; j < k; ++j) {
    // Real time, a clock missed while following the run: like the world's record line of a
    // step without a fused state, the step is fused empty (its state is the previous one)
    // and its samples late, at the next step (docs/protocol.md, real time); a shadow still
    // takes the planner's list of it.
    if (realtime_ && !first)
      open_[j] = OpenStep{{}, tag, false, follows ? Rule::follow : Rule::empty, std::nullopt};
    else
      open_[j] = OpenStep{{}, false, true, Rule::own, std::nullopt};
  }
  // A lost robot never comes back: a clock sent before its loss was known still names it.
  std::erase_if(live, [&](const std::string& id) { return dropped_.count(id) != 0; });
  // Nor does one the clock no longer names: no sample of it is fused any more. A node joining
  // a run in progress still rebuilds the history of robots dropped before it joined.
  if (first) {
    for (const auto& robot : scenario_.robots)
      if (std::find(live.begin(), live.end(), robot.id) == live.end())
        absent_at_join_.push_back(robot.id);
  } else {
    std::vector<std::string> kept = live;
    kept.insert(kept.end(), absent_at_join_.begin(), absent_at_join_.end());
    buffer_.follow_clock(kept);
  }
  open_[k] =
      OpenStep{std::move(live), tag, false, follows ? Rule::follow : Rule::own, std::nullopt};
  newest_ = k;
  if (first) buffer_.release(k, tally);
}

void StepFusion::retag(int k, bool tag) {
  if (const auto it = open_.find(k); it != open_.end()) it->second.tag = tag;
}

void StepFusion::follow(int k, const std::vector<FusedSample>& fused) {
  if (const auto it = open_.find(k);
      it != open_.end() && it->second.rule == Rule::follow && !it->second.listed)
    it->second.listed = fused;
}

void StepFusion::stop_following(int k) {
  for (auto& [j, step] : open_) {
    if (j > k) break;
    if (step.rule != Rule::follow || step.listed) continue;
    step.rule = realtime_ && j < k ? Rule::empty : Rule::own;
  }
}

void StepFusion::add(const ObservationsMsg& msg, RejectTally& tally) {
  buffer_.add(msg, newest_, tally);
}

void StepFusion::drop(const std::string& robot_id) {
  dropped_.insert(robot_id);
  for (auto& [k, step] : open_) std::erase(step.live, robot_id);
}

std::optional<FusedStep> StepFusion::fuse_next(RejectTally& tally, int deadline_through) {
  if (!status().ok() || awaiting_state_ || open_.empty()) return std::nullopt;
  const auto front = open_.begin();
  const OpenStep& open = front->second;
  bool ready = true;
  if (open.rule == Rule::follow) {  // no deadline: the planner's list arrives after its fusion
    ready = open.listed && buffer_.has(*open.listed);
  } else if (open.rule == Rule::own) {
    // A history step waits for the first step after it that waits for robots.
    auto waiting = front;
    while (waiting != open_.end() && waiting->second.history) ++waiting;
    ready = front->first <= deadline_through ||
            (waiting != open_.end() && buffer_.complete(waiting->first, waiting->second.live));
  }
  if (!ready) return std::nullopt;
  // The node fuses by its own rule again: what the followed node had fused before the state
  // restored from is of no use any more (it did not list it after).
  if (open.rule != Rule::follow && kept_through_ >= 0) {
    buffer_.discard_through(kept_through_);
    kept_through_ = -1;
  }
  FusedStep step;
  step.k = front->first;
  step.history = open.history;
  step.tag = open.tag;
  step.live = open.live;
  switch (open.rule) {
    case Rule::own:
      step.samples = buffer_.take(step.k);
      break;
    case Rule::follow:
      step.samples = buffer_.take(*open.listed);
      break;
    case Rule::empty:
      break;
  }
  open_.erase(front);
  step.fused = fusion_.fuse_step(step.k, step.samples, tally, realtime_);
  if (!status().ok()) return std::nullopt;
  return step;
}

void StepFusion::restore(FusedState state, bool following) {
  const int k = state.k;
  fusion_.restore(std::move(state));
  if (following)
    kept_through_ = k;
  else
    buffer_.discard_through(k);
  open_.erase(open_.begin(), open_.upper_bound(k));
  if (following)  // a step opened before (the one the world revised) is fused as listed too
    for (auto& [j, step] : open_) step = OpenStep{step.live, step.tag, false, Rule::follow, {}};
  newest_ = std::max(newest_, k);
  awaiting_state_ = false;
}

TargetsMsg StepFusion::targets_msg(const std::string& source, const FusedStep& step) const {
  TargetsMsg targets = fusion_.targets_msg(source);
  targets.fused = step.fused;
  return targets;
}

}  // namespace vantage
