#pragma once
// `vantage run`: the distributed mission on this machine. Starts the world, the planner
// (centralised) and one agent per robot as separate OS processes over DDS, on a domain no
// other run uses and under a run id of its own, labels their output, carries the mission on
// when an agent dies, forwards Ctrl-C, and prints the summary with what degraded
// (docs/failures.md).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vantage/io/record.hpp"
#include "vantage/model/types.hpp"
#include "vantage/protocol/log.hpp"

namespace vantage::cli {

struct RunFlags {
  std::string scenario;
  std::string mode;    ///< override; empty = the scenario's
  std::string method;  ///< override; empty = the scenario's
  std::string out = "out/run";
  std::optional<int> domain;  ///< default: a free one (lock_free_domain), printed
  std::string run_id;         ///< default: a new one (new_run_id), printed
  std::string profile;        ///< Fast DDS profile file; empty = built-in localhost-only
  std::optional<double> plan_budget;
  int threads = 1;                ///< of the planner's exact search (passed as --threads)
  std::uint64_t node_budget = 0;  ///< of the planner's exact search; 0 = none (--node-budget)
  bool quiet = false;             ///< no per-step progress lines
  bool no_mcap = false;  ///< no run.mcap beside run.jsonl (passed to the world as --no-mcap)
  /// The live view (docs/view.md): the world serves the Foxglove WebSocket protocol on this
  /// port of `view_address`; checked free before any process starts.
  std::optional<int> view_port;
  std::string view_address = "127.0.0.1";
  std::optional<std::size_t> view_queue;  ///< bytes per client before drops (world's --view-queue)
  std::size_t view_wait = 0;  ///< clients the world waits for before the mission (--view-wait)
  bool realtime = false;      ///< pace by the wall clock (passed to every process)
  std::uint64_t allow_unfused = 0;  ///< bearings never fused that do not fail the run (world)
  bool strict = false;              ///< any lost process fails the run (exit_code::strict_loss)
  bool ros2 = false;  ///< the world mirrors the mission on ROS 2 topics (docs/ros2.md)
  std::string ros2_frame = "map";
  /// The world publishes no view feed for vantage_view (docs/view.md, "Joining a run"); also
  /// so, with a log line, when its participant would exceed the built-in profile's 32.
  bool no_view_feed = false;
  LogLevel log_level = LogLevel::info;  ///< passed to every process
  /// DDS Security (docs/protocol.md, "Security"): the certificates are made or brought up
  /// to date in `secure_dir` (empty: <out>/security) by make-certs.sh, and every process is
  /// started with --secure.
  bool secure = false;
  std::string secure_dir;
  /// Endpoint discovery of every process ("static" | "dynamic"); empty: the
  /// VANTAGE_DDS_DISCOVERY of the environment if set, else static without --secure (the
  /// launcher starts every process of the run itself) and dynamic with it.
  std::string discovery;
};

/// The endpoint discovery `vantage run` starts its processes with (RunFlags::discovery):
/// empty when they are to take it from the environment.
[[nodiscard]] std::string launched_discovery(const RunFlags& flags);

/// Returns the exit code (vantage/app/command_line.hpp): ok when the world completed the
/// record (robots lost on the way are named in the summary), the code of the process that
/// ended the run otherwise (failed when it crashed), strict_loss under --strict,
/// interrupted; throws ScenarioError or std::invalid_argument on bad input.
int run_distributed(const RunFlags& flags);

/// A robot that left the run before its end, as the record shows it: absent from the last
/// line, present in an earlier one. `step` is the step at which it was lost: the one the
/// world logged when it dropped the robot (`world_logged`, robot id -> step, read from its
/// log lines, vantage/world/run_output.hpp) when there is one; else from the record: the step
/// of its last line when it applied no turn rate there (it died during that step), else the
/// next (the world's step in lockstep; in real time the robot's samples may have stopped
/// arriving some steps before the world dropped it); 0 for a robot in no line (it never took
/// part).
struct LostRobot {
  std::string id;
  int step = 0;
};
[[nodiscard]] std::vector<LostRobot> lost_robots(
    const Scenario& scenario, const std::vector<RecordLine>& record,
    const std::map<std::string, int>& world_logged = {});

/// Bearings that were fused at a later step than they were taken at (real time only).
[[nodiscard]] std::uint64_t late_bearings(const std::vector<RecordLine>& record);

}  // namespace vantage::cli
