#pragma once
// `vantage sim`: the in-process reference run (no DDS) with the very node logic the
// processes run, and the summary shared with `vantage run`. The outputs (run.jsonl,
// plot.svg, the progress line) are the world's, vantage/world/run_output.hpp.

#include <iosfwd>
#include <string>
#include <vector>

#include "vantage/io/record.hpp"
#include "vantage/model/types.hpp"
#include "vantage/protocol/log.hpp"
#include "vantage/world/run_output.hpp"

namespace vantage::cli {

/// Runs the whole mission in-process (world, planner unless decentralised, one agent per
/// robot) over an in-memory FIFO, the nodes logging to `logger`. Throws
/// std::runtime_error if the run fails, or if a node rejected a sample or failed a plan
/// (in-process, both are bugs).
[[nodiscard]] std::vector<RecordLine> simulate(const Scenario& scenario, Logger logger = {});

/// The end-of-run summary: final lambda_min, 95 % semi-axes and error per target, planning
/// time, wall time, and who planned which steps when the planner was lost (docs/record.md).
void print_summary(std::ostream& out, const Scenario& scenario,
                   const std::vector<RecordLine>& record, double wall_seconds,
                   const world::RunOutputs& outputs);

}  // namespace vantage::cli
