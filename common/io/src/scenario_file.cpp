// Scenario files read from disk (docs/scenario.md): the file I/O around read_scenario, an
// edge (docs/architecture.md, "The error rule"): a refused file throws ScenarioError.

#include <algorithm>
#include <array>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "scenario_problem.hpp"
#include "vantage/io/scenario.hpp"

namespace vantage {

ScenarioError::ScenarioError(std::string file, std::vector<std::string> problems)
    : std::runtime_error(scenario_detail::invalid_scenario_message(file, problems)),
      file_(std::move(file)),
      problems_(std::move(problems)) {}

ScenarioError::ScenarioError(std::string file, const Status& refused)
    : std::runtime_error(refused.message()), file_(std::move(file)) {
  // The problems are the lines under the first, each indented by two spaces
  // (invalid_scenario_message); a problem never holds a line break (control characters in
  // what a file holds are shown as '?').
  const std::string& text = refused.message();
  for (std::size_t at = text.find('\n'); at != std::string::npos;) {
    const std::size_t next = text.find('\n', at + 1);
    const std::size_t begin = std::min(at + 3, text.size());
    problems_.push_back(
        text.substr(begin, next == std::string::npos ? std::string::npos : next - begin));
    at = next;
  }
}

Scenario parse_scenario(const std::string& text, const std::string& source) {
  Expected<Scenario> scenario = read_scenario(text, source);
  if (!scenario.ok()) throw ScenarioError(source, scenario.status());
  return std::move(scenario).value();
}

Scenario load_scenario(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path, {path + ": cannot read scenario file: it is a directory"});
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw ScenarioError(
        path, {path + ": cannot read scenario file: " +
               (error != 0 ? std::generic_category().message(error) : std::string("cannot open"))});
  }
  // Read at most one byte more than a scenario may have: /dev/zero must not read forever.
  std::string text;
  std::array<char, 1 << 16> chunk{};
  while (in && text.size() <= scenario_bounds::kMaxFileBytes) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) {
    throw ScenarioError(path, {path + ": cannot read scenario file: read error"});
  }
  return parse_scenario(text, path);
}

}  // namespace vantage
