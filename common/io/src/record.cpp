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

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::runtime_error(where + ": " + what);
}

std::string type_name(const Json& value) { return value.type_name(); }

const Json& member(const Json& object, const std::string& where, const char* key) {
  const std::string path = where.empty() ? std::string(key) : where + "." + key;
  auto it = object.find(key);
  if (it == object.end()) fail(path, "missing key");
  return *it;
}

std::string child(const std::string& where, const char* key) {
  return where.empty() ? std::string(key) : where + "." + key;
}

const Json& object_member(const Json& object, const std::string& where, const char* key) {
  const Json& value = member(object, where, key);
  if (!value.is_object()) fail(child(where, key), "expected an object, got " + type_name(value));
  return value;
}

const Json& array_member(const Json& object, const std::string& where, const char* key) {
  const Json& value = member(object, where, key);
  if (!value.is_array()) fail(child(where, key), "expected an array, got " + type_name(value));
  return value;
}

std::string string_member(const Json& object, const std::string& where, const char* key) {
  const Json& value = member(object, where, key);
  if (!value.is_string()) fail(child(where, key), "expected a string, got " + type_name(value));
  return value.get<std::string>();
}

double number_value(const Json& value, const std::string& path) {
  if (!value.is_number()) fail(path, "expected a number, got " + type_name(value));
  const double out = value.get<double>();
  if (!std::isfinite(out)) fail(path, "expected a finite number");
  return out;
}

double number_member(const Json& object, const std::string& where, const char* key) {
  return number_value(member(object, where, key), child(where, key));
}

/// A fixed-length array of finite numbers.
std::vector<double> numbers_member(const Json& object, const std::string& where, const char* key,
                                   std::size_t count) {
  const Json& value = member(object, where, key);
  const std::string path = child(where, key);
  const std::string expected = "expected " + std::to_string(count) + " numbers";
  if (!value.is_array()) fail(path, expected + ", got " + type_name(value));
  if (value.size() != count) {
    fail(path, expected + ", got an array of " + std::to_string(value.size()));
  }
  std::vector<double> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (!value[i].is_number()) {
      fail(path, expected + ", element " + std::to_string(i) + " is " + type_name(value[i]));
    }
    out.push_back(number_value(value[i], indexed(path, i)));
  }
  return out;
}

void require_object(const Json& value, const std::string& path) {
  if (!value.is_object()) fail(path, "expected an object, got " + type_name(value));
}

RecordRobot parse_robot(const Json& json, const std::string& where) {
  require_object(json, where);
  RecordRobot robot;
  robot.id = string_member(json, where, "id");
  const auto pose = numbers_member(json, where, "pose", 3);
  robot.pose = Pose{pose[0], pose[1], pose[2]};
  const Json& omega = member(json, where, "omega");
  if (omega.is_null()) {
    robot.omega.reset();
  } else if (omega.is_number()) {
    robot.omega = number_value(omega, child(where, "omega"));
  } else {
    fail(child(where, "omega"), "expected a number or null, got " + type_name(omega));
  }
  if (const auto measured = json.find("measured"); measured != json.end()) {
    if (!measured->is_boolean())
      fail(child(where, "measured"), "expected a boolean, got " + type_name(*measured));
    robot.measured = measured->get<bool>();
  }
  return robot;
}

RecordObservation parse_observation(const Json& json, const std::string& where) {
  require_object(json, where);
  RecordObservation obs;
  obs.robot = string_member(json, where, "robot");
  obs.target = string_member(json, where, "target");
  obs.bearing = number_member(json, where, "bearing");
  if (json.contains("k")) {
    if (!json["k"].is_number_integer())
      throw std::runtime_error(where + ".k: expected an integer step");
    obs.taken_at = json["k"].get<int>();
  }
  if (json.contains("pose")) {
    if (!obs.taken_at)
      throw std::runtime_error(where + ".pose: only a late bearing (with \"k\") carries its pose");
    const auto pose = numbers_member(json, where, "pose", 3);
    obs.pose = Pose{pose[0], pose[1], pose[2]};
  }
  return obs;
}

RecordTarget parse_target(const Json& json, const std::string& where) {
  require_object(json, where);
  RecordTarget target;
  target.id = string_member(json, where, "id");
  const auto estimate = numbers_member(json, where, "estimate", 2);
  target.estimate = Eigen::Vector2d(estimate[0], estimate[1]);
  const auto information = numbers_member(json, where, "information", 3);
  for (std::size_t i = 0; i < 3; ++i) target.information[i] = information[i];
  const auto truth = numbers_member(json, where, "truth", 2);
  target.truth = Eigen::Vector2d(truth[0], truth[1]);
  return target;
}

