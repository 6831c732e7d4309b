// vantage_world: truth, step clock and run record. Wiring only: flags -> WorldNode -> DDS
// runner; writes run.jsonl line by line (flushed) and plot.svg at the end (RunWriter);
// with --view, serves the lines live to Foxglove/Lichtblick (docs/view.md, "Live view"), and
// publishes them on the view feed for vantage_view (docs/view.md, "Joining a run").
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/dds/ros2_mirror.hpp"
#include "vantage/dds/view_feed.hpp"
#include "vantage/io/output_error.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/io/scenario_writer.hpp"
#include "vantage/runner/dds_runner.hpp"
#include "vantage/view/live_server.hpp"
#include "vantage/view/view_messages.hpp"
#include "vantage/world/run_output.hpp"
#include "vantage/world/world_node.hpp"

namespace {

// The world's log, also into /vantage/events of run.mcap, of the live view and of the view
// feed (warnings and errors only; docs/view.md): each line takes the notes logged since the
// line before, so all three carry the same notes with the same line.
class EventsTee : public vantage::LogSink {
 public:
  using Note = std::pair<vantage::LogLevel, std::string>;
  explicit EventsTee(vantage::Logger inner) : inner_(inner) {}
  /// The notes logged since the last call.
  std::vector<Note> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(pending_, {});
  }
  void write(vantage::LogLevel level, std::string_view message) override {
    inner_.log(level, message);
    if (level < vantage::LogLevel::warn || level >= vantage::LogLevel::off) return;
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.emplace_back(level, std::string(message));
  }

 private:
  vantage::Logger inner_;
  std::mutex mutex_;
  std::vector<Note> pending_;
};

}  // namespace

