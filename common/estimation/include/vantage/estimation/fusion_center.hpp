#pragma once
// Fusion of one step's observations from many robots, with the step protocol's gates: what
// the planner and every agent run. Wraps the functional EIF (filter.hpp). Samples reach
// these classes validated (admit() in node.hpp); what is checked here is where each falls
// in the protocol (docs/protocol.md).

#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "vantage/estimation/filter.hpp"
#include "vantage/model/types.hpp"
#include "vantage/protocol/messages.hpp"
#include "vantage/protocol/reject.hpp"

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
  /// Returns the samples fused. A filter that fails (filter.hpp: its information lost its
  /// precision) leaves the state as it was and status() saying so; nothing is fused after.
  std::vector<FusedSample> fuse_step(int k, const std::vector<ObservationsMsg>& samples,
                                     RejectTally& tally, bool allow_late = false);

  [[nodiscard]] TargetsMsg targets_msg(const std::string& source) const;
  /// Success, or why the filter failed (then the node fails with it, node.hpp's status()).
  [[nodiscard]] const Status& status() const { return status_; }

  /// Continues from `state` (another node's fused state of step state.k, docs/protocol.md
  /// "Planner failover").
  void restore(FusedState state) { state_ = std::move(state); }

 private:
  const Scenario& scenario_;
  FusedState state_;
  Status status_;
};

/// Observation samples waiting to be fused, with the gate every fusing node applies:
/// samples from the future (beyond the next step; with `allow_late`, beyond the mission's
/// last step), duplicates and samples already fused are rejected; without `allow_late`, so
/// are samples of a step already fused (stale). Only the last kObservationStepsKept steps
/// are remembered (messages.hpp): a sample further back is refused as stale.
class ObservationBuffer {
 public:
  ObservationBuffer(const Scenario& scenario, bool allow_late);
  /// `current` is the step the node's clock is at. Before the first clock (`current` < 0)
  /// samples of the mission's steps are held, and gated by release() when it comes: a node
  /// that joins a run in progress receives the observation history before or after the
  /// clock, in any order.
  void add(const ObservationsMsg& msg, int current, RejectTally& tally);
  /// clock(k) names the robots `live` in step k. The world is the authority on liveness and
  /// never takes a dropped robot back (docs/protocol.md), so no sample of a robot it does
  /// not name, pending or still to come, is fused any more: what a robot sends after it
  /// was dropped (e.g. resumed after a pause) is stale, whatever step it is of.
  void follow_clock(const std::vector<std::string>& live);
  /// The first clock is at `current`: the samples held are gated as add() does.
  void release(int current, RejectTally& tally);
  /// Every robot of `live` has its sample of step k here.
  [[nodiscard]] bool complete(int k, const std::vector<std::string>& live) const;
  /// The samples to fuse at step k, in (step, scenario robot order): step k's, and with
  /// `allow_late` the pending ones of earlier steps. They are marked fused.
  [[nodiscard]] std::vector<ObservationsMsg> take(int k);
  /// Every sample of `listed` is here (or was fused already).
  [[nodiscard]] bool has(const std::vector<FusedSample>& listed) const;
  /// Exactly the samples of `listed` that are here, in (step, scenario robot order), marked
  /// fused: what another node fused at a step, as its targets(k) lists them.
  [[nodiscard]] std::vector<ObservationsMsg> take(const std::vector<FusedSample>& listed);
  /// The node continues from a fused state of step k: the samples of steps up to k are of
  /// no use any more, held or still to come (dropped without counting).
  void discard_through(int k);

 private:
  /// Forgets the samples fused more than kObservationStepsKept steps before the latest taken.
  void forget_old();
  [[nodiscard]] bool too_old(int k) const { return k < taken_through_ - kObservationStepsKept; }

  const Scenario& scenario_;
  bool allow_late_;
  std::map<std::pair<int, int>, ObservationsMsg> pending_;  // (k, robot index)
  std::map<std::pair<int, int>, ObservationsMsg> early_;    // before the first clock
  std::set<std::pair<int, int>> fused_;
  std::set<int> dropped_;       // robot indices the world dropped
  int taken_through_ = -1;      // the latest step taken
  int discarded_through_ = -1;  // discard_through()
};

/// One step as StepFusion fused it.
struct FusedStep {
  int k = 0;
  /// A step whose clock the node did not see (every step before the first clock of a node
  /// that joined a run in progress): rebuilt from the samples of it that arrived.
  bool history = false;
  bool tag = false;                      ///< what the caller marked it with at open()
  std::vector<std::string> live;         ///< the robots it waited for (still live at the end)
  std::vector<ObservationsMsg> samples;  ///< fused, in (step, scenario robot order)
  std::vector<FusedSample> fused;        ///< the same, as targets(k) lists them
};

