#pragma once
// What a process reports at its end for the launcher's summary (docs/failures.md): the
// samples it rejected. Written by the process runner, read by `vantage run` from the
// process's log, so the two sides share this one format.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace vantage::app {

/// "N samples rejected during the run: <per reason>".
[[nodiscard]] std::string rejected_report_line(std::uint64_t total, const std::string& per_reason);

/// N of a log line that contains a rejected_report_line() (after any log prefix), nothing
/// for any other line.
[[nodiscard]] std::optional<std::uint64_t> rejected_in_report_line(std::string_view line);

}  // namespace vantage::app
