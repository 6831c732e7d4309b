// vantage: the command users type. Thin: parse flags, call the subcommand library, map
// errors to log lines and exit codes (vantage/app/command_line.hpp, docs/failures.md).
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <optional>

#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/cli/certs_command.hpp"
#include "vantage/cli/check_command.hpp"
#include "vantage/cli/compare_command.hpp"
#include "vantage/cli/export_command.hpp"
#include "vantage/cli/plan_command.hpp"
#include "vantage/cli/run_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/io/output_error.hpp"
#include "vantage/io/record.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/planning/search_size.hpp"
#include "vantage/protocol/messages.hpp"
#include "vantage/protocol/run_id.hpp"
#include "vantage/world/run_output.hpp"

namespace {

void add_planner_overrides(CLI::App* cmd, vantage::cli::PlannerOverrides& o) {
  cmd->add_option("--mode", o.mode,
                  "centralised | decentralised | coordinated (overrides the scenario)");
  cmd->add_option("--method", o.method, "eets | eets+sqp");
  cmd->add_option("--options", o.turn_rate_options, "Turn-rate options per step (N_omega)");
  cmd->add_option("--lookahead", o.lookahead, "Prediction steps (N)");
  cmd->add_option("--objective", o.objective, vantage::objective_names(" | "));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Vantage: trajectory planning for multiple robots in bearing-only target localisation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "vantage 0.1.0");
  // One threshold, whichever command sets it (only one command runs).
  vantage::LogLevel log_level = vantage::LogLevel::info;

  vantage::cli::PlannerOverrides plan_overrides;
  std::string plan_scenario;
  std::optional<double> plan_deadline;
  auto* plan =
      app.add_subcommand("plan", "Plan once at k = 0 of a scenario (no DDS); JSON on stdout");
  plan->add_option("--scenario", plan_scenario, "Scenario file (YAML or JSON)")->required();
  add_planner_overrides(plan, plan_overrides);
  plan->add_option(
      "--deadline", plan_deadline,
      "Stop the search after this many seconds (needed when the exact search is too large, "
      "docs/model.md section 6)");
  vantage::PlanningOptions plan_planning;
  plan->add_option("--threads", plan_planning.threads, vantage::cli::SearchFlagTexts::threads)
      ->check(CLI::Range(1, vantage::PlanningOptions::kMaxThreads))
      ->capture_default_str();
  plan->add_option("--node-budget", plan_planning.node_budget,
                   vantage::cli::SearchFlagTexts::node_budget)
      ->check(CLI::PositiveNumber);
  vantage::app::add_log_level_option(*plan, log_level);

  vantage::cli::PlannerOverrides sim_overrides;
  std::string sim_scenario;
  std::string sim_out = "out/sim";
  bool sim_quiet = false, sim_no_mcap = false;
  auto* sim =
      app.add_subcommand("sim", "Run a whole mission in-process (no DDS): the reference run");
  sim->add_option("--scenario", sim_scenario, "Scenario file (YAML or JSON)")->required();
  sim->add_option("--out", sim_out, "Output directory for run.jsonl, run.mcap and plot.svg")
      ->capture_default_str();
  sim->add_flag("--quiet", sim_quiet, "No progress line per step");
  sim->add_flag("--no-mcap", sim_no_mcap, "Write no run.mcap (docs/view.md)");
  add_planner_overrides(sim, sim_overrides);
  vantage::app::add_log_level_option(*sim, log_level);

