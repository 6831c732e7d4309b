#include "vantage/runner/dds_runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/app/run_report.hpp"
#include "vantage/dds/bus.hpp"
#include "vantage/dds/fastdds_log.hpp"
#include "vantage/io/output_error.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/identities.hpp"

namespace vantage::runner {

namespace {

/// An environment variable of the process, "" when unset. The entry points read the DDS
/// settings here and pass them into the DDS library, which reads none (docs/architecture.md).
std::string environment_setting(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string() : std::string(value);
}

/// A duration flag: a number of seconds, > 0 (or >= 0 when zero is allowed), at most a day.
std::function<std::string(const std::string&)> seconds_check(bool zero_allowed) {
  return [zero_allowed](const std::string& text) -> std::string {
    double seconds = 0.0;
    std::size_t used = 0;
    try {
      seconds = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || !std::isfinite(seconds))
      return "expected a number of seconds, got '" + text + "'";
    if (seconds < 0.0 || (!zero_allowed && seconds == 0.0) || seconds > 86400.0)
      return std::string("must be ") + (zero_allowed ? ">= 0" : "> 0") +
             " and at most 86400 seconds, got " + text;
    return {};
  };
}

}  // namespace

void add_process_flags(CLI::App& app, ProcessFlags& flags,
                       const std::string& startup_timeout_help) {
  app.add_option("--scenario", flags.scenario, "Scenario file (YAML or JSON)")->required();
  app.add_option(
         "--domain", flags.domain,
         "DDS domain id (0.." + std::to_string(kMaxDomainId) + "); all processes of a run share it")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxDomainId));
  app.add_option(
         "--run-id", flags.run_id,
         "The run to join; all processes of a run share it, and runs on one domain never mix")
      ->capture_default_str()
      ->check([](const std::string& id) { return run_id_problem(id); });
  app.add_option("--startup-timeout", flags.startup_timeout, startup_timeout_help)
      ->capture_default_str()
      ->check(seconds_check(false));
  app.add_option(
         "--discovery-window", flags.discovery_window,
         "Seconds to look for another process of this name and run before starting (it refuses if "
         "there is one)")
      ->capture_default_str()
      ->check(seconds_check(true));
  app.add_option("--start-key", flags.start_key,
                 "<ns since the epoch>.<pid>: when this process counts as started; of two "
                 "processes of one name "
                 "and run that meet in their discovery windows the earlier goes on (default: now; "
                 "vantage run "
                 "gives its processes its own)")
      ->check([](const std::string& text) {
        return parse_start_key(text) ? std::string()
                                     : "expected <ns since the epoch>.<pid>, got '" + text + "'";
      });
  app.add_option("--report-peers-fd", flags.report_peers_fd,
                 "For a launcher: write the number of peers of the run this process has "
                 "(authenticated ones "
                 "under --secure) to this inherited file descriptor, a line each time it changes")
      ->check(CLI::Range(0, 1023));
  app.add_option("--dds-profile", flags.profile,
                 "Fast DDS XML profile file (default: built-in localhost-only profile; "
                 "deploy/profiles/udp-multihost.xml for real hosts). Also VANTAGE_DDS_PROFILE.");
  app.add_option("--mode", flags.mode,
                 "Override planner.mode: centralised | decentralised | coordinated");
  app.add_option("--method", flags.method, "Override planner.method: eets | eets+sqp");
  app.add_flag("--realtime", flags.realtime,
               "Pace steps by the wall clock (step_duration each) instead of lockstep; late "
               "observations are fused at the next step. Every process of a run must agree.");
  app::add_log_level_option(app, flags.log_level);
  app.add_option(
      "--secure", flags.secure,
      "DDS Security: directory made by deploy/security/make-certs.sh holding this process's "
      "identity (world, planner or agent.<robot id>): authenticated, encrypted, access-controlled. "
      "Every process of a run must agree.");
  app.add_option(
         "--discovery", flags.discovery,
         "Fast DDS endpoint discovery: dynamic (default; any DDS participant can join) or static "
         "(a table "
         "of the run's Vantage processes: far faster under packet loss; not with --secure). Also "
         "VANTAGE_DDS_DISCOVERY. Every process of a run must agree.")
      ->check(CLI::IsMember({"static", "dynamic"}));
}

