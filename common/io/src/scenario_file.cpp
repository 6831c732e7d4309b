// Scenario files read from disk (docs/scenario.md): the file I/O around parse_scenario.

#include <array>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "vantage/io/scenario.hpp"

namespace vantage {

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
