// The run record (docs/record.md): JSON Lines, one object per step.
//
// Writing uses nlohmann::ordered_json so the keys come out in the order of docs/record.md, and its
// default number output, which is the shortest text that reads back to the same double, so a
// record replays bit for bit. Non-finite doubles are refused (JSON has no NaN/Inf and
// nlohmann would silently write null). Reading validates every key and names it on error.

#include "vantage/io/record.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "vantage/model/sym2.hpp"

namespace vantage {

namespace {

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------- writing

double finite(double value, const std::string& field, int k) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("run record (k = " + std::to_string(k) + "): " + field +
                                " is not finite");
  }
  return value;
}

std::string indexed(const std::string& base, std::size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

Json pose_json(const Pose& pose, const std::string& where, int k) {
  return Json::array({finite(pose.x, where + ".pose[0]", k), finite(pose.y, where + ".pose[1]", k),
                      finite(pose.phi, where + ".pose[2]", k)});
}

Json robot_json(const RecordRobot& robot, const std::string& where, int k) {
  Json out;
  out["id"] = robot.id;
  out["pose"] = pose_json(robot.pose, where, k);
  if (robot.omega) {
    out["omega"] = finite(*robot.omega, where + ".omega", k);
  } else {
    out["omega"] = nullptr;
  }
  if (robot.measured) out["measured"] = true;
  return out;
}

Json observation_json(const RecordObservation& obs, const std::string& where, int k) {
  Json out;
  out["robot"] = obs.robot;
  out["target"] = obs.target;
  out["bearing"] = finite(obs.bearing, where + ".bearing", k);
  if (obs.taken_at) out["k"] = *obs.taken_at;  // only for late bearings (real-time runs)
  if (obs.pose) out["pose"] = pose_json(*obs.pose, where, k);
  return out;
}

Json target_json(const RecordTarget& target, const std::string& where, int k) {
  Json out;
  out["id"] = target.id;
  out["estimate"] = Json::array({finite(target.estimate.x(), where + ".estimate[0]", k),
                                 finite(target.estimate.y(), where + ".estimate[1]", k)});
  out["information"] = Json::array({finite(target.information[0], where + ".information[0]", k),
                                    finite(target.information[1], where + ".information[1]", k),
                                    finite(target.information[2], where + ".information[2]", k)});
  out["truth"] = Json::array({finite(target.truth.x(), where + ".truth[0]", k),
                              finite(target.truth.y(), where + ".truth[1]", k)});
  return out;
}

Json plan_json(const RecordPlan& plan, int k) {
  Json out;
  out["objective"] = finite(plan.objective, "plan.objective", k);
  if (plan.bound) out["bound"] = finite(*plan.bound, "plan.bound", k);
  Json controls = Json::object();
  for (const auto& [robot, values] : plan.controls) {
    if (controls.contains(robot)) {
      throw std::invalid_argument("run record (k = " + std::to_string(k) +
                                  "): plan.controls: duplicate robot \"" + robot + "\"");
    }
    Json list = Json::array();
    for (std::size_t i = 0; i < values.size(); ++i) {
      list.push_back(finite(values[i], indexed("plan.controls." + robot, i), k));
    }
    controls[robot] = std::move(list);
  }
  out["controls"] = std::move(controls);
  out["seconds"] = finite(plan.seconds, "plan.seconds", k);
  if (!plan.by.empty()) {  // only when the mode's own planner did not make every robot's controls
    Json by = Json::object();
    for (const auto& [robot, source] : plan.by) {
      if (by.contains(robot)) {
        throw std::invalid_argument("run record (k = " + std::to_string(k) +
                                    "): plan.by: duplicate robot \"" + robot + "\"");
      }
      by[robot] = to_string(source);
    }
    out["by"] = std::move(by);
  }
  if (!plan.own_state.empty()) out["own_state"] = plan.own_state;
  if (!plan.cut_short.empty()) out["cut_short"] = plan.cut_short;
  if (!plan.step_multiplier.empty()) {
    Json multipliers = Json::object();
    for (const auto& [robot, c] : plan.step_multiplier) multipliers[robot] = c;
    out["step_multiplier"] = std::move(multipliers);
  }
  if (!plan.partial.empty()) out["partial"] = plan.partial;
  return out;
}

// ---------------------------------------------------------------------------------- reading

std::string type_name(const Json& value) { return value.type_name(); }

std::string child(const std::string& where, const char* key) {
  return where.empty() ? std::string(key) : where + "." + key;
}

/// Reads one record line's JSON, keeping the first problem (a value, docs/architecture.md
/// "The error rule"): after one, every read gives a placeholder (null, 0, zeros of the
/// expected count) and the line is refused with that first problem.
class LineReader {
 public:
  [[nodiscard]] bool ok() const { return first_.empty(); }
  [[nodiscard]] const std::string& problem() const { return first_; }

  void fail(const std::string& where, const std::string& what) {
    if (ok()) first_ = where + ": " + what;
  }

  const Json& member(const Json& object, const std::string& where, const char* key) {
    if (!object.is_object()) return null_;  // reported where `object` was read
    auto it = object.find(key);
    if (it == object.end()) {
      fail(child(where, key), "missing key");
      return null_;
    }
    return *it;
  }

  const Json& object_member(const Json& object, const std::string& where, const char* key) {
    const Json& value = member(object, where, key);
    if (!value.is_object()) {
      fail(child(where, key), "expected an object, got " + type_name(value));
      return null_;
    }
    return value;
  }

  const Json& array_member(const Json& object, const std::string& where, const char* key) {
    const Json& value = member(object, where, key);
    if (!value.is_array()) {
      fail(child(where, key), "expected an array, got " + type_name(value));
      return null_;
    }
    return value;
  }

  std::string string_member(const Json& object, const std::string& where, const char* key) {
    const Json& value = member(object, where, key);
    if (!value.is_string()) {
      fail(child(where, key), "expected a string, got " + type_name(value));
      return {};
    }
    return value.get<std::string>();
  }

  double number_value(const Json& value, const std::string& path) {
    if (!value.is_number()) {
      fail(path, "expected a number, got " + type_name(value));
      return 0.0;
    }
    const double out = value.get<double>();
    if (!std::isfinite(out)) fail(path, "expected a finite number");
    return out;
  }

  double number_member(const Json& object, const std::string& where, const char* key) {
    return number_value(member(object, where, key), child(where, key));
  }

  /// A fixed-length array of finite numbers (`count` zeros after a problem).
  std::vector<double> numbers_member(const Json& object, const std::string& where, const char* key,
                                     std::size_t count) {
    const Json& value = member(object, where, key);
    const std::string path = child(where, key);
    const std::string expected = "expected " + std::to_string(count) + " numbers";
    std::vector<double> out(count, 0.0);
    if (!value.is_array()) {
      fail(path, expected + ", got " + type_name(value));
      return out;
    }
    if (value.size() != count) {
      fail(path, expected + ", got an array of " + std::to_string(value.size()));
      return out;
    }
    for (std::size_t i = 0; i < count; ++i) {
      if (!value[i].is_number()) {
        fail(path, expected + ", element " + std::to_string(i) + " is " + type_name(value[i]));
        return out;
      }
      out[i] = number_value(value[i], indexed(path, i));
    }
    return out;
  }

  bool require_object(const Json& value, const std::string& path) {
    if (!value.is_object()) fail(path, "expected an object, got " + type_name(value));
    return value.is_object();
  }

  /// An optional array of robot ids (`plan.own_state`, `plan.cut_short`).
  std::vector<std::string> robot_ids(const Json& json, const std::string& path) {
    std::vector<std::string> out;
    if (!json.is_array()) {
      fail(path, "expected an array of robot ids, got " + type_name(json));
      return out;
    }
    for (std::size_t i = 0; i < json.size(); ++i) {
      if (!json[i].is_string()) {
        fail(indexed(path, i), "expected a robot id, got " + type_name(json[i]));
        return out;
      }
      out.push_back(json[i].get<std::string>());
    }
    return out;
  }

 private:
  std::string first_;
  const Json null_;
};

RecordRobot parse_robot(LineReader& in, const Json& json, const std::string& where) {
  RecordRobot robot;
  if (!in.require_object(json, where)) return robot;
  robot.id = in.string_member(json, where, "id");
  const auto pose = in.numbers_member(json, where, "pose", 3);
  robot.pose = Pose{pose[0], pose[1], pose[2]};
  const Json& omega = in.member(json, where, "omega");
  if (omega.is_null()) {
    robot.omega.reset();
  } else if (omega.is_number()) {
    robot.omega = in.number_value(omega, child(where, "omega"));
  } else {
    in.fail(child(where, "omega"), "expected a number or null, got " + type_name(omega));
  }
  if (const auto measured = json.find("measured"); measured != json.end()) {
    if (measured->is_boolean()) {
      robot.measured = measured->get<bool>();
    } else {
      in.fail(child(where, "measured"), "expected a boolean, got " + type_name(*measured));
    }
  }
  return robot;
}

RecordObservation parse_observation(LineReader& in, const Json& json, const std::string& where) {
  RecordObservation obs;
  if (!in.require_object(json, where)) return obs;
  obs.robot = in.string_member(json, where, "robot");
  obs.target = in.string_member(json, where, "target");
  obs.bearing = in.number_member(json, where, "bearing");
  if (const auto k = json.find("k"); k != json.end()) {
    if (!k->is_number_integer()) {
      in.fail(where + ".k", "expected an integer step");
      return obs;
    }
    obs.taken_at = k->get<int>();
  }
  if (json.contains("pose")) {
    if (!obs.taken_at) {
      in.fail(where + ".pose", "only a late bearing (with \"k\") carries its pose");
      return obs;
    }
    const auto pose = in.numbers_member(json, where, "pose", 3);
    obs.pose = Pose{pose[0], pose[1], pose[2]};
  }
  return obs;
}

RecordTarget parse_target(LineReader& in, const Json& json, const std::string& where) {
  RecordTarget target;
  if (!in.require_object(json, where)) return target;
  target.id = in.string_member(json, where, "id");
  const auto estimate = in.numbers_member(json, where, "estimate", 2);
  target.estimate = Eigen::Vector2d(estimate[0], estimate[1]);
  const auto information = in.numbers_member(json, where, "information", 3);
  for (std::size_t i = 0; i < 3; ++i) target.information[i] = information[i];
  const auto truth = in.numbers_member(json, where, "truth", 2);
  target.truth = Eigen::Vector2d(truth[0], truth[1]);
  return target;
}

RecordPlan parse_plan(LineReader& in, const Json& json) {
  const std::string where = "plan";
  RecordPlan plan;
  if (!in.require_object(json, where)) return plan;
  plan.objective = in.number_member(json, where, "objective");
  if (json.contains("bound")) plan.bound = in.number_member(json, where, "bound");
  const Json& controls = in.object_member(json, where, "controls");
  for (auto it = controls.begin(); in.ok() && it != controls.end(); ++it) {
    const std::string path = "plan.controls." + it.key();
    if (!it->is_array()) {
      in.fail(path, "expected an array of numbers, got " + type_name(*it));
      break;
    }
    std::vector<double> values;
    values.reserve(it->size());
    for (std::size_t i = 0; i < it->size(); ++i) {
      values.push_back(in.number_value((*it)[i], indexed(path, i)));
    }
    plan.controls.emplace_back(it.key(), std::move(values));
  }
  plan.seconds = in.number_member(json, where, "seconds");
  if (const auto by = json.find("by"); by != json.end()) {
    if (!by->is_object()) {
      in.fail("plan.by", "expected an object, got " + type_name(*by));
      return plan;
    }
    for (auto it = by->begin(); it != by->end(); ++it) {
      const std::string path = "plan.by." + it.key();
      // Not a string: no name, refused like an unknown one.
      const Expected<PlanSource> source =
          parse_plan_source(it->is_string() ? it->get<std::string>() : std::string());
      if (!source.ok()) {
        in.fail(path,
                "expected \"planner\", \"agent\" or \"held\", got " +
                    (it->is_string() ? "\"" + it->get<std::string>() + "\"" : type_name(*it)));
        return plan;
      }
      plan.by.emplace_back(it.key(), source.value());
    }
  }
  if (const auto own = json.find("own_state"); own != json.end())
    plan.own_state = in.robot_ids(*own, "plan.own_state");
  if (const auto cut = json.find("cut_short"); cut != json.end())
    plan.cut_short = in.robot_ids(*cut, "plan.cut_short");
  if (const auto partial = json.find("partial"); partial != json.end())
    plan.partial = in.robot_ids(*partial, "plan.partial");
  if (const auto c = json.find("step_multiplier"); in.ok() && c != json.end()) {
    if (!c->is_object()) {
      in.fail("plan.step_multiplier", "expected an object, got " + type_name(*c));
      return plan;
    }
    for (auto it = c->begin(); it != c->end(); ++it) {
      if (!it->is_number_integer() || it->get<long long>() < 1 ||
          it->get<long long>() > std::numeric_limits<int>::max()) {
        in.fail("plan.step_multiplier." + it.key(),
                "expected an integer >= 1, got " + (it->is_number() ? it->dump() : type_name(*it)));
        return plan;
      }
      plan.step_multiplier.emplace_back(it.key(), it->get<int>());
    }
  }
  return plan;
}

}  // namespace

