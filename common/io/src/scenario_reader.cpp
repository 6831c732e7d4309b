// Scenario files (docs/scenario.md): reading with yaml-cpp, the schema walk; the semantic
// check is scenario_checker.cpp, the file I/O scenario_file.cpp. A refused scenario is a
// value (a Status listing every problem, docs/architecture.md "The error rule"); yaml-cpp's
// exceptions end here.
//
// How it works. Parsing is done in two passes over one data structure:
//   1. `Reader` walks the YAML tree along the schema and fills a raw `Scenario`. It reports
//      *structural* problems (not a map, unknown / duplicate / missing key, wrong type, a
//      number that is not a number) and remembers, for every key path it visits, the line
//      it was found on. A key path with a structural problem is marked "bad".
//   2. `SemanticChecker` checks the value constraints (finite, > 0, unique ids, symmetric
//      and positive-definite information, and the bounds of scenario_bounds: counts, id
//      lengths, coordinates, the information budget, ...) on the filled `Scenario`. It is
//      the very same check `validate_scenario` runs on in-memory scenarios, so the two can
//      never disagree. Problems on (or inside, or around) a bad key path are dropped: the value
//      there is only a placeholder and the structural problem already explains it.
// All problems of both passes are collected, sorted by line, and returned together.
//
// Choices where the schema leaves room (documented in docs/scenario.md):
//   - Numbers must be plain YAML scalars; a quoted "1.0" is a string, and so are booleans.
//     Integer keys accept only decimal integer literals (3, -2, +4); 3.0 and 1e3 are refused.
//   - `.nan`, `.inf`, `-.inf` (YAML) and NaN / Infinity / -Infinity (what Python's json
//     module writes) are read as numbers and then refused as "must be finite".
//   - A YAML mapping key given twice is an error (yaml-cpp would silently keep the first).
//   - Ids may be any non-empty scalar (`id: 1` is the id "1") of at most 64 bytes.
//   - The heading is wrapped into (-pi, pi] on load; `validate_scenario` on an in-memory
//     scenario refuses a heading outside that interval (the documented invariant of Pose).
//   - The information matrix is checked for symmetry on the values as written, then stored
//     exactly symmetric with the upper off-diagonal entry [0][1] in both places.
//   - Ids and the name must not hold control characters; messages show any text they quote
//     with control characters replaced by '?', so nothing a file holds reaches a terminal.
//   - The documents are counted with a YAML::EventHandler rather than YAML::LoadAll, which
//     never returns on some malformed input (see DocumentCounter).

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <utility>

#include "scenario_problem.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/angles.hpp"
#include "vantage/model/objective.hpp"
#include "vantage/planning/coordination.hpp"

namespace vantage {

using scenario_detail::check_semantics;
using scenario_detail::element_key;
using scenario_detail::is_control;
using scenario_detail::Problem;
using scenario_detail::shown;

namespace {

// ------------------------------------------------------------------------------------------
// Problems and formatting

std::string format_problem(const std::string& source, const Problem& p) {
  std::string out = source;
  if (p.line > 0) out += ":" + std::to_string(p.line);
  out += ": ";
  if (!p.key.empty()) out += p.key + ": ";
  out += p.message;
  return out;
}

std::string join(const std::vector<std::string_view>& items, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

std::string child_key(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

/// True when `inner` is a key path strictly inside `outer` ("a.b" inside "a", "a[0]" in "a").
bool is_inside(std::string_view inner, std::string_view outer) {
  if (outer.empty()) return true;
  return inner.size() > outer.size() && inner.substr(0, outer.size()) == outer &&
         (inner[outer.size()] == '.' || inner[outer.size()] == '[');
}

/// Levenshtein distance, for "did you mean" on unknown keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// ------------------------------------------------------------------------------------------
// Scalars

bool is_plain(const YAML::Node& node) {
  // yaml-cpp tags a quoted scalar "!", a plain one "?"; `!!str 5` is explicitly a string.
  return node.Tag() != "!" && node.Tag() != "tag:yaml.org,2002:str";
}

/// Decimal number per the YAML 1.2 core schema: [-+]? (.d+ | d+(.d*)?) ([eE][-+]?d+)?
bool is_decimal(std::string_view s, bool& integer) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t start = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])) != 0) ++i;
    return i - start;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  const std::size_t whole = digits();
  std::size_t fraction = 0;
  bool dot = false;
  if (i < s.size() && s[i] == '.') {
    dot = true;
    ++i;
    fraction = digits();
  }
  if (whole == 0 && fraction == 0) return false;
  bool exponent = false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    exponent = true;
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  integer = !dot && !exponent;
  return i == s.size();
}

