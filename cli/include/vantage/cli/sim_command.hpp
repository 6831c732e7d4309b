#pragma once
// `vantage sim`: the in-process reference run (no DDS) with the very node logic the
// processes run, and the summary/outputs shared with `vantage run`.

#include <iosfwd>
#include <string>
#include <vector>

#include "vantage/core/record.hpp"
#include "vantage/core/types.hpp"

namespace vantage::cli {

/// Runs the whole mission in-process (world, planner unless decentralised, one agent per
/// robot) over an in-memory FIFO. Throws std::runtime_error if the run fails.
[[nodiscard]] std::vector<RecordLine> simulate(const Scenario& scenario);

/// Writes `dir`/run.jsonl and `dir`/plot.svg (creating `dir`). Returns their paths.
struct RunOutputs {
  std::string record;
  std::string plot;
};
RunOutputs write_outputs(const Scenario& scenario, const std::vector<RecordLine>& record,
                         const std::string& dir);

/// The end-of-run summary: final lambda_min, 95 % semi-axes and error per target, planning
/// time, wall time.
void print_summary(std::ostream& out, const Scenario& scenario,
                   const std::vector<RecordLine>& record, double wall_seconds,
                   const RunOutputs& outputs);

/// One progress line for record line k (what `run` and `sim` print per step).
[[nodiscard]] std::string progress_line(const Scenario& scenario, const RecordLine& line);

}  // namespace vantage::cli
