#include "vantage/cli/run_command.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <vector>

#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/app/run_report.hpp"
#include "vantage/cli/certs_command.hpp"
#include "vantage/cli/domain_lock.hpp"
#include "vantage/cli/plan_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/io/record.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/planning/search_size.hpp"
#include "vantage/protocol/messages.hpp"
#include "vantage/protocol/run_id.hpp"
#include "vantage/view/live_server.hpp"
#include "vantage/world/run_output.hpp"

namespace vantage::cli {

std::vector<LostRobot> lost_robots(const Scenario& scenario, const std::vector<RecordLine>& record,
                                   const std::map<std::string, int>& world_logged) {
  std::vector<LostRobot> lost;
  if (record.empty()) return lost;
  auto find = [](const RecordLine& line, const std::string& id) -> const RecordRobot* {
    for (const RecordRobot& r : line.robots)
      if (r.id == id) return &r;
    return nullptr;
  };
  for (const RobotSpec& robot : scenario.robots) {
    if (find(record.back(), robot.id)) continue;
    if (const auto logged = world_logged.find(robot.id); logged != world_logged.end()) {
      lost.push_back({robot.id, logged->second});
      continue;
    }
    LostRobot gone{robot.id, 0};  // in no line at all: never took part
    for (std::size_t i = record.size() - 1; i-- > 0;) {
      if (const RecordRobot* last = find(record[i], robot.id)) {
        gone.step = last->omega ? record[i].k + 1 : record[i].k;
        break;
      }
    }
    lost.push_back(gone);
  }
  return lost;
}

std::uint64_t late_bearings(const std::vector<RecordLine>& record) {
  std::uint64_t late = 0;
  for (const RecordLine& line : record)
    for (const RecordObservation& o : line.observations)
      if (o.taken_at) ++late;
  return late;
}

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_launcher_signal(int) { g_interrupted = 1; }

/// After the world has ended the run, the others get this long to end on their own (their
/// own wait for the acknowledgement of their last samples is at most 0.3 s; one that missed
/// the final clock notices the world's loss after its
/// 1 s lease) before they are stopped.
constexpr auto kAfterWorldGrace = std::chrono::seconds(3);
/// SIGTERM first; SIGKILL for those still running this long after.
constexpr auto kStopGrace = std::chrono::seconds(3);

std::filesystem::path bin_dir() {
  if (const char* env = std::getenv("VANTAGE_BIN_DIR"); env && *env) return env;
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : self.parent_path();
}

enum class Role { world, planner, agent };

struct Child {
  std::string label;  ///< "world", "planner", "agent r1"
  Role role = Role::agent;
  pid_t pid = -1;
  int out_fd = -1, err_fd = -1;
  std::string out_buf, err_buf;
  bool exited = false;
  int status = 0;
  std::uint64_t rejected = 0;  ///< from its end-of-run report line
  /// Paced start (--secure): the pipe on which the child reports its peers (--report-peers-fd)
  /// and the last number it reported (-1: none yet).
  int peers_fd = -1;
  std::string peers_buf;
  int peers = -1;
  std::map<std::string, int> robots_lost;  ///< the world's: robot id -> the step it logged
};

/// How a child ended: "exited with 4 (the world was lost)", "killed by signal 9".
std::string ending(int status) {
  if (WIFEXITED(status))
    return "exited with " + std::to_string(WEXITSTATUS(status)) + " (" +
           app::describe_exit_code(WEXITSTATUS(status)) + ")";
  if (WIFSIGNALED(status))
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  return "ended with status " + std::to_string(status);
}

bool ended_ok(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

/// The file descriptor on which a child of a paced start reports its peers.
constexpr int kPeersFd = 3;

/// Starts a child. `report_peers`: it reports its peers on a pipe (Child::peers_fd).
Child spawn(const std::string& label, Role role, const std::filesystem::path& exe,
            std::vector<std::string> args, bool report_peers) {
  if (!std::filesystem::exists(exe))
    throw std::runtime_error("cannot find " + exe.string() + " (set VANTAGE_BIN_DIR)");
  int out[2], err[2], peers[2] = {-1, -1};
  if (pipe(out) != 0 || pipe(err) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  if (report_peers) {
    if (pipe(peers) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    args.emplace_back("--report-peers-fd");
    args.push_back(std::to_string(kPeersFd));
  }
  const pid_t launcher = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // A launcher that is SIGKILLed cannot stop its children: the kernel sends each the
    // SIGTERM they stop on (exit 130) when it dies (docs/failures.md). The signal is armed
    // only now, so a launcher that died since fork() is noticed by the child itself. It
    // survives execv(), and it is tied to this (the launcher's main) thread.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != launcher) _exit(app::exit_code::interrupted);
    if (report_peers) {
      // Above the descriptors dup2 writes to, then onto kPeersFd (one of them may be it).
      const int report = fcntl(peers[1], F_DUPFD, 10);
      dup2(report, kPeersFd);
      close(report);
      close(peers[0]);
      close(peers[1]);
    }
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    close(out[0]);
    close(out[1]);
    close(err[0]);
    close(err[1]);
    std::vector<char*> argv;
    std::string exe_s = exe.string();
    argv.push_back(exe_s.data());
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe_s.c_str(), argv.data());
    std::fprintf(stderr, "exec %s: %s\n", exe_s.c_str(), std::strerror(errno));
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  fcntl(out[0], F_SETFL, O_NONBLOCK);
  fcntl(err[0], F_SETFL, O_NONBLOCK);
  Child c;
  if (report_peers) {
    close(peers[1]);
    fcntl(peers[0], F_SETFL, O_NONBLOCK);
    c.peers_fd = peers[0];
  }
  c.label = label;
  c.role = role;
  c.pid = pid;
  c.out_fd = out[0];
  c.err_fd = err[0];
  return c;
}

/// One line of a child's output, labelled: "[<label>] <line>". A log line of the child
/// already starts with its label (the processes log as "[world] ...", "[agent r1] ...",
/// vantage/app/logging.hpp) and is passed on as it is.
void print_labelled(std::ostream& os, const std::string& label, std::string_view line) {
  const std::string prefix = "[" + label + "] ";
  if (line.substr(0, prefix.size()) == prefix)
    os << line << std::endl;
  else
    os << prefix << line << std::endl;
}

/// Reads what is available; hands every complete line on to `on_line`.
template <class OnLine>
void pump(int& fd, std::string& buf, OnLine on_line) {
  if (fd < 0) return;
  char chunk[4096];
  for (;;) {
    const ssize_t n = read(fd, chunk, sizeof chunk);
    if (n > 0) {
      buf.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) {  // EOF
      if (!buf.empty()) on_line(std::string_view(buf));
      buf.clear();
      close(fd);
      fd = -1;
    }
    break;
  }
  std::size_t nl;
  while ((nl = buf.find('\n')) != std::string::npos) {
    on_line(std::string_view(buf).substr(0, nl));
    buf.erase(0, nl + 1);
  }
}

void pump_child(Child& c) {
  pump(c.peers_fd, c.peers_buf, [&](std::string_view line) {
    int n = 0;
    if (std::from_chars(line.data(), line.data() + line.size(), n).ec != std::errc()) return;
    c.peers = n;
    app::logger().debug("run: " + c.label + " has " + std::to_string(n) + " peers");
  });
  pump(c.out_fd, c.out_buf,
       [&](std::string_view line) { print_labelled(std::cout, c.label, line); });
  pump(c.err_fd, c.err_buf, [&](std::string_view line) {
    if (const auto n = app::rejected_in_report_line(line)) c.rejected += *n;
    if (c.role == Role::world)
      if (auto lost = world::robot_lost_in_log_line(line))
        c.robots_lost.emplace(std::move(lost->id), lost->step);
    print_labelled(std::cerr, c.label, line);
  });
}

void signal_all(std::vector<Child>& children, int sig) {
  for (auto& c : children)
    if (!c.exited) kill(c.pid, sig);
}

/// SIGTERM to every child, SIGKILL to those still running kStopGrace later; reaps them all.
void stop_all(std::vector<Child>& children);

/// The domain of the run, with its lock held for the launcher's lifetime: the one asked
/// for, or the first free one (docs/protocol.md, "Runs").
struct DomainChoice {
  int domain = 0;
  std::optional<DomainLock> lock;
  std::string how;  ///< for the start line
};

DomainChoice choose_domain(const RunFlags& flags, const Logger& log) {
  DomainChoice choice;
  if (flags.domain) {
    choice.domain = *flags.domain;
    choice.how = "as asked";
    try {
      choice.lock = DomainLock::try_lock(choice.domain);
    } catch (const std::exception& e) {
      log.debug(std::string("run: ") + e.what());
    }
    if (!choice.lock)
      log.info("run: another vantage run on this machine uses DDS domain " +
               std::to_string(choice.domain) + " too; the run ids keep the two apart");
    return choice;
  }
  choice.lock = lock_free_domain(static_cast<unsigned>(getpid()));
  if (!choice.lock)
    throw std::runtime_error("no free DDS domain on this machine (every domain 0.." +
                             std::to_string(kMaxDomainId) +
                             " is in use or locked); give one with --domain");
  choice.domain = choice.lock->domain();
  choice.how = "free";
  return choice;
}

/// The Vantage processes of a run: the world, the planner when centralised, an agent per robot.
std::size_t vantage_processes(const Scenario& scenario) {
  return 1 + (scenario.planner.mode == PlanningMode::centralised ? 1 : 0) + scenario.robots.size();
}

/// The processes of the run and their command lines.
struct Launch {
  std::string label;
  Role role;
  std::string exe;
  std::vector<std::string> args;
};

}  // namespace

std::string launched_discovery(const RunFlags& flags) {
  if (!flags.discovery.empty()) return flags.discovery;
  if (const char* env = std::getenv("VANTAGE_DDS_DISCOVERY"); env != nullptr && *env != '\0')
    return {};
  // Only Vantage processes the launcher starts itself are in the run, so the static table is
  // complete; DDS Security protects dynamic discovery's announcements (docs/protocol.md).
  return flags.secure ? "dynamic" : "static";
}

namespace {

std::vector<Launch> launches(const RunFlags& flags, const Scenario& scenario, int domain,
                             const std::string& run_id, const std::string& security) {
  std::vector<std::string> common{"--scenario", flags.scenario,
                                  "--domain",   std::to_string(domain),
                                  "--run-id",   run_id,
                                  "--mode",     to_string(scenario.planner.mode),
                                  "--method",   to_string(scenario.planner.method)};
  if (!flags.profile.empty()) {
    common.push_back("--dds-profile");
    common.push_back(flags.profile);
  }
  if (flags.realtime) common.emplace_back("--realtime");
  if (!security.empty()) {
    common.emplace_back("--secure");
    common.push_back(security);
  }
  if (const std::string discovery = launched_discovery(flags); !discovery.empty()) {
    common.emplace_back("--discovery");
    common.push_back(discovery);
  }
  common.emplace_back("--log-level");
  common.emplace_back(app::to_string(flags.log_level));
  // A run id the launcher made itself is new, and the launcher starts each process once:
  // nobody else can be in this run, so the start-up look for a namesake would only cost
  // its window (0.5 s) on every run. A run id the user gave may be shared: keep the look.
  if (flags.run_id.empty()) {
    common.emplace_back("--discovery-window");
    common.emplace_back("0");
  } else {
    // All the processes of this launcher start as one: of two launchers of one run id
    // started at once, the processes of the earlier one all go on, those of the later one
    // all refuse (docs/protocol.md, "Runs"). Per process starts could split them.
    common.emplace_back("--start-key");
    common.push_back(to_string(start_key_now()));
  }

  std::vector<Launch> all;
  auto world_args = common;
  for (const char* a : {"--out", flags.out.c_str()}) world_args.emplace_back(a);
  if (!flags.quiet) world_args.emplace_back("--progress");
  if (flags.no_mcap) world_args.emplace_back("--no-mcap");
  if (flags.no_view_feed) world_args.emplace_back("--no-view-feed");
  if (flags.view_port) {
    for (const std::string& a : {std::string("--view"), std::to_string(*flags.view_port),
                                 std::string("--view-address"), flags.view_address})
      world_args.push_back(a);
    if (flags.view_queue)
      for (const std::string& a : {std::string("--view-queue"), std::to_string(*flags.view_queue)})
        world_args.push_back(a);
    if (flags.view_wait > 0)
      for (const std::string& a : {std::string("--view-wait"), std::to_string(flags.view_wait)})
        world_args.push_back(a);
  }
  if (flags.strict) world_args.emplace_back("--strict");
  if (flags.ros2) {
    for (const char* a : {"--ros2", "--ros2-frame", flags.ros2_frame.c_str()})
      world_args.emplace_back(a);
  }
  if (flags.allow_unfused != 0) {
    world_args.emplace_back("--allow-unfused");
    world_args.push_back(std::to_string(flags.allow_unfused));
  }
  if (!security.empty()) {
    // A paced start (Supervisor::pace) takes a few seconds per process on a loaded machine:
    // the world waits for its robots as long as the start may take, not the 30 s default.
    const std::size_t processes = vantage_processes(scenario);
    world_args.emplace_back("--startup-timeout");
    world_args.push_back(std::to_string(30 + 10 * processes));
  }
  all.push_back({"world", Role::world, "vantage_world", world_args});
  if (scenario.planner.mode == PlanningMode::centralised) {
    auto planner_args = common;
    if (flags.plan_budget) {
      planner_args.emplace_back("--plan-budget");
      planner_args.push_back(std::to_string(*flags.plan_budget));
    }
    if (flags.threads != 1) {
      planner_args.emplace_back("--threads");
      planner_args.push_back(std::to_string(flags.threads));
    }
    if (flags.node_budget != 0) {
      planner_args.emplace_back("--node-budget");
      planner_args.push_back(std::to_string(flags.node_budget));
    }
    all.push_back({"planner", Role::planner, "vantage_planner", planner_args});
  }
  for (const auto& r : scenario.robots) {
    auto agent_args = common;
    agent_args.emplace_back("--robot");
    agent_args.push_back(r.id);
    all.push_back({"agent " + r.id, Role::agent, "vantage_agent", agent_args});
  }
  return all;
}

/// Exit codes of a process that say the run as a whole is wrong (its input, its run id, its
/// outputs, its world), not that this one process was lost: they end the run whoever
/// reports them, and the launcher passes them on.
bool ends_the_run(int code) {
  switch (code) {
    case app::exit_code::bad_input:
    case app::exit_code::strict_loss:
    case app::exit_code::output_error:
    case app::exit_code::run_conflict:
    case app::exit_code::no_world:
      return true;
    default:
      return false;
  }
}

/// Watches the processes of a run until they have all ended, deciding for each one that
/// ends before the run is over what that means for the run (docs/failures.md):
///   * the world: the run is over; it completed the record if it exited 0, else the run
///     failed with its code (or failed, when it crashed);
///   * an agent that crashed, was killed or failed: the run goes on without that robot (the
///     world drops it after its lease), unless --strict;
///   * the planner likewise: the world decides whether the run can go on without it (today
///     it fails the run; with planner failover the agents plan on), unless --strict;
///   * any process exiting with a code that ends_the_run(): the run fails with that code;
///   * an agent or the planner that lost the world: the world's own exit follows and says
///     why; if it does not (a world that hangs), the run fails with world_lost.
class Supervisor {
 public:
  Supervisor(std::vector<Child> children, bool strict, Logger log)
      : children_(std::move(children)), strict_(strict), log_(std::move(log)) {}

  /// A paced start (--secure): the processes of `rest` are started one at a time by `start`,
  /// each once the one before it has authenticated every process started before that one
  /// (it reports its peers, Child::peers), or kPaceBound after its start. Started at once,
  /// 18 processes' DDS Security handshakes (certificates and permissions of ~5 KB each, resent
  /// while unanswered) overflow the sockets of 2 cores: announcements are lost, leases expire
  /// and the handshakes start again (docs/protocol.md, "Security").
  void pace(std::vector<Launch> rest, std::function<Child(const Launch&)> start) {
    pending_ = std::move(rest);
    start_ = std::move(start);
    pace_deadline_ = std::chrono::steady_clock::now() + kPaceBound;
  }

  /// Returns the launcher's exit code so far (ok until something ended the run).
  int supervise() {
    for (;;) {
      wait_for_output();
      // Before reaping: a terminal's Ctrl-C reaches the children too, and their exit on it
      // is no loss.
      if (g_interrupted && !stopping_)
        stop(app::exit_code::interrupted, "interrupted; stopping every process", true);
      for (auto& c : children_) {
        pump_child(c);
        reap(c);
      }
      if (!stopping_) start_next_when_ready();
      const auto now = std::chrono::steady_clock::now();
      if (world_lost_ && !world_ended_ && !stopping_ && now > world_lost_->deadline)
        stop(app::exit_code::world_lost,
             world_lost_->who + ", and the world did not end; stopping the others");
      if (now > after_world_deadline_ && !stopping_) {
        log_.warn("run: " + still_running() + " still running " +
                  std::to_string(kAfterWorldGrace.count()) +
                  " s after the world ended; stopping them");
        stopping_ = true;
        signal_all(children_, SIGTERM);
        kill_deadline_ = now + kStopGrace;
      }
      if (now > kill_deadline_) signal_all(children_, SIGKILL);
      if (all_done()) return rc_;
    }
  }

  [[nodiscard]] const std::vector<Child>& children() const { return children_; }
  /// The processes lost during the run (by label: "agent r3", "planner") and how they
  /// ended ("killed by signal 9 (Killed)").
  [[nodiscard]] const std::map<std::string, std::string>& losses() const { return losses_; }

 private:
  /// How long a paced start waits for a process to authenticate the ones before it.
  static constexpr std::chrono::seconds kPaceBound{20};

  void start_next_when_ready() {
    if (pending_.empty()) return;
    const Child& last = children_.back();
    const int before = static_cast<int>(children_.size()) - 1;  // started before `last`
    const auto now = std::chrono::steady_clock::now();
    if (!last.exited && last.peers < before) {
      if (now < pace_deadline_) return;
      log_.warn("run: " + last.label + " authenticated " + std::to_string(std::max(last.peers, 0)) +
                " of the " + std::to_string(before) + " processes started before it within " +
                std::to_string(kPaceBound.count()) + " s: starting the next one anyway");
    }
    try {
      children_.push_back(start_(pending_.front()));
    } catch (const std::exception& e) {
      pending_.clear();
      return stop(app::exit_code::failed, e.what());
    }
    pending_.erase(pending_.begin());
    pace_deadline_ = now + kPaceBound;
  }

  void wait_for_output() {
    std::vector<pollfd> fds;
    for (auto& c : children_) {
      if (c.peers_fd >= 0) fds.push_back({c.peers_fd, POLLIN, 0});
      if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
      if (c.err_fd >= 0) fds.push_back({c.err_fd, POLLIN, 0});
    }
    if (!fds.empty())
      poll(fds.data(), fds.size(), 50);
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  void reap(Child& c) {
    if (c.exited) return;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) != c.pid) return;
    c.exited = true;
    c.status = status;
    log_.debug("run: " + c.label + " (pid " + std::to_string(c.pid) + ") " + ending(status));
    if (!stopping_) on_end(c);
  }

  void on_end(const Child& c) {
    const int code = WIFEXITED(c.status) ? WEXITSTATUS(c.status) : -1;
    if (c.role == Role::world) {
      world_ended_ = true;
      if (ended_ok(c.status)) {
        if (!all_done())
          after_world_deadline_ = std::chrono::steady_clock::now() + kAfterWorldGrace;
        return;
      }
      return stop(code > 0 ? code : app::exit_code::failed,
                  "the world " + ending(c.status) + "; stopping the others");
    }
    if (ended_ok(c.status)) return;  // after the final clock, as it should
    if (world_ended_) {
      // The record is the world's, and it has ended: nothing of the run is lost any more.
      log_.warn("run: " + c.label + " " + ending(c.status) + " after the world ended");
      return;
    }
    if (code == app::exit_code::world_lost) {
      // The world's own exit says why (a full disk, a crash), and comes a moment later than
      // its participant's goodbye; a world that hangs never exits, hence the bound.
      if (!world_lost_)
        world_lost_ = WorldLost{c.label + " " + ending(c.status),
                                std::chrono::steady_clock::now() + kStopGrace};
      return;
    }
    if (ends_the_run(code))
      return stop(code, c.label + " " + ending(c.status) + "; stopping the others");
    if (strict_)
      return stop(app::exit_code::strict_loss,
                  c.label + " " + ending(c.status) +
                      ": --strict fails the run on any loss; stopping the others");
    losses_[c.label] = ending(c.status);
    if (c.role == Role::agent)
      log_.warn("run: " + c.label + " " + ending(c.status) +
                "; the run goes on without its robot (the world drops it when its lease expires)");
    else
      log_.warn("run: the planner " + ending(c.status) +
                "; the world decides whether the run can go on without it");
  }

  void stop(int rc, const std::string& why, bool interrupted = false) {
    rc_ = rc;
    stopping_ = true;
    pending_.clear();
    std::string earlier;  // what was lost before, which is often why the run failed now
    for (const auto& [label, how] : losses_)
      earlier += (earlier.empty() ? " (earlier: " : "; ") + label + " " + how;
    if (!earlier.empty()) earlier += ")";
    if (interrupted)
      log_.warn("run: " + why + earlier);
    else
      log_.error("run: " + why + earlier);
    signal_all(children_, SIGTERM);
    kill_deadline_ = std::chrono::steady_clock::now() + kStopGrace;
  }

  [[nodiscard]] bool all_done() const {
    return std::all_of(children_.begin(), children_.end(),
                       [](const Child& c) { return c.exited && c.out_fd < 0 && c.err_fd < 0; });
  }

  [[nodiscard]] std::string still_running() const {
    std::string names;
    for (const auto& c : children_)
      if (!c.exited) names += (names.empty() ? "" : ", ") + c.label;
    return names;
  }

  std::vector<Child> children_;
  bool strict_;
  Logger log_;
  std::vector<Launch> pending_;  ///< a paced start's processes not started yet
  std::function<Child(const Launch&)> start_;
  std::chrono::steady_clock::time_point pace_deadline_;
  int rc_ = app::exit_code::ok;
  bool stopping_ = false;
  bool world_ended_ = false;
  std::map<std::string, std::string> losses_;
  struct WorldLost {
    std::string who;  ///< the first process that reported it, and how
    std::chrono::steady_clock::time_point deadline;
  };
  std::optional<WorldLost> world_lost_;
  std::chrono::steady_clock::time_point after_world_deadline_ =
      std::chrono::steady_clock::time_point::max();
  std::chrono::steady_clock::time_point kill_deadline_ =
      std::chrono::steady_clock::time_point::max();
};

void stop_all(std::vector<Child>& children) {
  signal_all(children, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + kStopGrace;
  for (auto& c : children) {
    while (!c.exited && waitpid(c.pid, &c.status, WNOHANG) != c.pid) {
      if (std::chrono::steady_clock::now() > deadline) kill(c.pid, SIGKILL);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    c.exited = true;
  }
}

/// The summary's account of what degraded (docs/failures.md): robots lost and at which
/// step, processes lost, samples late and rejected.
void print_degradation(std::ostream& out, const Scenario& scenario,
                       const std::vector<RecordLine>& record, const Supervisor& supervisor) {
  std::map<std::string, int> world_logged;
  for (const Child& c : supervisor.children())
    world_logged.insert(c.robots_lost.begin(), c.robots_lost.end());
  const std::vector<LostRobot> lost = lost_robots(scenario, record, world_logged);
  const auto& processes = supervisor.losses();
  out << "  robots lost: ";
  if (lost.empty()) out << "none";
  for (std::size_t i = 0; i < lost.size(); ++i) {
    out << (i ? ", " : "") << lost[i].id << " at step " << lost[i].step;
    // A robot whose process is alive but cut off is dropped after its lease just the same.
    const auto how = processes.find("agent " + lost[i].id);
    out << (how != processes.end() ? " (its agent " + how->second + ")"
                                   : " (its agent's lease expired)");
  }
  out << "\n";
  if (const auto planner = processes.find("planner"); planner != processes.end())
    out << "  planner lost: " << planner->second << "; the world completed the run without it\n";
  std::uint64_t rejected = 0;
  std::string per_process;
  for (const Child& c : supervisor.children()) {
    rejected += c.rejected;
    if (c.rejected)
      per_process += (per_process.empty() ? "" : ", ") + c.label + " " + std::to_string(c.rejected);
  }
  out << "  samples: " << late_bearings(record) << " bearings fused late, " << rejected
      << " rejected" << (per_process.empty() ? "" : " (" + per_process + ")")
      << "; retransmissions are not measured\n";
}

}  // namespace

namespace {

// The live view's port must be free before anything starts: a run must not go on silently
// without its view (docs/view.md).
void require_view_port_free(const std::string& address, int port) {
  if (const std::string why = view::live_view_port_problem(address, port); !why.empty())
    throw std::invalid_argument("run: " + why);
}

}  // namespace

int run_distributed(const RunFlags& given_flags) {
  RunFlags flags = given_flags;  // --no-view-feed may be added below
  const Logger log = app::logger();
  const auto start = std::chrono::steady_clock::now();
  Scenario scenario = load_scenario(flags.scenario);  // refused here, before any process starts
  if (flags.view_port) require_view_port_free(flags.view_address, *flags.view_port);
  PlannerOverrides overrides;
  if (!flags.mode.empty()) overrides.mode = flags.mode;
  if (!flags.method.empty()) overrides.method = flags.method;
  apply_overrides(scenario, overrides);
  // Lockstep without a plan budget: every plan runs to its proven optimum. In real time the
  // planner stops each search at its deadline in the step (docs/protocol.md).
  if (!flags.realtime)
    if (const Status why = ros2_lockstep_refusal(scenario); !why.ok())
      throw std::invalid_argument("run: " + why.message());
  if (!flags.plan_budget && flags.node_budget == 0 && !flags.realtime)
    if (const Status why = exact_search_refusal(scenario); !why.ok())
      throw std::invalid_argument("run: " + why.message());
  // Discovery on the built-in profile reaches participant ids 0..31 of the domain only: more
  // processes would start and never find each other (docs/protocol.md).
  std::size_t ros2_participants =
      0;  // an agent of a ROS 2 robot has a second participant (docs/ros2.md)
  for (const RobotSpec& r : scenario.robots) ros2_participants += r.io == RobotIoKind::ros2 ? 1 : 0;
  if (flags.ros2) ++ros2_participants;  // the world's mirror
  const std::size_t processes = vantage_processes(scenario) + ros2_participants;
  // The world's view feed is a participant too (docs/view.md, "Joining a run"): left out
  // rather than refusing a run that fits without it.
  if (flags.profile.empty() && !flags.secure && !flags.no_view_feed &&
      processes + 1 > static_cast<std::size_t>(kParticipantIdsPerDomain)) {
    log.info("run: no view feed for vantage_view: the run's " + std::to_string(processes) +
             " participants leave the built-in profile no participant id for it");
    flags.no_view_feed = true;
  }
  if (flags.profile.empty() && processes > static_cast<std::size_t>(kParticipantIdsPerDomain))
    throw std::invalid_argument(
        "run: " + std::to_string(scenario.robots.size()) + " robots make " +
        std::to_string(processes) + " processes (the world, " +
        (processes > scenario.robots.size() + 1 ? "the planner, " : "") +
        "an agent per robot), but the built-in localhost profile finds at most " +
        std::to_string(kParticipantIdsPerDomain) +
        " per DDS domain; give a profile with a larger maxInitialPeersRange (--dds-profile)");
  if (!flags.run_id.empty())
    if (const std::string problem = run_id_problem(flags.run_id); !problem.empty())
      throw std::invalid_argument("--run-id: " + problem);
  const std::string run_id = flags.run_id.empty() ? new_run_id() : flags.run_id;
  const DomainChoice domain = choose_domain(flags, log);  // its lock is held until we return
  const auto dir = bin_dir();

  // --secure: certificates for this scenario's robots and mode first (make-certs.sh).
  std::string security;
  if (flags.secure) {
    const auto security_dir = flags.secure_dir.empty()
                                  ? std::filesystem::path(flags.out) / "security"
                                  : std::filesystem::path(flags.secure_dir);
    security = std::filesystem::absolute(security_dir).lexically_normal().string();
    make_certificates(scenario, security);
  }
  std::cout << "vantage run: " << scenario.name << " (" << scenario.robots.size() << " robots, "
            << scenario.targets.size() << " targets, " << scenario.steps << " steps), "
            << to_string(scenario.planner.mode) << " " << to_string(scenario.planner.method)
            << ", DDS domain " << domain.domain << " (" << domain.how << "), run id " << run_id
            << (flags.profile.empty() ? ", localhost only" : ", profile " + flags.profile)
            << (flags.realtime ? ", real time" : ", lockstep") << (flags.strict ? ", strict" : "")
            << (security.empty() ? "" : ", DDS Security (" + security + ")")
            << (launched_discovery(flags) == "static" ? ", static endpoint discovery" : "")
            << std::endl;

  std::signal(SIGINT, on_launcher_signal);
  std::signal(SIGTERM, on_launcher_signal);
  // Secured, the processes start one at a time (Supervisor::pace), the world first.
  const bool paced = !security.empty();
  std::vector<Launch> to_start = launches(flags, scenario, domain.domain, run_id, security);
  auto start_process = [&](const Launch& l) {
    Child c = spawn(l.label, l.role, dir / l.exe, l.args, paced);
    log.debug("run: started " + l.label + " (pid " + std::to_string(c.pid) + ")");
    return c;
  };
  std::vector<Child> children;
  try {
    const std::size_t now = paced ? 1 : to_start.size();
    for (std::size_t i = 0; i < now; ++i) children.push_back(start_process(to_start[i]));
    to_start.erase(to_start.begin(), to_start.begin() + static_cast<std::ptrdiff_t>(now));
  } catch (const std::exception& e) {
    log.error(std::string("run: ") + e.what());
    stop_all(children);
    return app::exit_code::failed;
  }

  Supervisor supervisor(std::move(children), flags.strict, log);
  if (paced) supervisor.pace(std::move(to_start), start_process);
  const int rc = supervisor.supervise();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (rc != app::exit_code::ok) return rc;

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const world::RunOutputs outputs = world::run_outputs_in(flags.out);
  const auto record = read_record(outputs.record);
  if (record.empty() || record.back().k != scenario.steps) {
    log.error("run: the record " + outputs.record + " is incomplete");
    return app::exit_code::failed;
  }
  print_summary(std::cout, scenario, record, wall, outputs);
  print_degradation(std::cout, scenario, record, supervisor);
  return app::exit_code::ok;
}

}  // namespace vantage::cli
