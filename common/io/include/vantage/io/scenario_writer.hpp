#pragma once
// Writing a scenario back to a file (docs/scenario.md), so that a scenario built in code (a
// generated trial of `vantage compare`, an override applied on the command line) can be
// rerun with `vantage plan`, `sim`, `run` or `check`.

#include <string>

#include "vantage/model/types.hpp"

namespace vantage {

/// The scenario as YAML in the layout of docs/scenario.md, every key written (defaults too).
/// Numbers are written with the shortest text that reads back as the same double and ids as
/// double-quoted strings, so `parse_scenario(format_scenario_yaml(s))` gives `s` back bit for
/// bit (its `source` aside). `comment` (may be several lines) goes on top as `#` lines.
/// Throws std::invalid_argument when the scenario is not valid (validate_scenario), naming
/// the first problem: a file that `load_scenario` would refuse is never written.
[[nodiscard]] std::string format_scenario_yaml(const Scenario& scenario,
                                               const std::string& comment = {});

/// Writes format_scenario_yaml() to `path`; throws std::runtime_error naming the path on failure.
void write_scenario(const Scenario& scenario, const std::string& path,
                    const std::string& comment = {});

}  // namespace vantage
