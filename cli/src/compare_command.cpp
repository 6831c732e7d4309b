// `vantage compare`: running the experiments (docs/results.md). The outputs (CSV, report,
// figures) are written by compare_report.cpp.

#include "vantage/cli/compare_command.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <numbers>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "vantage/cli/check_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/estimation/filter.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/io/scenario_writer.hpp"

extern char** environ;

namespace vantage::cli {

// ------------------------------------------------------------------------------ methods

bool at_turn_rate_bound(double omega, double max_turn_rate) {
  return std::fabs(omega) >= max_turn_rate * (1.0 - 1e-9);
}

std::string CompareMethod::flags() const {
  std::string out;
  auto add = [&](const std::string& flag) { out += (out.empty() ? "" : " ") + flag; };
  if (mode != PlanningMode::centralised) add("--mode " + std::string(to_string(mode)));
  if (method != PlanningMethod::eets) add("--method " + std::string(to_string(method)));
  if (turn_rate_options != 3) add("--options " + std::to_string(turn_rate_options));
  if (objective != ObjectiveKind::min_eig) add("--objective " + std::string(to_string(objective)));
  return out;
}

Scenario CompareMethod::applied_to(Scenario scenario) const {
  scenario.planner.mode = mode;
  scenario.planner.method = method;
  scenario.planner.turn_rate_options = turn_rate_options;
  scenario.planner.objective = objective;
  return scenario;
}

std::vector<CompareMethod> table1_methods(const std::vector<ObjectiveKind>& extra_objectives) {
  using M = PlanningMethod;
  std::vector<CompareMethod> out{
      {"eets3", "EETS N_ω = 3", PlanningMode::centralised, M::eets, 3, ObjectiveKind::min_eig},
      {"eets3+sqp", "EETS (N_ω = 3) + SQP", PlanningMode::centralised, M::eets_sqp, 3,
       ObjectiveKind::min_eig},
      {"eets9", "EETS N_ω = 9", PlanningMode::centralised, M::eets, 9, ObjectiveKind::min_eig},
      {"dec-eets3", "EETS (N_ω = 3) decentralised", PlanningMode::decentralised, M::eets, 3,
       ObjectiveKind::min_eig},
      // Past the paper: the robots negotiate in turn (docs/model.md §6, "Coordinated").
      {"coord-eets3", "EETS (N_ω = 3) coordinated", PlanningMode::coordinated, M::eets, 3,
       ObjectiveKind::min_eig},
  };
  for (const ObjectiveKind objective : extra_objectives) {
    if (objective == ObjectiveKind::min_eig) continue;
    const std::string name = to_string(objective);
    bool seen = false;
    for (const auto& m : out) seen = seen || m.objective == objective;
    if (!seen)
      out.push_back({"eets3-" + name, "EETS N_ω = 3, objective " + name, PlanningMode::centralised,
                     M::eets, 3, objective});
  }
  return out;
}

Status CompareOptions::validate() const {
  if (trials < 1)
    return Status::invalid_input("--trials must be >= 1, got " + std::to_string(trials));
  if (jobs < 1) return Status::invalid_input("--jobs must be >= 1, got " + std::to_string(jobs));
  if (distributed < 0 || distributed > trials)
    return Status::invalid_input("--distributed must be in 0 .. --trials (" +
                                 std::to_string(trials) + "), got " + std::to_string(distributed));
  if (plot_trial < 0 || plot_trial >= trials)
    return Status::invalid_input("--plot-trial must be in 0 .. " + std::to_string(trials - 1) +
                                 ", got " + std::to_string(plot_trial));
  if (const Status why = trial.validate(); !why.ok())
    return Status::invalid_input("trial generator: " + why.message());
  if (distributed > 0) {
    const int runs = distributed * static_cast<int>(table1_methods(extra_objectives).size());
    if (domain_base < 0 || domain_base + runs - 1 > 232)
      return Status::invalid_input("--domain-base: the " + std::to_string(runs) +
                                   " DDS runs need domains " + std::to_string(domain_base) +
                                   " .. " + std::to_string(domain_base + runs - 1) +
                                   ", which must lie within 0 .. 232");
    if (vantage_executable.empty() || !std::filesystem::exists(vantage_executable))
      return Status::invalid_input("--distributed: cannot find the vantage executable '" +
                                   vantage_executable.string() + "'");
  }
  return {};
}

namespace {

// ------------------------------------------------------------------------------ progress

/// A progress display on a stream: redrawn in place on a terminal, otherwise one line per
/// tenth of the work (a log file stays short). Thread-safe `advance`.
class Progress {
 public:
  Progress(std::ostream& out, bool enabled, bool redraw)
      : out_(out), enabled_(enabled), redraw_(redraw) {}

