#include "vantage/view/view_messages.hpp"

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "vantage/estimation/ellipse.hpp"

namespace vantage::view {

namespace detail {
std::string embedded_schema(const std::string& name);
}

std::string foxglove_schema(const std::string& name) {
  std::string text = detail::embedded_schema(name);
  if (text.empty()) throw std::logic_error("no vendored Foxglove schema " + name);
  return text;
}

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kFrame = "world";
constexpr int kEllipsePoints = 32;

// Foxglove's colours and poses in the JSON shapes of @foxglove/schemas.
Json color(double r, double g, double b, double a = 1.0) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}
Json point(double x, double y) { return {{"x", x}, {"y", y}, {"z", 0.0}}; }
// A point of a drawing only (a path, an ellipse, a bearing ray), to the millimetre: the
// exact values are on /vantage/robots and /vantage/targets, and full digits would double the
// scene's size.
Json drawn(double x, double y) {
  return point(std::round(x * 1e3) / 1e3, std::round(y * 1e3) / 1e3);
}
Json pose(double x, double y, double yaw = 0.0) {
  return {{"position", point(x, y)},
          {"orientation",
           {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw / 2)}, {"w", std::cos(yaw / 2)}}}};
}
Json time_of(std::uint64_t ns) { return {{"sec", ns / 1000000000U}, {"nsec", ns % 1000000000U}}; }

