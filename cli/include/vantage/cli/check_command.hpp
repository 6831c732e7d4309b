#pragma once
// `vantage check`: replays a run record (docs/record.md) against the scenario, from the file alone:
// poses against the motion model, estimates against the filter, every plan against the
// solver (re-solved where the exact search fits its budget, docs/model.md §6). What the integration
// tests use, and what a user runs on a record from the field.

#include <string>
#include <vector>

#include "vantage/io/record.hpp"
#include "vantage/model/types.hpp"
#include "vantage/planning/search_size.hpp"

namespace vantage::cli {

struct CheckOptions {
  double tolerance = 1e-9;  ///< relative, for recomputed numbers
  /// Check optimality with the naive reference search (independent of EETS) when a step has
  /// at most this many joint plans; above, with EETS (itself tested against the reference).
  double reference_limit = 20000;
  /// Re-solve a planner's joint plan only when its exact search has at most this many joint
  /// plans (docs/model.md §6, "Search size": the budget `vantage plan` and `vantage run`
  /// refuse beyond); the plans beyond are checked for all but optimality.
  double exact_search_budget = kExactSearchBudget;
  bool check_plans = true;
  /// A real-time record: a plan covers the robots whose observations made the fusion
  /// deadline; a robot without a plan kept to its previous one. Poses, filter and the
  /// optimality of each plan for the robots it covers are checked all the same.
  bool realtime = false;
};

struct CheckReport {
  std::vector<std::string> problems;  ///< empty: the record is consistent
  int lines = 0, poses = 0, bearings = 0, plans = 0, plans_by_reference = 0;
  /// Robot plans made on an agent's own fused state (record key plan.own_state): their
  /// optimality cannot be re-proven from the record. Coordinated: every agent plan of such a
  /// line (the negotiation ran over the differing states).
  int plans_on_own_state = 0;
  /// Real time, coordinated: agent plans of lines whose negotiation stopped at its deadline
  /// (plan.cut_short, docs/record.md): objective and feasibility checked, not replayed.
  int plans_cut_short = 0;
  /// Real time, centralised: planner plans of lines that hold only part of the planner's
  /// joint plan (plan.partial, docs/record.md): objective and feasibility checked.
  int plans_partial = 0;
  /// Real time: lines whose fused state starts another agent's chain (docs/record.md,
  /// "rebased"): taken as they are, not recomputed from the line before.
  int rebased_lines = 0;
  /// Steps whose joint plan could not be re-solved within the exact-search budget
  /// (docs/model.md §6, "Search size"): everything else about them was checked.
  std::vector<int> not_reproven_steps;
  double exact_search_budget = kExactSearchBudget;  ///< the one of the options, for summary()
  /// Who planned which steps (PlanningRuns::describe()) when not the mode's own planner
  /// everywhere, else empty.
  std::string planned_by;
  [[nodiscard]] bool ok() const { return problems.empty(); }
  [[nodiscard]] std::string summary() const;
};

[[nodiscard]] CheckReport check_record(const Scenario& scenario,
                                       const std::vector<RecordLine>& record,
                                       const CheckOptions& options = {});

/// The record with every plan's `seconds` set to 0: the only field that differs between two
/// runs of the same scenario (wall time). Used to compare runs.
[[nodiscard]] std::vector<RecordLine> without_timing(std::vector<RecordLine> record);
/// Empty when the records are equal line for line with plan.seconds set aside (what
/// `vantage check --compare` asserts), else the first difference ("line k = 12 differs").
[[nodiscard]] std::string record_difference(const std::vector<RecordLine>& a,
                                            const std::vector<RecordLine>& b);

}  // namespace vantage::cli
