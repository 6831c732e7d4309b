#pragma once
// Fusion of one step's observations from many robots, with the step protocol's gates: what
// the planner and every decentralised agent run. Wraps the functional EIF (filter.hpp).
// Samples reach these classes validated (admit() in node.hpp); what is checked here is
// where each falls in the protocol (docs/protocol.md).

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "vantage/core/filter.hpp"
#include "vantage/core/messages.hpp"
#include "vantage/core/reject.hpp"
#include "vantage/core/types.hpp"

namespace vantage {

class FusionCenter {
 public:
  explicit FusionCenter(const Scenario& scenario);

  [[nodiscard]] const FusedState& state() const { return state_; }

  /// Fuses step k (k = state().k + 1, or k = 0 for the prior; with `allow_late` any
  /// k > state().k, the node having missed the clocks between) from one sample per robot and
  /// step: in lockstep, every live robot's sample of step k; with `allow_late` (real time)
  /// also samples of earlier steps that missed their deadline (each bearing is linearised at
  /// the pose it was taken from). Samples of a later step or, without `allow_late`, of
  /// another step, a second sample of a robot and step, bearings at k = 0 and bearings
  /// taken at a target's estimate are rejected into `tally` and not fused; the rest is.
  /// Returns the samples fused.
  std::vector<FusedSample> fuse_step(int k, const std::vector<ObservationsMsg>& samples,
                                     RejectTally& tally, bool allow_late = false);

  [[nodiscard]] TargetsMsg targets_msg(const std::string& source) const;

 private:
  const Scenario& scenario_;
  FusedState state_;
};

/// Observation samples waiting to be fused, with the gate every fusing node applies:
/// samples from the future (beyond the next step; with `allow_late`, beyond the mission's
/// last step), duplicates and samples already fused are rejected; without `allow_late`, so
/// are samples of past steps (stale).
class ObservationBuffer {
 public:
  ObservationBuffer(const Scenario& scenario, bool allow_late);
  /// `current` is the step the node's clock is at (-1 before clock(0)).
  void add(const ObservationsMsg& msg, int current, RejectTally& tally);
  /// clock(k) names the robots `live` in step k. The world is the authority on liveness and
  /// never takes a dropped robot back (docs/protocol.md), so no sample of a robot it does
  /// not name, pending or still to come, is fused any more: what a robot sends after it
  /// was dropped (e.g. resumed after a pause) is stale, whatever step it is of.
  void follow_clock(const std::vector<std::string>& live);
  /// Every robot of `live` has its sample of step k here.
  [[nodiscard]] bool complete(int k, const std::vector<std::string>& live) const;
  /// The samples to fuse at step k, in (step, scenario robot order): step k's, and with
  /// `allow_late` the pending ones of earlier steps. They are marked fused.
  [[nodiscard]] std::vector<ObservationsMsg> take(int k);

 private:
  const Scenario& scenario_;
  bool allow_late_;
  std::map<std::pair<int, int>, ObservationsMsg> pending_;  // (k, robot index)
  std::set<std::pair<int, int>> fused_;
  std::set<int> dropped_;  // robot indices the world dropped
};

}  // namespace vantage
