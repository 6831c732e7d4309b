// vantage_bench_dds: per-step latency of the lockstep protocol over DDS, against the REAL
// planner process. Not a test (timings are not pass/fail) and not a Google Benchmark: a plain
// program that prints a table.
//
// Usage (from the repository root, after building; executables are in <build>/bin):
//   build/bin/vantage_bench_dds                        # 5 runs x 80 steps, domains 200..204
//   build/bin/vantage_bench_dds --runs 5 --domain 200 --scenario scenarios/default.yaml
//   build/bin/vantage_bench_dds --buses one            # one Bus for every role (see below)
//   build/bin/vantage_bench_dds --method eets+sqp      # passed on to the planner
//   build/bin/vantage_bench_dds --json out.json        # also write the table as JSON
//   build/bin/vantage_bench_dds --secure               # every participant with DDS Security
//   build/bin/vantage_bench_dds --round-trips 2000     # floor samples per run (0: none)
//   build/bin/vantage_bench_dds --list-rows            # the JSON row keys; runs nothing
//
// What it does, per run (run i uses DDS domain D+i, D = --domain, 200 by default; 200..215):
//   1. fork/exec <dir of this executable>/vantage_planner --scenario F --domain D+i (found
//      through /proc/self/exe), the real centralised planner process;
//   2. plays the world and every agent itself, in this process, over vantage::dds::Bus with
//      the built-in localhost-only profile (BusOptions::profile_file empty; nothing leaves
//      the machine). --buses per-role (default): one Bus per role, named and subscribed as the
//      real processes are (world; agent/r1; agent/r2), so the planner sees the same
//      participants, matches and fan-out (its plan and targets go to every reader) as in
//      `vantage run`. --buses one: a single Bus "bench" (publishes clock + observations,
//      subscribes plan + targets): the bare request/reply path, one reader per topic.
//      One receiver thread per Bus blocks in Bus::wait and timestamps each sample as it is
//      taken (steady_clock), like a node's loop would;
//   3. waits for discovery (every expected reader/writer of the planner matched, then 250 ms
//      so the planner's side of the matching settles too) before the first step;
//   4. for k = 0..T: publishes clock(k), takes t0, publishes every robot's observations(k)
//      (agent::SimulatedRobot::observe at the robot's pose, seeded noise: exactly the agents'
//      bearings), waits for plan(k) of every robot and targets(k); latency(k) = last plan
//      received - t0 (targets separately). Then applies each robot's first turn rate with
//      SimulatedRobot::apply (and publishes done(k), as agents do) and goes on. At k = T the
//      planner only fuses (no plan): reported separately, as is the warm-up step k = 0;
//   5. publishes the final clock (finished) and waits for the planner to exit (status 0);
//   6. the floor, on the same domain once the planner is gone: --round-trips (1000, after
//      100 unmeasured) round trips of a bare Fast DDS ping-pong between this process and a
//      copy of it (started with --pong D), same library, built-in profile and the clock
//      topic's QoS, none of Vantage's code on the path (dds_round_trip.hpp; unsecured also
//      with --secure, dynamic endpoint discovery: neither is on a sample's path once matched).
// VANTAGE_TOPIC_LAYOUT=per-robot without --secure: the per-robot topics alone (their cost
// apart from the encryption's; the planner process reads the variable too).
// --secure: DDS Security on every participant, as `vantage run --secure`: certificates made
// once by deploy/security/make-certs.sh in a temporary directory, the planner started with
// --secure, the world and agent Buses with their identities (world, agent.<id>) and the
// per-robot topic layout (docs/protocol.md, "Security"). Not with --buses one (one Bus
// cannot hold every identity).
// Printed: p50/p90/p99/max/mean of latency over k = 1..T-1 of all runs, the planner's own
// solve time (PlanMsg::seconds), their difference (transport + fusion + scheduling), the
// floor's round trip and each latency as a multiple of it (its p50 over the round trip's
// p50, p99 over p99, ...), and the slowest steps. With --json FILE the same rows are also written
// to FILE as one JSON object (what bench/make_tables.py reads):
//   {"scenario": name, "method": "eets", "secure": false, "runs": 5, "steps": 80,
//    "rows": {"latency_plans": {"n": .., "p50": .., "p90": .., "p99": .., "max": .., "mean": ..},
//             "latency_targets": {..}, "solve": {..}, "overhead": {..},
//             "warmup_latency": {..}, "warmup_solve": {..}, "last_targets": {..},
//             "round_trip": {..}, "latency_plans_in_round_trips": {..},
//             "latency_targets_in_round_trips": {..}}}
// in milliseconds, the "_in_round_trips" rows in round trips (n: the latency's samples).

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "dds_round_trip.hpp"
#include "vantage/agent/agent_node.hpp"
#include "vantage/dds/bus.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/identities.hpp"
#include "vantage/protocol/messages.hpp"

