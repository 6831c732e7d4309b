// vantage_view: joins a run it did not start, by DDS domain and run id, and serves its live
// view over the Foxglove WebSocket protocol: the same channels and messages as the world's
// run.mcap and `vantage run --view` (docs/view.md, "Joining a run: vantage_view"), built by
// the same code from the scenario and record lines of the world's view feed. An observer: it
// writes nothing to the run, and its coming and going never touches it.
#include <CLI/CLI.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/dds/bus.hpp"
#include "vantage/dds/fastdds_log.hpp"
#include "vantage/dds/view_feed.hpp"
#include "vantage/protocol/run_id.hpp"
#include "vantage/runner/dds_runner.hpp"
#include "vantage/view/joined_view.hpp"
#include "vantage/view/live_server.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// What the feed's reader delivers (on Fast DDS threads), for the main thread.
struct Inbox {
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::string> scenarios;  ///< YAML, as they came
  std::deque<vantage::dds::ViewLineSample> lines;
  std::vector<std::string> rejects;  ///< the feed adapter's, not yet logged
};

// Bad samples are counted; the first ones are logged (a flood must not flood the log).
class RejectLog {
 public:
  explicit RejectLog(vantage::Logger log) : log_(log) {}
  void add(const std::string& what) {
    if (++count_ <= kLogged) log_.warn("view: rejected view feed sample: " + what);
    if (count_ == kLogged) log_.warn("view: further rejected samples are counted only");
  }
  [[nodiscard]] std::uint64_t count() const { return count_; }

 private:
  static constexpr std::uint64_t kLogged = 20;
  vantage::Logger log_;
  std::uint64_t count_ = 0;
};

std::string seconds_text(double seconds) {
  std::ostringstream os;
  os << seconds << " s";
  return os.str();
}

std::string environment_setting(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string() : std::string(value);
}

}  // namespace