std::string to_json_line(const RecordLine& line) {
  const int k = line.k;
  Json out;
  out["k"] = k;
  Json robots = Json::array();
  for (std::size_t i = 0; i < line.robots.size(); ++i) {
    robots.push_back(robot_json(line.robots[i], indexed("robots", i), k));
  }
  out["robots"] = std::move(robots);
  Json observations = Json::array();
  for (std::size_t i = 0; i < line.observations.size(); ++i) {
    observations.push_back(observation_json(line.observations[i], indexed("observations", i), k));
  }
  out["observations"] = std::move(observations);
  Json targets = Json::array();
  for (std::size_t i = 0; i < line.targets.size(); ++i) {
    targets.push_back(target_json(line.targets[i], indexed("targets", i), k));
  }
  out["targets"] = std::move(targets);
  if (line.plan) out["plan"] = plan_json(*line.plan, k);
  if (line.rebased) out["rebased"] = *line.rebased;
  // Default dump: compact, shortest round-trip doubles. Strict UTF-8 for ids.
  return out.dump();
}

Expected<RecordLine> parse_record_line(const std::string& text) {
  Json json;
  try {  // nlohmann reports malformed JSON only by throwing: it ends here
    json = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, number overflow
    return Status::invalid_input(std::string("invalid JSON: ") + e.what());
  }
  LineReader in;
  RecordLine line;
  if (!json.is_object()) {
    in.fail("record line", "expected a JSON object, got " + type_name(json));
    return Status::invalid_input(in.problem());
  }
  const Json& k = in.member(json, "", "k");
  if (!in.ok()) return Status::invalid_input(in.problem());
  if (!k.is_number_integer()) {
    in.fail("k", "expected an integer, got " + type_name(k));
    return Status::invalid_input(in.problem());
  }
  const auto k_value = k.get<std::int64_t>();
  if (k_value < 0 || k_value > std::numeric_limits<int>::max()) {
    in.fail("k", "expected a non-negative integer, got " + std::to_string(k_value));
    return Status::invalid_input(in.problem());
  }
  line.k = static_cast<int>(k_value);

  const Json& robots = in.array_member(json, "", "robots");
  for (std::size_t i = 0; in.ok() && i < robots.size(); ++i) {
    line.robots.push_back(parse_robot(in, robots[i], indexed("robots", i)));
  }
  const Json& observations = in.array_member(json, "", "observations");
  for (std::size_t i = 0; in.ok() && i < observations.size(); ++i) {
    line.observations.push_back(parse_observation(in, observations[i], indexed("observations", i)));
  }
  const Json& targets = in.array_member(json, "", "targets");
  for (std::size_t i = 0; in.ok() && i < targets.size(); ++i) {
    line.targets.push_back(parse_target(in, targets[i], indexed("targets", i)));
  }
  if (auto it = json.find("plan"); in.ok() && it != json.end()) line.plan = parse_plan(in, *it);
  if (auto it = json.find("rebased"); in.ok() && it != json.end()) {
    if (it->is_string()) {
      line.rebased = it->get<std::string>();
    } else {
      in.fail("rebased", "expected a robot id, got " + type_name(*it));
    }
  }
  if (!in.ok()) return Status::invalid_input(in.problem());
  return line;
}

