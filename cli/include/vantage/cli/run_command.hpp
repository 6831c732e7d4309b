#pragma once
// `vantage run`: the distributed mission on this machine. Starts the world, the planner
// (centralised) and one agent per robot as separate OS processes over DDS, labels their
// output, forwards Ctrl-C, fails if any process fails, and prints the summary.

#include <cstdint>
#include <optional>
#include <string>

#include "vantage/core/log.hpp"

namespace vantage::cli {

struct RunFlags {
  std::string scenario;
  std::string mode;    ///< override; empty = the scenario's
  std::string method;  ///< override; empty = the scenario's
  std::string out = "out/run";
  std::optional<int> domain;  ///< default: derived from the launcher's pid (printed)
  std::string profile;        ///< Fast DDS profile file; empty = built-in localhost-only
  std::optional<double> plan_budget;
  bool quiet = false;  ///< no per-step progress lines
  bool realtime = false;  ///< pace by the wall clock (passed to every process)
  std::uint64_t allow_unfused = 0;  ///< bearings never fused that do not fail the run (world)
  LogLevel log_level = LogLevel::info;  ///< passed to every process
};

/// Returns the exit code (vantage/app/command_line.hpp: ok, failed when a process failed,
/// interrupted); throws ScenarioError or std::invalid_argument on bad input.
int run_distributed(const RunFlags& flags);

}  // namespace vantage::cli