  vantage::cli::RunFlags run_flags;
  auto* run = app.add_subcommand("run",
                                 "Run a mission distributed: world, planner and one agent process "
                                 "per robot over DDS (localhost)");
  run->add_option("--scenario", run_flags.scenario, "Scenario file (YAML or JSON)")->required();
  run->add_option("--mode", run_flags.mode,
                  "centralised | decentralised | coordinated (overrides the scenario)");
  run->add_option("--method", run_flags.method, "eets | eets+sqp (overrides the scenario)");
  run->add_option("--out", run_flags.out, "Output directory for run.jsonl, run.mcap and plot.svg")
      ->capture_default_str();
  run->add_flag("--no-mcap", run_flags.no_mcap, "Write no run.mcap (docs/view.md)");
  std::string run_view;
  auto* run_view_option = run->add_option("--view", run_view,
                                          "Serve the run live to Foxglove/Lichtblick (Foxglove "
                                          "WebSocket) on PORT (default 8765)")
                              ->expected(0, 1)
                              ->type_name("[PORT]");
  run->add_option("--view-address", run_flags.view_address, "Address the live view listens on")
      ->capture_default_str();
  run->add_option("--view-wait", run_flags.view_wait,
                  "Start the mission only once this many live-view clients subscribed (up to the "
                  "startup timeout)");
  run->add_option(
      "--view-queue", run_flags.view_queue,
      "Bytes a live-view client may have waiting before its messages are dropped (default 4 MiB)");
  run->add_option("--domain", run_flags.domain,
                  "DDS domain id 0.." + std::to_string(vantage::kMaxDomainId) +
                      " (default: a free one, printed)")
      ->check(CLI::Range(0, vantage::kMaxDomainId));
  run->add_option("--dds-profile", run_flags.profile,
                  "Fast DDS XML profile (default: built-in localhost-only)");
  run->add_option("--plan-budget", run_flags.plan_budget,
                  "Seconds allowed per plan (default: unlimited, exact; needed in lockstep when "
                  "the exact search is "
                  "too large, docs/model.md section 6)");
  run->add_option("--threads", run_flags.threads, vantage::cli::SearchFlagTexts::threads)
      ->check(CLI::Range(1, vantage::PlanningOptions::kMaxThreads))
      ->capture_default_str();
  run->add_option("--node-budget", run_flags.node_budget,
                  vantage::cli::SearchFlagTexts::node_budget)
      ->check(CLI::PositiveNumber);
  run->add_option("--run-id", run_flags.run_id,
                  "Run id passed to every process (default: a new one, printed); runs never mix")
      ->check([](const std::string& id) { return vantage::run_id_problem(id); });
  run->add_flag("--strict", run_flags.strict,
                "Fail the run (exit 3) when any process is lost, instead of going on without it");
  run->add_flag("--quiet", run_flags.quiet, "No progress line per step");
  run->add_flag("--ros2", run_flags.ros2,
                "The world mirrors the mission on ROS 2 topics under /vantage (poses, paths, "
                "estimates, markers)");
  run->add_option("--ros2-frame", run_flags.ros2_frame, "Frame id of the ROS 2 mirror")
      ->capture_default_str();
  run->add_flag("--no-view-feed", run_flags.no_view_feed,
                "The world publishes no view feed for vantage_view (docs/view.md)");
  run->add_flag(
      "--realtime", run_flags.realtime,
      "Pace steps by the wall clock (step_duration each) instead of lockstep, as on real robots");
  run->add_option("--allow-unfused", run_flags.allow_unfused,
                  "Bearings that reached the world but were never fused (real time) still let the "
                  "run succeed "
                  "up to this many")
      ->capture_default_str();
  vantage::app::add_log_level_option(*run, run_flags.log_level)
      ->description(
          "Log messages from this level up, on stderr, here and in every process started: trace | "
          "debug | info | "
          "warn | error | off");
  run->add_option(
         "--discovery", run_flags.discovery,
         "Fast DDS endpoint discovery of every process: static (default without --secure: a table "
         "of "
         "the run's processes, far faster under packet loss; only Vantage processes can join) or "
         "dynamic (default with --secure; lets another DDS participant, e.g. a Cyclone DDS peer, "
         "join)")
      ->check(CLI::IsMember({"static", "dynamic"}));
  auto* run_secure =
      run->add_option("--secure", run_flags.secure_dir,
                      "DDS Security on every process: certificates made (or brought up to date) "
                      "by deploy/security/make-certs.sh in DIR (default: <out>/security)")
          ->expected(0, 1)
          ->type_name("[DIR]");

  std::string check_scenario, check_record_path, check_compare;
  auto* check = app.add_subcommand(
      "check", "Replay a run record: poses vs motion model, estimates vs filter, plans vs solver");
  check->add_option("--scenario", check_scenario, "The scenario the run used")->required();
  check->add_option("--record", check_record_path, "run.jsonl to check")->required();
  check->add_option("--compare", check_compare,
                    "Another run.jsonl that must be identical (timings aside)");
  vantage::cli::PlannerOverrides check_overrides;
  add_planner_overrides(check, check_overrides);
  vantage::cli::CheckOptions check_options;
  check->add_flag("--realtime", check_options.realtime, "The record is of a --realtime run");
  vantage::app::add_log_level_option(*check, log_level);