Scenario load_for_process(const ProcessFlags& flags) {
  Scenario s = load_scenario(flags.scenario);
  if (!flags.mode.empty()) s.planner.mode = app::flag_value("--mode", parse_mode(flags.mode));
  if (!flags.method.empty())
    s.planner.method = app::flag_value("--method", parse_method(flags.method));
  if (!flags.realtime)
    if (const Status why = ros2_lockstep_refusal(s); !why.ok())
      throw std::invalid_argument(why.message());
  return s;
}

std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
extern "C" void on_signal(int) { stop_requested().store(true); }

std::chrono::milliseconds to_milliseconds(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0 + 0.5));
}
}  // namespace

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

namespace {

std::string security_identity(Role role, const std::string& robot) {
  switch (role) {
    case Role::agent:
      return agent_identity(robot);
    case Role::planner:
      return kPlannerIdentity;
    case Role::world:
      return kWorldIdentity;
  }
  return {};
}

}  // namespace

RunOptions run_options(Role role, std::string participant_name, const ProcessFlags& flags,
                       const Scenario& scenario, const std::string& robot) {
  RunOptions run;
  run.role = role;
  run.participant_name = std::move(participant_name);
  run.domain = flags.domain;
  run.run_id = flags.run_id;
  run.profile = flags.profile;
  run.discovery_window = to_milliseconds(flags.discovery_window);
  if (!flags.start_key.empty())
    run.start = *parse_start_key(flags.start_key);  // checked by its flag
  if (role != Role::world) {
    run.world_startup_timeout = to_milliseconds(flags.startup_timeout);
    run.fatal_losses.push_back(
        {kWorldParticipantName, app::exit_code::world_lost,
         "the world was lost (it left, or its lease of 1 s expired): stopping, since "
         "nobody goes on without it"});
  }
  for (const auto& r : scenario.robots) run.known_robot_ids.push_back(r.id);
  for (const auto& t : scenario.targets) run.known_target_ids.push_back(t.id);
  run.mode = scenario.planner.mode;
  run.robot_id = robot;
  run.incarnation = new_incarnation();
  run.security_dir = flags.secure;
  run.discovery = flags.discovery;
  run.security_identity = security_identity(role, robot);
  run.logger = app::logger();
  run.log_level = flags.log_level;
  run.report_peers_fd = flags.report_peers_fd;
  return run;
}

namespace {

class BusOutbox final : public Outbox {
 public:
  explicit BusOutbox(dds::Bus& bus) : bus_(bus) {}
  void send(const Message& message) override {
    if (std::holds_alternative<ClockMsg>(message)) clock_sent_ = true;
    std::visit([this](const auto& m) { bus_.publish(m); }, message);
  }
  /// The node published a clock: it is the world, and the mission has begun.
  [[nodiscard]] bool clock_sent() const { return clock_sent_; }

 private:
  dds::Bus& bus_;
  bool clock_sent_ = false;
};

// What each process reads and writes: exactly what the permissions of its identity grant
// (deploy/security/make-certs.sh), so a secured Bus asks for nothing it would be refused.
std::vector<dds::Topic> subscriptions(Role role, PlanningMode mode) {
  using dds::Topic;
  switch (role) {
    case Role::agent:  // every robot's observations and the planner's fused state: the agents'
                       // own fusion, in every mode (docs/protocol.md, "Planner failover");
                       // coordinated, every robot's proposals (docs/protocol.md, "Coordinated")
      if (mode == PlanningMode::coordinated)
        return {Topic::clock, Topic::truth, Topic::observations, Topic::proposal};
      if (mode == PlanningMode::decentralised)
        return {Topic::clock, Topic::truth, Topic::observations};
      return {Topic::clock, Topic::truth, Topic::plan, Topic::observations, Topic::targets};
    case Role::planner:  // the agents' fused state too: a restarted planner starts from it
                         // (docs/protocol.md, "Planner failover")
      return {Topic::clock, Topic::observations, Topic::targets};
    case Role::world:
      return {Topic::robot_description, Topic::observations, Topic::plan, Topic::targets,
              Topic::done};
  }
  return {};
}

std::vector<dds::Topic> publications(Role role, PlanningMode mode) {
  using dds::Topic;
  switch (role) {
    case Role::agent:  // also its own plans and fused targets: decentralised always, centralised
                       // when the planner is lost (docs/protocol.md, "Planner failover")
      if (mode == PlanningMode::coordinated)
        return {Topic::robot_description, Topic::observations, Topic::plan,
                Topic::targets,           Topic::done,         Topic::proposal};
      return {Topic::robot_description, Topic::observations, Topic::plan, Topic::targets,
              Topic::done};
    case Role::planner:
      return {Topic::plan, Topic::targets};
    case Role::world:
      return {Topic::clock, Topic::truth};
  }
  return {};
}

/// Every participant a run of these robots can have, with what each reads and writes: the
/// table of static endpoint discovery (docs/protocol.md, "Endpoint discovery"). The planner
/// is listed in every mode (decentralised runs simply have none).
std::vector<dds::RunParticipant> run_participants(const std::vector<std::string>& robots,
                                                  PlanningMode mode) {
  std::vector<dds::RunParticipant> members{
      {kWorldParticipantName, "", publications(Role::world, mode),
       subscriptions(Role::world, mode)},
      {kPlannerParticipantName, "", publications(Role::planner, mode),
       subscriptions(Role::planner, mode)}};
  for (const auto& robot : robots)
    members.push_back({agent_participant_name(robot), robot, publications(Role::agent, mode),
                       subscriptions(Role::agent, mode)});
  return members;
}

/// The participant names whose loss the nodes act on (PeerLost), with the identity each
/// must be authenticated as.
std::vector<std::pair<std::string, std::string>> authenticated_names(
    const std::vector<std::string>& robots) {
  std::vector<std::pair<std::string, std::string>> names{
      {kWorldParticipantName, kWorldIdentity}, {kPlannerParticipantName, kPlannerIdentity}};
  for (const auto& robot : robots)
    names.emplace_back(agent_participant_name(robot), agent_identity(robot));
  return names;
}

}  // namespace

