#pragma once
// The view of a run that vantage_view joined (docs/view.md, "Joining a run: vantage_view"):
// the scenario and record lines the world's view feed delivers, checked, turned into the same
// messages the world's MCAP file and live view carry (ViewMessages). No DDS here: the feed's
// adapter (vantage/dds/view_feed.hpp) hands over the text.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/io/record.hpp"
#include "vantage/model/status.hpp"
#include "vantage/model/types.hpp"
#include "vantage/protocol/log.hpp"
#include "vantage/view/view_messages.hpp"

namespace vantage::view {

/// The scenario a feed sample carries (YAML, docs/scenario.md), parsed and validated as a
/// scenario file would be; the failure names the first problem.
struct FeedScenario {
  Status status;
  std::optional<Scenario> scenario;
};
[[nodiscard]] FeedScenario parse_feed_scenario(const std::string& yaml, const std::string& source);

/// "" when every id the line names (robots, observations, targets, the plan's robots) is of
/// the scenario and its step is within 0 … steps, else the first problem, e.g.
/// "unknown robot 'r9' in robots".
[[nodiscard]] std::string record_line_problem(const Scenario& scenario, const RecordLine& line);

class JoinedView {
 public:
  explicit JoinedView(Scenario scenario);
  JoinedView(const JoinedView&) = delete;
  JoinedView& operator=(const JoinedView&) = delete;

  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const std::vector<ViewChannel>& channels() const { return messages_.channels(); }

  /// The messages of line `k` of the feed (its text as in run.jsonl and the notes the world
  /// logged before it), or a failure naming the problem: not JSON of a record line, another
  /// step than the text's, an id of no robot or target of the scenario, a step not after the
  /// last line taken (a repeat or out of order). A refused line changes nothing.
  Status take_line(int k, const std::string& line_json,
                   const std::vector<std::pair<LogLevel, std::string>>& notes,
                   std::vector<ViewMessage>& out);

  /// The step of the last line taken; nothing before the first.
  [[nodiscard]] std::optional<int> last_k() const { return last_k_; }
  /// Whether the last line taken is the run's last (k = steps).
  [[nodiscard]] bool complete() const { return last_k_ && *last_k_ == scenario_.steps; }

 private:
  Scenario scenario_;  // before messages_, which keeps a reference to it
  ViewMessages messages_;
  std::optional<int> last_k_;
};

}  // namespace vantage::view
