#include "vantage/view/joined_view.hpp"

#include <exception>

#include "vantage/io/scenario.hpp"

namespace vantage::view {

FeedScenario parse_feed_scenario(const std::string& yaml, const std::string& source) {
  // The scenario reader throws ScenarioError naming the key (docs/architecture.md, "The
  // error rule": one of the readers that do not return a Status yet).
  try {
    return {Status(), parse_scenario(yaml, source)};
  } catch (const std::exception& e) {
    return {Status::failure(e.what()), std::nullopt};
  }
}

std::string record_line_problem(const Scenario& s, const RecordLine& line) {
  if (line.k < 0 || line.k > s.steps)
    return "step " + std::to_string(line.k) + " outside 0 ... " + std::to_string(s.steps);
  const auto robot = [&](const std::string& id, const char* where) -> std::string {
    return robot_index(s, id) < 0 ? "unknown robot '" + id + "' in " + where : "";
  };
  for (const RecordRobot& r : line.robots)
    if (auto why = robot(r.id, "robots"); !why.empty()) return why;
  for (const RecordObservation& o : line.observations) {
    if (auto why = robot(o.robot, "observations"); !why.empty()) return why;
    if (target_index(s, o.target) < 0) return "unknown target '" + o.target + "' in observations";
  }
  for (const RecordTarget& t : line.targets)
    if (target_index(s, t.id) < 0) return "unknown target '" + t.id + "' in targets";
  if (line.plan) {
    for (const auto& [id, controls] : line.plan->controls)
      if (auto why = robot(id, "plan.controls"); !why.empty()) return why;
    for (const auto& [id, source] : line.plan->by)
      if (auto why = robot(id, "plan.by"); !why.empty()) return why;
    for (const std::string& id : line.plan->own_state)
      if (auto why = robot(id, "plan.own_state"); !why.empty()) return why;
    for (const std::string& id : line.plan->cut_short)
      if (auto why = robot(id, "plan.cut_short"); !why.empty()) return why;
    for (const std::string& id : line.plan->partial)
      if (auto why = robot(id, "plan.partial"); !why.empty()) return why;
  }
  if (line.rebased)
    if (auto why = robot(*line.rebased, "rebased"); !why.empty()) return why;
  return {};
}

JoinedView::JoinedView(Scenario scenario) : scenario_(std::move(scenario)), messages_(scenario_) {}

Status JoinedView::take_line(int k, const std::string& line_json,
                             const std::vector<std::pair<LogLevel, std::string>>& notes,
                             std::vector<ViewMessage>& out) {
  // A line that is not a record line is refused naming the key (parse_record_line).
  Expected<RecordLine> parsed = parse_record_line(line_json);
  if (!parsed.ok()) return Status::failure("not a record line: " + parsed.status().message());
  const RecordLine line = std::move(parsed).value();
  if (line.k != k)
    return Status::failure("the sample says k=" + std::to_string(k) +
                           ", its line k=" + std::to_string(line.k));
  if (const std::string why = record_line_problem(scenario_, line); !why.empty())
    return Status::failure(why);
  if (last_k_ && k <= *last_k_)
    return Status::failure("not after the last line taken (k=" + std::to_string(*last_k_) + ")");
  for (const auto& [level, text] : notes) messages_.note(level, text);
  out = messages_.of_line(line);
  last_k_ = k;
  return Status();
}

}  // namespace vantage::view