/// `.nan`, `.inf`, `-.inf` (YAML, any case) and NaN, Infinity, -Infinity, inf (JSON dialects).
std::optional<double> non_finite(std::string_view s) {
  bool negative = false;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    s.remove_prefix(1);
  }
  if (!s.empty() && s[0] == '.') s.remove_prefix(1);
  std::string lower(s);
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (lower == "inf" || lower == "infinity") {
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  return std::nullopt;
}

std::string_view without_plus(std::string_view s) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  return s;
}

// ------------------------------------------------------------------------------------------
// The schema walk

constexpr std::array<std::string_view, 9> kTopKeys = {"name",          "seed",     "steps",
                                                      "step_duration", "substeps", "no_go_radius",
                                                      "planner",       "robots",   "targets"};
constexpr std::array<std::string_view, 7> kPlannerKeys = {"mode",
                                                          "method",
                                                          "lookahead",
                                                          "turn_rate_options",
                                                          "max_step_multiplier",
                                                          "objective",
                                                          "coordination_rounds"};
constexpr std::array<std::string_view, 7> kRobotKeys = {
    "id", "pose", "speed", "max_turn_rate", "sensor", "io", "ros_namespace"};
constexpr std::array<std::string_view, 2> kRobotIoNames = {"simulated", "ros2"};
constexpr std::array<std::string_view, 3> kSensorKeys = {"fov", "range", "bearing_sigma"};
constexpr std::array<std::string_view, 4> kTargetKeys = {"id", "position", "estimate",
                                                         "information"};

template <std::size_t N>
std::vector<std::string_view> key_list(const std::array<std::string_view, N>& keys) {
  std::vector<std::string_view> out;
  for (const std::string_view k : keys) {
    if (!k.empty()) out.push_back(k);
  }
  return out;
}

struct Field {
  YAML::Node key;
  YAML::Node value;
};

/// The entries of one mapping, by key, plus where the mapping is.
struct Fields {
  std::string path;
  std::map<std::string, Field> entries;
};

class Reader {
 public:
  /// Line of a YAML mark, 1-based, 0 when unknown.
  static int line_of(const YAML::Mark& mark) { return mark.line >= 0 ? mark.line + 1 : 0; }

  void problem(const std::string& key, int line, std::string message) {
    problems_.push_back(Problem{key, line, std::move(message)});
    bad_.insert(key);
  }

  /// Remembers where a key path was found (the first time it is seen).
  void remember(const std::string& path, int line) {
    if (line > 0) lines_.emplace(path, line);
  }

  [[nodiscard]] int line(const std::string& path) const {
    const auto it = lines_.find(path);
    return it == lines_.end() ? 0 : it->second;
  }

  /// Line for a key path: its own, else that of the nearest enclosing path that has one.
  [[nodiscard]] int line_for(std::string path) const {
    while (true) {
      if (const int l = line(path); l > 0) return l;
      const std::size_t cut = path.find_last_of(".[");
      if (cut == std::string::npos || cut == 0) return line("");
      path.resize(cut);
    }
  }

  /// True when a problem at `key` is already explained by a structural problem.
  [[nodiscard]] bool explained(const std::string& key) const {
    return std::any_of(bad_.begin(), bad_.end(), [&](const std::string& bad) {
      return bad == key || is_inside(key, bad) || is_inside(bad, key);
    });
  }

  [[nodiscard]] std::vector<Problem>& problems() { return problems_; }

