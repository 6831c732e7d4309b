#pragma once
// Scenario files (docs/scenario.md): YAML (JSON is accepted, being YAML), validated in full before
// anything runs.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage/model/scenario_bounds.hpp"
#include "vantage/model/status.hpp"
#include "vantage/model/types.hpp"

namespace vantage {

/// Reads and validates a scenario from text (YAML or JSON); `source` names it in messages.
/// A refused one is an invalid_input Status listing every problem found, one a line under
/// "invalid scenario <source>:", each as "<source>:<line>: <key>: <problem>", e.g.
///   "scenarios/bad.yaml:12: robots[1].sensor.bearing_sigma: must be > 0, got -0.05".
[[nodiscard]] Expected<Scenario> read_scenario(const std::string& text, const std::string& source);

/// A refused scenario at the edges (load_scenario, parse_scenario): `what()` is
/// read_scenario's message, problems() its problems.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::vector<std::string> problems);
  /// From read_scenario's refusal.
  ScenarioError(std::string file, const Status& refused);
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::string file_;
  std::vector<std::string> problems_;
};

/// Loads and validates a scenario file: file I/O, an edge. Throws ScenarioError (also for an
/// unreadable file or a YAML syntax error) naming the file, the key and what is wrong.
[[nodiscard]] Scenario load_scenario(const std::string& path);

/// read_scenario for the edges and tests that take the scenario whole: throws ScenarioError.
[[nodiscard]] Scenario parse_scenario(const std::string& text, const std::string& source);

/// Checks an in-memory scenario (what load_scenario checks after parsing): success when valid,
/// else an invalid_input Status with every problem, one a line ("key: what is wrong", in the
/// order of the scenario's keys, no file). Lets code that builds scenarios (tests, overrides
/// from the command line) get the same checks.
Status validate_scenario(const Scenario& scenario);

}  // namespace vantage