  void begin(const std::string& phase, int total) {
    phase_ = phase;
    total_ = total;
    done_ = 0;
    last_tenth_ = 0;
    start_ = std::chrono::steady_clock::now();
    draw(true);
  }
  void advance() {
    ++done_;
    draw(false);
  }
  void end() {
    std::lock_guard lock(mutex_);
    if (enabled_ && redraw_) out_ << "\n" << std::flush;
  }

 private:
  void draw(bool first) {
    if (!enabled_) return;
    std::lock_guard lock(mutex_);
    const int done = done_.load();
    std::ostringstream elapsed;
    elapsed << std::fixed;
    elapsed.precision(1);
    elapsed << std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count()
            << " s";
    if (redraw_) {
      constexpr int width = 30;
      const int filled = total_ > 0 ? done * width / total_ : width;
      out_ << "\r  " << phase_ << " [" << std::string(static_cast<std::size_t>(filled), '#')
           << std::string(static_cast<std::size_t>(width - filled), '-') << "] " << done << "/"
           << total_ << "  " << elapsed.str() << "   " << std::flush;
      return;
    }
    const int tenth = total_ > 0 ? done * 10 / total_ : 10;
    if (first || tenth > last_tenth_) {
      last_tenth_ = tenth;
      out_ << "  " << phase_ << ": " << done << "/" << total_ << ", " << elapsed.str() << "\n"
           << std::flush;
    }
  }