#ifndef VANTAGE_SOURCE_DIR
#define VANTAGE_SOURCE_DIR "."
#endif

namespace {

/// VANTAGE_TOPIC_LAYOUT, "" when unset: this program is an entry point, so it reads the
/// variable and passes it into the DDS library (docs/architecture.md).
std::string topic_layout_setting() {
  const char* value = std::getenv("VANTAGE_TOPIC_LAYOUT");
  return value == nullptr ? std::string() : std::string(value);
}

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using vantage::dds::Bus;
using vantage::dds::BusOptions;
using vantage::dds::Topic;

struct Flags {
  std::string scenario = std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml";
  int runs = 5;
  int domain = 200;
  bool one_bus = false;
  std::string method;  // empty: the scenario's
  int top = 5;
  std::string json;  // empty: no JSON output
  bool secure = false;
  std::string security_dir;  // set by main() when secure
  int round_trips = 1000;    // floor samples per run
  bool list_rows = false;
};

/// The echo side of the floor's ping-pong: how the bench starts a copy of itself.
constexpr const char* kPongFlag = "--pong";
constexpr int kRoundTripWarmup = 100;

/// Every row of the table and the JSON, in order (key, label); `steps` names the last step.
std::vector<std::pair<std::string, std::string>> row_labels(int steps) {
  return {
      {"latency_plans", "latency: observations(k) -> all plan(k)"},
      {"latency_targets", "latency: observations(k) -> targets(k)"},
      {"solve", "planner solve time (PlanMsg.seconds)"},
      {"overhead", "latency - solve (DDS, fusion, scheduling)"},
      {"warmup_latency", "warm-up k = 0: observations -> all plan(0)"},
      {"warmup_solve", "warm-up k = 0: solve"},
      {"last_targets", "last k = " + std::to_string(steps) + " (fuse only): -> targets"},
      {"round_trip", "floor: bare Fast DDS round trip"},
      {"latency_plans_in_round_trips", "-> all plan(k), in round trips [x]"},
      {"latency_targets_in_round_trips", "-> targets(k), in round trips [x]"},
  };
}

[[noreturn]] void usage(int rc) {
  std::cout
      << "usage: vantage_bench_dds [--scenario F] [--runs N] [--domain D] [--buses per-role|one]\n"
         "                         [--method eets|eets+sqp] [--top N] [--json FILE] [--secure]\n"
         "                         [--round-trips N] [--list-rows]\n"
         "  Starts the real vantage_planner (next to this executable) on domains D..D+N-1\n"
         "  (default 200.., each within 200..215), plays world and agents over DDS\n"
         "  (localhost-only built-in profile) and prints the per-step latency\n"
         "  observations(k) published -> plan(k) received. --json FILE also writes the\n"
         "  table as JSON (milliseconds). --secure: DDS Security on every participant.\n"
         "  --round-trips N: bare Fast DDS round trips per run, the floor each latency is\n"
         "  also given as a multiple of (default 1000). --list-rows: the JSON row keys.\n";
  std::exit(rc);
}

Flags parse(int argc, char** argv) {
  Flags f;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "vantage_bench_dds: " << a << " needs a value\n";
        usage(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h")
      usage(0);
    else if (a == "--scenario")
      f.scenario = value();
    else if (a == "--runs")
      f.runs = std::stoi(value());
    else if (a == "--domain")
      f.domain = std::stoi(value());
    else if (a == "--method")
      f.method = value();
    else if (a == "--top")
      f.top = std::stoi(value());
    else if (a == "--json")
      f.json = value();
    else if (a == "--secure")
      f.secure = true;
    else if (a == "--round-trips")
      f.round_trips = std::stoi(value());
    else if (a == "--list-rows")
      f.list_rows = true;
    else if (a == "--buses") {
      const std::string b = value();
      if (b != "per-role" && b != "one") usage(2);
      f.one_bus = b == "one";
    } else {
      std::cerr << "vantage_bench_dds: unknown argument " << a << "\n";
      usage(2);
    }
  }
  if (f.secure && f.one_bus) {
    std::cerr << "vantage_bench_dds: --secure needs --buses per-role (one identity per Bus)\n";
    std::exit(2);
  }
  if (f.round_trips < 0) {
    std::cerr << "vantage_bench_dds: --round-trips must be >= 0\n";
    std::exit(2);
  }
  if (f.runs < 1 || f.domain < 200 || f.domain + f.runs - 1 > 215) {
    std::cerr << "vantage_bench_dds: domains must stay within 200..215 (got " << f.domain << ".."
              << f.domain + f.runs - 1 << ")\n";
    std::exit(2);
  }
  return f;
}

std::filesystem::path own_dir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path();
}