std::vector<RecordLine> read_record(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open run record for reading");
  std::vector<RecordLine> lines;
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.find_first_not_of(" \t") == std::string::npos) continue;
    Expected<RecordLine> line = parse_record_line(text);
    if (!line.ok()) {
      const std::string where = path + ":" + std::to_string(number) + ": ";
      throw std::runtime_error(line.status().prefixed(where).message());
    }
    lines.push_back(std::move(line).value());
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return lines;
}

void write_record(std::ostream& out, const std::vector<RecordLine>& lines) {
  for (const auto& line : lines) out << to_json_line(line) << '\n';
  if (!out) throw std::runtime_error("run record: write failed");
}

FusedState recorded_state(const RecordLine& line) {
  FusedState state;
  state.k = line.k;
  for (const auto& t : line.targets) {
    Eigen::Matrix2d information;
    information << t.information[0], t.information[1], t.information[1], t.information[2];
    state.targets.push_back({t.id, t.estimate, information});
  }
  return state;
}

std::string planned_by(const RecordPlan& plan, PlanningMode mode) {
  if (plan.by.empty()) return mode == PlanningMode::centralised ? "planner" : "agents";
  const PlanSource first = plan.by.front().second;
  for (const auto& entry : plan.by)
    if (entry.second != first) return "mixed";
  switch (first) {
    case PlanSource::planner:
      return "planner";
    case PlanSource::agent:
      return "agents";
    case PlanSource::held:
      return "held";
  }
  return "mixed";
}

void PlanningRuns::add(const RecordLine& line) {
  if (!line.plan) return;
  if (!line.plan->by.empty()) ++deviations_;
  const std::string by = planned_by(*line.plan, mode_);
  if (!runs_.empty() && runs_.back().by == by && runs_.back().last + 1 == line.k) {
    runs_.back().last = line.k;
  } else {
    runs_.push_back({by, line.k, line.k});
  }
}

std::string PlanningRuns::describe() const {
  std::string out;
  for (const Run& run : runs_) {
    if (!out.empty()) out += ", ";
    out += run.by + " " + std::to_string(run.first);
    if (run.last != run.first) out += "-" + std::to_string(run.last);
  }
  return out;
}

double min_eigenvalue(const RecordTarget& target) {
  return lambda_min({target.information[0], target.information[1], target.information[2]});
}

}  // namespace vantage
