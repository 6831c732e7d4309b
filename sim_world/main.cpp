// vantage_world: truth, step clock and run record. Wiring only: flags -> WorldNode -> DDS
// runner; writes run.jsonl line by line (flushed) and plot.svg at the end.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "vantage/core/plot.hpp"
#include "vantage/core/scenario.hpp"
#include "vantage/runner/dds_runner.hpp"
#include "vantage/world/world_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Vantage simulated world: target truth, the lockstep step clock and the run record"};
  vantage::runner::ProcessFlags flags;
  std::string out_dir = "out";
  bool progress = false;
  double startup_timeout = 30.0, step_timeout = 60.0;
  vantage::runner::add_process_flags(app, flags);
  app.add_option("--out", out_dir, "Directory for run.jsonl and plot.svg")->capture_default_str();
  app.add_flag("--progress", progress, "Print a progress line per step on stdout");
  app.add_option("--startup-timeout", startup_timeout, "Seconds to wait for every robot to announce itself")
      ->capture_default_str();
  app.add_option("--step-timeout", step_timeout, "Seconds after which a stuck step fails the run")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::string prefix = "world";
  try {
    const vantage::Scenario scenario = vantage::runner::load_for_process(flags);
    std::filesystem::create_directories(out_dir);
    const std::string record_path = (std::filesystem::path(out_dir) / "run.jsonl").string();
    std::ofstream record_file(record_path, std::ios::trunc);
    if (!record_file) throw std::runtime_error("cannot write " + record_path);
    std::vector<vantage::RecordLine> record;
    vantage::world::WorldOptions options;
    options.mode = scenario.planner.mode;
    options.logger = [&](const std::string& m) { vantage::runner::log_line(prefix, m); };
    options.startup_timeout = std::chrono::milliseconds(static_cast<long>(startup_timeout * 1000));
    options.step_timeout = std::chrono::milliseconds(static_cast<long>(step_timeout * 1000));
    options.realtime = flags.realtime;
    options.on_record = [&](const vantage::RecordLine& line) {
      record.push_back(line);
      record_file << vantage::to_json_line(line) << "\n" << std::flush;
      if (progress) {
        double j = 1e300;
        for (const auto& t : line.targets) j = std::min(j, vantage::min_eigenvalue(t));
        std::cout << "step " << line.k << "/" << scenario.steps << "  min lambda_min " << j << "  bearings "
                  << line.observations.size() << "  robots " << line.robots.size() << std::endl;
      }
    };
    vantage::world::WorldNode node(scenario, options);
    vantage::runner::install_signal_handlers();
    auto run = vantage::runner::run_options(vantage::runner::Role::world, vantage::kWorldParticipantName, flags,
                                            scenario, prefix);
    run.linger = std::chrono::milliseconds(500);  // the final clock must reach everyone
    const int rc = vantage::runner::run_over_dds(node, run);
    record_file.close();
    if (rc == 0) vantage::write_svg_plot(scenario, record, (std::filesystem::path(out_dir) / "plot.svg").string());
    return rc;
  } catch (const std::exception& e) {
    vantage::runner::log_line(prefix, e.what());
    return 2;
  }
}
