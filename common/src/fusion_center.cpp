#include "vantage/core/fusion_center.hpp"

#include <algorithm>
#include <iterator>
#include <set>

#include "vantage/core/scenario.hpp"

namespace vantage {

FusionCenter::FusionCenter(const Scenario& scenario) : scenario_(scenario), state_(initial_state(scenario)) {}

std::vector<FusedSample> FusionCenter::fuse_step(int k, const std::vector<ObservationsMsg>& samples,
                                                 RejectTally& tally, bool allow_late) {
  std::vector<FusionInput> inputs;
  std::vector<FusedSample> fused;
  std::set<std::pair<int, int>> seen;  // (robot, step)
  for (const auto& msg : samples) {
    const std::string who = "observations of '" + msg.robot_id + "' at k=" + std::to_string(msg.k);
    const int r = robot_index(scenario_, msg.robot_id);
    if (r < 0) { tally.reject(who, RejectReason::unknown_id); continue; }
    if (msg.k > k || (msg.k < k && !allow_late)) {
      tally.reject(who, msg.k < k ? RejectReason::stale_step : RejectReason::future_step);
      continue;
    }
    if (!seen.insert({r, msg.k}).second) { tally.reject(who, RejectReason::duplicate_sample); continue; }
    for (const auto& b : msg.bearings) {
      const std::string bearing = who + " target '" + b.target_id + "'";
      const int j = target_index(scenario_, b.target_id);
      if (j < 0) { tally.reject(bearing, RejectReason::unknown_id); continue; }
      if (k == 0) { tally.reject(who, RejectReason::bearing_at_prior); continue; }  // docs/model.md §1
      const auto& e = state_.targets[static_cast<std::size_t>(j)].estimate;
      if (e.x() == msg.pose.x && e.y() == msg.pose.y) {  // H undefined at r = 0
        tally.reject(bearing, RejectReason::observer_at_estimate);
        continue;
      }
      inputs.push_back({static_cast<std::size_t>(r), static_cast<std::size_t>(j), msg.pose,
                        scenario_.robots[static_cast<std::size_t>(r)].sensor.bearing_sigma, b.bearing});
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
    tally.reject("step " + std::to_string(k) + " after " + std::to_string(state_.k), RejectReason::out_of_order_step);
    return {};
  }
  state_ = fuse(state_, std::move(inputs), k);
  return fused;
}

ObservationBuffer::ObservationBuffer(const Scenario& scenario, bool allow_late)
    : scenario_(scenario), allow_late_(allow_late) {}

void ObservationBuffer::add(const ObservationsMsg& msg, int current, RejectTally& tally) {
  const std::string who = "observations of '" + msg.robot_id + "' at k=" + std::to_string(msg.k);
  const int r = robot_index(scenario_, msg.robot_id);
  if (r < 0) return tally.reject(who, RejectReason::unknown_id);
  // Lockstep: nothing beyond the next step. Real time: a node that missed clocks may receive
  // samples of any later step of the mission before the clock that brings it there; they
  // wait here for their step (rejecting them would lose those bearings for good).
  const int latest = allow_late_ ? scenario_.steps : current + 1;
  if (msg.k < 0 || msg.k > latest) return tally.reject(who, RejectReason::future_step);
  const std::pair<int, int> key{msg.k, r};
  if (fused_.count(key)) return tally.reject(who, RejectReason::duplicate_sample);
  if (!allow_late_ && msg.k < current) return tally.reject(who, RejectReason::stale_step);
  if (dropped_.count(r)) return tally.reject(who, {RejectReason::unexpected_sender, "robot dropped by the world"});
  if (!pending_.emplace(key, msg).second) return tally.reject(who, RejectReason::duplicate_sample);
}

void ObservationBuffer::follow_clock(const std::vector<std::string>& live) {
  for (std::size_t i = 0; i < scenario_.robots.size(); ++i) {
    if (std::find(live.begin(), live.end(), scenario_.robots[i].id) != live.end()) continue;
    const int r = static_cast<int>(i);
    if (!dropped_.insert(r).second) continue;
    for (auto p = pending_.begin(); p != pending_.end();) p = p->first.second == r ? pending_.erase(p) : std::next(p);
  }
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
  return out;
}

TargetsMsg FusionCenter::targets_msg(const std::string& source) const {
  return {source, state_.k, state_.targets, {}};
}

}  // namespace vantage