  static std::string describe(const YAML::Node& node) {
    switch (node.Type()) {
      case YAML::NodeType::Undefined:
        return "nothing";
      case YAML::NodeType::Null:
        return "null (no value)";
      case YAML::NodeType::Sequence:
        return "a sequence of " + std::to_string(node.size()) +
               (node.size() == 1 ? " element" : " elements");
      case YAML::NodeType::Map:
        return "a map";
      case YAML::NodeType::Scalar:
        break;
    }
    std::string text = node.Scalar();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return "'" + shown(text) + "'";
  }

  /// Checks that `node` is a mapping with only `allowed` keys, each once.
  template <std::size_t N>
  std::optional<Fields> fields(const YAML::Node& node, const std::string& path,
                               const std::array<std::string_view, N>& allowed_keys,
                               std::string_view what) {
    const std::vector<std::string_view> allowed = key_list(allowed_keys);
    if (!node.IsMap()) {
      problem(path, line_for_node(path, node),
              "expected " + std::string(what) + " (a map with keys: " + join(allowed, ", ") +
                  "), got " + describe(node));
      return std::nullopt;
    }
    Fields out;
    out.path = path;
    if (path.empty()) remember("", line_of(node.Mark()));
    for (auto it = node.begin(); it != node.end(); ++it) {
      // Copies: the iterator's value is a temporary proxy, references into it would dangle.
      const YAML::Node key = it->first;
      const YAML::Node value = it->second;
      const int key_line = line_of(key.Mark());
      if (!key.IsScalar()) {
        // Not marked bad: nothing is read from it, so nothing else needs explaining.
        problems_.push_back(
            Problem{path, key_line, "keys must be plain names, got " + describe(key)});
        continue;
      }
      const std::string& name = key.Scalar();
      // Shown, not raw: an unknown key may hold anything, control characters, spaces and
      // colons included; one that is not a plain name is quoted in the key path.
      const bool plain_name = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
      });
      const std::string child = child_key(path, plain_name ? name : "'" + shown(name) + "'");
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        std::string message = "unknown key; expected one of: " + join(allowed, ", ");
        std::string_view best;
        std::size_t best_distance = 3;  // suggest only close matches
        for (const std::string_view candidate : allowed) {
          const std::size_t distance = edit_distance(name, candidate);
          if (distance < best_distance) {
            best_distance = distance;
            best = candidate;
          }
        }
        if (!best.empty()) message += " (did you mean '" + std::string(best) + "'?)";
        problem(child, key_line, std::move(message));
        continue;
      }
      if (const auto previous = out.entries.find(name); previous != out.entries.end()) {
        problem(child, key_line,
                "duplicate key (first given on line " +
                    std::to_string(line_of(previous->second.key.Mark())) + ")");
        continue;
      }
      remember(child, key_line);
      out.entries.emplace(name, Field{key, value});
    }
    return out;
  }

  /// The value of a key, or nullptr; reports a missing required key.
  const YAML::Node* get(const Fields& fields, std::string_view key, bool required) {
    const auto it = fields.entries.find(std::string(key));
    if (it != fields.entries.end()) return &it->second.value;
    if (required) {
      const std::string child = child_key(fields.path, key);
      problem(child, line_for(fields.path), "missing required key");
    }
    return nullptr;
  }

  bool read_string(const YAML::Node& node, const std::string& path, std::string& out) {
    if (!node.IsScalar()) {
      problem(path, line_for_node(path, node), "expected a string, got " + describe(node));
      return false;
    }
    out = node.Scalar();
    return true;
  }

  bool read_double(const YAML::Node& node, const std::string& path, double& out) {
    if (!node.IsScalar()) {
      problem(path, line_for_node(path, node), "expected a number, got " + describe(node));
      return false;
    }
    const std::string& text = node.Scalar();
    bool integer = false;
    if (!is_plain(node)) {
      std::string message = "expected a number, got the string " + describe(node);
      if (is_decimal(text, integer) || non_finite(text)) message += " (remove the quotes)";
      problem(path, line_for_node(path, node), std::move(message));
      return false;
    }
    if (const auto special = non_finite(text)) {
      out = *special;  // refused as "must be finite" by the semantic checks
      return true;
    }
    if (!is_decimal(text, integer)) {
      problem(path, line_for_node(path, node), "expected a number, got " + describe(node));
      return false;
    }
    const std::string_view digits = without_plus(text);
    double value = 0.0;
    const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (result.ec != std::errc() || result.ptr != digits.data() + digits.size()) {
      problem(path, line_for_node(path, node),
              "number out of the range of a double, got " + describe(node));
      return false;
    }
    out = value;
    return true;
  }

  bool read_int(const YAML::Node& node, const std::string& path, int& out) {
    long long value = 0;
    if (!read_integer_text(node, path, "an integer", value)) return false;
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
      problem(path, line_for_node(path, node), "integer out of range, got " + describe(node));
      return false;
    }
    out = static_cast<int>(value);
    return true;
  }

  bool read_seed(const YAML::Node& node, const std::string& path, std::uint64_t& out) {
    if (!is_integer_node(node, path, "an integer >= 0")) return false;
    const std::string_view text = without_plus(node.Scalar());
    if (!text.empty() && text[0] == '-') {
      if (text.find_first_not_of("-0") == std::string_view::npos) {  // "-0"
        out = 0;
        return true;
      }
      problem(path, line_for_node(path, node), "must be >= 0, got " + node.Scalar());
      return false;
    }
    std::uint64_t value = 0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
      problem(path, line_for_node(path, node),
              "must fit in an unsigned 64-bit integer (<= 18446744073709551615), got " +
                  describe(node));
      return false;
    }
    out = value;
    return true;
  }

  /// A sequence of exactly N numbers into out[0..N).
  template <std::size_t N>
  bool read_numbers(const YAML::Node& node, const std::string& path, std::string_view shape,
                    std::array<double, N>& out) {
    if (!node.IsSequence() || node.size() != N) {
      problem(path, line_for_node(path, node),
              "expected a sequence of " + std::to_string(N) + " numbers " + std::string(shape) +
                  ", got " + describe(node));
      return false;
    }
    bool ok = true;
    for (std::size_t i = 0; i < N; ++i) {
      const std::string element = element_key(path, i);
      remember(element, line_of(node[i].Mark()));
      ok = read_double(node[i], element, out[i]) && ok;
    }
    return ok;
  }

  /// A string naming one of `names`; `parse` maps it to the enum.
  template <typename Enum, std::size_t N>
  void read_choice(const YAML::Node& node, const std::string& path,
                   const std::array<std::string_view, N>& names,
                   Expected<Enum> (*parse)(std::string_view), Enum& out) {
    std::string text;
    if (!read_string(node, path, text)) return;
    if (const Expected<Enum> parsed = parse(text); parsed.ok()) {
      out = parsed.value();
    } else {
      std::vector<std::string_view> list(names.begin(), names.end());
      problem(path, line_for_node(path, node),
              "must be one of: " + join(list, ", ") + "; got '" + shown(text) + "'");
    }
  }

 private:
  /// The line to blame for a value: where its key (or sequence element) is; a block value
  /// or an empty value starts on a later line than its key.
  int line_for_node(const std::string& path, const YAML::Node& node) const {
    if (const int l = line(path); l > 0) return l;
    return line_of(node.Mark());
  }

  bool is_integer_node(const YAML::Node& node, const std::string& path, std::string_view what) {
    bool integer = false;
    if (!node.IsScalar() || !is_plain(node) || !is_decimal(node.Scalar(), integer) || !integer) {
      std::string message = "expected " + std::string(what) + ", got ";
      message +=
          node.IsScalar() && !is_plain(node) ? "the string " + describe(node) : describe(node);
      problem(path, line_for_node(path, node), std::move(message));
      return false;
    }
    return true;
  }

  bool read_integer_text(const YAML::Node& node, const std::string& path, std::string_view what,
                         long long& out) {
    if (!is_integer_node(node, path, what)) return false;
    const std::string_view text = without_plus(node.Scalar());
    const auto result = std::from_chars(text.data(), text.data() + text.size(), out);
    if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
      problem(path, line_for_node(path, node), "integer out of range, got " + describe(node));
      return false;
    }
    return true;
  }

  std::vector<Problem> problems_;
  std::set<std::string> bad_;
  std::map<std::string, int> lines_;
};

