#include "vantage/io/scenario_writer.hpp"

#include <array>
#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "vantage/io/scenario.hpp"
#include "vantage/planning/coordination.hpp"

namespace vantage {

namespace {

/// Shortest text that reads back as the same double (the scenario is valid, so finite).
std::string number(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

/// A double-quoted YAML string: YAML's double-quoted style accepts JSON's escapes, and a
/// quoted id can never be mistaken for a number, a boolean or null.
std::string quoted(const std::string& text) { return nlohmann::json(text).dump(); }

std::string list(std::initializer_list<double> values) {
  std::string out = "[";
  bool first = true;
  for (const double v : values) {
    if (!first) out += ", ";
    out += number(v);
    first = false;
  }
  return out + "]";
}

}  // namespace

std::string format_scenario_yaml(const Scenario& s, const std::string& comment) {
  if (const Status problems = validate_scenario(s); !problems.ok())
    throw std::invalid_argument("cannot write an invalid scenario: " + problems.message());
  std::ostringstream out;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);)
      out << (line.empty() ? "#" : "# " + line) << "\n";
    out << "\n";
  }
  // An empty name is refused by the loader; without the key it defaults to the file name.
  if (!s.name.empty()) out << "name: " << quoted(s.name) << "\n";
  out << "seed: " << s.seed << "\n"
      << "steps: " << s.steps << "\n"
      << "step_duration: " << number(s.step_duration) << "\n"
      << "substeps: " << s.substeps << "\n"
      << "no_go_radius: " << number(s.no_go_radius) << "\n"
      << "planner:\n"
      << "  mode: " << to_string(s.planner.mode) << "\n"
      << "  method: " << to_string(s.planner.method) << "\n"
      << "  lookahead: " << s.planner.lookahead << "\n"
      << "  turn_rate_options: " << s.planner.turn_rate_options << "\n"
      << "  max_step_multiplier: " << s.planner.max_step_multiplier << "\n"
      << "  objective: " << to_string(s.planner.objective) << "\n";
  // Written only when it differs from the default, so that other scenarios read as before.
  if (s.planner.coordination_rounds != kDefaultCoordinationRounds)
    out << "  coordination_rounds: " << s.planner.coordination_rounds << "\n";
  out << "robots:\n";
  for (const auto& r : s.robots) {
    out << "  - id: " << quoted(r.id) << "\n"
        << "    pose: " << list({r.pose.x, r.pose.y, r.pose.phi}) << "\n"
        << "    speed: " << number(r.speed) << "\n"
        << "    max_turn_rate: " << number(r.max_turn_rate) << "\n"
        << "    sensor: {fov: " << number(r.sensor.fov) << ", range: " << number(r.sensor.range)
        << ", bearing_sigma: " << number(r.sensor.bearing_sigma) << "}\n";
    // Written only when not the default, so that other scenarios read as before.
    if (r.io != RobotIoKind::simulated) out << "    io: " << to_string(r.io) << "\n";
    if (!r.ros_namespace.empty()) out << "    ros_namespace: " << quoted(r.ros_namespace) << "\n";
  }
  out << "targets:\n";
  for (const auto& t : s.targets) {
    // The loader keeps row 0, column 1 in both off-diagonal places (docs/scenario.md).
    const double a = t.information(0, 0), b = t.information(0, 1), d = t.information(1, 1);
    out << "  - id: " << quoted(t.id) << "\n"
        << "    position: " << list({t.position.x(), t.position.y()}) << "\n"
        << "    estimate: " << list({t.estimate.x(), t.estimate.y()}) << "\n"
        << "    information: [" << list({a, b}) << ", " << list({b, d}) << "]\n";
  }
  return out.str();
}

void write_scenario(const Scenario& scenario, const std::string& path, const std::string& comment) {
  const std::string text = format_scenario_yaml(scenario, comment);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error(path + ": cannot open for writing the scenario");
  file << text;
  file.close();
  if (!file) throw std::runtime_error(path + ": write failed");
}

}  // namespace vantage
