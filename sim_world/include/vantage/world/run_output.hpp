#pragma once
// The outputs of a run, written the same way by the world process (line by line, as the
// steps complete) and by `vantage sim` (at the end): run.jsonl (docs/record.md), run.mcap
// (docs/view.md) and plot.svg in one directory, and the progress line printed per step.

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/io/record.hpp"
#include "vantage/model/types.hpp"
#include "vantage/plot/plot.hpp"
#include "vantage/view/record_view.hpp"

namespace vantage::world {

/// Where a run's outputs are.
struct RunOutputs {
  std::string record;  ///< <dir>/run.jsonl
  std::string mcap;    ///< <dir>/run.mcap; empty when none is written (--no-mcap)
  std::string plot;    ///< <dir>/plot.svg
};

/// The output paths in `dir`.
[[nodiscard]] RunOutputs run_outputs_in(const std::string& dir);

/// Writes <dir>/run.jsonl line by line, each flushed (a run that dies leaves the lines of
/// the steps it completed), <dir>/run.mcap a chunk per line (its summary on finish()), and
/// <dir>/plot.svg of every line on finish() (keeping only what the plot needs of them, PlotTrace,
/// not the lines). Throws OutputError (vantage/io/output_error.hpp) naming the path it cannot
/// create or write and why, at the line whose write failed.
class RunWriter {
 public:
  /// Creates `dir` and truncates run.jsonl and run.mcap.
  RunWriter(const Scenario& scenario, const std::string& dir, bool mcap = true);
  void append(const RecordLine& line);
  /// A warning the run logged, into run.mcap's /vantage/events (docs/view.md). Any thread.
  void note(LogLevel level, std::string_view text) {
    if (mcap_) mcap_->note(level, text);
  }
  /// Closes run.jsonl, ends run.mcap and writes plot.svg. Returns the paths.
  const RunOutputs& finish();

 private:
  const Scenario& scenario_;
  RunOutputs paths_;
  std::ofstream record_;
  std::unique_ptr<view::McapRecordWriter> mcap_;
  PlotTrace plot_;
};

/// Writes a whole record at once, as a RunWriter would.
RunOutputs write_outputs(const Scenario& scenario, const std::vector<RecordLine>& record,
                         const std::string& dir, bool mcap = true);

/// `value` with `digits` decimals ("%.*f"), as the progress line and the summary print.
[[nodiscard]] std::string fixed(double value, int digits);

/// The progress line of record line k, e.g.
/// "k=  3/40  min lambda_min      1.234  bearings 4  plan J 1.234 in 0.123 ms".
[[nodiscard]] std::string progress_line(const Scenario& scenario, const RecordLine& line);

/// The world's log line for a robot it drops from the live set (docs/protocol.md,
/// "Liveness"): "robot 'r2' lost at step 14". `vantage run`'s summary takes the step from it
/// (docs/failures.md): in real time the record alone cannot say it (a robot whose samples
/// stopped arriving is absent from the lines before the world dropped it).
[[nodiscard]] std::string robot_lost_message(const std::string& robot_id, int k);

struct RobotLostAt {
  std::string id;
  int step = 0;
};
/// The robot and step of a log line that contains a robot_lost_message() (after any log
/// prefix, "[world] warning: "); nothing for any other line.
[[nodiscard]] std::optional<RobotLostAt> robot_lost_in_log_line(std::string_view line);

}  // namespace vantage::world