// ---------------------------------------------------------------- the planner process

class PlannerProcess {
 public:
  PlannerProcess(const std::filesystem::path& exe, const std::string& scenario, int domain,
                 const std::string& run_id, const std::string& method,
                 const std::string& security_dir) {
    std::vector<std::string> args{exe.string(),           "--scenario", scenario, "--domain",
                                  std::to_string(domain), "--run-id",   run_id};
    if (!method.empty()) {
      args.emplace_back("--method");
      args.push_back(method);
    }
    if (!security_dir.empty()) {
      args.emplace_back("--secure");
      args.push_back(security_dir);
    }
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      execv(argv[0], argv.data());
      std::perror("vantage_bench_dds: execv vantage_planner");
      _exit(127);
    }
  }
  ~PlannerProcess() {
    if (pid_ > 0 && !status_) {
      kill(pid_, SIGTERM);
      wait_exit(3s);
      if (!status_) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
      }
    }
  }
  PlannerProcess(const PlannerProcess&) = delete;
  PlannerProcess& operator=(const PlannerProcess&) = delete;

  /// Exit status once exited (waitpid status), nullopt on timeout.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (!status_) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        status_ = st;
        break;
      }
      if (Clock::now() > end) break;
      std::this_thread::sleep_for(5ms);
    }
    return status_;
  }
  [[nodiscard]] bool running() {
    if (status_) return false;
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) == pid_) status_ = st;
    return !status_;
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// ---------------------------------------------------------------- receiving side

struct StepArrivals {
  std::map<std::string, Clock::time_point> plan_at;
  std::map<std::string, vantage::PlanMsg> plans;
  std::optional<Clock::time_point> targets_at;
};

class Inbox {
 public:
  void plan(const vantage::PlanMsg& p, Clock::time_point at) {
    {
      std::lock_guard<std::mutex> lock(m_);
      auto& s = steps_[p.k];
      if (s.plan_at.count(p.robot_id)) return;  // only the first copy counts
      s.plan_at[p.robot_id] = at;
      s.plans[p.robot_id] = p;
    }
    cv_.notify_all();
  }
  void targets(int k, Clock::time_point at) {
    {
      std::lock_guard<std::mutex> lock(m_);
      auto& s = steps_[k];
      if (!s.targets_at) s.targets_at = at;
    }
    cv_.notify_all();
  }
  /// Waits until step k has a plan for every id in `robots` (none if empty) and targets.
  std::optional<StepArrivals> wait(int k, const std::vector<std::string>& robots,
                                   std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    const bool ok = cv_.wait_for(lock, timeout, [&] {
      const auto it = steps_.find(k);
      if (it == steps_.end() || !it->second.targets_at) return false;
      for (const auto& r : robots)
        if (!it->second.plan_at.count(r)) return false;
      return true;
    });
    if (!ok) return std::nullopt;
    return steps_.at(k);
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::map<int, StepArrivals> steps_;
};

/// A Bus and the thread that drains it. `plans_for`: the robot whose plans this Bus
/// delivers (an agent takes its own plan; "*" = every robot); `targets`: whether targets
/// samples received here count.
class Role {
 public:
  Role(BusOptions options, std::string plans_for, bool targets, Inbox& inbox)
      : bus_(std::make_unique<Bus>(std::move(options))),
        plans_for_(std::move(plans_for)),
        targets_(targets),
        inbox_(inbox) {}
  ~Role() { stop(); }
  Role(const Role&) = delete;
  Role& operator=(const Role&) = delete;

