#include "vantage/app/run_report.hpp"

#include <charconv>

namespace vantage::app {

namespace {
constexpr std::string_view kRejectedMarker = " samples rejected during the run: ";
}  // namespace

std::string rejected_report_line(std::uint64_t total, const std::string& per_reason) {
  return std::to_string(total) + std::string(kRejectedMarker) + per_reason;
}

std::optional<std::uint64_t> rejected_in_report_line(std::string_view line) {
  const std::size_t marker = line.find(kRejectedMarker);
  if (marker == std::string_view::npos || marker == 0) return std::nullopt;
  std::size_t first = marker;
  while (first > 0 && line[first - 1] >= '0' && line[first - 1] <= '9') --first;
  if (first == marker || (first > 0 && line[first - 1] != ' ')) return std::nullopt;
  std::uint64_t total = 0;
  const auto [end, error] = std::from_chars(line.data() + first, line.data() + marker, total);
  if (error != std::errc() || end != line.data() + marker) return std::nullopt;
  return total;
}

}  // namespace vantage::app