namespace {

/// The fatal loss a PeerLost event is, if any.
const FatalLoss* fatal_loss(const Event& event, const RunOptions& options) {
  const auto* lost = std::get_if<PeerLost>(&event);
  if (lost == nullptr) return nullptr;
  for (const FatalLoss& loss : options.fatal_losses)
    if (loss.peer == lost->participant_name) return &loss;
  return nullptr;
}

/// Where the process stands on the peers: the world must appear in time, some losses end
/// the run, and a loss that may only look like one is held back before the node sees it.
/// Returns the exit code to end with, if any.
///
/// A process that was itself stalled (SIGSTOP, a swapped-out or frozen VM) cannot judge
/// the leases of others: while it was stopped it received no announcement, so on waking
/// it sees every peer's lease expired, though the peers are alive and announce again
/// within 0.25 s. A loss seen within kStallGrace of waking from a stall is therefore held
/// back up to kStallGrace: a peer seen again in that time was never lost; one still gone
/// is then lost as ever (a fatal loss ends the process, any other reaches the node). The
/// world, whose losses are not fatal, so keeps a stall of its own from dropping its robots
/// or the planner (docs/protocol.md, "How a lost process is noticed"). Before the mission
/// begins (no clock yet) every loss is held back so, a fatal one up to the startup timeout:
/// nothing is lost by waiting then, and a start-up that loads the machine (the DDS Security
/// handshakes of a large team: 16 secured robots on 2 cores) can hold a peer's
/// announcements past its lease. Any other loss acts at once.
class PeerWatch {
 public:
  /// A wait for events is at most 20 ms; one this much longer means the process did not run.
  static constexpr std::chrono::milliseconds kStallGap{300};
  /// One lease (1 s) and two announcement periods: long enough for a live peer to be
  /// seen again, short enough that a process that really died is still noticed quickly.
  static constexpr std::chrono::milliseconds kStallGrace{1500};

  PeerWatch(const RunOptions& options, const dds::Bus& bus)
      : options_(options),
        bus_(bus),
        deadline_(Node::Clock::now() + options.world_startup_timeout) {}

  /// Around every wait for events: notices that the process was stalled during it.
  void start_wait(Node::Clock::time_point now) { wait_started_ = now; }
  void end_wait(Node::Clock::time_point now) {
    if (now - wait_started_ <= kStallGap) return;
    woke_at_ = now;
    options_.logger.warn("this process did not run for " + seconds(now - wait_started_) +
                         " s (stopped or starved): a peer lost in the next " +
                         seconds(kStallGrace) +
                         " s is first waited for, it may only look lost to us");
  }

