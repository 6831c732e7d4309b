#include "vantage/cli/certs_command.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "vantage/model/identities.hpp"

#ifndef VANTAGE_SOURCE_DIR
#error "VANTAGE_SOURCE_DIR must name the source tree (cli/CMakeLists.txt)"
#endif

namespace vantage::cli {

namespace {

constexpr const char* kScriptEnv = "VANTAGE_MAKE_CERTS";

/// Runs `argv` (argv[0] a path) with this process's stdout and stderr; its exit status.
int run_and_wait(std::vector<std::string> argv) {
  std::vector<char*> pointers;
  for (auto& a : argv) pointers.push_back(a.data());
  pointers.push_back(nullptr);
  std::fflush(nullptr);  // nothing buffered twice after the fork
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    execv(pointers[0], pointers.data());
    std::fprintf(stderr, "exec %s: %s\n", pointers[0], std::strerror(errno));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

std::string make_certs_script() {
  std::string path = std::string(VANTAGE_SOURCE_DIR) + "/deploy/security/make-certs.sh";
  if (const char* env = std::getenv(kScriptEnv); env != nullptr && *env != '\0') path = env;
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw std::runtime_error("cannot find deploy/security/make-certs.sh at '" + path + "' (set " +
                             kScriptEnv + " to the script)");
  }
  return path;
}

void make_certificates(const Scenario& scenario, const std::string& directory) {
  std::vector<std::string> argv{"/bin/bash", make_certs_script(),
                                "--out",     directory,
                                "--mode",    to_string(scenario.planner.mode)};
  for (const auto& robot : scenario.robots) argv.push_back(robot.id);
  const int status = run_and_wait(argv);
  if (status == 2) {
    throw std::invalid_argument(
        "make-certs.sh refused the scenario's robots or mode (its message above)");
  }
  if (status != 0) {
    throw std::runtime_error("make-certs.sh failed (exit " + std::to_string(status) + ") making " +
                             directory);
  }
}

void print_identities(std::ostream& out, const Scenario& scenario, const std::string& directory) {
  const std::filesystem::path dir(directory);
  out << "DDS Security identities of " << scenario.name << " (" << to_string(scenario.planner.mode)
      << "), in " << directory << ":\n";
  for (const std::string& identity : mission_identities(scenario)) {
    out << "  " << identity << ": " << (dir / "ca.pem").string() << " "
        << (dir / "governance.p7s").string() << " " << (dir / (identity + ".pem")).string() << " "
        << (dir / (identity + ".key")).string() << " "
        << (dir / (identity + ".permissions.p7s")).string() << "\n";
  }
  out << "Each process needs the five files of its identity (--secure DIR, same names); ca.key "
         "stays with "
         "whoever makes certificates.\n";
}

}  // namespace vantage::cli
