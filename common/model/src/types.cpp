#include "vantage/model/types.hpp"

namespace vantage {

const char* to_string(PlanningMode mode) {
  switch (mode) {
    case PlanningMode::centralised: return "centralised";
    case PlanningMode::decentralised: return "decentralised";
    case PlanningMode::coordinated: return "coordinated";
  }
  return "unknown";
}

const char* to_string(PlanningMethod method) {
  return method == PlanningMethod::eets ? "eets" : "eets+sqp";
}

const char* to_string(PlanSource source) {
  switch (source) {
    case PlanSource::planner: return "planner";
    case PlanSource::agent: return "agent";
    case PlanSource::held: return "held";
  }
  return "unknown";
}

bool parse_mode(const std::string& text, PlanningMode& out) {
  if (text == "centralised") { out = PlanningMode::centralised; return true; }
  if (text == "decentralised") { out = PlanningMode::decentralised; return true; }
  if (text == "coordinated") { out = PlanningMode::coordinated; return true; }
  return false;
}

bool parse_method(const std::string& text, PlanningMethod& out) {
  if (text == "eets") { out = PlanningMethod::eets; return true; }
  if (text == "eets+sqp") { out = PlanningMethod::eets_sqp; return true; }
  return false;
}

bool parse_plan_source(const std::string& text, PlanSource& out) {
  for (PlanSource s : {PlanSource::planner, PlanSource::agent, PlanSource::held}) {
    if (text == to_string(s)) {
      out = s;
      return true;
    }
  }
  return false;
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