constexpr std::array<std::string_view, 3> kModeNames = {"centralised", "decentralised",
                                                        "coordinated"};
constexpr std::array<std::string_view, 2> kMethodNames = {"eets", "eets+sqp"};
constexpr auto kObjectiveNames = [] {
  std::array<std::string_view, kObjectives.size()> names{};
  for (std::size_t i = 0; i < kObjectives.size(); ++i) names[i] = kObjectives[i].name;
  return names;
}();

void read_planner(Reader& in, const YAML::Node& node, PlannerSettings& out) {
  const auto fields = in.fields(node, "planner", kPlannerKeys, "the planner settings");
  if (!fields) return;
  if (const auto* v = in.get(*fields, "mode", true)) {
    in.read_choice(*v, "planner.mode", kModeNames, &parse_mode, out.mode);
  }
  if (const auto* v = in.get(*fields, "method", true)) {
    in.read_choice(*v, "planner.method", kMethodNames, &parse_method, out.method);
  }
  if (const auto* v = in.get(*fields, "lookahead", true)) {
    in.read_int(*v, "planner.lookahead", out.lookahead);
  }
  if (const auto* v = in.get(*fields, "turn_rate_options", true)) {
    in.read_int(*v, "planner.turn_rate_options", out.turn_rate_options);
  }
  if (const auto* v = in.get(*fields, "max_step_multiplier", false)) {
    in.read_int(*v, "planner.max_step_multiplier", out.max_step_multiplier);
  }
  if (const auto* v = in.get(*fields, "objective", false)) {
    in.read_choice(*v, "planner.objective", kObjectiveNames, &parse_objective, out.objective);
  }
  if (const auto* v = in.get(*fields, "coordination_rounds", false)) {
    in.read_int(*v, "planner.coordination_rounds", out.coordination_rounds);
  }
}

