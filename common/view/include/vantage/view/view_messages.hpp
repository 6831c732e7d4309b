#pragma once
// The messages of a run's view (docs/view.md): from each record line (docs/record.md) the
// Foxglove scene, the robots' poses, the targets, the plan and the events, JSON encoded,
// each on its channel with its JSON Schema. The MCAP file carries them; the same builder
// gives every reader of a record the same messages (`vantage run`, `vantage sim`,
// `vantage export`).

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "vantage/io/record.hpp"
#include "vantage/model/types.hpp"
#include "vantage/protocol/log.hpp"

namespace vantage::view {

struct ViewChannel {
  std::string topic;        ///< e.g. "/vantage/scene"
  std::string schema_name;  ///< e.g. "foxglove.SceneUpdate"
  std::string schema;       ///< JSON Schema text
};

struct ViewMessage {
  std::size_t channel = 0;     ///< index into ViewMessages::channels()
  std::uint64_t log_time = 0;  ///< k x step_duration [ns]
  std::string data;            ///< JSON
};

/// The vendored Foxglove schema `name` (e.g. "foxglove.SceneUpdate"), from
/// common/view/schemas/ (npm's @foxglove/schemas; see its LICENSE.md there).
[[nodiscard]] std::string foxglove_schema(const std::string& name);

class ViewMessages {
 public:
  explicit ViewMessages(const Scenario& scenario);

  /// The channels, in the order they are advertised and written: /vantage/scene,
  /// /vantage/robots, /vantage/robots/<id> per scenario robot, /vantage/targets,
  /// /vantage/plan, /vantage/events.
  [[nodiscard]] const std::vector<ViewChannel>& channels() const { return channels_; }

  /// The messages of one record line, lines given in order (the scene draws each robot's
  /// path so far, and the events compare the line with the one before).
  [[nodiscard]] std::vector<ViewMessage> of_line(const RecordLine& line);

  /// A warning or error the run logged (the world's log): sent on /vantage/events with the
  /// next line's messages, at its time. Safe from any thread (the DDS layer logs from its
  /// listeners). A record alone has none: `vantage export` gives only the record's events.
  void note(LogLevel level, std::string_view text);

 private:
  [[nodiscard]] std::string scene(const RecordLine& line) const;
  [[nodiscard]] std::string targets(const RecordLine& line) const;
  [[nodiscard]] std::string plan(const RecordLine& line) const;
  [[nodiscard]] std::vector<std::string> events(const RecordLine& line) const;
  [[nodiscard]] std::uint64_t log_time(int k) const;

  const Scenario& scenario_;
  std::vector<ViewChannel> channels_;
  std::size_t robot_channels_ = 0;  ///< index of /vantage/robots/<first robot>
  std::optional<RecordLine> previous_;
  std::set<std::string> lost_;                       ///< robots reported absent and not yet back
  std::map<std::string, std::vector<Pose>> trails_;  ///< each robot's poses so far
  std::mutex notes_mutex_;
  std::vector<std::pair<LogLevel, std::string>> notes_;  ///< logged since the last line
};

}  // namespace vantage::view