namespace {

int run_world(int argc, char** argv) {
  namespace app = vantage::app;
  namespace runner = vantage::runner;
  CLI::App cli{"Vantage simulated world: target truth, the lockstep step clock and the run record"};
  runner::ProcessFlags flags;
  std::string out_dir = "out";
  bool progress = false, strict = false, no_mcap = false, ros2 = false, no_view_feed = false;
  std::string ros2_frame = "map";
  double step_timeout = 60.0;
  std::uint64_t allow_unfused = 0;
  runner::add_process_flags(cli, flags, "Seconds to wait for every robot to announce itself");
  cli.add_option("--out", out_dir, "Directory for run.jsonl, run.mcap and plot.svg")
      ->capture_default_str();
  cli.add_flag("--no-mcap", no_mcap, "Write no run.mcap (docs/view.md)");
  std::optional<std::uint16_t> view_port;
  vantage::view::LiveServerOptions view_options;
  cli.add_option("--view", view_port,
                 "Serve the run live (Foxglove WebSocket) on this port (0: any free one)");
  cli.add_option("--view-address", view_options.address, "Address the live view listens on")
      ->capture_default_str();
  std::size_t view_wait = 0;
  cli.add_option(
         "--view-wait", view_wait,
         "Start the mission only once this many live-view clients subscribed to every channel "
         "(up to the startup timeout)")
      ->capture_default_str();
  cli.add_option("--view-queue", view_options.queue_bytes,
                 "Bytes a live-view client may have waiting before its messages are dropped")
      ->capture_default_str();
  cli.add_flag("--no-view-feed", no_view_feed,
               "Publish no view feed for vantage_view (docs/view.md, \"Joining a run\")");
  cli.add_flag("--progress", progress, "Print a progress line per step on stdout");
  cli.add_option("--step-timeout", step_timeout, "Seconds after which a stuck step fails the run")
      ->capture_default_str();
  cli.add_option("--allow-unfused", allow_unfused,
                 "Bearings that reached the world but were never fused still let the run succeed "
                 "up to this many")
      ->capture_default_str();
  cli.add_flag("--strict", strict,
               "Fail the run (exit 3) as soon as a robot or the planner is lost, instead of going "
               "on without it");
  cli.add_flag("--ros2", ros2,
               "Mirror the mission on ROS 2 topics under /vantage (poses, paths, estimates, "
               "markers; docs/ros2.md)");
  cli.add_option("--ros2-frame", ros2_frame, "Frame id of the ROS 2 mirror")->capture_default_str();
  if (const auto exit = app::parse_command_line(cli, argc, argv)) return *exit;
  app::setup_logging(vantage::kWorldParticipantName, flags.log_level);
  EventsTee events(app::logger());
  const vantage::Logger log(events);
  try {
    const vantage::Scenario scenario = runner::load_for_process(flags);
    vantage::world::RunWriter outputs(scenario, out_dir, !no_mcap);
    // The live view: the same messages as run.mcap, from the same builder (docs/view.md).
    std::optional<vantage::view::ViewMessages> view_messages;
    std::unique_ptr<vantage::view::LiveServer> view;
    if (view_port) {
      view_messages.emplace(scenario);
      std::vector<vantage::view::LiveChannel> channels;
      for (const auto& c : view_messages->channels())
        channels.push_back({c.topic, c.schema_name, c.schema});
      view_options.port = *view_port;
      view_options.logger = log;
      view = std::make_unique<vantage::view::LiveServer>(std::move(channels), view_options);
      log.info("view: live at " + vantage::view::live_view_url(view_options.address, view->port()));
      if (view_wait > 0) {
        log.info("view: waiting for " + std::to_string(view_wait) +
                 " client(s) before the mission starts");
        if (!view->wait_for_clients(view_wait, static_cast<int>(flags.startup_timeout * 1000)))
          log.warn("view: fewer than " + std::to_string(view_wait) +
                   " clients within the startup timeout: starting");
      }
    }
    vantage::world::WorldOptions options;
    options.mode = scenario.planner.mode;
    options.logger = log;
    options.startup_timeout =
        std::chrono::milliseconds(static_cast<long>(flags.startup_timeout * 1000));
    options.step_timeout = std::chrono::milliseconds(static_cast<long>(step_timeout * 1000));
    options.realtime = flags.realtime;
    options.unfused_tolerance = allow_unfused;
    std::unique_ptr<vantage::dds::ros2::MissionMirror> mirror;
    if (ros2)
      mirror = std::make_unique<vantage::dds::ros2::MissionMirror>(
          scenario,
          vantage::dds::ros2::MirrorOptions{flags.domain, flags.profile, ros2_frame, log});
    // The view feed (docs/view.md, "Joining a run"): not under --secure, whose permissions
    // grant the feed's participant no identity (vantage_view refuses --secure).
    std::unique_ptr<vantage::dds::ViewFeedWriter> feed;
    if (!no_view_feed && flags.secure.empty()) {
      feed = std::make_unique<vantage::dds::ViewFeedWriter>(
          vantage::dds::ViewFeedOptions{flags.domain, flags.profile, flags.run_id, log});
      feed->publish_scenario(vantage::format_scenario_yaml(scenario));
    }
    options.on_record = [&](const vantage::RecordLine& line) {
      const std::vector<EventsTee::Note> notes = events.take();
      for (const auto& [level, text] : notes) {
        outputs.note(level, text);
        if (view) view_messages->note(level, text);
      }
      outputs.append(line);
      if (view)
        for (const auto& m : view_messages->of_line(line))
          view->publish(m.channel, m.log_time, m.data);
      if (feed) {  // after the outputs: a viewer shows what run.mcap holds
        vantage::dds::ViewLineSample sample{flags.run_id, line.k, vantage::to_json_line(line), {}};
        for (const auto& [level, text] : notes) sample.notes.push_back({level, text});
        feed->publish_line(sample);
      }
      if (mirror) mirror->publish(line);
      if (progress) std::cout << vantage::world::progress_line(scenario, line) << std::endl;
    };
    vantage::world::WorldNode node(scenario, options);
    runner::install_signal_handlers();
    auto run =
        runner::run_options(runner::Role::world, vantage::kWorldParticipantName, flags, scenario);
    run.logger = log;  // the DDS layer's warnings (rejected samples) reach the events too
    // The final clock must reach everyone: the world waits longer for its acknowledgements.
    run.acknowledgment_timeout = std::chrono::milliseconds(500);
    if (strict) {
      std::vector<std::string> peers;
      if (scenario.planner.mode == vantage::PlanningMode::centralised)
        peers.push_back(vantage::kPlannerParticipantName);
      for (const auto& r : scenario.robots) peers.push_back(vantage::agent_participant_name(r.id));
      for (const auto& peer : peers)
        run.fatal_losses.push_back({peer, app::exit_code::strict_loss,
                                    "'" + peer + "' was lost: --strict fails the run on any loss"});
    }
    const int rc = runner::run_over_dds(node, run);
    if (view) view->drain(1000);  // the last lines reach the clients that keep up
    if (feed) feed->wait_acknowledged(std::chrono::milliseconds(500));  // and the viewers
    if (rc == app::exit_code::ok) outputs.finish();  // the plot only of a complete run
    return rc;
  } catch (const vantage::OutputError& e) {
    app::log_lines(log, vantage::LogLevel::error, e.what());
    return app::exit_code::output_error;
  } catch (const std::exception& e) {
    app::log_lines(log, vantage::LogLevel::error, e.what());
    return app::exit_code::bad_input;
  }
}

}  // namespace

// Every local of run_world (the DDS participants, the outputs) is gone when it returns.
int main(int argc, char** argv) { vantage::runner::end_process(run_world(argc, argv)); }