void read_id(Reader& in, const Fields& fields, const std::string& path, std::string& out) {
  if (const auto* v = in.get(fields, "id", true)) in.read_string(*v, path + ".id", out);
}

RobotSpec read_robot(Reader& in, const YAML::Node& node, const std::string& path) {
  RobotSpec robot;
  const auto fields = in.fields(node, path, kRobotKeys, "a robot");
  if (!fields) return robot;
  read_id(in, *fields, path, robot.id);
  if (const auto* v = in.get(*fields, "pose", true)) {
    std::array<double, 3> pose{};
    if (in.read_numbers(*v, path + ".pose", "[x, y, heading]", pose)) {
      // Wrapped here so that the semantic check of the in-memory invariant passes.
      robot.pose = Pose{pose[0], pose[1], std::isfinite(pose[2]) ? wrap_angle(pose[2]) : pose[2]};
    }
  }
  if (const auto* v = in.get(*fields, "speed", true))
    in.read_double(*v, path + ".speed", robot.speed);
  if (const auto* v = in.get(*fields, "max_turn_rate", true)) {
    in.read_double(*v, path + ".max_turn_rate", robot.max_turn_rate);
  }
  if (const auto* v = in.get(*fields, "sensor", true)) {
    const std::string sensor_path = path + ".sensor";
    if (const auto sensor = in.fields(*v, sensor_path, kSensorKeys, "a sensor")) {
      if (const auto* s = in.get(*sensor, "fov", true)) {
        in.read_double(*s, sensor_path + ".fov", robot.sensor.fov);
      }
      if (const auto* s = in.get(*sensor, "range", true)) {
        in.read_double(*s, sensor_path + ".range", robot.sensor.range);
      }
      if (const auto* s = in.get(*sensor, "bearing_sigma", true)) {
        in.read_double(*s, sensor_path + ".bearing_sigma", robot.sensor.bearing_sigma);
      }
    }
  }
  if (const auto* v = in.get(*fields, "io", false)) {
    in.read_choice(*v, path + ".io", kRobotIoNames, &parse_robot_io, robot.io);
  }
  if (const auto* v = in.get(*fields, "ros_namespace", false)) {
    in.read_string(*v, path + ".ros_namespace", robot.ros_namespace);
  }
  return robot;
}

