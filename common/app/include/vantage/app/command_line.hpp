#pragma once
// Command-line parsing shared by every Vantage executable, and the exit codes of all of
// them (docs/failures.md) instead of CLI11's own (105, 106, 109, ...).

#include <CLI/CLI.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "vantage/model/status.hpp"
#include "vantage/protocol/log.hpp"

namespace vantage::app {

/// Exit codes of every Vantage executable: the `vantage` command (plan, sim, run, check) and
/// the three processes (vantage_world, vantage_planner, vantage_agent). This is the one
/// list; docs/failures.md gives the fault behind each, and `vantage run` passes a process's
/// code on when that process ended the run (see describe()).
namespace exit_code {
inline constexpr int ok = 0;
/// The run failed: a process or a node gave up (a step timed out, no robot left, the
/// planner left, a process crashed), or a record is inconsistent (`vantage check`).
inline constexpr int failed = 1;
/// The command line, a scenario or a record is wrong; nothing was started.
inline constexpr int bad_input = 2;
/// `--strict`: a process of the run was lost (an agent, the planner), which a run without
/// --strict would have carried on without.
inline constexpr int strict_loss = 3;
/// vantage_agent, vantage_planner: the world left or its lease expired; nobody goes on
/// without it.
inline constexpr int world_lost = 4;
/// The run record (run.jsonl) or the plot (plot.svg) could not be created or written; the
/// message names the file.
inline constexpr int output_error = 5;
/// A process with the same name (world, planner, agent/<id>) and the same run id is already
/// on the domain; this one refused to start.
inline constexpr int run_conflict = 6;
/// vantage_agent, vantage_planner: no world of the run appeared within --startup-timeout.
inline constexpr int no_world = 7;
/// SIGINT / SIGTERM.
inline constexpr int interrupted = 130;
}  // namespace exit_code

/// What an exit code means, in a few words ("the world was lost"); "exit code N" for a
/// code not in the list above.
[[nodiscard]] std::string describe_exit_code(int code);

/// Parses the command line. Returns std::nullopt when the program goes on, else the exit
/// code to return at once: exit_code::ok after --help or --version (printed on stdout),
/// exit_code::bad_input after a parse error, printed on stderr as one line naming the
/// command, flag or value at fault (e.g. "vantage: unknown command 'frobnicate' (commands:
/// plan, sim, run, check)", "vantage sim: unknown flag '--frob'"), then a pointer to --help.
[[nodiscard]] std::optional<int> parse_command_line(CLI::App& app, int argc,
                                                    const char* const* argv);

/// The value of a flag parsed by the core (parse_mode, ...); a refused value throws
/// std::invalid_argument "<flag>: <why>" (exit code 2 at the entry point: docs/architecture.md,
/// "The error rule").
template <class T>
[[nodiscard]] T flag_value(std::string_view flag, Expected<T> parsed) {
  if (!parsed.ok())
    throw std::invalid_argument(std::string(flag) + ": " + parsed.status().message());
  return std::move(parsed).value();
}

/// Adds --log-level trace|debug|info|warn|error|off (default: the value of `level`).
CLI::Option* add_log_level_option(CLI::App& app, LogLevel& level);

}  // namespace vantage::app
