#pragma once
// The view feed (docs/view.md, "Joining a run: vantage_view"; docs/protocol.md, "The view
// feed"): the world publishes the scenario it loaded and every record line it writes, with
// the warnings it logged, so that a viewer that did not start the run (vantage_view) can
// serve the run's live view. A participant of its own, like the ROS 2 mirror's: dynamic
// endpoint discovery whatever the run uses (a viewer is in no static table), a name of no
// run (the Buses of the run ignore it), the run's partition (a viewer of another run id
// sees nothing), the process's profile (the built-in one is localhost-only). Topics
// "vantage/view/scenario" (keep last 1) and "vantage/view/lines" (keep last
// kViewLinesKept), reliable and transient-local: a viewer that joins late gets the scenario
// and the recent lines. No DDS headers here.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vantage/protocol/log.hpp"

namespace vantage::dds {

inline constexpr const char* kViewScenarioTopic = "vantage/view/scenario";
inline constexpr const char* kViewLinesTopic = "vantage/view/lines";
/// Lines the feed's writer and readers keep (per run id): a viewer that joins within the first
/// kViewLinesKept lines gets the whole run, a later one the last kViewLinesKept.
inline constexpr std::size_t kViewLinesKept = 256;
/// Longest scenario, record line and note text a viewer takes (bytes); longer ones are rejected.
inline constexpr std::size_t kMaxViewTextLength = std::size_t{16} << 20;

struct ViewNoteSample {
  LogLevel level = LogLevel::warn;  ///< warn or error
  std::string text;
};

struct ViewLineSample {
  std::string run_id;  ///< the run the line is of
  int k = 0;
  std::string line_json;  ///< the record line, as run.jsonl has it
  std::vector<ViewNoteSample> notes;
};

struct ViewFeedOptions {
  int domain = 0;
  std::string profile_file;  ///< as BusOptions::profile_file ("": the built-in profile)
  std::string run_id;
  Logger logger;
};

/// The world's side: writes the scenario once and each line as it is written.
class ViewFeedWriter {
 public:
  /// Throws std::runtime_error naming what could not be created.
  explicit ViewFeedWriter(const ViewFeedOptions& options);
  ~ViewFeedWriter();
  ViewFeedWriter(const ViewFeedWriter&) = delete;
  ViewFeedWriter& operator=(const ViewFeedWriter&) = delete;
  void publish_scenario(const std::string& scenario_yaml);
  /// Never blocks on a viewer (keep-last history: the oldest line goes). The sample names
  /// `line.run_id`, or the feed's run id when that is empty.
  void publish_line(const ViewLineSample& line);
  /// Viewers matched: those whose scenario and line readers both are.
  [[nodiscard]] std::size_t matched_readers() const;
  /// Waits up to `timeout` for the viewers to acknowledge what was written.
  void wait_acknowledged(std::chrono::milliseconds timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Why a viewer refused a sample, as counted and logged.
struct ViewReject {
  std::string what;  ///< e.g. "line k=3: unknown robot 'r9'"
};

/// The viewer's side: calls `on_scenario` and `on_line` on a Fast DDS thread for every
/// sample of its run id that passes the wire checks (run id, text sizes, note levels);
/// the others go to `on_reject`.
struct ViewFeedCallbacks {
  std::function<void(const std::string& scenario_yaml)> on_scenario;
  std::function<void(ViewLineSample line)> on_line;
  std::function<void(const ViewReject& reject)> on_reject;
};

class ViewFeedReader {
 public:
  ViewFeedReader(const ViewFeedOptions& options, ViewFeedCallbacks callbacks);
  ~ViewFeedReader();
  ViewFeedReader(const ViewFeedReader&) = delete;
  ViewFeedReader& operator=(const ViewFeedReader&) = delete;
  /// Writers of the run's lines currently matched (the world's feed; 0 once it left).
  [[nodiscard]] std::size_t matched_writers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage::dds