void read_point(Reader& in, const Fields& fields, const std::string& path, std::string_view key,
                Eigen::Vector2d& out) {
  if (const auto* v = in.get(fields, key, true)) {
    std::array<double, 2> point{};
    if (in.read_numbers(*v, child_key(path, key), "[x, y]", point)) out = {point[0], point[1]};
  }
}

TargetSpec read_target(Reader& in, const YAML::Node& node, const std::string& path) {
  TargetSpec target;
  const auto fields = in.fields(node, path, kTargetKeys, "a target");
  if (!fields) return target;
  read_id(in, *fields, path, target.id);
  read_point(in, *fields, path, "position", target.position);
  read_point(in, *fields, path, "estimate", target.estimate);
  if (const auto* v = in.get(*fields, "information", true)) {
    const std::string info_path = path + ".information";
    if (!v->IsSequence() || v->size() != 2) {
      in.problem(info_path, in.line_for(info_path),
                 "expected a 2x2 matrix [[a, b], [c, d]], got " + Reader::describe(*v));
    } else {
      bool ok = true;
      Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
      for (std::size_t r = 0; r < 2; ++r) {
        const std::string row_path = element_key(info_path, r);
        in.remember(row_path, Reader::line_of((*v)[r].Mark()));
        std::array<double, 2> row{};
        if (in.read_numbers((*v)[r], row_path, "(a row of the 2x2 matrix)", row)) {
          m(static_cast<Eigen::Index>(r), 0) = row[0];
          m(static_cast<Eigen::Index>(r), 1) = row[1];
        } else {
          ok = false;
        }
      }
      if (ok) target.information = m;
    }
  }
  return target;
}

template <typename Spec>
void read_list(Reader& in, const Fields& top, std::string_view key, std::string_view what,
               Spec (*read_one)(Reader&, const YAML::Node&, const std::string&),
               std::vector<Spec>& out) {
  const auto* v = in.get(top, key, true);
  if (v == nullptr) return;
  const std::string path(key);
  if (!v->IsSequence()) {
    in.problem(path, in.line_for(path),
               "expected a sequence of " + std::string(what) + ", got " + Reader::describe(*v));
    return;
  }
  for (std::size_t i = 0; i < v->size(); ++i) {
    const std::string element = element_key(path, i);
    in.remember(element, Reader::line_of((*v)[i].Mark()));
    // Always appended, so that robots[i] in a message is the i-th entry of the file.
    out.push_back(read_one(in, (*v)[i], element));
  }
}

/// Counts the documents of a YAML text, up to two (all a scenario needs to know), and
/// where the second one starts.
///
/// Why not YAML::LoadAll: in yaml-cpp 0.7 it never returns on a stray ',' outside any
/// collection ("{...},", a JSON file with one '{' too few): it appends empty documents until
/// memory runs out (yaml-cpp issue 1040, fixed upstream by pull request 1319 in 2024).
/// Each HandleNextDocument call does return, so at most two calls cannot hang.
class DocumentCounter final : public YAML::EventHandler {
 public:
  void count(const std::string& text) {
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    while (documents_ < 2 && parser.HandleNextDocument(*this)) {
    }
  }
  [[nodiscard]] int documents() const { return documents_; }
  [[nodiscard]] const YAML::Mark& second_start() const { return second_start_; }