  std::string export_scenario, export_record, export_mcap;
  auto* export_cmd = app.add_subcommand(
      "export", "Write the MCAP file of a run record (docs/view.md), for Foxglove or Lichtblick");
  export_cmd->add_option("--scenario", export_scenario, "The scenario the run used")->required();
  export_cmd
      ->add_option("--record", export_record, "run.jsonl to export (vantage check must accept it)")
      ->required();
  export_cmd->add_option("--mcap", export_mcap, "The MCAP file to write")->required();
  vantage::cli::PlannerOverrides export_overrides;
  add_planner_overrides(export_cmd, export_overrides);
  vantage::cli::CheckOptions export_options;
  export_cmd->add_flag("--realtime", export_options.realtime, "The record is of a --realtime run");
  vantage::app::add_log_level_option(*export_cmd, log_level);

  vantage::cli::CompareFlags compare_flags;
  auto* compare = app.add_subcommand("compare",
                                     "Compare planning strategies on generated trials: the paper's "
                                     "tables, closed loop, statistics");
  compare->add_option("--trials", compare_flags.trials, "Number of trials (K)")
      ->capture_default_str();
  compare->add_option("--seed", compare_flags.seed, "Seed of the trial generator")
      ->capture_default_str();
  compare->add_option("--robots", compare_flags.robots, "Robots per trial (n)")
      ->capture_default_str();
  compare->add_option("--targets", compare_flags.targets, "Targets per trial (m)")
      ->capture_default_str();
  compare->add_option("--steps", compare_flags.steps, "Closed-loop mission length (T)")
      ->capture_default_str();
  compare->add_option("--jobs", compare_flags.jobs,
                      "Trials in parallel (default: the number of cores)");
  compare->add_option(
      "--distributed", compare_flags.distributed,
      "Also run the first K2 trials over DDS (vantage run) and require identical records");
  compare
      ->add_option("--domain-base", compare_flags.domain_base,
                   "First DDS domain of the --distributed runs")
      ->capture_default_str();
  compare->add_option("--out", compare_flags.out, "Output directory")->capture_default_str();
  compare
      ->add_option(
          "--layout", compare_flags.layout,
          "Trial layout: spread | together | paper, or several comma-separated (spread,paper)")
      ->capture_default_str();
  compare->add_option("--area", compare_flags.area,
                      "Targets in [A/4, A] x [0, A] m, robots in [-A/4, 0] x [0, A] m (layout's "
                      "default: 20, paper 10)");
  compare->add_option("--bearing-sigma", compare_flags.bearing_sigma,
                      "Every robot's bearing sigma [rad] (layout's default: 0.05, paper 0.0846)");
  compare->add_option(
      "--prior-scale", compare_flags.prior_scale,
      "The paper's prior information matrices times this (layout's default: 1, paper 0.175)");
  compare->add_flag("--heterogeneous", compare_flags.heterogeneous,
                    "Draw speeds, turn rates and sensors per robot");
  compare
      ->add_option("--objectives", compare_flags.objectives,
                   "Extra objectives to compare: logdet,trace_cov")
      ->delimiter(',');
  compare
      ->add_option("--plot-trial", compare_flags.plot_trial,
                   "Trial of the lambda_min-against-step figure")
      ->capture_default_str();
  compare->add_flag("--quiet", compare_flags.quiet, "No progress on stderr");
  vantage::app::add_log_level_option(*compare, log_level);

  std::string certs_scenario, certs_mode, certs_dir = "security";
  bool certs_list = false;
  auto* certs = app.add_subcommand("certs",
                                   "Make the DDS Security certificates of a scenario (CA, one "
                                   "identity per process, permissions)");
  certs->add_option("--scenario", certs_scenario, "Scenario file (YAML or JSON)")->required();
  certs->add_option("--mode", certs_mode,
                    "centralised | decentralised | coordinated (overrides the scenario)");
  certs->add_option("--dir", certs_dir, "Directory of the certificates")->capture_default_str();
  certs->add_flag("--list", certs_list,
                  "Only list the identities and the files each process needs");
  vantage::app::add_log_level_option(*certs, log_level);

