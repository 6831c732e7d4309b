#pragma once
// Node logic, independent of the transport. Each process (agent, planner, world) is a Node
// plus a thin runner: over DDS (the processes) or an in-memory router (`vantage sim`, the
// component tests). Both runners deliver the same messages, so both write the same record.

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/model/status.hpp"
#include "vantage/protocol/messages.hpp"
#include "vantage/protocol/reject.hpp"
#include "vantage/protocol/validate.hpp"

namespace vantage {

/// Where a node's messages go.
class Outbox {
 public:
  virtual ~Outbox() = default;
  virtual void send(const Message& message) = 0;
};

/// The first gate of every node's handle(): validates the event against the mission's ids
/// (validate.hpp); a refused one is rejected into `tally` under the sample's name. Returns
/// whether to go on with the event.
[[nodiscard]] bool admit(const Event& event, const KnownIds& known, RejectTally& tally);

class Node {
 public:
  using Clock = std::chrono::steady_clock;
  virtual ~Node() = default;
  /// First messages (descriptions, truth, ...).
  virtual void start(Outbox& out) = 0;
  virtual void handle(const Event& event, Outbox& out) = 0;
  /// Called now and then by real-time runners (timeouts). In-memory runs never call it.
  virtual void tick(Clock::time_point /*now*/, Outbox& /*out*/) {}
  [[nodiscard]] virtual bool finished() const = 0;
  /// A failure when the node gave up (the runner exits non-zero with its message).
  [[nodiscard]] virtual Status status() const { return {}; }
  /// Incoming samples refused so far, by reason.
  [[nodiscard]] virtual const RejectCounts& rejected() const = 0;
  /// Plans that could not be made (the solver failed); not samples, so counted apart.
  [[nodiscard]] virtual std::uint64_t plan_failures() const { return 0; }
  /// Whether a participant of the run (by name: "planner", "agent/r1") is present now.
  using PeerQuery = std::function<bool(std::string_view)>;
  /// Given by a runner that can see the run's participants (DDS), before start(). In-memory
  /// runs give none: there, every process of the run is present from the start.
  virtual void watch_peers(PeerQuery /*present*/) {}
};

}  // namespace vantage

namespace vantage {

/// Runs nodes in one thread with an in-memory FIFO: every message a node sends is
/// delivered to every other node, in order. Deterministic. Returns when `until` is finished
/// (success) or a node fails or the queue runs dry (a failure naming the node, or saying
/// the run stalled). `names` label the nodes in messages.
[[nodiscard]] Status run_in_memory(const std::vector<Node*>& nodes,
                                   const std::vector<std::string>& names, const Node& until);

}  // namespace vantage
