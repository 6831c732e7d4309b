#pragma once
// `vantage compare` (docs/results.md): planning strategies compared on generated trials,
// the paper's Table I (one shot), the same methods in closed loop, Table II and the Fig. 1
// experiment, with paired statistics, exact properties checked on every trial, and
// optionally some trials rerun over DDS whose records must equal the in-process ones.

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "vantage/analysis/trials.hpp"
#include "vantage/io/record.hpp"
#include "vantage/model/types.hpp"
#include "vantage/planning/planner.hpp"

namespace vantage::cli {

/// One planning strategy of the comparison: planner settings applied to a trial's scenario.
struct CompareMethod {
  std::string
      key;  ///< CSV and file names: "eets3", "eets3+sqp", "eets9", "dec-eets3", "eets3-logdet"
  std::string label;  ///< report: "EETS N_ω = 3"
  PlanningMode mode = PlanningMode::centralised;
  PlanningMethod method = PlanningMethod::eets;
  int turn_rate_options = 3;
  ObjectiveKind objective = ObjectiveKind::min_eig;
  /// The `vantage plan` / `sim` flags that select this method on a trial file ("" for the
  /// file's own settings, which are the baseline's).
  [[nodiscard]] std::string flags() const;
  /// The trial's scenario with this method's planner settings.
  [[nodiscard]] Scenario applied_to(Scenario scenario) const;
};

/// The methods of the paper's Table I, baseline first: EETS N_ω = 3, EETS(3) + SQP,
/// EETS N_ω = 9, decentralised EETS(3); then EETS(3) with each extra objective.
[[nodiscard]] std::vector<CompareMethod> table1_methods(
    const std::vector<ObjectiveKind>& extra_objectives = {});

struct CompareOptions {
  int trials = 200;
  std::uint64_t seed = 1;
  TrialOptions trial;  ///< robots, targets, steps (T), layout, ranges
  bool heterogeneous = false;
  std::vector<ObjectiveKind> extra_objectives;  ///< besides min_eig, on request
  int jobs = 1;                                 ///< trials in parallel (in-process)
  int distributed = 0;    ///< the first K2 trials also run over DDS, every method
  int domain_base = 100;  ///< DDS domains domain_base .. domain_base + K2 * methods - 1
  int plot_trial = 0;     ///< the trial of the lambda_min-against-step figure
  std::filesystem::path out = "out/compare";
  /// `vantage` executable for the distributed runs (its processes next to it).
  std::filesystem::path vantage_executable;
  bool progress = true;       ///< progress on the progress stream (stderr)
  bool progress_bar = false;  ///< redraw a bar in place (a terminal); else a line per tenth
  std::string command_line;   ///< quoted in the report