  /// Before the node sees `event`: an exit code (a fatal loss), or whether to hold it back.
  struct Verdict {
    std::optional<int> exit_code;
    bool held = false;
  };
  /// `clock_sent`: this process published a clock (the world's mission has begun; it never
  /// receives one).
  Verdict check_event(const Event& event, Node::Clock::time_point now, bool clock_sent) {
    if (std::holds_alternative<ClockMsg>(event) || clock_sent) mission_begun_ = true;
    const auto* lost = std::get_if<PeerLost>(&event);
    // Another process of this one's own name leaving (one refused as a second world or
    // agent of the run) is no loss of a peer.
    if (lost == nullptr || lost->participant_name == options_.participant_name) return {};
    const FatalLoss* fatal = fatal_loss(event, options_);
    const bool after_stall = woke_at_ && now - *woke_at_ < kStallGrace;
    if (!mission_begun_ || after_stall) {
      const auto until = !mission_begun_ && fatal != nullptr
                             ? std::max(now + kStallGrace, deadline_)
                             : now + kStallGrace;
      options_.logger.warn(
          "lost sight of '" + lost->participant_name + "' " +
          (mission_begun_ ? "right after this process was stalled" : "before the mission began") +
          ": waiting up to " + seconds(until - now) + " s for it to be seen again");
      held_.push_back({*lost, fatal, until});
      return {std::nullopt, true};
    }
    if (fatal == nullptr) return {};
    options_.logger.error(fatal->message);
    return {fatal->exit_code, false};
  }

  /// The losses held back: a peer seen again is forgiven; one still gone when its wait ends
  /// ends the process (fatal) or goes to `release` for the node.
  std::optional<int> check_held(Node::Clock::time_point now, std::vector<Event>& release) {
    for (auto it = held_.begin(); it != held_.end();) {
      // The same process seen again (its incarnation): another of its name started since is
      // not it (a restarted agent is a new robot body, the world never takes it back).
      if (bus_.has_peer(it->lost.participant_name, it->lost.incarnation)) {
        options_.logger.info("'" + it->lost.participant_name +
                             "' is seen again: it was alive, going on");
        it = held_.erase(it);
      } else if (now >= it->until) {
        if (it->fatal != nullptr) {
          options_.logger.error(it->fatal->message);
          return it->fatal->exit_code;
        }
        release.emplace_back(it->lost);
        it = held_.erase(it);
      } else {
        ++it;
      }
    }
    return std::nullopt;
  }

  std::optional<int> check_startup() {
    if (world_seen_ || options_.world_startup_timeout.count() == 0) return std::nullopt;
    if (bus_.has_peer(kWorldParticipantName)) {
      world_seen_ = true;
      options_.logger.debug("found the world of run '" + options_.run_id + "'");
      return std::nullopt;
    }
    if (Node::Clock::now() < deadline_) return std::nullopt;
    options_.logger.error("no world of run '" + options_.run_id + "' on DDS domain " +
                          std::to_string(options_.domain) + " within the startup timeout of " +
                          seconds(options_.world_startup_timeout) +
                          " s (start vantage_world with the same --domain and --run-id)");
    return app::exit_code::no_world;
  }

 private:
  template <class Duration>
  static std::string seconds(Duration d) {
    const long long ms = std::chrono::duration_cast<std::chrono::milliseconds>(d).count();
    const long long whole = ms / 1000, tenths = (ms % 1000) / 100;
    return std::to_string(whole) + (tenths ? "." + std::to_string(tenths) : "");
  }

  struct HeldLoss {
    PeerLost lost;
    const FatalLoss* fatal;  ///< null: the node's to act on
    Node::Clock::time_point until;
  };

