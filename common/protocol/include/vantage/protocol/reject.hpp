#pragma once
// Why an incoming sample was refused, and the counts of refusals. One vocabulary for every
// receiver: the DDS Bus (validation of each sample, validate.hpp) and node logic (the same
// validation, then the step protocol's gates, docs/protocol.md) report the same reasons.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "vantage/protocol/log.hpp"

namespace vantage {

enum class RejectReason : std::uint8_t {
  // What a sample says about itself (validate.hpp).
  bad_id,         ///< empty, longer than kMaxIdLength, or containing control characters
  non_finite,     ///< NaN or infinity in any number
  oversize,       ///< a sequence longer than kMaxSequenceLength
  negative_step,  ///< k < 0
  out_of_range,   ///< a value outside its domain (sigma <= 0, |bearing| > pi, a turn rate
                  ///< beyond max_turn_rate, ...)
  duplicate_id,   ///< the same id twice in one sample (two bearings to one target, ...)
  unknown_id,     ///< an id that is not the mission's (KnownIds)
  // Where a sample falls in the step protocol (node logic, docs/protocol.md).
  future_step,           ///< a step the receiver's clock has not reached
  stale_step,            ///< a step the receiver is done with
  duplicate_sample,      ///< a second sample of the same sender and step
  unexpected_sender,     ///< a sender with no part in the step (not live, not the source)
  wrong_target_count,    ///< targets of another number than the mission's
  bearing_at_prior,      ///< a bearing at k = 0, where the prior stands (docs/model.md §1)
  observer_at_estimate,  ///< taken at a target's estimate, where H is undefined (r = 0)
  out_of_order_step,     ///< a fusion of a step that does not follow the last one fused
};
inline constexpr std::size_t kRejectReasonCount = 15;

/// "bad id", "non-finite value", ..., "future step", ... (the counters' names in logs).
[[nodiscard]] const char* to_string(RejectReason reason);

/// A refused sample: the reason (for counting) and a one-line explanation (for the log;
/// empty = to_string(reason) says it all).
struct Rejection {
  RejectReason reason = RejectReason::bad_id;
  std::string detail;  ///< e.g. "non-finite bearing to target 't1'", "unknown robot id 'x'"
};

/// The log line of a rejection: "rejected <what>: <detail>", e.g.
/// "rejected observations of 'r1' at k=100000: future step".
[[nodiscard]] std::string rejection_line(std::string_view what, const Rejection& rejection);

/// Refusals counted by reason.
class RejectCounts {
 public:
  void add(RejectReason reason) { ++counts_[static_cast<std::size_t>(reason)]; }
  [[nodiscard]] std::uint64_t count(RejectReason reason) const {
    return counts_[static_cast<std::size_t>(reason)];
  }
  [[nodiscard]] std::uint64_t total() const;
  RejectCounts& operator+=(const RejectCounts& other);
  /// The non-zero counts, most frequent first: "12 future step, 3 non-finite value"
  /// ("" when there are none).
  [[nodiscard]] std::string summary() const;

 private:
  std::array<std::uint64_t, kRejectReasonCount> counts_{};
};

/// What a node refused: counted by reason, and each logged (warn) as rejection_line().
class RejectTally {
 public:
  explicit RejectTally(Logger logger = {}) : logger_(logger) {}
  /// `what` names the sample, e.g. "observations of 'r1' at k=3".
  void reject(std::string_view what, const Rejection& rejection);
  void reject(std::string_view what, RejectReason reason) { reject(what, Rejection{reason, {}}); }
  [[nodiscard]] const RejectCounts& counts() const { return counts_; }

 private:
  Logger logger_;
  RejectCounts counts_;
};

}  // namespace vantage