  /// Success when usable, else an invalid_input Status naming the flag and the broken
  /// constraint.
  [[nodiscard]] Status validate() const;
};

/// The k = 0 plan of one method on one trial (paper Table I).
struct OneShotResult {
  double information =
      0.0;  ///< J = min_j lambda_min(I_j(N)) of the plan (eq. 16), whatever the objective
  double objective = 0.0;  ///< the method's own objective value of the plan
  double seconds =
      0.0;  ///< solver wall time (fastest of 3 solves); decentralised: all robots in turn
  PlanStatus status = PlanStatus::invalid_problem;
  bool feasible = true;  ///< every robot clear of the no-go zones
  /// The plan's turn rates (all N of every robot), those at +-omega_max (within 1e-9 of it,
  /// relative), and of the first turn rates (one per robot) those at the bound: the paper's
  /// "maximum turn-rate 70 percent of the time" (docs/results.md, "Turn rates at the bound").
  int controls = 0, controls_at_bound = 0, first_at_bound = 0;
};

/// Whether |omega| is at the turn-rate bound: within 1e-9 of it (relative). EETS's extreme
/// options are +-omega_max exactly; SQP's continuous ones are clamped to it.
[[nodiscard]] bool at_turn_rate_bound(double omega, double max_turn_rate);

/// A whole mission of one method on one trial, in process.
struct ClosedLoopResult {
  double final_lambda_min = 0.0;  ///< min_j lambda_min(I_j(T)) (eq. 11)
  double rmse = 0.0;              ///< sqrt(mean_j |x̂_j(T) - x_j|²) [m]
  double nees = 0.0;     ///< mean_j e_jᵀ I_j(T) e_j, e_j = x̂_j(T) - x_j (2 when consistent)
  int nees_over_95 = 0;  ///< targets with e_jᵀ I_j e_j > 5.991 (χ²₂ 95 %)
  double planning_seconds = 0.0;  ///< sum of the record's plan.seconds
};

struct TrialResult {
  int trial = 0;
  std::vector<OneShotResult> one_shot;  ///< per method, table1_methods order
  std::vector<ClosedLoopResult> closed;
};

/// Table II: 1 robot, 1 target, N = 2, EETS N_ω = 3 against N_ω = 129, one shot.
struct Table2Result {
  int trial = 0;
  OneShotResult coarse, fine;
};

/// One Fig. 1 run: the default scenario's priors rotated by `rotation`.
struct Fig1Run {
  double rotation = 0.0;  ///< [rad]
  Scenario scenario;
  std::vector<RecordLine> record;
};

/// A trial and method rerun over DDS with `vantage run`.
struct DistributedRun {
  int trial = 0;
  std::size_t method = 0;
  int domain = 0;
  bool identical = false;
  std::string problem;  ///< why not identical (empty when identical)
};

struct CompareResult {
  CompareOptions options;
  std::vector<CompareMethod> methods;
  std::vector<TrialResult> trials;
  std::vector<Table2Result> table2;
  std::vector<Fig1Run> fig1;
  std::vector<DistributedRun> distributed;
  /// Trial options.plot_trial and its in-process records, per method.
  Scenario plot_trial_scenario;
  std::vector<std::vector<RecordLine>> plot_trial_records;
  /// Violations of the exact one-shot properties (docs/results.md), one message each.
  std::vector<std::string> violations;
  double wall_seconds = 0.0;
};

/// One trial, every method: the k = 0 plan and the whole mission in process. With
/// `records`, each method's record is appended to it.
[[nodiscard]] TrialResult evaluate_trial(const Scenario& trial, int index,
                                         const std::vector<CompareMethod>& methods,
                                         std::vector<std::vector<RecordLine>>* records = nullptr);

/// Generates the trials (writing DIR/trials/NNN.yaml), runs every experiment, checks the
/// exact properties and, with options.distributed, the DDS runs. Writes nothing else.
/// Progress goes to `progress` (when options.progress). Throws std::invalid_argument on bad
/// options, std::runtime_error when a run fails.
[[nodiscard]] CompareResult run_compare(const CompareOptions& options, std::ostream& progress);

/// Writes DIR/trials.csv, DIR/table2.csv, DIR/report.md and the SVG figures. Returns the
/// paths written.
std::vector<std::string> write_compare_outputs(const CompareResult& result);

/// The short summary `vantage compare` prints on stdout.
void print_compare_summary(std::ostream& out, const CompareResult& result);

/// The flags of `vantage compare` as typed (strings not yet parsed).
struct CompareFlags {
  int trials = 200;
  std::uint64_t seed = 1;
  int robots = 2, targets = 2, steps = 80;
  std::optional<int> jobs;  ///< default: the number of cores
  int distributed = 0;
  std::string out = "out/compare";
  std::string layout = "spread";  ///< one layout or several, comma-separated
  std::optional<double> area, bearing_sigma, prior_scale;  ///< override the layout's
  bool heterogeneous = false;
  std::vector<std::string> objectives;
  int plot_trial = 0;
  int domain_base = 100;
  bool quiet = false;
};

/// The command: parses the flags (std::invalid_argument naming a bad one), runs, writes the
/// outputs, prints the summary. Returns 0, or 1 when an exact property was violated or a
/// DDS record differed.
int run_compare_command(const CompareFlags& flags);

/// The number of exact property violations and DDS differences: nonzero means exit 1.
[[nodiscard]] int compare_failures(const CompareResult& result);

/// Several layouts side by side (`--layout spread,paper`): each layout's Table I summary
/// beside the paper's, with which layout matches it and how closely (docs/results.md,
/// "Beside the paper"). Markdown, written to DIR/layouts.md.
[[nodiscard]] std::string layouts_report(const std::vector<CompareResult>& results);
/// The same, short, for stdout.
void print_layouts_summary(std::ostream& out, const std::vector<CompareResult>& results);

}  // namespace vantage::cli