  void OnDocumentStart(const YAML::Mark&) override { ++documents_; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node_at(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node_at(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node_at(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node_at(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node_at(mark);
  }
  void OnMapEnd() override {}

 private:
  /// The second document starts where its first node does (as YAML::Node::Mark says).
  void node_at(const YAML::Mark& mark) {
    if (documents_ == 2 && !second_marked_) {
      second_start_ = mark;
      second_marked_ = true;
    }
  }

  int documents_ = 0;
  bool second_marked_ = false;
  YAML::Mark second_start_ = YAML::Mark::null_mark();
};

std::string default_name(const std::string& source) {
  std::string stem = std::filesystem::path(source).stem().string();
  if (!stem.empty()) return stem;
  return source.empty() ? std::string("scenario") : source;
}

/// The scenario refused with every problem, sorted by line (unknown lines last), keeping the
/// order of discovery within a line.
Status refused(const std::string& source, std::vector<Problem> problems) {
  std::stable_sort(problems.begin(), problems.end(), [](const Problem& a, const Problem& b) {
    const auto rank = [](int line) { return line > 0 ? line : std::numeric_limits<int>::max(); };
    return rank(a.line) < rank(b.line);
  });
  std::vector<std::string> messages;
  messages.reserve(problems.size());
  for (const Problem& p : problems) messages.push_back(format_problem(source, p));
  return Status::invalid_input(scenario_detail::invalid_scenario_message(source, messages));
}

}  // namespace

Expected<Scenario> read_scenario(const std::string& text, const std::string& source) {
  if (text.size() > scenario_bounds::kMaxFileBytes) {
    return refused(source, {Problem{"", 0,
                                    "more than " + std::to_string(scenario_bounds::kMaxFileBytes) +
                                        " bytes; a scenario file is far smaller"}});
  }
  YAML::Node document;
  DocumentCounter counter;
  try {
    counter.count(text);
    document = YAML::Load(text);  // the first document only
  } catch (const YAML::Exception& e) {
    // yaml-cpp quotes the offending character, which may be a control character.
    std::string message = "YAML syntax error: " + e.msg;
    std::replace_if(message.begin(), message.end(), is_control, '?');
    if (e.mark.column >= 0) message += " (column " + std::to_string(e.mark.column + 1) + ")";
    return refused(source, {Problem{"", Reader::line_of(e.mark), std::move(message)}});
  }

  const std::vector<std::string_view> top_keys = key_list(kTopKeys);
  if (counter.documents() == 0 || document.IsNull()) {
    return refused(
        source,
        {Problem{"", 0, "empty document; expected a map with keys: " + join(top_keys, ", ")}});
  }
  if (counter.documents() > 1) {
    return refused(source,
                   {Problem{"", Reader::line_of(counter.second_start()),
                            "more than one YAML document (or text after the end of the first); a "
                            "scenario file holds exactly one"}});
  }

  Reader in;
  const auto top = in.fields(document, "", kTopKeys, "a scenario");
  if (!top) return refused(source, std::move(in.problems()));

  Scenario s;
  s.source = source;
  s.name = default_name(source);
  if (const auto* v = in.get(*top, "name", false)) {
    std::string name;
    if (in.read_string(*v, "name", name)) {
      if (name.empty()) {
        in.problem("name", in.line("name"),
                   "must not be empty (omit the key to use the file name)");
      } else {
        s.name = name;
      }
    }
  }
  if (const auto* v = in.get(*top, "seed", true)) in.read_seed(*v, "seed", s.seed);
  if (const auto* v = in.get(*top, "steps", true)) in.read_int(*v, "steps", s.steps);
  if (const auto* v = in.get(*top, "step_duration", true)) {
    in.read_double(*v, "step_duration", s.step_duration);
  }
  if (const auto* v = in.get(*top, "substeps", true)) in.read_int(*v, "substeps", s.substeps);
  if (const auto* v = in.get(*top, "no_go_radius", true)) {
    in.read_double(*v, "no_go_radius", s.no_go_radius);
  }
  if (const auto* v = in.get(*top, "planner", true)) read_planner(in, *v, s.planner);
  read_list(in, *top, "robots", "robots", &read_robot, s.robots);
  read_list(in, *top, "targets", "targets", &read_target, s.targets);

  std::vector<Problem> semantic;
  check_semantics(s, semantic);
  std::vector<Problem>& problems = in.problems();
  for (Problem& p : semantic) {
    if (in.explained(p.key)) continue;
    p.line = in.line_for(p.key);
    problems.push_back(std::move(p));
  }
  if (!problems.empty()) return refused(source, std::move(problems));

  for (TargetSpec& t : s.targets) t.information(1, 0) = t.information(0, 1);
  return s;
}

}  // namespace vantage
