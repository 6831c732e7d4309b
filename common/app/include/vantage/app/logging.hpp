#pragma once
// The one logger setup of every Vantage executable: one line per message on stderr,
// "[<process>] <level>: <message>", e.g. "[agent r1] warning: rejected plan for 'r1' at
// k=7: stale step", from a chosen level up. The core and node logic log through
// vantage::Logger (vantage/protocol/log.hpp); this is the sink behind it, written with spdlog,
// which serialises the lines of every thread (Fast DDS's own log included, see
// vantage/dds/fastdds_log.hpp), so lines never interleave.

#include <optional>
#include <string>
#include <string_view>

#include "vantage/protocol/log.hpp"

namespace vantage::app {

/// The names of --log-level: "trace", "debug", "info", "warn", "error", "off".
[[nodiscard]] const char* to_string(LogLevel level);
[[nodiscard]] std::optional<LogLevel> parse_log_level(std::string_view name);

/// Sets up the process-wide logger: `process` names every line ("world", "agent r1",
/// "vantage"), messages below `level` are dropped. Call it once, right after parsing the
/// command line and before any other thread logs.
void setup_logging(const std::string& process, LogLevel level);

/// The process-wide sink (it lives until the process ends). Before setup_logging it
/// writes as "vantage" at info.
[[nodiscard]] LogSink& log_sink();
/// A Logger on log_sink().
[[nodiscard]] Logger logger();
/// The threshold set by setup_logging (info before).
[[nodiscard]] LogLevel log_level();

/// Logs each line of `text` as its own message (e.g. a ScenarioError listing several
/// problems), so that every line carries the process name.
void log_lines(const Logger& logger, LogLevel level, std::string_view text);

}  // namespace vantage::app