int main(int argc, char** argv) {
  namespace app = vantage::app;
  CLI::App cli{
      "vantage_view: joins a run by DDS domain and run id and serves its live view (Foxglove "
      "WebSocket) on 127.0.0.1 unless told otherwise"};
  int domain = 0;
  std::string run_id = vantage::kDefaultRunId, profile, secure;
  double startup_timeout = 30.0;
  std::uint16_t port = 8765;
  std::size_t view_wait = 0;
  vantage::view::LiveServerOptions view_options;
  vantage::LogLevel log_level = vantage::LogLevel::info;
  cli.add_option("--domain", domain, "DDS domain of the run")
      ->check(CLI::Range(0, vantage::kMaxDomainId))
      ->capture_default_str();
  cli.add_option("--run-id", run_id, "Run id of the run to join (as `vantage run` printed it)")
      ->check([](const std::string& id) { return vantage::run_id_problem(id); })
      ->capture_default_str();
  cli.add_option("--dds-profile", profile,
                 "Fast DDS XML profile file (default: VANTAGE_DDS_PROFILE, else the built-in "
                 "localhost-only profile)");
  cli.add_option("--secure", secure, "Not supported: a secured run publishes no view feed");
  cli.add_option("--startup-timeout", startup_timeout,
                 "Seconds to wait for the run's view feed to appear")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--view", port, "Port of the live view (0: any free one)")->capture_default_str();
  cli.add_option("--view-address", view_options.address, "Address the live view listens on")
      ->capture_default_str();
  cli.add_option("--view-queue", view_options.queue_bytes,
                 "Bytes a client may have waiting before its messages are dropped")
      ->capture_default_str();
  cli.add_option("--view-wait", view_wait,
                 "Serve the lines only once this many clients subscribed to every channel (up "
                 "to the startup timeout; the lines meanwhile are kept)")
      ->capture_default_str();
  app::add_log_level_option(cli, log_level);
  if (const auto exit = app::parse_command_line(cli, argc, argv)) return *exit;
  app::setup_logging("view", log_level);
  const vantage::Logger log = app::logger();
  if (!secure.empty()) {
    log.error(
        "view: --secure is not supported: a run under --secure publishes no view feed "
        "(docs/view.md); watch it with `vantage run --secure --view` instead");
    return app::exit_code::bad_input;
  }
  if (const std::string why = vantage::view::live_view_port_problem(view_options.address, port);
      !why.empty()) {
    log.error("view: " + why);
    return app::exit_code::bad_input;
  }
  if (profile.empty()) profile = environment_setting("VANTAGE_DDS_PROFILE");
  const auto timeout = std::chrono::milliseconds(static_cast<long>(startup_timeout * 1000));
  const std::string run = "run '" + run_id + "' on DDS domain " + std::to_string(domain);
  vantage::runner::install_signal_handlers();
  try {
    const vantage::dds::FastDdsLogRoute fastdds_log(app::log_sink(), log_level);
    Inbox inbox;
    vantage::dds::ViewFeedCallbacks callbacks;
    callbacks.on_scenario = [&inbox](const std::string& yaml) {
      const std::lock_guard<std::mutex> lock(inbox.mutex);
      inbox.scenarios.push_back(yaml);
      inbox.changed.notify_all();
    };
    callbacks.on_line = [&inbox](vantage::dds::ViewLineSample line) {
      const std::lock_guard<std::mutex> lock(inbox.mutex);
      inbox.lines.push_back(std::move(line));
      inbox.changed.notify_all();
    };
    callbacks.on_reject = [&inbox](const vantage::dds::ViewReject& r) {
      const std::lock_guard<std::mutex> lock(inbox.mutex);
      inbox.rejects.push_back(r.what);
      inbox.changed.notify_all();
    };
    RejectLog rejects(log);
    const auto log_rejects = [&](std::unique_lock<std::mutex>&) {
      for (const std::string& r : std::exchange(inbox.rejects, {})) rejects.add(r);
    };
    const vantage::dds::ViewFeedReader feed({domain, profile, run_id, log}, std::move(callbacks));
    log.info("view: joining " + run);

    // The scenario first: without it there are no channels to advertise.
    std::optional<vantage::view::JoinedView> view;
    std::string scenario_yaml;  // the one taken
    const auto start = Clock::now();
    {
      std::unique_lock<std::mutex> lock(inbox.mutex);
      while (!view) {
        log_rejects(lock);
        while (!view && !inbox.scenarios.empty()) {
          scenario_yaml = std::move(inbox.scenarios.front());
          inbox.scenarios.pop_front();
          vantage::view::FeedScenario parsed =
              vantage::view::parse_feed_scenario(scenario_yaml, "the view feed's scenario");
          if (parsed.status.ok())
            view.emplace(std::move(*parsed.scenario));
          else
            rejects.add("scenario: " + parsed.status.message());  // a valid one may still come
        }
        if (view) break;
        if (vantage::runner::stop_requested()) return app::exit_code::interrupted;
        if (Clock::now() - start > timeout) {
          log.error("view: no world of " + run + " publishes a view feed within the startup " +
                    "timeout of " + seconds_text(startup_timeout) +
                    " (is the run id right? a run under --secure or with --no-view-feed " +
                    "publishes none): nothing to show");
          return app::exit_code::no_world;
        }
        inbox.changed.wait_for(lock, std::chrono::milliseconds(100));
      }
    }
    std::vector<vantage::view::LiveChannel> channels;
    for (const auto& c : view->channels()) channels.push_back({c.topic, c.schema_name, c.schema});
    view_options.port = port;
    view_options.logger = log;
    vantage::view::LiveServer server(std::move(channels), view_options);
    log.info("view: " + run + " (" + std::to_string(view->scenario().robots.size()) + " robots, " +
             std::to_string(view->scenario().steps) + " steps) live at " +
             vantage::view::live_view_url(view_options.address, server.port()));
    if (view_wait > 0 && !server.wait_for_clients(view_wait, static_cast<int>(timeout.count())))
      log.warn("view: fewer than " + std::to_string(view_wait) +
               " clients within the startup timeout: serving");

    // Then every line, in order, until the run's last; the world's feed gone before it is
    // the world lost (its lease, or its end without a complete run).
    std::uint64_t served = 0;
    bool feed_seen_gone = false;  // since writer_gone
    Clock::time_point writer_gone{};
    std::unique_lock<std::mutex> lock(inbox.mutex);
    while (!view->complete()) {
      log_rejects(lock);
      // The run has one scenario: another one is a stranger's.
      for (const std::string& other : std::exchange(inbox.scenarios, {}))
        if (other != scenario_yaml) rejects.add("scenario: not the run's first one");
      if (!inbox.lines.empty()) {
        vantage::dds::ViewLineSample line = std::move(inbox.lines.front());
        inbox.lines.pop_front();
        lock.unlock();
        const std::optional<int> before = view->last_k();
        std::vector<vantage::view::ViewMessage> messages;
        std::vector<std::pair<vantage::LogLevel, std::string>> notes;
        for (auto& n : line.notes) notes.emplace_back(n.level, std::move(n.text));
        const vantage::Status taken = view->take_line(line.k, line.line_json, notes, messages);
        if (!taken.ok()) {
          rejects.add("line k=" + std::to_string(line.k) + ": " + taken.message());
        } else {
          if (!before && line.k > 0)
            log.info("view: joined at line k=" + std::to_string(line.k) +
                     ": the lines before it left the feed's history (the last " +
                     std::to_string(vantage::dds::kViewLinesKept) + "); run.mcap has them");
          else if (before && line.k > *before + 1)
            log.warn("view: lines k=" + std::to_string(*before + 1) + " .. " +
                     std::to_string(line.k - 1) + " missed (this viewer fell " +
                     std::to_string(vantage::dds::kViewLinesKept) + " lines behind)");
          for (const auto& m : messages) server.publish(m.channel, m.log_time, m.data);
          ++served;
        }
        lock.lock();
        continue;
      }
      if (vantage::runner::stop_requested()) return app::exit_code::interrupted;
      // A writer that leaves has delivered what it wrote (reliable), so a feed unmatched with
      // nothing queued for a second is gone for good. Asked without the inbox's lock: the
      // reader's listener holds the reader's lock while it takes the inbox's.
      lock.unlock();
      const bool feed_gone = feed.matched_writers() == 0;
      lock.lock();
      if (!inbox.lines.empty()) continue;
      if (feed_gone) {
        if (!feed_seen_gone) writer_gone = Clock::now();
        feed_seen_gone = true;
        if (Clock::now() - writer_gone > std::chrono::seconds(1)) {
          const std::string at =
              view->last_k() ? "line k=" + std::to_string(*view->last_k()) : "no line";
          log.error("view: the world of " + run + " left after " + at + " of " +
                    std::to_string(view->scenario().steps) +
                    ": the run ended without its last line");
          server.drain(1000);
          return app::exit_code::world_lost;
        }
      } else {
        feed_seen_gone = false;
      }
      inbox.changed.wait_for(lock, std::chrono::milliseconds(100));
    }
    lock.unlock();
    server.drain(1000);  // the last line reaches the clients that keep up
    log.info("view: " + run + " complete: " + std::to_string(served) + " lines served" +
             (rejects.count() > 0 ? ", " + std::to_string(rejects.count()) + " samples rejected"
                                  : std::string()));
    return app::exit_code::ok;
  } catch (const std::exception& e) {
    app::log_lines(log, vantage::LogLevel::error, "view: " + std::string(e.what()));
    return app::exit_code::bad_input;
  }
}