/// The fusing side of a node that follows the world's step clock: the planner, and every
/// agent (decentralised it plans on this state; centralised it keeps it as a shadow of the
/// planner's, so that it can take over at any step, docs/protocol.md "Planner failover").
/// The clock opens steps with the robots they wait for; they are fused strictly in order,
/// each once its samples are in, so every node that fuses the same samples holds the same
/// state bit for bit however late it receives them.
class StepFusion {
 public:
  StepFusion(const Scenario& scenario, bool realtime);

  /// clock(k): step k begins and waits for the samples of `live`; `tag` is handed back with
  /// the step once fused. Steps between the newest one opened and k (every step before the
  /// first clock of a node that joins a run in progress, or in lockstep a clock it missed)
  /// are opened as history steps: each is fused from the samples of it that arrived, once
  /// the next step that waits for robots is complete; by then every live robot's earlier
  /// samples have arrived (reliable, in order per writer). In real time a clock missed later
  /// opens a step tagged `tag` that is fused empty (or, `follows`, as the planner listed it):
  /// its samples are fused late. A robot `live` does not name is fused no more (except the
  /// history of one dropped before the first clock). A k not beyond the newest step is ignored.
  /// With `follows` the step is fused as the planner fused it: exactly the samples its
  /// targets(k) lists (follow()). That is how an agent's shadow holds the planner's state in
  /// real time too, where what a fusion takes depends on timing.
  void open(int k, std::vector<std::string> live, bool tag, RejectTally& tally,
            bool follows = false);
  /// Changes the tag of step k if it is still open.
  void retag(int k, bool tag);
  /// The planner's targets(k): the samples it fused at step k (for a step opened `follows`).
  void follow(int k, const std::vector<FusedSample>& fused);
  /// The planner fuses no more: the open steps up to k still waiting for its list are fused
  /// by the node's own rule instead (every live robot's sample, or in real time what arrived
  /// by the deadline), except that in real time a step before k is fused empty: the world
  /// recorded it without a fused state, and its samples are fused late, at the next step.
  void stop_following(int k);
  void add(const ObservationsMsg& msg, RejectTally& tally);
  /// A robot was lost: no step waits for it any more, open or opened later.
  void drop(const std::string& robot_id);
  /// Fuses the oldest open step if it is ready (every robot it waits for has its sample here,
  /// or its k <= `deadline_through`: real time, its fusion deadline passed) and returns it;
  /// state() is then the state after it. nullopt if it is not ready, or once the filter
  /// failed (status()).
  [[nodiscard]] std::optional<FusedStep> fuse_next(RejectTally& tally, int deadline_through = -1);
  [[nodiscard]] const FusedState& state() const { return fusion_.state(); }
  /// Success, or why the filter failed: the node fails with it (node.hpp's status()).
  [[nodiscard]] const Status& status() const { return fusion_.status(); }
  /// The newest step opened (-1 before the first clock).
  [[nodiscard]] int newest() const { return newest_; }
  [[nodiscard]] bool is_open(int k) const { return open_.count(k) != 0; }
  /// targets(step.k) from `source`: call right after fuse_next() returned `step`.
  [[nodiscard]] TargetsMsg targets_msg(const std::string& source, const FusedStep& step) const;
  /// A node joining a run in progress (a restarted planner) fuses nothing until restore():
  /// the bounded observation history no longer holds the mission's first steps.
  void await_state() { awaiting_state_ = true; }
  [[nodiscard]] bool awaiting_state() const { return awaiting_state_; }
  /// Continues from `state`, another node's fused state of step state.k (docs/protocol.md,
  /// "Planner failover"): the open steps up to it are closed unfused, their samples dropped.
  /// With `following` (real time: the next steps follow that node's lists) the samples of
  /// those steps are kept until the first step fused by the node's own rule: that node may
  /// still fuse a late one of them, and lists it then.
  void restore(FusedState state, bool following = false);

 private:
  /// How an open step is fused.
  enum class Rule {
    own,     ///< from the samples of `live` (or, for a history step, whatever arrived)
    follow,  ///< exactly the samples the planner's targets(k) lists
    empty,   ///< with no sample (real time: the planner was lost before it published the step)
  };
  struct OpenStep {
    std::vector<std::string> live;
    bool tag = false;
    bool history = false;
    Rule rule = Rule::own;
    std::optional<std::vector<FusedSample>>
        listed;  ///< Rule::follow: the planner's list, once here
  };
  const Scenario& scenario_;
  bool realtime_;
  FusionCenter fusion_;
  ObservationBuffer buffer_;
  std::map<int, OpenStep> open_;
  std::set<std::string> dropped_;
  std::vector<std::string> absent_at_join_;  // robots the first clock did not name
  int newest_ = -1;
  bool awaiting_state_ = false;
  int kept_through_ = -1;  // restore(following): samples up to this step kept for the lists
};

}  // namespace vantage