/// An optional array of robot ids under `key` of a plan (plan.own_state, plan.cut_short,
/// plan.partial: docs/record.md).
void read_robot_ids(const Json& plan, const char* key, std::vector<std::string>& ids) {
  const auto list = plan.find(key);
  if (list == plan.end()) return;
  const std::string path = std::string("plan.") + key;
  if (!list->is_array()) fail(path, "expected an array of robot ids, got " + type_name(*list));
  for (std::size_t i = 0; i < list->size(); ++i) {
    if (!(*list)[i].is_string())
      fail(indexed(path, i), "expected a robot id, got " + type_name((*list)[i]));
    ids.push_back((*list)[i].get<std::string>());
  }
}

RecordPlan parse_plan(const Json& json) {
  const std::string where = "plan";
  require_object(json, where);
  RecordPlan plan;
  plan.objective = number_member(json, where, "objective");
  if (json.contains("bound")) plan.bound = number_member(json, where, "bound");
  const Json& controls = object_member(json, where, "controls");
  for (auto it = controls.begin(); it != controls.end(); ++it) {
    const std::string path = "plan.controls." + it.key();
    if (!it->is_array()) fail(path, "expected an array of numbers, got " + type_name(*it));
    std::vector<double> values;
    values.reserve(it->size());
    for (std::size_t i = 0; i < it->size(); ++i) {
      values.push_back(number_value((*it)[i], indexed(path, i)));
    }
    plan.controls.emplace_back(it.key(), std::move(values));
  }
  plan.seconds = number_member(json, where, "seconds");
  if (const auto by = json.find("by"); by != json.end()) {
    if (!by->is_object()) fail("plan.by", "expected an object, got " + type_name(*by));
    for (auto it = by->begin(); it != by->end(); ++it) {
      const std::string path = "plan.by." + it.key();
      PlanSource source = PlanSource::planner;
      if (!it->is_string() || !parse_plan_source(it->get<std::string>(), source)) {
        fail(path, "expected \"planner\", \"agent\" or \"held\", got " +
                       (it->is_string() ? "\"" + it->get<std::string>() + "\"" : type_name(*it)));
      }
      plan.by.emplace_back(it.key(), source);
    }
  }
  read_robot_ids(json, "own_state", plan.own_state);
  read_robot_ids(json, "cut_short", plan.cut_short);
  read_robot_ids(json, "partial", plan.partial);
  if (const auto c = json.find("step_multiplier"); c != json.end()) {
    if (!c->is_object()) fail("plan.step_multiplier", "expected an object, got " + type_name(*c));
    for (auto it = c->begin(); it != c->end(); ++it) {
      if (!it->is_number_integer() || it->get<long long>() < 1 ||
          it->get<long long>() > std::numeric_limits<int>::max())
        fail("plan.step_multiplier." + it.key(),
             "expected an integer >= 1, got " + (it->is_number() ? it->dump() : type_name(*it)));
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

RecordLine parse_record_line(const std::string& text) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, number overflow
    throw std::runtime_error(std::string("invalid JSON: ") + e.what());
  }
  if (!json.is_object()) fail("record line", "expected a JSON object, got " + type_name(json));

  RecordLine line;
  const Json& k = member(json, "", "k");
  if (!k.is_number_integer()) fail("k", "expected an integer, got " + type_name(k));
  const auto k_value = k.get<std::int64_t>();
  if (k_value < 0 || k_value > std::numeric_limits<int>::max()) {
    fail("k", "expected a non-negative integer, got " + std::to_string(k_value));
  }
  line.k = static_cast<int>(k_value);

  const Json& robots = array_member(json, "", "robots");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    line.robots.push_back(parse_robot(robots[i], indexed("robots", i)));
  }
  const Json& observations = array_member(json, "", "observations");
  for (std::size_t i = 0; i < observations.size(); ++i) {
    line.observations.push_back(parse_observation(observations[i], indexed("observations", i)));
  }
  const Json& targets = array_member(json, "", "targets");
  for (std::size_t i = 0; i < targets.size(); ++i) {
    line.targets.push_back(parse_target(targets[i], indexed("targets", i)));
  }
  if (auto it = json.find("plan"); it != json.end()) line.plan = parse_plan(*it);
  if (auto it = json.find("rebased"); it != json.end()) {
    if (!it->is_string())
      throw std::runtime_error("rebased: expected a robot id, got " + type_name(*it));
    line.rebased = it->get<std::string>();
  }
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
    try {
      lines.push_back(parse_record_line(text));
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + e.what());
    }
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