  const RunOptions& options_;
  const dds::Bus& bus_;
  Node::Clock::time_point deadline_;
  bool world_seen_ = false;
  bool mission_begun_ = false;  ///< a clock was delivered
  Node::Clock::time_point wait_started_ = Node::Clock::now();
  std::optional<Node::Clock::time_point> woke_at_;
  std::vector<HeldLoss> held_;
};

/// How long a process waits for another of its name to leave before refusing to start: one
/// lease (1 s) and two announcement periods.
constexpr std::chrono::milliseconds kPredecessorGrace{1500};

/// A second process of the same name and run would send every sample twice under one
/// name (two worlds: two clocks; two agents: one robot in two places). Returns whether one
/// that started before this one was found within the discovery window (logged): of two
/// started at once, each sees the other, and only the later one refuses (docs/protocol.md,
/// "Runs").
bool another_of_our_name(dds::Bus& bus, const RunOptions& options) {
  if (!bus.wait_for_earlier_namesake(options.participant_name, options.discovery_window))
    return false;
  // Secured, a departed peer whose GUID was announced with another lease is reported one
  // hold later (dds::kSecuredLossHold).
  const auto grace =
      options.security_dir.empty() ? kPredecessorGrace : kPredecessorGrace + dds::kSecuredLossHold;
  // A process started again at once (a supervisor restarting a crashed planner) still sees
  // its dead predecessor until that one's lease expires: an earlier process of our name that
  // leaves within a lease and its announcements was that, and is no conflict.
  options.logger.info("another '" + options.participant_name + "' of run '" + options.run_id +
                      "' is on the domain: waiting up to " + std::to_string(grace.count()) +
                      " ms for it to leave (the process before this one, if it died)");
  if (bus.wait_for_earlier_namesakes_gone(options.participant_name, grace)) {
    options.logger.info("the other '" + options.participant_name + "' left: starting");
    return false;
  }
  options.logger.error("another '" + options.participant_name + "' of run '" + options.run_id +
                       "' is already on DDS domain " + std::to_string(options.domain) +
                       ": refusing to start (give each run its own --run-id)");
  return true;
}

/// Fast DDS 2.9 can hang while it deletes its entities (seen rarely when a process of the
/// same name came and went during the run, or under heavy load: a writer waiting on a reader
/// that left). A process that has done its part must still exit: past `grace` it logs that
/// and ends with the code it would have returned, without the rest of DDS's shutdown.
void close_bus_within(std::optional<dds::Bus>& bus, int code, std::chrono::seconds grace,
                      const Logger& log) {
  std::mutex mutex;
  std::condition_variable closed_cv;
  bool closed = false;
  std::thread watchdog([&] {
    std::unique_lock lock(mutex);
    if (closed_cv.wait_for(lock, grace, [&] { return closed; })) return;
    log.error("DDS did not shut down within " + std::to_string(grace.count()) +
              " s: exiting without the rest of its shutdown");
    std::_Exit(code);
  });
  bus.reset();
  {
    std::lock_guard lock(mutex);
    closed = true;
  }
  closed_cv.notify_one();
  watchdog.join();
}

/// Tells a launcher how many peers of the run this process has, each time it changes
/// (RunOptions::report_peers_fd): a secured `vantage run` starts its next process only once
/// the last one has authenticated every process started before it (docs/protocol.md,
/// "Security"). A launcher that is gone (EPIPE) ends the reports, never the process.
class PeerReport {
 public:
  explicit PeerReport(int fd) : fd_(fd) {
    if (fd_ >= 0) std::signal(SIGPIPE, SIG_IGN);
  }
  void update(const dds::Bus& bus) {
    if (fd_ < 0) return;
    const std::size_t peers = bus.peers().size();
    if (peers == last_) return;
    last_ = peers;
    const std::string line = std::to_string(peers) + "\n";
    if (write(fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size())) fd_ = -1;
  }

 private:
  int fd_;
  std::size_t last_ = static_cast<std::size_t>(-1);
};

/// How long the Bus may take to shut down (it takes milliseconds).
constexpr std::chrono::seconds kShutdownGrace{5};

}  // namespace