  std::ostream& out_;
  bool enabled_, redraw_;
  std::mutex mutex_;
  std::string phase_;
  int total_ = 0;
  std::atomic<int> done_{0};
  int last_tenth_ = 0;
  std::chrono::steady_clock::time_point start_;
};

/// Runs body(0 .. count-1) on `jobs` threads; the first exception stops the others and is
/// rethrown.
void parallel_for(int count, int jobs, Progress& progress, const std::function<void(int)>& body) {
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (int i = next++; i < count && !failed; i = next++) {
      try {
        body(i);
        progress.advance();
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::min(jobs, count); ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

// ------------------------------------------------------------------------------ one shot

std::vector<Pose> initial_poses(const Scenario& s) {
  std::vector<Pose> poses;
  for (const auto& r : s.robots) poses.push_back(r.pose);
  return poses;
}

/// Counts the plan's turn rates at the bound (OneShotResult::controls_at_bound).
void count_turn_rates(const PlanningProblem& problem, const PlanResult& plan, OneShotResult& out) {
  for (std::size_t r = 0; r < plan.robots.size(); ++r) {
    const double bound = problem.robots[r].spec.max_turn_rate;
    const auto& controls = plan.robots[r].controls;
    for (std::size_t s = 0; s < controls.size(); ++s) {
      const bool at = at_turn_rate_bound(controls[s], bound);
      ++out.controls;
      out.controls_at_bound += at ? 1 : 0;
      if (s == 0) out.first_at_bound += at ? 1 : 0;
    }
  }
}

OneShotResult one_shot(const Scenario& s) {
  const PlanningProblem problem = make_problem(s, initial_poses(s), initial_state(s));
  if (const Status why = problem.validate(); !why.ok())
    throw std::invalid_argument(s.name + ": " + why.message());
  const auto planner =
      make_planner(s.planner.mode, s.planner.method, s.planner.coordination_rounds);
  // The fastest of three solves: one solve of a few microseconds is mostly timer noise.
  PlanResult result = planner->plan(problem, Deadline::none());
  double seconds = result.seconds;
  for (int repeat = 0; repeat < 2; ++repeat)
    seconds = std::min(seconds, planner->plan(problem, Deadline::none()).seconds);
  if (!result.ok()) throw std::runtime_error(s.name + ": " + result.message);
  OneShotResult out;
  out.objective = result.objective;
  out.seconds = seconds;
  out.status = result.status;
  out.feasible = evaluate_plan(problem, result.sequences()).feasible();
  count_turn_rates(problem, result, out);
  if (s.planner.objective == ObjectiveKind::min_eig) {
    out.information = result.objective;
  } else {
    PlanningProblem by_min_eig = problem;
    by_min_eig.objective = ObjectiveKind::min_eig;
    out.information = evaluate_plan(by_min_eig, result.sequences()).objective;
  }
  return out;
}

// ------------------------------------------------------------------------------ closed loop

ClosedLoopResult closed_loop_metrics(const std::vector<RecordLine>& record) {
  if (record.empty()) throw std::runtime_error("empty record");
  ClosedLoopResult out;
  const auto& targets = record.back().targets;
  out.final_lambda_min = std::numeric_limits<double>::infinity();
  double squared = 0.0, nees = 0.0;
  for (const auto& t : targets) {
    out.final_lambda_min = std::min(out.final_lambda_min, min_eigenvalue(t));
    const Eigen::Vector2d e = t.estimate - t.truth;
    squared += e.squaredNorm();
    const double q = e.x() * (t.information[0] * e.x() + t.information[1] * e.y()) +
                     e.y() * (t.information[1] * e.x() + t.information[2] * e.y());
    nees += q;
    if (q > 5.991464547107979) ++out.nees_over_95;
  }
  const double m = static_cast<double>(targets.size());
  out.rmse = std::sqrt(squared / m);
  out.nees = nees / m;
  for (const auto& line : record)
    if (line.plan) out.planning_seconds += line.plan->seconds;
  return out;
}

/// Trial `index`, at the edge: one that cannot be generated (robots or targets that cannot be
/// placed) refuses the comparison, exit 2; a generated trial the checks refuse is a bug, exit 1.
Scenario trial_scenario(const TrialOptions& options, std::uint64_t seed, int index) {
  Expected<Scenario> trial = generate_trial(options, seed, index);
  if (trial.ok()) return std::move(trial).value();
  if (trial.status().code() == StatusCode::invalid_input)
    throw std::invalid_argument(trial.status().message());
  throw std::runtime_error(trial.status().message());
}

// ------------------------------------------------------------------------------ files

void make_directories(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory " + dir.string() + ": " + ec.message());
}

std::string trial_comment(const CompareOptions& o, const std::string& what,
                          const std::string& file) {
  std::ostringstream c;
  c << what << " of `vantage compare --seed " << o.seed << "` (docs/results.md).\n"
    << "Generated: " << o.trial.robots << " robots, " << o.trial.targets << " targets, layout "
    << to_string(o.trial.layout) << (o.heterogeneous ? ", heterogeneous robots" : "") << ".\n"
    << "Rerun a row of the comparison (flags: none = EETS N_omega = 3; --method eets+sqp;\n"
    << "--options 9; --mode decentralised):\n"
    << "  vantage plan --scenario " << file << " [flags]    (one shot, k = 0)\n"
    << "  vantage sim  --scenario " << file << " [flags]    (closed loop, in process)\n"
    << "  vantage run  --scenario " << file << " [--mode M] [--method M]   (over DDS)";
  return c.str();
}

// ------------------------------------------------------------------------------ DDS runs

/// `vantage run --scenario F --domain D --out DIR --quiet`, output to DIR/run.log. Returns
/// the exit status (or a negative number when it did not exit normally).
int run_vantage(const std::filesystem::path& vantage, const std::filesystem::path& scenario,
                int domain, const std::filesystem::path& dir) {
  const std::string log = (dir / "run.log").string();
  std::vector<std::string> args{vantage.string(),  "run",        "--scenario",
                                scenario.string(), "--domain",   std::to_string(domain),
                                "--out",           dir.string(), "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The last lines of a log, for an error message.
std::string tail(const std::filesystem::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i)
    out += "\n    " + all[i];
  return out;
}

}  // namespace

// ------------------------------------------------------------------------------ the run

TrialResult evaluate_trial(const Scenario& trial, int index,
                           const std::vector<CompareMethod>& methods,
                           std::vector<std::vector<RecordLine>>* records) {
  TrialResult row;
  row.trial = index;
  for (const auto& method : methods) {
    const Scenario scenario = method.applied_to(trial);
    row.one_shot.push_back(one_shot(scenario));
    auto record = simulate(scenario);
    row.closed.push_back(closed_loop_metrics(record));
    if (records) records->push_back(std::move(record));
  }
  return row;
}

CompareResult run_compare(const CompareOptions& options, std::ostream& progress_stream) {
  if (const Status why = options.validate(); !why.ok()) throw std::invalid_argument(why.message());
  const auto start = std::chrono::steady_clock::now();
  CompareResult result;
  result.options = options;
  result.methods = table1_methods(options.extra_objectives);
  const std::size_t methods = result.methods.size();
  TrialOptions trial_options = options.heterogeneous ? heterogeneous(options.trial) : options.trial;
  const auto& out = options.out;
  make_directories(out / "trials");
  Progress progress(progress_stream, options.progress, options.progress_bar);

  // Table I, one shot and closed loop, per trial.
  result.trials.resize(static_cast<std::size_t>(options.trials));
  std::vector<std::vector<std::vector<RecordLine>>> kept(static_cast<std::size_t>(options.trials));
  progress.begin("trials (one shot + closed loop, " + std::to_string(methods) + " methods)",
                 options.trials);
  parallel_for(options.trials, options.jobs, progress, [&](int i) {
    const Scenario trial = trial_scenario(trial_options, options.seed, i);
    const std::string file = (out / "trials" / (trial_number(i) + ".yaml")).string();
    write_scenario(trial, file, trial_comment(options, "Trial " + std::to_string(i), file));
    const bool keep = i == options.plot_trial || i < options.distributed;
    result.trials[static_cast<std::size_t>(i)] = evaluate_trial(
        trial, i, result.methods, keep ? &kept[static_cast<std::size_t>(i)] : nullptr);
  });
  progress.end();
  result.plot_trial_scenario = trial_scenario(trial_options, options.seed, options.plot_trial);
  result.plot_trial_records = kept[static_cast<std::size_t>(options.plot_trial)];

  // Table II: 1 robot, 1 target, N = 2; N_omega = 3 against 129.
  TrialOptions table2_options = trial_options;
  table2_options.robots = 1;
  table2_options.targets = 1;
  table2_options.lookahead = 2;
  make_directories(out / "table2");
  result.table2.resize(static_cast<std::size_t>(options.trials));
  progress.begin("Table II (1 robot, 1 target, N = 2, N_ω = 3 and 129)", options.trials);
  parallel_for(options.trials, options.jobs, progress, [&](int i) {
    Scenario trial = trial_scenario(table2_options, options.seed, i);
    const std::string file = (out / "table2" / (trial_number(i) + ".yaml")).string();
    write_scenario(trial, file,
                   trial_comment(options, "Table II trial " + std::to_string(i), file) +
                       "\nTable II compares the file (N_omega = 3) with --options 129.");
    Table2Result& row = result.table2[static_cast<std::size_t>(i)];
    row.trial = i;
    row.coarse = one_shot(trial);
    trial.planner.turn_rate_options = 129;
    row.fine = one_shot(trial);
  });
  progress.end();

  // Fig. 1: the default scenario's priors rotated three ways, T = 10.
  make_directories(out / "fig1");
  for (int r = 0; r < 3; ++r) {
    Fig1Run run;
    run.rotation = r * std::numbers::pi / 3.0;
    run.scenario = paper_default_scenario(10);
    run.scenario.name = "fig1-rotation-" + std::to_string(r * 60);
    for (auto& t : run.scenario.targets)
      t.information = rotated_information(t.information, run.rotation);
    const std::string file = (out / "fig1" / (run.scenario.name + ".yaml")).string();
    write_scenario(run.scenario, file,
                   "Fig. 1 experiment of `vantage compare` (docs/results.md): "
                   "scenarios/default.yaml with T = 10\n"
                   "and both prior information matrices rotated by " +
                       std::to_string(r * 60) +
                       " degrees (same eigenvalues).\n  vantage sim --scenario " + file);
    run.record = simulate(run.scenario);
    result.fig1.push_back(std::move(run));
  }

  // The exact one-shot properties (docs/results.md, "Exact properties").
  auto index_of = [&](const std::string& key) {
    for (std::size_t m = 0; m < methods; ++m)
      if (result.methods[m].key == key) return m;
    throw std::logic_error("no method " + key);
  };
  const std::size_t base = index_of("eets3"), sqp = index_of("eets3+sqp"), fine = index_of("eets9"),
                    dec = index_of("dec-eets3"), coord = index_of("coord-eets3");
  auto violated = [&](int trial, const std::string& what, double a, double b) {
    std::ostringstream m;
    m.precision(17);
    m << "trial " << trial << ": " << what << " (" << a << " against " << b << ")";
    result.violations.push_back(m.str());
  };
  for (const auto& row : result.trials) {
    const auto& o = row.one_shot;
    if (!(o[sqp].information >= o[base].information))
      violated(row.trial, "EETS(3) + SQP < EETS N_ω = 3", o[sqp].information, o[base].information);
    if (!(o[base].information >= o[dec].information))
      violated(row.trial, "centralised EETS(3) < decentralised EETS(3)", o[base].information,
               o[dec].information);
    if (!(o[coord].information >= o[dec].information))
      violated(row.trial, "coordinated EETS(3) < decentralised EETS(3)", o[coord].information,
               o[dec].information);
    if (!(o[base].information >= o[coord].information))
      violated(row.trial, "centralised EETS(3) < coordinated EETS(3)", o[base].information,
               o[coord].information);
    if (o[base].feasible && !(o[fine].information >= o[base].information))
      violated(row.trial, "EETS N_ω = 9 < EETS N_ω = 3 with a feasible N_ω = 3 plan",
               o[fine].information, o[base].information);
  }
  for (const auto& row : result.table2)
    if (row.coarse.feasible && !(row.fine.information >= row.coarse.information))
      violated(row.trial, "Table II: EETS N_ω = 129 < N_ω = 3 with a feasible N_ω = 3 plan",
               row.fine.information, row.coarse.information);

  // The first K2 trials over DDS, every method, each run on its own domain.
  if (options.distributed > 0) {
    make_directories(out / "distributed");
    const int runs = options.distributed * static_cast<int>(methods);
    result.distributed.resize(static_cast<std::size_t>(runs));
    progress.begin("over DDS (vantage run, " + std::to_string(runs) + " runs)", runs);
    parallel_for(runs, options.jobs, progress, [&](int r) {
      DistributedRun& run = result.distributed[static_cast<std::size_t>(r)];
      run.trial = r / static_cast<int>(methods);
      run.method = static_cast<std::size_t>(r) % methods;
      run.domain = options.domain_base + r;
      const CompareMethod& method = result.methods[run.method];
      const auto dir = out / "distributed" / (trial_number(run.trial) + "-" + method.key);
      make_directories(dir);
      const Scenario scenario =
          method.applied_to(trial_scenario(trial_options, options.seed, run.trial));
      write_scenario(scenario, (dir / "scenario.yaml").string(),
                     "Trial " + std::to_string(run.trial) + ", method " + method.key +
                         ", run over DDS on domain " + std::to_string(run.domain) +
                         " by `vantage compare --distributed`.");
      const int rc =
          run_vantage(options.vantage_executable, dir / "scenario.yaml", run.domain, dir);
      if (rc != 0) {
        run.problem = "vantage run exited with " + std::to_string(rc) + "; last lines of " +
                      (dir / "run.log").string() + ":" + tail(dir / "run.log", 8);
        return;
      }
      const auto& in_process = kept[static_cast<std::size_t>(run.trial)][run.method];
      run.problem = record_difference(read_record((dir / "run.jsonl").string()), in_process);
      run.identical = run.problem.empty();
    });
    progress.end();
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace {

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ',')) out.push_back(item);
  if (out.empty()) out.push_back(text);
  return out;
}

/// The flags of one layout's run: its defaults (with_layout), then the overrides.
CompareOptions layout_options(const CompareFlags& flags, StartLayout layout,
                              const std::filesystem::path& out) {
  CompareOptions o;
  o.trials = flags.trials;
  o.seed = flags.seed;
  o.trial.robots = flags.robots;
  o.trial.targets = flags.targets;
  o.trial.steps = flags.steps;
  o.trial = with_layout(o.trial, layout);
  if (flags.area) o.trial.area = *flags.area;
  if (flags.bearing_sigma) o.trial.bearing_sigma = {*flags.bearing_sigma, *flags.bearing_sigma};
  if (flags.prior_scale) o.trial.prior_scale = *flags.prior_scale;
  o.heterogeneous = flags.heterogeneous;
  for (const auto& name : flags.objectives) {
    const Expected<ObjectiveKind> objective = parse_objective(name);
    if (!objective.ok())
      throw std::invalid_argument(
          "--objectives: expected logdet or trace_cov (comma-separated), got '" + name + "'");
    o.extra_objectives.push_back(objective.value());
  }
  o.jobs = flags.jobs.value_or(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  o.distributed = flags.distributed;
  o.domain_base = flags.domain_base;
  o.plot_trial = flags.plot_trial;
  o.out = out;
  o.progress = !flags.quiet;
  o.progress_bar = isatty(STDERR_FILENO) != 0;
  std::error_code ec;
  o.vantage_executable = std::filesystem::read_symlink("/proc/self/exe", ec);
  // The command that reproduces this run, every setting spelt out (quoted in the report).
  std::ostringstream command;
  command.precision(17);
  command << "vantage compare --trials " << o.trials << " --seed " << o.seed << " --robots "
          << o.trial.robots << " --targets " << o.trial.targets << " --steps " << o.trial.steps
          << " --layout " << to_string(o.trial.layout);
  if (flags.area) command << " --area " << *flags.area;
  if (flags.bearing_sigma) command << " --bearing-sigma " << *flags.bearing_sigma;
  if (flags.prior_scale) command << " --prior-scale " << *flags.prior_scale;
  if (o.heterogeneous) command << " --heterogeneous";
  if (!flags.objectives.empty()) {
    command << " --objectives ";
    for (std::size_t i = 0; i < flags.objectives.size(); ++i)
      command << (i ? "," : "") << flags.objectives[i];
  }
  command << " --jobs " << o.jobs;
  if (o.distributed > 0)
    command << " --distributed " << o.distributed << " --domain-base " << o.domain_base;
  if (o.plot_trial != 0) command << " --plot-trial " << o.plot_trial;
  command << " --out " << o.out.string();
  o.command_line = command.str();
  return o;
}

}  // namespace

int run_compare_command(const CompareFlags& flags) {
  std::vector<StartLayout> layouts;
  for (const auto& name : split_commas(flags.layout)) {
    const Expected<StartLayout> parsed = parse_layout(name);
    if (!parsed.ok())
      throw std::invalid_argument(
          "--layout: expected spread, together or paper (comma-separated), got '" + name + "'");
    const StartLayout layout = parsed.value();
    for (const StartLayout seen : layouts)
      if (seen == layout) throw std::invalid_argument("--layout: '" + name + "' given twice");
    layouts.push_back(layout);
  }
  if (flags.heterogeneous && flags.bearing_sigma)
    throw std::invalid_argument(
        "--bearing-sigma: --heterogeneous draws every robot's bearing sigma; give one or the "
        "other");
  if (flags.distributed > 0 && layouts.size() > 1)
    throw std::invalid_argument(
        "--distributed: one layout at a time (their runs would share domains)");
  // One layout: its outputs in DIR, as always; several: each in DIR/<layout>/, and
  // DIR/layouts.md beside the paper.
  std::vector<CompareOptions> runs;
  for (const StartLayout layout : layouts) {
    const std::filesystem::path out = layouts.size() == 1
                                          ? std::filesystem::path(flags.out)
                                          : std::filesystem::path(flags.out) / to_string(layout);
    runs.push_back(layout_options(flags, layout, out));
    if (const Status why = runs.back().validate(); !why.ok())
      throw std::invalid_argument(why.message());
  }
  std::vector<CompareResult> results;
  int failures = 0;
  for (const auto& o : runs) {
    results.push_back(run_compare(o, std::cerr));
    (void)write_compare_outputs(results.back());
    print_compare_summary(std::cout, results.back());
    failures += compare_failures(results.back());
  }
  if (results.size() > 1) {
    const std::filesystem::path path = std::filesystem::path(flags.out) / "layouts.md";
    std::ofstream md(path, std::ios::binary | std::ios::trunc);
    md << layouts_report(results);
    md.close();
    if (!md) throw std::runtime_error(path.string() + ": write failed");
    print_layouts_summary(std::cout, results);
    std::cout << "  beside the paper: " << path.string() << "\n";
  }
  return failures == 0 ? 0 : 1;
}

int compare_failures(const CompareResult& result) {
  int failures = static_cast<int>(result.violations.size());
  for (const auto& run : result.distributed)
    if (!run.identical) ++failures;
  return failures;
}

}  // namespace vantage::cli
