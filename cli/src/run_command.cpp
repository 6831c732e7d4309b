#include "vantage/cli/run_command.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string_view>
#include <thread>
#include <vector>

#include "vantage/app/command_line.hpp"
#include "vantage/app/logging.hpp"
#include "vantage/cli/plan_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/core/record.hpp"
#include "vantage/core/scenario.hpp"
#include "vantage/world/run_output.hpp"

namespace vantage::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_launcher_signal(int) { g_interrupted = 1; }

std::filesystem::path bin_dir() {
  if (const char* env = std::getenv("VANTAGE_BIN_DIR"); env && *env) return env;
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : self.parent_path();
}

struct Child {
  std::string label;
  pid_t pid = -1;
  int out_fd = -1, err_fd = -1;
  std::string out_buf, err_buf;
  bool exited = false;
  int status = 0;
};

Child spawn(const std::string& label, const std::filesystem::path& exe, const std::vector<std::string>& args) {
  if (!std::filesystem::exists(exe)) throw std::runtime_error("cannot find " + exe.string() + " (set VANTAGE_BIN_DIR)");
  int out[2], err[2];
  if (pipe(out) != 0 || pipe(err) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    close(out[0]); close(out[1]); close(err[0]); close(err[1]);
    std::vector<char*> argv;
    std::string exe_s = exe.string();
    argv.push_back(exe_s.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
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
  c.label = label;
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
  if (line.substr(0, prefix.size()) == prefix) os << line << std::endl;
  else os << prefix << line << std::endl;
}

/// Reads what is available; prints complete lines with the child's label.
void pump(int& fd, std::string& buf, const std::string& label, std::ostream& os) {
  if (fd < 0) return;
  char chunk[4096];
  for (;;) {
    const ssize_t n = read(fd, chunk, sizeof chunk);
    if (n > 0) {
      buf.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) {  // EOF
      if (!buf.empty()) print_labelled(os, label, buf);
      buf.clear();
      close(fd);
      fd = -1;
    }
    break;
  }
  std::size_t nl;
  while ((nl = buf.find('\n')) != std::string::npos) {
    print_labelled(os, label, std::string_view(buf).substr(0, nl));
    buf.erase(0, nl + 1);
  }
}

void signal_all(std::vector<Child>& children, int sig) {
  for (auto& c : children)
    if (!c.exited) kill(c.pid, sig);
}

}  // namespace

int run_distributed(const RunFlags& flags) {
  const Logger log = app::logger();
  const auto start = std::chrono::steady_clock::now();
  Scenario scenario = load_scenario(flags.scenario);  // refused here, before any process starts
  PlannerOverrides overrides;
  if (!flags.mode.empty()) overrides.mode = flags.mode;
  if (!flags.method.empty()) overrides.method = flags.method;
  apply_overrides(scenario, overrides);
  const int domain = flags.domain.value_or(static_cast<int>(20 + getpid() % 200));
  const auto dir = bin_dir();

  std::vector<std::string> common{"--scenario", flags.scenario, "--domain", std::to_string(domain), "--mode",
                                  to_string(scenario.planner.mode), "--method", to_string(scenario.planner.method)};
  if (!flags.profile.empty()) {
    common.push_back("--dds-profile");
    common.push_back(flags.profile);
  }
  if (flags.realtime) common.emplace_back("--realtime");
  common.emplace_back("--log-level");
  common.emplace_back(app::to_string(flags.log_level));
  std::cout << "vantage run: " << scenario.name << " (" << scenario.robots.size() << " robots, "
            << scenario.targets.size() << " targets, " << scenario.steps << " steps), "
            << to_string(scenario.planner.mode) << " " << to_string(scenario.planner.method) << ", DDS domain "
            << domain << (flags.profile.empty() ? ", localhost only" : ", profile " + flags.profile)
            << (flags.realtime ? ", real time" : ", lockstep") << std::endl;

  std::signal(SIGINT, on_launcher_signal);
  std::signal(SIGTERM, on_launcher_signal);
  std::vector<Child> children;
  try {
    auto world_args = common;
    for (const char* a : {"--out", flags.out.c_str()}) world_args.emplace_back(a);
    if (!flags.quiet) world_args.emplace_back("--progress");
    if (flags.allow_unfused != 0) {
      world_args.emplace_back("--allow-unfused");
      world_args.push_back(std::to_string(flags.allow_unfused));
    }
    children.push_back(spawn("world", dir / "vantage_world", world_args));
    if (scenario.planner.mode == PlanningMode::centralised) {
      auto planner_args = common;
      if (flags.plan_budget) {
        planner_args.emplace_back("--plan-budget");
        planner_args.push_back(std::to_string(*flags.plan_budget));
      }
      children.push_back(spawn("planner", dir / "vantage_planner", planner_args));
    }
    for (const auto& r : scenario.robots) {
      auto agent_args = common;
      agent_args.emplace_back("--robot");
      agent_args.push_back(r.id);
      children.push_back(spawn("agent " + r.id, dir / "vantage_agent", agent_args));
    }
  } catch (const std::exception& e) {
    log.error(std::string("run: ") + e.what());
    signal_all(children, SIGTERM);
    for (auto& c : children) waitpid(c.pid, nullptr, 0);
    return app::exit_code::failed;
  }

  int rc = 0;
  bool stopping = false;
  auto stop_deadline = std::chrono::steady_clock::time_point::max();
  std::string failed;
  for (;;) {
    std::vector<pollfd> fds;
    for (auto& c : children) {
      if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
      if (c.err_fd >= 0) fds.push_back({c.err_fd, POLLIN, 0});
    }
    if (!fds.empty()) poll(fds.data(), fds.size(), 50);
    else std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (auto& c : children) {
      pump(c.out_fd, c.out_buf, c.label, std::cout);
      pump(c.err_fd, c.err_buf, c.label, std::cerr);
      if (!c.exited) {
        int status = 0;
        if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
          c.exited = true;
          c.status = status;
          const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
          if (!ok && !stopping) {
            failed = c.label + (WIFEXITED(status) ? " exited with " + std::to_string(WEXITSTATUS(status))
                                                  : " killed by signal " + std::to_string(WTERMSIG(status)));
            log.error("run: " + failed + "; stopping the others");
            rc = app::exit_code::failed;
            stopping = true;
            signal_all(children, SIGTERM);
            stop_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
          }
        }
      }
    }
    if (g_interrupted && !stopping) {
      log.warn("run: interrupted; stopping every process");
      rc = app::exit_code::interrupted;
      stopping = true;
      signal_all(children, SIGTERM);
      stop_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    }
    if (std::chrono::steady_clock::now() > stop_deadline) signal_all(children, SIGKILL);
    bool all = true;
    for (auto& c : children) all = all && c.exited && c.out_fd < 0 && c.err_fd < 0;
    if (all) break;
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (rc != 0) return rc;

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const world::RunOutputs outputs = world::run_outputs_in(flags.out);
  const auto record = read_record(outputs.record);
  if (record.empty() || record.back().k != scenario.steps) {
    log.error("run: the record " + outputs.record + " is incomplete");
    return app::exit_code::failed;
  }
  print_summary(std::cout, scenario, record, wall, outputs);
  return app::exit_code::ok;
}

}  // namespace vantage::cli
