#pragma once
// Node logic, independent of the transport. Each process (agent, planner, world) is a Node
// plus a thin runner: over DDS (the processes) or an in-memory router (`vantage sim`, the
// component tests). Both runners deliver the same messages, so both write the same record.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <vector>
#include <string>

#include "vantage/core/messages.hpp"

namespace vantage {

/// Where a node's messages go.
class Outbox {
 public:
  virtual ~Outbox() = default;
  virtual void send(const Message& message) = 0;
};

/// Rejected incoming samples, counted by reason, and logged once each.
class RejectTally {
 public:
  using Logger = std::function<void(const std::string&)>;
  explicit RejectTally(Logger logger = {}) : logger_(std::move(logger)) {}
  void reject(const std::string& reason, const std::string& detail);
  [[nodiscard]] std::uint64_t total() const { return total_; }
  [[nodiscard]] std::uint64_t count(const std::string& reason) const;
  [[nodiscard]] const std::map<std::string, std::uint64_t>& counts() const { return counts_; }

 private:
  Logger logger_;
  std::map<std::string, std::uint64_t> counts_;
  std::uint64_t total_ = 0;
};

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
  /// Non-empty when the node gave up (the runner exits non-zero with this message).
  [[nodiscard]] virtual std::string failure() const { return {}; }
  [[nodiscard]] virtual const RejectTally& rejected() const = 0;
};

}  // namespace vantage

namespace vantage {

/// Runs nodes in one thread with an in-memory FIFO: every message a node sends is
/// delivered to every other node, in order. Deterministic. Returns when `until` is finished
/// (empty string) or a node fails or the queue runs dry (the failure, naming the node and
/// what it waited for). `names` label the nodes in messages.
[[nodiscard]] std::string run_in_memory(const std::vector<Node*>& nodes,
                                        const std::vector<std::string>& names, const Node& until);

}  // namespace vantage
