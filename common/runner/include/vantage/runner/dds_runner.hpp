#pragma once
// The loop every Vantage process runs: a Node (transport-free logic) wired to a DDS Bus.
// Also the flags and signal handling the three process mains share, so each main.cpp is
// only wiring.

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include "vantage/core/log.hpp"
#include "vantage/core/node.hpp"
#include "vantage/core/types.hpp"

namespace vantage::runner {

/// Flags common to every process.
struct ProcessFlags {
  std::string scenario;
  int domain = 0;
  std::string profile;  ///< Fast DDS XML profile file; empty = built-in localhost-only
  std::string mode;     ///< override of planner.mode
  std::string method;   ///< override of planner.method
  bool realtime = false;  ///< pace steps by the wall clock (step_duration) instead of lockstep
  LogLevel log_level = LogLevel::info;
  /// DDS Security: the directory of deploy/security/make-certs.sh, where this process finds
  /// the files of its identity (world, planner, agent.<robot id>); empty = unsecured.
  std::string secure;
};

/// Adds --scenario, --domain, --dds-profile, --mode, --method, --realtime, --log-level,
/// --secure.
void add_process_flags(CLI::App& app, ProcessFlags& flags);

/// Loads the scenario and applies --mode/--method. Throws ScenarioError or
/// std::invalid_argument with a message naming the file, key or flag.
[[nodiscard]] Scenario load_for_process(const ProcessFlags& flags);

/// SIGINT/SIGTERM set this flag (installed by install_signal_handlers).
[[nodiscard]] std::atomic<bool>& stop_requested();
void install_signal_handlers();

enum class Role { agent, planner, world };

struct RunOptions {
  Role role = Role::agent;
  std::string participant_name;
  int domain = 0;
  std::string profile;
  std::vector<std::string> known_robot_ids, known_target_ids;
  PlanningMode mode = PlanningMode::centralised;  ///< what the process reads and writes depends on it
  std::string robot_id;  ///< an agent's robot; empty for the world and the planner
  /// DDS Security (docs/protocol.md, "Security"): the make-certs.sh directory and this
  /// process's identity in it; an empty directory = unsecured. Secured, the Bus uses the
  /// per-robot topic layout.
  std::string security_dir;
  std::string security_identity;
  Logger logger;      ///< the process's (the Bus logs through it too)
  LogLevel log_level = LogLevel::info;  ///< Fast DDS's own log is routed through `logger` at this level
  /// After the node finishes, keep the participant up this long so reliable samples reach
  /// their readers (a destroyed writer cannot repair losses).
  std::chrono::milliseconds linger{300};
};

/// The run options of a process from its flags and scenario (domain, profile, the mission's
/// robot and target ids for the bus's unknown-id check, mode, security identity from the
/// role: world, planner, agent.<robot>), logging through the process's logger
/// (vantage/app/logging.hpp). `robot`: an agent's robot id.
[[nodiscard]] RunOptions run_options(Role role, std::string participant_name, const ProcessFlags& flags,
                                     const Scenario& scenario, const std::string& robot = {});

/// Runs `node` until it finishes, fails or a signal arrives, with Fast DDS's log routed
/// through the process's logger. Returns the exit code (vantage/app/command_line.hpp): ok,
/// failed (the message logged), interrupted, bad input (a security file missing, named). At the end it logs the samples rejected (by
/// the Bus and by the node), per reason, and the plans that failed.
int run_over_dds(Node& node, const RunOptions& options);

}  // namespace vantage::runner