  void start() {
    thread_ = std::thread([this] {
      vantage::dds::Event event;
      while (!stop_.load()) {
        if (!bus_->wait(event, 50ms)) continue;
        const auto at = Clock::now();
        if (const auto* p = std::get_if<vantage::PlanMsg>(&event)) {
          if (plans_for_ == "*" || plans_for_ == p->robot_id) inbox_.plan(*p, at);
        } else if (const auto* t = std::get_if<vantage::TargetsMsg>(&event)) {
          if (targets_) inbox_.targets(t->k, at);
        }
      }
    });
  }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  Bus& bus() { return *bus_; }

 private:
  std::unique_ptr<Bus> bus_;
  std::string plans_for_;
  bool targets_;
  Inbox& inbox_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

void expect(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("discovery: " + what);
}

// ---------------------------------------------------------------- one run

struct StepSample {
  int run = 0;
  int k = 0;
  double latency_ms =
      0;  ///< observations published -> last plan received (k < T), or targets (k = T)
  double targets_ms = 0;  ///< observations published -> targets received
  double solve_ms = 0;    ///< PlanMsg::seconds (0 at k = T)
};

struct RunResult {
  std::vector<StepSample> steps;
  double discovery_ms = 0;
  double wall_ms = 0;  ///< the T + 1 steps, first clock to last targets
  double exit_ms = 0;  ///< final clock -> planner exited (its wait for acknowledgements included)
  std::vector<vantage::Pose> final_poses;  ///< x_r(T): the same in every run (deterministic)
};

RunResult run_once(const Flags& flags, const vantage::Scenario& scenario, int run, int domain) {
  const std::size_t n = scenario.robots.size();
  std::vector<std::string> ids;
  for (const auto& r : scenario.robots) ids.push_back(r.id);
  std::vector<std::string> target_ids;
  std::vector<Eigen::Vector2d> truth;
  for (const auto& t : scenario.targets) {
    target_ids.push_back(t.id);
    truth.push_back(t.position);
  }

  // Start the planner first: fork before this process has any DDS thread.
  const auto t_start = Clock::now();
  // The played world and agents join the planner's run (docs/protocol.md, "Runs").
  const std::string run_id = "bench-" + std::to_string(::getpid()) + "-" + std::to_string(domain);
  PlannerProcess planner(own_dir() / "vantage_planner", flags.scenario, domain, run_id,
                         flags.method, flags.security_dir);

  Inbox inbox;
  const vantage::dds::TopicLayout layout =
      vantage::dds::process_topic_layout(flags.secure, topic_layout_setting());
  // `identity` and `robot` matter with --secure only: as the runner sets up each process.
  auto options = [&](std::string name, std::vector<Topic> subs, std::vector<Topic> pubs,
                     const std::string& identity = {}, const std::string& robot = {}) {
    BusOptions o;
    o.domain = domain;  // profile_file empty: built-in localhost-only profile
    o.participant_name = std::move(name);
    o.run_id = run_id;
    o.subscriptions = std::move(subs);
    o.publications = std::move(pubs);
    o.known_robot_ids = ids;
    o.known_target_ids = target_ids;
    o.own_robot_id = robot;
    o.topic_layout = layout;  // the planner process's (VANTAGE_TOPIC_LAYOUT reaches it too)
    if (flags.secure) o.security = vantage::dds::security_files_in(flags.security_dir, identity);
    return o;
  };
  std::unique_ptr<Role> world;                // publishes clock (and truth); receives targets
  std::vector<std::unique_ptr<Role>> agents;  // publish observations (and done); receive plans
  if (flags.one_bus) {
    world = std::make_unique<Role>(
        options("bench", {Topic::plan, Topic::targets}, {Topic::clock, Topic::observations}), "*",
        true, inbox);
  } else {
    // Subscriptions and publications of the real processes (common/runner), centralised.
    world = std::make_unique<Role>(options(vantage::kWorldParticipantName,
                                           {Topic::robot_description, Topic::observations,
                                            Topic::plan, Topic::targets, Topic::done},
                                           {Topic::clock, Topic::truth}, vantage::kWorldIdentity),
                                   "", true, inbox);
    for (const auto& id : ids)
      agents.push_back(std::make_unique<Role>(
          options(vantage::agent_participant_name(id), {Topic::clock, Topic::truth, Topic::plan},
                  {Topic::robot_description, Topic::observations, Topic::done},
                  vantage::agent_identity(id), id),
          id, false, inbox));
  }
  auto agent_bus = [&](std::size_t i) -> Bus& {
    return flags.one_bus ? world->bus() : agents[i]->bus();
  };
  world->start();
  for (auto& a : agents) a->start();

  std::vector<vantage::agent::SimulatedRobot> bodies;
  for (std::size_t i = 0; i < n; ++i) bodies.emplace_back(scenario, i);
  if (!flags.one_bus) {
    for (const auto& t : scenario.targets)
      world->bus().publish(vantage::TruthMsg{.target_id = t.id, .position = t.position});
    for (std::size_t i = 0; i < n; ++i) {
      vantage::RobotSpec d = bodies[i].spec();
      d.pose = bodies[i].pose();
      agent_bus(i).publish(d);
    }
  }

  // Discovery: every endpoint of the planner matched with ours (counts include our own
  // local endpoints: see Bus::matched_readers).
  const auto limit = 15s;
  expect(world->bus().wait_for_peers(1, limit), "no peer");
  if (flags.one_bus) {
    Bus& b = world->bus();
    expect(b.wait_for_readers(Topic::clock, 1, limit), "planner's clock reader");
    expect(b.wait_for_readers(Topic::observations, 1, limit), "planner's observations reader");
    expect(b.wait_for_writers(Topic::plan, 1, limit), "planner's plan writer");
    expect(b.wait_for_writers(Topic::targets, 1, limit), "planner's targets writer");
  } else {
    Bus& w = world->bus();
    expect(w.wait_for_peers(n + 1, limit),
           "world sees " + std::to_string(w.peers().size()) + " peers");
    expect(w.wait_for_readers(Topic::clock, n + 1, limit),
           "clock readers " + std::to_string(w.matched_readers(Topic::clock)) + " of " +
               std::to_string(n + 1));
    // The planner's plan writers the world matches: one, or one per robot (per-robot topics).
    const std::size_t plan_writers = layout == vantage::dds::TopicLayout::per_robot ? n : 1;
    expect(w.wait_for_writers(Topic::plan, plan_writers, limit), "world: planner's plan writers");
    expect(w.wait_for_writers(Topic::targets, 1, limit), "world: planner's targets writer");
    for (std::size_t i = 0; i < n; ++i) {
      Bus& a = agents[i]->bus();
      // observations readers: planner and world (centralised agents do not read them)
      expect(a.wait_for_readers(Topic::observations, 2, limit),
             ids[i] + ": observations readers " +
                 std::to_string(a.matched_readers(Topic::observations)) + " of 2");
      expect(a.wait_for_writers(Topic::plan, 1, limit), ids[i] + ": planner's plan writer");
    }
  }
  std::this_thread::sleep_for(250ms);  // the planner's side of the matching
  const auto t_ready = Clock::now();
  if (!planner.running()) throw std::runtime_error("the planner exited before the first step");

  RunResult result;
  result.discovery_ms = std::chrono::duration<double, std::milli>(t_ready - t_start).count();
  for (int k = 0; k <= scenario.steps; ++k) {
    std::vector<vantage::ObservationsMsg> obs;
    for (auto& b : bodies) obs.push_back(b.observe(k, truth));
    world->bus().publish(vantage::ClockMsg{.k = k, .finished = false, .live_robots = ids});
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < n; ++i) agent_bus(i).publish(obs[i]);
    const bool last = k >= scenario.steps;
    const auto got = inbox.wait(k, last ? std::vector<std::string>{} : ids, 20s);
    if (!got)
      throw std::runtime_error("step " + std::to_string(k) + ": no plan/targets within 20 s" +
                               (planner.running() ? "" : " (the planner exited)"));
    StepSample s;
    s.run = run;
    s.k = k;
    s.targets_ms = std::chrono::duration<double, std::milli>(*got->targets_at - t0).count();
    auto t1 = *got->targets_at;
    if (!last) {
      t1 = t0;
      for (const auto& [id, at] : got->plan_at) t1 = std::max(t1, at);
      s.solve_ms = got->plans.at(ids.front()).seconds * 1e3;
    }
    s.latency_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    result.steps.push_back(s);
    if (!last)
      for (std::size_t i = 0; i < n; ++i) {
        const vantage::DoneMsg done =
            bodies[i].apply(k, got->plans.at(ids[i]).plan.controls, vantage::PlanSource::planner);
        if (!flags.one_bus) agent_bus(i).publish(done);
      }
  }
  result.wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_ready).count();
  world->bus().publish(
      vantage::ClockMsg{.k = scenario.steps + 1, .finished = true, .live_robots = ids});
  const auto t_final = Clock::now();
  const auto st = planner.wait_exit(10s);
  if (!st) throw std::runtime_error("the planner did not exit after the final clock");
  if (!WIFEXITED(*st) || WEXITSTATUS(*st) != 0)
    throw std::runtime_error("the planner exited with status " + std::to_string(*st));
  result.exit_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_final).count();
  for (const auto& b : bodies) result.final_poses.push_back(b.pose());
  for (auto& a : agents) a->stop();
  world->stop();
  return result;
}