  if (const auto exit = vantage::app::parse_command_line(app, argc, argv)) return *exit;
  run_flags.secure = run_secure->count() > 0;
  if (run_view_option->count() > 0) {
    try {
      run_flags.view_port = run_view.empty() ? 8765 : std::stoi(run_view);
    } catch (const std::exception&) {
      std::cerr << "--view: '" << run_view << "' is not a port\n";
      return vantage::app::exit_code::bad_input;
    }
  }
  vantage::app::setup_logging("vantage", *run ? run_flags.log_level : log_level);
  const vantage::Logger log = vantage::app::logger();
  using vantage::app::exit_code::bad_input;
  using vantage::app::exit_code::failed;
  try {
    if (*plan) {
      std::cout << vantage::cli::run_plan(plan_scenario, plan_overrides, plan_deadline,
                                          plan_planning)
                << "\n";
      return vantage::app::exit_code::ok;
    }
    if (*run) return vantage::cli::run_distributed(run_flags);
    if (*certs) {
      vantage::Scenario scenario = vantage::load_scenario(certs_scenario);
      vantage::cli::PlannerOverrides overrides;
      if (!certs_mode.empty()) overrides.mode = certs_mode;
      vantage::cli::apply_overrides(scenario, overrides);
      if (!certs_list) vantage::cli::make_certificates(scenario, certs_dir);
      vantage::cli::print_identities(std::cout, scenario, certs_dir);
      return vantage::app::exit_code::ok;
    }
    if (*compare) return vantage::cli::run_compare_command(compare_flags);
    if (*check) {
      vantage::Scenario scenario = vantage::load_scenario(check_scenario);
      vantage::cli::apply_overrides(scenario, check_overrides);
      const auto record = vantage::read_record(check_record_path);
      const auto report = vantage::cli::check_record(scenario, record, check_options);
      for (const auto& p : report.problems) std::cout << "  " << p << "\n";
      std::cout << report.summary() << "\n";
      bool same = true;
      if (!check_compare.empty()) {
        const std::string difference =
            vantage::cli::record_difference(record, vantage::read_record(check_compare));
        same = difference.empty();
        std::cout << (same ? "records identical (timings aside): "
                           : "records DIFFER (" + difference + "): ")
                  << check_record_path << " vs " << check_compare << "\n";
      }
      return report.ok() && same ? vantage::app::exit_code::ok : failed;
    }
    if (*export_cmd) {
      vantage::Scenario scenario = vantage::load_scenario(export_scenario);
      vantage::cli::apply_overrides(scenario, export_overrides);
      vantage::cli::export_mcap(scenario, export_record, export_mcap, export_options, std::cout);
      return vantage::app::exit_code::ok;
    }
    if (*sim) {
      const auto start = std::chrono::steady_clock::now();
      vantage::Scenario scenario = vantage::load_scenario(sim_scenario);
      vantage::cli::apply_overrides(scenario, sim_overrides);
      // The reference run plans exactly (a stopped search is not reproducible): no budget.
      if (const vantage::Status why = vantage::exact_search_refusal(scenario); !why.ok())
        throw std::invalid_argument("sim: " + why.message());
      const auto record = vantage::cli::simulate(scenario, log);
      if (!sim_quiet)
        for (const auto& line : record)
          std::cout << vantage::world::progress_line(scenario, line) << "\n";
      const auto outputs = vantage::world::write_outputs(scenario, record, sim_out, !sim_no_mcap);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      vantage::cli::print_summary(std::cout, scenario, record, wall, outputs);
      return vantage::app::exit_code::ok;
    }
  } catch (const vantage::OutputError& e) {
    vantage::app::log_lines(log, vantage::LogLevel::error, e.what());
    return vantage::app::exit_code::output_error;
  } catch (const vantage::ScenarioError& e) {
    vantage::app::log_lines(log, vantage::LogLevel::error, e.what());
    return bad_input;
  } catch (const std::invalid_argument& e) {
    vantage::app::log_lines(log, vantage::LogLevel::error, e.what());
    return bad_input;
  } catch (const std::exception& e) {
    vantage::app::log_lines(log, vantage::LogLevel::error, e.what());
    return failed;
  }
  return vantage::app::exit_code::ok;
}