Json entity(const std::string& id, const Json& stamp) {
  Json e = {{"timestamp", stamp},
            {"frame_id", kFrame},
            {"id", id},
            {"lifetime", {{"sec", 0}, {"nsec", 0}}},
            {"frame_locked", false},
            {"metadata", Json::array()}};
  for (const char* kind :
       {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"})
    e[kind] = Json::array();
  return e;
}

// LINE_STRIP 0, LINE_LOOP 1, LINE_LIST 2 (foxglove.LineType).
Json line_primitive(int type, Json points, const Json& rgba, double thickness) {
  return {{"type", type},
          {"pose", pose(0, 0)},
          {"thickness", thickness},
          {"scale_invariant", false},
          {"points", std::move(points)},
          {"color", rgba},
          {"colors", Json::array()},
          {"indices", Json::array()}};
}

Json text(double x, double y, const std::string& label, const Json& rgba) {
  return {{"pose", pose(x, y)},      {"billboard", true}, {"font_size", 14.0},
          {"scale_invariant", true}, {"color", rgba},     {"text", label}};
}

Json sphere(double x, double y, double size, const Json& rgba) {
  return {{"pose", pose(x, y)}, {"size", {{"x", size}, {"y", size}, {"z", size}}}, {"color", rgba}};
}

Json circle(double cx, double cy, double a, double b, double angle) {
  Json points = Json::array();
  for (int i = 0; i < kEllipsePoints; ++i) {
    const double t = 2 * std::numbers::pi * i / kEllipsePoints;
    const double u = a * std::cos(t), v = b * std::sin(t);
    points.push_back(drawn(cx + u * std::cos(angle) - v * std::sin(angle),
                           cy + u * std::sin(angle) + v * std::cos(angle)));
  }
  return points;
}

// At most kTrailPoints of a path: all of its last half, the earlier poses thinned evenly
// (the first always kept).
constexpr std::size_t kTrailPoints = 64;
std::vector<Pose> thinned_trail(const std::vector<Pose>& path) {
  if (path.size() <= kTrailPoints) return path;
  const std::size_t recent = kTrailPoints / 2, earlier = path.size() - recent;
  const std::size_t stride = (earlier + recent - 1) / recent;
  std::vector<Pose> out;
  for (std::size_t i = 0; i < earlier; i += stride) out.push_back(path[i]);
  out.insert(out.end(), path.end() - static_cast<std::ptrdiff_t>(recent), path.end());
  return out;
}

Json number_schema() { return {{"type", "number"}}; }
Json string_enum(std::initializer_list<const char*> values) {
  Json e = Json::array();
  for (const char* v : values) e.push_back(v);
  return {{"type", "string"}, {"enum", e}};
}
// An object of these properties, all required but `optional` (JSON has no NaN: a value
// that does not exist is left out).
Json object_schema(Json properties, const std::string& title = "",
                   const std::set<std::string>& optional = {}) {
  Json required = Json::array();
  for (const auto& [key, value] : properties.items())
    if (!optional.contains(key)) required.push_back(key);
  Json s = {{"type", "object"}};
  if (!title.empty()) s["title"] = title;
  s["properties"] = std::move(properties);
  s["required"] = std::move(required);
  s["additionalProperties"] = false;
  return s;
}

std::string targets_schema(const Scenario& scenario) {
  const Json xy = object_schema({{"x", number_schema()}, {"y", number_schema()}});
  const Json target = object_schema(
      {
          {"estimate", xy},
          {"information",
           object_schema(
               {{"xx", number_schema()}, {"xy", number_schema()}, {"yy", number_schema()}})},
          {"lambda_min", number_schema()},
          {"semi_major", number_schema()},
          {"semi_minor", number_schema()},
          {"truth", xy},
          {"error", number_schema()},
      },
      "", {"semi_major", "semi_minor"});
  Json properties = Json::object();
  for (const auto& t : scenario.targets) properties[t.id] = target;
  Json s = object_schema(std::move(properties), "vantage.Targets");
  s["description"] =
      "Per target id its estimate, information matrix, lambda_min and 95 % semi-axes "
      "(docs/view.md)";
  return s.dump();
}

std::string plan_schema(const Scenario& scenario) {
  Json controls = Json::object(), by = Json::object(), multipliers = Json::object();
  for (const auto& r : scenario.robots) {
    controls[r.id] = {{"type", "array"}, {"items", number_schema()}};
    by[r.id] = string_enum({"planner", "agent", "held"});
    multipliers[r.id] = {{"type", "integer"}, {"minimum", 1}};
  }
  Json s = object_schema(
      {
          {"k", {{"type", "integer"}, {"minimum", 0}}},
          {"planned_by", string_enum({"planner", "agents", "held", "mixed"})},
          {"by", {{"type", "object"}, {"properties", by}, {"additionalProperties", false}}},
          {"controls",
           {{"type", "object"}, {"properties", controls}, {"additionalProperties", false}}},
          {"step_multiplier",
           {{"type", "object"}, {"properties", multipliers}, {"additionalProperties", false}}},
          {"objective", number_schema()},
          {"bound", number_schema()},
          {"gap", number_schema()},
          {"seconds", number_schema()},
          {"own_state", {{"type", "array"}, {"items", {{"type", "string"}}}}},
          {"cut_short", {{"type", "array"}, {"items", {{"type", "string"}}}}},
          {"partial", {{"type", "array"}, {"items", {{"type", "string"}}}}},
      },
      "vantage.Plan", {"bound", "gap"});
  s["description"] =
      "The plan of step k: who planned, the controls per robot, objective, bound, gap "
      "(docs/view.md)";
  return s.dump();
}

Json log_message(std::uint64_t ns, int level, const std::string& message) {
  return {{"timestamp", time_of(ns)}, {"level", level}, {"message", message},
          {"name", "vantage_world"},  {"file", ""},     {"line", 0}};
}

}  // namespace

ViewMessages::ViewMessages(const Scenario& scenario) : scenario_(scenario) {
  channels_.push_back(
      {"/vantage/scene", "foxglove.SceneUpdate", foxglove_schema("foxglove.SceneUpdate")});
  channels_.push_back(
      {"/vantage/robots", "foxglove.PosesInFrame", foxglove_schema("foxglove.PosesInFrame")});
  robot_channels_ = channels_.size();
  const std::string pose_schema = foxglove_schema("foxglove.PoseInFrame");
  for (const auto& r : scenario.robots)
    channels_.push_back({"/vantage/robots/" + r.id, "foxglove.PoseInFrame", pose_schema});
  channels_.push_back({"/vantage/targets", "vantage.Targets", targets_schema(scenario)});
  channels_.push_back({"/vantage/plan", "vantage.Plan", plan_schema(scenario)});
  channels_.push_back({"/vantage/events", "foxglove.Log", foxglove_schema("foxglove.Log")});
}

std::uint64_t ViewMessages::log_time(int k) const {
  return static_cast<std::uint64_t>(std::llround(k * scenario_.step_duration * 1e9));
}

std::string ViewMessages::scene(const RecordLine& line) const {
  const Json stamp = time_of(log_time(line.k));
  Json entities = Json::array(), deletions = Json::array();
  const Json robot_colour = color(0.2, 0.5, 1.0), path_colour = color(0.2, 0.5, 1.0, 0.6);
  const Json bearing_colour = color(1.0, 0.8, 0.1, 0.8);
  Json bearings = entity("bearings", stamp);
  for (const auto& r : line.robots) {
    Json e = entity("robot/" + r.id, stamp);
    e["arrows"].push_back({{"pose", pose(r.pose.x, r.pose.y, r.pose.phi)},
                           {"shaft_length", 1.0},
                           {"shaft_diameter", 0.25},
                           {"head_length", 0.6},
                           {"head_diameter", 0.6},
                           {"color", robot_colour}});
    e["texts"].push_back(text(r.pose.x, r.pose.y + 1.0, r.id, color(1, 1, 1)));
    entities.push_back(std::move(e));
    // The path so far as one line of at most kTrailPoints poses: every pose of the last
    // kTrailPoints / 2 steps, the earlier ones thinned evenly. A viewer that seeks shows only
    // the last message of a topic, so each message carries the whole path, and its size is
    // bounded: the file grows linearly with the steps (docs/view.md, "/vantage/scene").
    const auto found = trails_.find(r.id);
    if (found != trails_.end() && found->second.size() > 1) {
      Json points = Json::array();
      for (const Pose& p : thinned_trail(found->second)) points.push_back(drawn(p.x, p.y));
      Json trail = entity("path/" + r.id, stamp);
      trail["lines"].push_back(line_primitive(0, std::move(points), path_colour, 0.15));
      entities.push_back(std::move(trail));
    }
  }
  // The bearings of the step, each drawn from the pose it was taken at, as far as the
  // robot's sensor reaches.
  Json rays = Json::array();
  for (const auto& o : line.observations) {
    std::optional<Pose> from = o.pose;
    double range = 0.0;
    for (const auto& r : scenario_.robots)
      if (r.id == o.robot) range = r.sensor.range;
    if (!from)
      for (const auto& r : line.robots)
        if (r.id == o.robot) from = r.pose;
    if (!from) continue;
    const double angle = from->phi + o.bearing;
    rays.push_back(drawn(from->x, from->y));
    rays.push_back(drawn(from->x + range * std::cos(angle), from->y + range * std::sin(angle)));
  }
  if (!rays.empty())
    bearings["lines"].push_back(line_primitive(2, std::move(rays), bearing_colour, 0.05));
  entities.push_back(std::move(bearings));
  for (const auto& t : line.targets) {
    Json e = entity("target/" + t.id, stamp);
    e["spheres"].push_back(sphere(t.estimate.x(), t.estimate.y(), 0.6, color(1.0, 0.3, 0.2)));
    e["spheres"].push_back(sphere(t.truth.x(), t.truth.y(), 0.4, color(0.2, 0.9, 0.3)));
    e["texts"].push_back(text(t.estimate.x(), t.estimate.y() + 1.0, t.id, color(1.0, 0.6, 0.5)));
    const ConfidenceEllipse ellipse =
        confidence_ellipse_95(t.information[0], t.information[1], t.information[2]);
    if (ellipse.ok)
      e["lines"].push_back(line_primitive(
          1, circle(t.estimate.x(), t.estimate.y(), ellipse.major, ellipse.minor, ellipse.angle),
          color(1.0, 0.3, 0.2), 0.08));
    if (scenario_.no_go_radius > 0.0)
      e["lines"].push_back(
          line_primitive(1,
                         circle(t.estimate.x(), t.estimate.y(), scenario_.no_go_radius,
                                scenario_.no_go_radius, 0.0),
                         color(0.8, 0.1, 0.1, 0.5), 0.05));
    entities.push_back(std::move(e));
  }
  // A robot gone from the line is taken out of the scene (its path stays).
  if (previous_)
    for (const auto& p : previous_->robots) {
      bool present = false;
      for (const auto& r : line.robots) present = present || r.id == p.id;
      if (!present)
        deletions.push_back({{"timestamp", stamp}, {"type", 0}, {"id", "robot/" + p.id}});
    }
  return Json{{"deletions", std::move(deletions)}, {"entities", std::move(entities)}}.dump();
}

std::string ViewMessages::targets(const RecordLine& line) const {
  Json out = Json::object();
  for (const auto& t : line.targets) {
    const ConfidenceEllipse ellipse =
        confidence_ellipse_95(t.information[0], t.information[1], t.information[2]);
    Json& v = out[t.id];
    v["estimate"] = {{"x", t.estimate.x()}, {"y", t.estimate.y()}};
    v["information"] = {
        {"xx", t.information[0]}, {"xy", t.information[1]}, {"yy", t.information[2]}};
    v["lambda_min"] = min_eigenvalue(t);
    if (ellipse.ok) {
      v["semi_major"] = ellipse.major;
      v["semi_minor"] = ellipse.minor;
    }
    v["truth"] = {{"x", t.truth.x()}, {"y", t.truth.y()}};
    v["error"] = (t.estimate - t.truth).norm();
  }
  return out.dump();
}

std::string ViewMessages::plan(const RecordLine& line) const {
  const RecordPlan& p = *line.plan;
  Json controls = Json::object(), by = Json::object();
  Json multipliers = Json::object();
  for (const auto& [id, robot_controls] : p.controls) {
    controls[id] = robot_controls;
    multipliers[id] = 1;  // the record names only the robots whose c > 1 (docs/record.md)
  }
  for (const auto& [id, c] : p.step_multiplier) multipliers[id] = c;
  for (const auto& [id, source] : p.by) by[id] = to_string(source);
  Json out = {{"k", line.k},
              {"planned_by", planned_by(p, scenario_.planner.mode)},
              {"by", std::move(by)},
              {"controls", std::move(controls)},
              {"step_multiplier", std::move(multipliers)},
              {"objective", p.objective}};
  if (p.bound) {
    out["bound"] = *p.bound;
    out["gap"] = *p.bound - p.objective;
  }
  out["seconds"] = p.seconds;
  // The robots `vantage check` cannot replay (docs/record.md): always present, maybe empty.
  out["own_state"] = p.own_state;
  out["cut_short"] = p.cut_short;
  out["partial"] = p.partial;
  return out.dump();
}

std::vector<std::string> ViewMessages::events(const RecordLine& line) const {
  const std::string at = "step " + std::to_string(line.k) + ": ";
  std::vector<std::string> out;
  if (previous_) {
    for (const auto& p : previous_->robots) {
      bool present = false;
      for (const auto& r : line.robots) present = present || r.id == p.id;
      if (!present)
        out.push_back(
            at + "robot '" + p.id +
            "' is not in the record (lost; in real time perhaps only late for this step)");
    }
    for (const auto& r : line.robots)
      if (lost_.contains(r.id)) out.push_back(at + "robot '" + r.id + "' is back in the record");
    const bool had_plan = previous_->plan.has_value();
    if (had_plan && line.plan) {
      const std::string before = planned_by(*previous_->plan, scenario_.planner.mode);
      const std::string now = planned_by(*line.plan, scenario_.planner.mode);
      if (before != now) out.push_back(at + "planned by " + now + " (was " + before + ")");
    }
  } else if (line.plan && !line.plan->by.empty()) {
    out.push_back(at + "planned by " + planned_by(*line.plan, scenario_.planner.mode));
  }
  if (!line.plan && line.k < scenario_.steps) out.push_back(at + "no plan arrived in time");
  int late = 0;
  for (const auto& o : line.observations) late += o.taken_at ? 1 : 0;
  if (late > 0) out.push_back(at + std::to_string(late) + " bearing(s) fused late");
  if (line.rebased)
    out.push_back(at + "fused state taken as '" + *line.rebased + "' has it (rebased)");
  if (line.plan && !line.plan->own_state.empty())
    out.push_back(at + std::to_string(line.plan->own_state.size()) +
                  " robot(s) planned on their agent's own fused state");
  if (line.plan && !line.plan->cut_short.empty())
    out.push_back(at + std::to_string(line.plan->cut_short.size()) +
                  " robot(s) applied a negotiation cut short at its deadline");
  if (line.plan && !line.plan->partial.empty())
    out.push_back(at + std::to_string(line.plan->partial.size()) +
                  " robot(s) hold their part of a joint plan for other robots or poses");
  return out;
}

void ViewMessages::note(LogLevel level, std::string_view text) {
  std::lock_guard<std::mutex> lock(notes_mutex_);
  notes_.emplace_back(level, std::string(text));
}

std::vector<ViewMessage> ViewMessages::of_line(const RecordLine& line) {
  const std::uint64_t t = log_time(line.k);
  for (const auto& r : line.robots) trails_[r.id].push_back(r.pose);
  std::vector<ViewMessage> out;
  out.push_back({0, t, scene(line)});
  Json poses = Json::array();
  for (const auto& r : line.robots) poses.push_back(pose(r.pose.x, r.pose.y, r.pose.phi));
  out.push_back(
      {1, t, Json{{"timestamp", time_of(t)}, {"frame_id", kFrame}, {"poses", poses}}.dump()});
  for (const auto& r : line.robots)
    for (std::size_t i = 0; i < scenario_.robots.size(); ++i)
      if (scenario_.robots[i].id == r.id)
        out.push_back({robot_channels_ + i, t,
                       Json{{"timestamp", time_of(t)},
                            {"frame_id", kFrame},
                            {"pose", pose(r.pose.x, r.pose.y, r.pose.phi)}}
                           .dump()});
  const std::size_t targets_channel = robot_channels_ + scenario_.robots.size();
  out.push_back({targets_channel, t, targets(line)});
  if (line.plan) out.push_back({targets_channel + 1, t, plan(line)});
  const int warning = 3, error = 4;  // foxglove.LogLevel
  for (const std::string& e : events(line))
    out.push_back({targets_channel + 2, t, log_message(t, warning, e).dump()});
  {
    std::lock_guard<std::mutex> lock(notes_mutex_);
    for (const auto& [level, text] : notes_)
      out.push_back({targets_channel + 2, t,
                     log_message(t, level >= LogLevel::error ? error : warning, text).dump()});
    notes_.clear();
  }
  if (previous_) {
    for (const auto& p : previous_->robots) lost_.insert(p.id);
    for (const auto& r : line.robots) lost_.erase(r.id);
  }
  previous_ = line;
  return out;
}

}  // namespace vantage::view
