#pragma once
// Command-line parsing shared by every Vantage executable, with the documented exit codes
// (README: 0 ok, 1 a run failed, 2 bad input, 130 interrupted) instead of CLI11's own
// (105, 106, 109, ...).

#include <CLI/CLI.hpp>
#include <optional>

#include "vantage/core/log.hpp"

namespace vantage::app {

/// Exit codes of every Vantage executable.
namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int failed = 1;       ///< the run failed (a process, a node, the record)
inline constexpr int bad_input = 2;    ///< the command line, a scenario or a record is wrong
inline constexpr int interrupted = 130;  ///< SIGINT / SIGTERM
}  // namespace exit_code

/// Parses the command line. Returns std::nullopt when the program goes on, else the exit
/// code to return at once: exit_code::ok after --help or --version (printed on stdout),
/// exit_code::bad_input after a parse error, printed on stderr as one line naming the
/// command, flag or value at fault (e.g. "vantage: unknown command 'frobnicate' (commands:
/// plan, sim, run, check)", "vantage sim: unknown flag '--frob'"), then a pointer to --help.
[[nodiscard]] std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv);

/// Adds --log-level trace|debug|info|warn|error|off (default: the value of `level`).
CLI::Option* add_log_level_option(CLI::App& app, LogLevel& level);

}  // namespace vantage::app
