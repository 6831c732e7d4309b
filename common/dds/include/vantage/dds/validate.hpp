#pragma once
// Validation of the core messages that cross the DDS bus. No DDS headers: these checks run
// on every incoming sample (vantage::dds::Bus) before it reaches node logic, and on every
// outgoing message before it is written, and they can be reused by in-process transports.
//
// What is checked here is what a single sample says about itself: finite numbers, sane
// ids, bounded sizes, k >= 0, physically meaningful parameters, and (optionally) that the
// ids it names belong to the mission. Whether a step is stale or a robot is expected at
// this step is node logic's business.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/core/messages.hpp"
#include "vantage/core/types.hpp"

namespace vantage::dds {

/// Longest id (robot, target, source) accepted on the bus, in bytes.
inline constexpr std::size_t kMaxIdLength = 64;
/// Longest sequence (bearings, omegas, target beliefs) accepted on the bus.
inline constexpr std::size_t kMaxSequenceLength = 4096;

/// Why a sample was refused (the counter index; the text of a Rejection says more).
enum class RejectReason : std::uint8_t {
  bad_id,        ///< empty, longer than kMaxIdLength, or containing control characters
  non_finite,    ///< NaN or infinity in any number
  oversize,      ///< a sequence longer than kMaxSequenceLength
  negative_step, ///< k < 0
  out_of_range,  ///< a value outside its domain (sigma, speed, range <= 0, |bearing| > pi, ...)
  duplicate_id,  ///< the same target twice in one sample
  unknown_id,    ///< an id not in the mission's known ids (KnownIds)
};
inline constexpr std::size_t kRejectReasonCount = 7;
const char* to_string(RejectReason reason);

/// A refused sample: the reason (for counting) and a one-line explanation (for the log).
struct Rejection {
  RejectReason reason = RejectReason::bad_id;
  std::string detail;  ///< e.g. "non-finite bearing to target 't1'", "unknown robot id 'x'"
};

/// The ids of the mission. An empty list accepts every (well-formed) id; a non-empty list
/// rejects samples naming any other id ("unknown robot id 'x'"). Robot ids are checked on
/// robot_description, observations, plan and done, and on the source of targets unless
/// the source is "planner"; target ids on bearings, target beliefs and truth.
class KnownIds {
 public:
  KnownIds() = default;
  KnownIds(std::vector<std::string> robots, std::vector<std::string> targets);
  [[nodiscard]] bool robot_known(std::string_view id) const;
  [[nodiscard]] bool target_known(std::string_view id) const;
  [[nodiscard]] bool empty() const { return robots_.empty() && targets_.empty(); }

 private:
  std::vector<std::string> robots_;   // sorted
  std::vector<std::string> targets_;  // sorted
};

/// Each returns std::nullopt when the message is acceptable, else the first problem found.
[[nodiscard]] std::optional<Rejection> validate(const RobotSpec& description,
                                                const KnownIds& known = {});
[[nodiscard]] std::optional<Rejection> validate(const ObservationsMsg& msg,
                                                const KnownIds& known = {});
[[nodiscard]] std::optional<Rejection> validate(const PlanMsg& msg, const KnownIds& known = {});
[[nodiscard]] std::optional<Rejection> validate(const TargetsMsg& msg,
                                                const KnownIds& known = {});
[[nodiscard]] std::optional<Rejection> validate(const ClockMsg& msg, const KnownIds& known = {});
[[nodiscard]] std::optional<Rejection> validate(const TruthMsg& msg, const KnownIds& known = {});
[[nodiscard]] std::optional<Rejection> validate(const DoneMsg& msg, const KnownIds& known = {});

/// An id made safe for a log line: control characters replaced by '?', cut after
/// kMaxIdLength characters ("..." appended), "<empty>" for "".
[[nodiscard]] std::string printable_id(std::string_view id);

}  // namespace vantage::dds
