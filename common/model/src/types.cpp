#include "vantage/model/types.hpp"

#include <array>

#include "vantage/model/name_lookup.hpp"

namespace vantage {

const char* to_string(PlanningMode mode) {
  switch (mode) {
    case PlanningMode::centralised:
      return "centralised";
    case PlanningMode::decentralised:
      return "decentralised";
    case PlanningMode::coordinated:
      return "coordinated";
  }
  return "unknown";
}

const char* to_string(RobotIoKind io) { return io == RobotIoKind::ros2 ? "ros2" : "simulated"; }

std::string ros_namespace_of(const RobotSpec& robot) {
  return robot.ros_namespace.empty() ? "/" + robot.id : robot.ros_namespace;
}

Status ros_namespace_problem(const std::string& ns) {
  // ROS 2 names (design.ros2.org, "Topic and Service name mapping"): tokens of letters,
  // digits and underscores separated by '/', not starting with a digit; the DDS topic is
  // "rt" + namespace + "/odom".
  if (ns.size() < 2 || ns.front() != '/')
    return Status::invalid_input("must start with '/' and name at least one token (\"/r1\")");
  if (ns.size() > 64) return Status::invalid_input("must be at most 64 characters");
  if (ns.back() == '/') return Status::invalid_input("must not end with '/'");
  bool token_start = true;
  for (const char c : ns.substr(1)) {
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (c == '/') {
      if (token_start) return Status::invalid_input("must not contain an empty token ('//')");
      token_start = true;
      continue;
    }
    if (!alpha && !(digit && !token_start))
      return Status::invalid_input("tokens are letters, digits and '_', not starting with a digit");
    token_start = false;
  }
  return {};
}

Status ros2_lockstep_refusal(const Scenario& scenario) {
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    if (scenario.robots[i].io != RobotIoKind::ros2) continue;
    // A real robot moves whether or not the others are done (docs/ros2.md, "Timing").
    return Status::invalid_input(
        scenario.source + ": robots[" + std::to_string(i) + "] ('" + scenario.robots[i].id +
        "') is a ROS 2 robot (io: ros2), which runs in real time only: a real robot does not "
        "wait for a "
        "lockstep step; add --realtime");
  }
  return {};
}

const char* to_string(PlanningMethod method) {
  return method == PlanningMethod::eets ? "eets" : "eets+sqp";
}

const char* to_string(PlanSource source) {
  switch (source) {
    case PlanSource::planner:
      return "planner";
    case PlanSource::agent:
      return "agent";
    case PlanSource::held:
      return "held";
  }
  return "unknown";
}

Expected<RobotIoKind> parse_robot_io(std::string_view text) {
  return lookup_name(text, std::array{NamedValue<RobotIoKind>{"simulated", RobotIoKind::simulated},
                                      NamedValue<RobotIoKind>{"ros2", RobotIoKind::ros2}});
}

Expected<PlanningMode> parse_mode(std::string_view text) {
  return lookup_name(
      text, std::array{NamedValue<PlanningMode>{"centralised", PlanningMode::centralised},
                       NamedValue<PlanningMode>{"decentralised", PlanningMode::decentralised},
                       NamedValue<PlanningMode>{"coordinated", PlanningMode::coordinated}});
}

Expected<PlanningMethod> parse_method(std::string_view text) {
  return lookup_name(text,
                     std::array{NamedValue<PlanningMethod>{"eets", PlanningMethod::eets},
                                NamedValue<PlanningMethod>{"eets+sqp", PlanningMethod::eets_sqp}});
}

Expected<PlanSource> parse_plan_source(std::string_view text) {
  return lookup_name(text, std::array{NamedValue<PlanSource>{"planner", PlanSource::planner},
                                      NamedValue<PlanSource>{"agent", PlanSource::agent},
                                      NamedValue<PlanSource>{"held", PlanSource::held}});
}

int robot_index(const Scenario& scenario, const std::string& id) {
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    if (scenario.robots[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

int target_index(const Scenario& scenario, const std::string& id) {
  for (std::size_t i = 0; i < scenario.targets.size(); ++i) {
    if (scenario.targets[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace vantage