// ---------------------------------------------------------------- statistics

double percentile(std::vector<double> v, double p) {  // nearest rank
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

/// One row of the table: nearest-rank percentiles, maximum and mean of `v`.
struct Summary {
  std::size_t n = 0;
  double p50 = 0, p90 = 0, p99 = 0, max = 0, mean = 0;
};

Summary summarise(const std::vector<double>& v) {
  Summary s;
  s.n = v.size();
  s.p50 = percentile(v, 50);
  s.p90 = percentile(v, 90);
  s.p99 = percentile(v, 99);
  s.max = percentile(v, 100);
  s.mean = v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  return s;
}

/// A latency's percentiles as multiples of the floor's same percentiles (n: the latency's);
/// zeros without a floor.
Summary in_round_trips(const Summary& latency, const Summary& floor) {
  auto over = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  Summary s;
  s.n = latency.n;
  s.p50 = over(latency.p50, floor.p50);
  s.p90 = over(latency.p90, floor.p90);
  s.p99 = over(latency.p99, floor.p99);
  s.max = over(latency.max, floor.max);
  s.mean = over(latency.mean, floor.mean);
  return s;
}

void row(const std::string& name, const Summary& s) {
  std::cout << "| " << std::left << std::setw(44) << name << std::right << " | " << std::setw(4)
            << s.n;
  for (double x : {s.p50, s.p90, s.p99, s.max, s.mean})
    std::cout << " | " << std::setw(8) << std::fixed << std::setprecision(3) << x;
  std::cout << " |\n";
}

void write_json(const std::string& path, const vantage::Scenario& scenario, bool secure, int runs,
                const std::vector<std::pair<std::string, Summary>>& rows) {
  nlohmann::ordered_json out;
  out["scenario"] = scenario.name;
  out["method"] = vantage::to_string(scenario.planner.method);
  out["secure"] = secure;
  out["topic_layout"] = vantage::dds::process_topic_layout(secure, topic_layout_setting()) ==
                                vantage::dds::TopicLayout::per_robot
                            ? "per-robot"
                            : "shared";
  out["runs"] = runs;
  out["steps"] = scenario.steps;
  nlohmann::ordered_json& table = out["rows"] = nlohmann::ordered_json::object();
  for (const auto& [key, s] : rows)
    table[key] = {{"n", s.n},     {"p50", s.p50}, {"p90", s.p90},
                  {"p99", s.p99}, {"max", s.max}, {"mean", s.mean}};
  std::ofstream file(path);
  file << out.dump() << "\n";
  if (!file) throw std::runtime_error("cannot write " + path);
}

}  // namespace

