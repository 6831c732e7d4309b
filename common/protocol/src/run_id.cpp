#include "vantage/protocol/run_id.hpp"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <random>

namespace vantage {

std::string run_id_problem(std::string_view run_id) {
  if (run_id.empty()) return "a run id must not be empty";
  if (run_id.size() > kMaxRunIdLength)
    return "a run id has at most " + std::to_string(kMaxRunIdLength) + " characters, got " +
           std::to_string(run_id.size());
  for (const char c : run_id) {
    const bool allowed = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                         (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (!allowed) return "a run id may only hold letters, digits, '.', '_' and '-'";
  }
  return {};
}

std::string new_run_id() {
  std::random_device entropy;
  char random[9];
  std::snprintf(random, sizeof random, "%08x", static_cast<unsigned>(entropy()));
  return "run-" + std::to_string(::getpid()) + "-" + random;
}

std::uint64_t new_incarnation() {
  std::random_device entropy;
  std::uint64_t value = 0;
  while (value == 0) value = (static_cast<std::uint64_t>(entropy()) << 32) ^ entropy();
  return value;
}

std::string run_partition(std::string_view run_id) { return "vantage-" + std::string(run_id); }

std::string announced_participant_name(std::string_view name, std::string_view run_id) {
  return std::string(name) + "@" + std::string(run_id);
}

ParticipantName split_participant_name(std::string_view announced) {
  const std::size_t at = announced.rfind('@');
  if (at == std::string_view::npos) return {std::string(announced), {}};
  return {std::string(announced.substr(0, at)), std::string(announced.substr(at + 1))};
}

StartKey start_key_now() {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  return {static_cast<std::uint64_t>(
              std::chrono::duration_cast<std::chrono::nanoseconds>(since_epoch).count()),
          static_cast<std::uint64_t>(::getpid())};
}

std::string to_string(const StartKey& key) {
  return std::to_string(key.ns) + "." + std::to_string(key.pid);
}

std::optional<StartKey> parse_start_key(std::string_view text) {
  StartKey key;
  const char* end = text.data() + text.size();
  const auto [dot, ns_error] = std::from_chars(text.data(), end, key.ns);
  if (ns_error != std::errc() || dot == text.data() || dot == end || *dot != '.')
    return std::nullopt;
  const auto [last, pid_error] = std::from_chars(dot + 1, end, key.pid);
  if (pid_error != std::errc() || last == dot + 1 || last != end) return std::nullopt;
  return key;
}

}  // namespace vantage
