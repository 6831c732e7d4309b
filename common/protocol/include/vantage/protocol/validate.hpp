#pragma once
// Validation of the core messages, transport-neutral: the DDS Bus runs it on every incoming
// sample before queueing it and on every outgoing message before writing it; node logic
// runs it on every event it handles (admit() in node.hpp), whatever carried the event.
//
// What is checked here is what a single sample says about itself: finite numbers, sane
// ids, bounded sizes, k >= 0, physically meaningful parameters, and (optionally) that the
// ids it names belong to the mission. Whether a step is stale or a robot is expected at
// this step is the step protocol's business (the nodes' gates, docs/protocol.md).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/model/scenario_bounds.hpp"  // kMaxIdLength, kMaxSequenceLength
#include "vantage/model/types.hpp"
#include "vantage/protocol/messages.hpp"
#include "vantage/protocol/reject.hpp"

namespace vantage {

/// The ids of the mission. An empty list accepts every (well-formed) id; a non-empty list
/// rejects samples naming any other id ("unknown robot id 'x'"). Robot ids are checked on
/// robot_description, observations, plan and done, and on the source of targets unless
/// the source is "planner"; target ids on bearings, target beliefs and truth.
class KnownIds {
 public:
  KnownIds() = default;
  KnownIds(std::vector<std::string> robots, std::vector<std::string> targets);
  /// The robot and target ids of a scenario.
  explicit KnownIds(const Scenario& scenario);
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
[[nodiscard]] std::optional<Rejection> validate(const TargetsMsg& msg, const KnownIds& known = {});
[[nodiscard]] std::optional<Rejection> validate(const ClockMsg& msg, const KnownIds& known = {});
[[nodiscard]] std::optional<Rejection> validate(const TruthMsg& msg, const KnownIds& known = {});
[[nodiscard]] std::optional<Rejection> validate(const DoneMsg& msg, const KnownIds& known = {});
[[nodiscard]] std::optional<Rejection> validate(const ProposalMsg& msg, const KnownIds& known = {});

/// validate() of the message an event carries; PeerLost always passes.
[[nodiscard]] std::optional<Rejection> validate_event(const Event& event,
                                                      const KnownIds& known = {});

/// How logs name the sample an event carries, e.g. "observations of 'r1' at k=3",
/// "clock k=4" (ids made printable).
[[nodiscard]] std::string sample_name(const Event& event);

/// An id made safe for a log line: control characters replaced by '?', cut after
/// kMaxIdLength characters ("..." appended), "<empty>" for "".
[[nodiscard]] std::string printable_id(std::string_view id);

}  // namespace vantage
