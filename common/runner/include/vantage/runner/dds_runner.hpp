#pragma once
// The loop every Vantage process runs: a Node (transport-free logic) wired to a DDS Bus.
// Also the flags and signal handling the three process mains share, so each main.cpp is
// only wiring.

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/model/types.hpp"
#include "vantage/protocol/log.hpp"
#include "vantage/protocol/node.hpp"
#include "vantage/protocol/run_id.hpp"

namespace vantage::runner {

/// Flags common to every process.
struct ProcessFlags {
  std::string scenario;
  int domain = 0;
  std::string run_id = kDefaultRunId;  ///< the run this process joins (docs/protocol.md, "Runs")
  /// Fast DDS XML profile file; empty = VANTAGE_DDS_PROFILE if set, else the built-in
  /// localhost-only profile.
  std::string profile;
  std::string mode;       ///< override of planner.mode
  std::string method;     ///< override of planner.method
  bool realtime = false;  ///< pace steps by the wall clock (step_duration) instead of lockstep
  LogLevel log_level = LogLevel::info;
  /// World: seconds to wait for every robot to announce itself. Agent, planner: seconds to
  /// wait for the world of the run to appear.
  double startup_timeout = 30.0;
  /// Seconds after joining during which a process looks for another process of its name
  /// and run (and refuses to start if there is one) before it starts its part.
  double discovery_window = 0.5;
  /// When this process counts as started, for the order of two of one name and run that
  /// meet in their discovery windows ("<ns since the epoch>.<pid>", vantage/protocol/run_id.hpp);
  /// empty: now. `vantage run` gives every process it starts its own start.
  std::string start_key;
  /// DDS Security: the directory of deploy/security/make-certs.sh, where this process finds
  /// the files of its identity (world, planner, agent.<robot id>); empty = unsecured.
  std::string secure;
  /// Fast DDS endpoint discovery: "static" or "dynamic"; empty = VANTAGE_DDS_DISCOVERY, else
  /// dynamic (docs/protocol.md, "Endpoint discovery").
  std::string discovery;
  /// A file descriptor (inherited from a launcher) to which the process writes, as a line,
  /// the number of peers of its run it has each time that number changes (authenticated
  /// ones under --secure); -1: none. `vantage run --secure` paces its start-up by it.
  int report_peers_fd = -1;
};

/// Adds --scenario, --domain, --run-id, --dds-profile, --mode, --method, --realtime,
/// --log-level, --secure, --startup-timeout (its help text: `startup_timeout_help`),
/// --discovery-window, --start-key and --report-peers-fd.
void add_process_flags(CLI::App& app, ProcessFlags& flags, const std::string& startup_timeout_help);

/// Loads the scenario and applies --mode/--method. Throws ScenarioError or
/// std::invalid_argument with a message naming the file, key or flag.
/// Refuses (std::invalid_argument) a ROS 2 robot (io: ros2) without --realtime.
[[nodiscard]] Scenario load_for_process(const ProcessFlags& flags);

/// SIGINT/SIGTERM set this flag (installed by install_signal_handlers).
[[nodiscard]] std::atomic<bool>& stop_requested();
void install_signal_handlers();

enum class Role { agent, planner, world };

/// The loss of a peer this process cannot go on without: its name, and the exit code and
/// message the process ends with when that peer leaves or its lease expires.
struct FatalLoss {
  std::string peer;
  int exit_code = 1;
  std::string message;
};

struct RunOptions {
  Role role = Role::agent;
  std::string participant_name;
  int domain = 0;
  std::string run_id = kDefaultRunId;
  std::string profile;
  std::vector<std::string> known_robot_ids, known_target_ids;
  PlanningMode mode =
      PlanningMode::centralised;  ///< what the process reads and writes depends on it
  std::string robot_id;           ///< an agent's robot; empty for the world and the planner
  /// This process's incarnation (new_incarnation(), run_id.hpp), announced by its Bus; the
  /// planner also stamps it on its samples (ClockMsg::planner, messages.hpp).
  std::uint64_t incarnation = 0;
  /// DDS Security (docs/protocol.md, "Security"): the make-certs.sh directory and this
  /// process's identity in it; an empty directory = unsecured. Secured, the Bus uses the
  /// per-robot topic layout.
  std::string security_dir;
  std::string discovery;  ///< ProcessFlags::discovery
  std::string security_identity;
  Logger logger;  ///< the process's (the Bus logs through it too)
  LogLevel log_level =
      LogLevel::info;  ///< Fast DDS's own log is routed through `logger` at this level
  /// After the node finishes, the participant stays up until every sample it wrote is
  /// acknowledged by every matched reader (a destroyed writer cannot repair losses), at most
  /// this long (a reader that stalled or died must not hold the process).
  std::chrono::milliseconds acknowledgment_timeout{300};
  /// After joining, look this long for another participant of our name and run before the
  /// node starts; if there is one that started before this one (`start`), exit with
  /// exit_code::run_conflict. Samples that arrive meanwhile are kept for the node.
  std::chrono::milliseconds discovery_window{500};
  StartKey start = start_key_now();
  /// Agent, planner: the world of the run must be discovered within this, else the process
  /// exits with exit_code::no_world. Zero: no such wait (the world itself).
  std::chrono::milliseconds world_startup_timeout{0};
  /// Peers whose loss ends the process at once (agent, planner: the world; the world under
  /// --strict: every agent and the planner), checked before the node sees the PeerLost.
  std::vector<FatalLoss> fatal_losses;
  /// ProcessFlags::report_peers_fd.
  int report_peers_fd = -1;
};

/// The run options of a process from its flags and scenario (domain, profile, the mission's
/// robot and target ids for the bus's unknown-id check, mode, security identity from the
/// role: world, planner, agent.<robot>), logging through the process's logger
/// (vantage/app/logging.hpp). `robot`: an agent's robot id.
[[nodiscard]] RunOptions run_options(Role role, std::string participant_name,
                                     const ProcessFlags& flags, const Scenario& scenario,
                                     const std::string& robot = {});

/// Runs `node` until it finishes, fails or a signal arrives, with Fast DDS's log routed
/// through the process's logger. Returns the exit code (vantage/app/command_line.hpp): ok;
/// failed (the node's message logged); run_conflict, no_world or a FatalLoss's code (with
/// their messages); output_error when the node's record callback threw OutputError;
/// interrupted; bad_input when a security file is missing (named). At the end it logs the samples
/// rejected (by the Bus and by the node), per reason (vantage/app/run_report.hpp), and the plans
/// that failed.
int run_over_dds(Node& node, const RunOptions& options);

/// Ends the process with `code` once `main`'s work is done (every participant deleted, every
/// output closed): stdio is flushed, then the process exits without running the destructors
/// of static objects, because the one of Fast DDS 2.9's participant factory sleeps a fixed
/// 100 ms, with no participant left to settle (docs/protocol.md, "Start and end").
[[noreturn]] void end_process(int code);

}  // namespace vantage::runner