int run_over_dds(Node& node, const RunOptions& options) {
  const Logger& log = options.logger;
  try {
    // Before the Bus and outliving it: Fast DDS logs while entities are created and deleted.
    const dds::FastDdsLogRoute fastdds_log(app::log_sink(), options.log_level);
    dds::BusOptions bo;
    bo.domain = options.domain;
    bo.profile_file =
        options.profile.empty() ? environment_setting("VANTAGE_DDS_PROFILE") : options.profile;
    bo.participant_name = options.participant_name;
    bo.run_id = options.run_id;
    bo.subscriptions = subscriptions(options.role, options.mode);
    bo.publications = publications(options.role, options.mode);
    bo.known_robot_ids = options.known_robot_ids;
    bo.known_target_ids = options.known_target_ids;
    bo.own_robot_id = options.robot_id;
    bo.incarnation = options.incarnation;
    bo.start = options.start;
    bo.topic_layout = dds::process_topic_layout(!options.security_dir.empty(),
                                                environment_setting("VANTAGE_TOPIC_LAYOUT"));
    if (!options.security_dir.empty()) {
      bo.security = dds::security_files_in(options.security_dir, options.security_identity);
      bo.authenticated_names = authenticated_names(options.known_robot_ids);
      if (const Status problem = bo.security.validate(); !problem.ok()) {
        log.error(problem.message());  // bad input, like a missing scenario file
        return app::exit_code::bad_input;
      }
    }
    try {
      bo.endpoint_discovery =
          dds::process_endpoint_discovery(!options.security_dir.empty(), options.discovery,
                                          environment_setting("VANTAGE_DDS_DISCOVERY"));
    } catch (const std::invalid_argument& e) {
      log.error(e.what());  // a bad VANTAGE_DDS_DISCOVERY, or static with --secure: nothing started
      return app::exit_code::bad_input;
    }
    if (bo.endpoint_discovery == dds::EndpointDiscovery::static_table)
      bo.run_participants = run_participants(options.known_robot_ids, options.mode);
    bo.logger = log;
    std::optional<dds::Bus> bus_holder;
    bus_holder.emplace(bo);
    dds::Bus& bus = *bus_holder;
    PeerReport peer_report(options.report_peers_fd);
    peer_report.update(bus);
    const int exit_code = [&]() -> int {
      // A participant of the run that can never match this one (the other endpoint discovery,
      // or not in the static table): nothing it sends would ever arrive, so stop at once
      // instead of waiting out a timeout (the Bus has logged the problem).
      auto mismatched = [&bus] { return !bus.discovery_problem().empty(); };
      if (another_of_our_name(bus, options)) return app::exit_code::run_conflict;
      if (mismatched()) return app::exit_code::failed;
      PeerWatch watch(options, bus);
      BusOutbox out(bus);
      node.watch_peers([&bus](std::string_view name) { return bus.has_peer(name); });
      node.start(out);
      Event event;
      // One event: a fatal loss ends the process before the node sees it.
      auto deliver = [&](const Event& e) -> std::optional<int> {
        // Asked to stop (SIGTERM to every process of a run at once): the world leaving first
        // is then part of the stop, not a loss; the stop is what ends this process.
        if (stop_requested().load()) {
          log.warn("interrupted");
          return app::exit_code::interrupted;
        }
        const PeerWatch::Verdict verdict =
            watch.check_event(e, Node::Clock::now(), out.clock_sent());
        if (verdict.exit_code) return verdict.exit_code;
        if (!verdict.held) node.handle(e, out);
        return std::nullopt;
      };
      while (!node.finished()) {
        if (stop_requested().load()) {
          log.warn("interrupted");
          return app::exit_code::interrupted;
        }
        // Only the wait is timed for stalls: the node's own work (a long plan) is not one.
        watch.start_wait(Node::Clock::now());
        const bool got = bus.wait(event, std::chrono::milliseconds(20));
        watch.end_wait(Node::Clock::now());
        if (got) {
          if (const auto code = deliver(event)) return *code;
          while (!node.finished() && bus.wait(event, std::chrono::milliseconds(0)))
            if (const auto code = deliver(event)) return *code;
        }
        if (node.finished()) break;
        peer_report.update(bus);
        std::vector<Event> released;  // losses held back that stand: the node acts on them now
        if (const auto code = watch.check_held(Node::Clock::now(), released)) return *code;
        for (const Event& e : released) node.handle(e, out);
        if (mismatched()) return app::exit_code::failed;
        if (const auto code = watch.check_startup()) return *code;
        node.tick(Node::Clock::now(), out);
        if (const Status status = node.status(); !status.ok()) {
          log.error(status.message());
          return app::exit_code::failed;
        }
      }
      // The last samples must reach their readers before the writers go (a deleted writer
      // cannot repair a loss): wait for them to be acknowledged, not a fixed time
      // (docs/protocol.md, "Start and end").
      if (!bus.wait_for_acknowledgments(options.acknowledgment_timeout))
        log.debug("the last samples were not acknowledged by every reader within " +
                  std::to_string(options.acknowledgment_timeout.count()) + " ms: ending anyway");
      RejectCounts rejected = bus.rejects().all();
      rejected += node.rejected();
      if (rejected.total() != 0)
        log.warn(app::rejected_report_line(rejected.total(), rejected.summary()));
      if (node.plan_failures() != 0)
        log.warn(std::to_string(node.plan_failures()) + " plans failed during the run");
      return app::exit_code::ok;
    }();
    close_bus_within(bus_holder, exit_code, kShutdownGrace, log);
    return exit_code;
  } catch (const OutputError& e) {
    log.error(e.what());
    return app::exit_code::output_error;
  } catch (const std::exception& e) {
    log.error(e.what());
    return app::exit_code::failed;
  }
}

void end_process(int code) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::_Exit(code);
}

}  // namespace vantage::runner