/// The certificates of a --secure bench, in a temporary directory removed at the end.
class Certificates {
 public:
  explicit Certificates(const vantage::Scenario& scenario)
      : dir_(std::filesystem::temp_directory_path() /
             ("vantage-bench-dds-security-" + std::to_string(getpid()))) {
    std::string command = std::string("bash ") + VANTAGE_SOURCE_DIR +
                          "/deploy/security/make-certs.sh --out " + dir_.string();
    for (const auto& r : scenario.robots) command += " " + r.id;
    command += " >/dev/null";
    if (std::system(command.c_str()) != 0)
      throw std::runtime_error("make-certs.sh failed: " + command);
  }
  ~Certificates() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  Certificates(const Certificates&) = delete;
  Certificates& operator=(const Certificates&) = delete;
  [[nodiscard]] std::string dir() const { return dir_.string(); }

 private:
  std::filesystem::path dir_;
};

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == kPongFlag)
    return vantage::bench::run_pong(std::stoi(argv[2]), 10s);
  Flags flags = parse(argc, argv);
  if (flags.list_rows) {
    for (const auto& [key, label] : row_labels(0)) std::cout << key << "\n";
    return 0;
  }
  try {
    vantage::Scenario scenario = vantage::load_scenario(flags.scenario);
    if (!flags.method.empty()) {
      const vantage::Expected<vantage::PlanningMethod> method = vantage::parse_method(flags.method);
      if (!method.ok()) throw std::invalid_argument("--method: expected eets or eets+sqp");
      scenario.planner.method = method.value();
    }
    if (scenario.planner.mode != vantage::PlanningMode::centralised)
      throw std::invalid_argument("the scenario is decentralised: no planner process to measure");
    std::optional<Certificates> certificates;
    if (flags.secure) {
      certificates.emplace(scenario);
      flags.security_dir = certificates->dir();
    }
    std::cout << "vantage_bench_dds: " << scenario.name << " (" << scenario.robots.size()
              << " robots, " << scenario.targets.size() << " targets, " << scenario.steps
              << " steps), " << vantage::to_string(scenario.planner.method) << ", " << flags.runs
              << " runs on DDS domains " << flags.domain << ".." << flags.domain + flags.runs - 1
              << ", localhost-only built-in profile" << (flags.secure ? ", DDS Security" : "")
              << (vantage::dds::process_topic_layout(flags.secure, topic_layout_setting()) ==
                          vantage::dds::TopicLayout::per_robot
                      ? ", per-robot topics"
                      : "")
              << "\n"
              << "  buses: "
              << (flags.one_bus ? "one Bus 'bench' for world and agents"
                                : "one Bus per role (world, agent/<id> ...), as the real processes")
              << "; planner: " << (own_dir() / "vantage_planner").string() << "\n";

    std::vector<StepSample> all;
    std::vector<double> round_trip;
    std::vector<vantage::Pose> final_poses;
    bool same_trajectory = true;
    for (int r = 0; r < flags.runs; ++r) {
      const RunResult res = run_once(flags, scenario, r + 1, flags.domain + r);
      if (r == 0) final_poses = res.final_poses;
      for (std::size_t i = 0; i < final_poses.size(); ++i)
        same_trajectory = same_trajectory && final_poses[i] == res.final_poses[i];
      std::cout << "  run " << r + 1 << " (domain " << flags.domain + r << "): discovery + settle "
                << std::fixed << std::setprecision(0) << res.discovery_ms << " ms, "
                << scenario.steps + 1 << " steps in " << res.wall_ms << " ms, planner exit "
                << res.exit_ms << " ms after the final clock\n";
      all.insert(all.end(), res.steps.begin(), res.steps.end());
      if (flags.round_trips > 0) {
        const auto trips = vantage::bench::measure_round_trips(
            std::filesystem::read_symlink("/proc/self/exe"), kPongFlag, flags.domain + r,
            flags.round_trips, kRoundTripWarmup);
        round_trip.insert(round_trip.end(), trips.begin(), trips.end());
      }
    }

    std::cout << "  final poses x_r(" << scenario.steps << "):" << std::setprecision(6);
    for (std::size_t i = 0; i < final_poses.size(); ++i)
      std::cout << " " << scenario.robots[i].id << " (" << final_poses[i].x << ", "
                << final_poses[i].y << ", " << final_poses[i].phi << ")";
    std::cout << (same_trajectory ? ", identical in every run\n" : ", DIFFERENT between runs\n");

    std::vector<double> lat, solve, over, tgt, warm, warm_solve, last;
    for (const auto& s : all) {
      if (s.k == 0) {
        warm.push_back(s.latency_ms);
        warm_solve.push_back(s.solve_ms);
      } else if (s.k == scenario.steps) {
        last.push_back(s.latency_ms);
      } else {
        lat.push_back(s.latency_ms);
        solve.push_back(s.solve_ms);
        over.push_back(s.latency_ms - s.solve_ms);
        tgt.push_back(s.targets_ms);
      }
    }
    std::cout << "\n| " << std::left << std::setw(44)
              << "[ms], steps k = 1.." + std::to_string(scenario.steps - 1) + " of all runs"
              << std::right << " |    n |      p50 |      p90 |      p99 |      max |     mean |\n"
              << "|" << std::string(46, '-')
              << "|-----:|---------:|---------:|---------:|---------:|---------:|\n";
    const Summary floor = summarise(round_trip);
    const std::map<std::string, Summary> summary_of = {
        {"latency_plans", summarise(lat)},
        {"latency_targets", summarise(tgt)},
        {"solve", summarise(solve)},
        {"overhead", summarise(over)},
        {"warmup_latency", summarise(warm)},
        {"warmup_solve", summarise(warm_solve)},
        {"last_targets", summarise(last)},
        {"round_trip", floor},
        {"latency_plans_in_round_trips", in_round_trips(summarise(lat), floor)},
        {"latency_targets_in_round_trips", in_round_trips(summarise(tgt), floor)},
    };
    std::vector<std::pair<std::string, Summary>> summaries;
    for (const auto& [key, label] : row_labels(scenario.steps)) {
      if (round_trip.empty() && key.find("round_trip") != std::string::npos)
        continue;  // --round-trips 0: no floor
      summaries.emplace_back(key, summary_of.at(key));
      row(label, summaries.back().second);
    }
    if (!flags.json.empty()) write_json(flags.json, scenario, flags.secure, flags.runs, summaries);

    std::vector<StepSample> sorted;
    for (const auto& s : all)
      if (s.k > 0 && s.k < scenario.steps) sorted.push_back(s);
    std::sort(sorted.begin(), sorted.end(),
              [](const auto& a, const auto& b) { return a.latency_ms > b.latency_ms; });
    std::cout << "\nslowest steps (k = 1.." << scenario.steps - 1 << "):\n";
    for (int i = 0; i < flags.top && i < static_cast<int>(sorted.size()); ++i) {
      const auto& s = sorted[static_cast<std::size_t>(i)];
      std::cout << "  run " << s.run << " k = " << std::setw(2) << s.k << ": latency "
                << std::setprecision(3) << s.latency_ms << " ms, solve " << s.solve_ms
                << " ms, targets after " << s.targets_ms << " ms\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "vantage_bench_dds: " << e.what() << std::endl;
    return 1;
  }
}
