#pragma once
// DDS Security identities of a mission: one per process, named after its role (docs/protocol.md,
// "Security"). deploy/security/make-certs.sh makes "<identity>.pem", "<identity>.key" and
// "<identity>.permissions.p7s" for each; the processes find theirs by these names.

#include <string>
#include <vector>

#include "vantage/model/types.hpp"

namespace vantage {

inline constexpr const char* kWorldIdentity = "world";
inline constexpr const char* kPlannerIdentity = "planner";

/// "agent.<robot id>".
[[nodiscard]] inline std::string agent_identity(const std::string& robot_id) {
  return "agent." + robot_id;
}

/// The identities of the processes a run of `scenario` starts (in its planner.mode): the
/// world, the planner when centralised, and one agent per robot, in scenario order.
[[nodiscard]] inline std::vector<std::string> mission_identities(const Scenario& scenario) {
  std::vector<std::string> identities{kWorldIdentity};
  if (scenario.planner.mode == PlanningMode::centralised) identities.emplace_back(kPlannerIdentity);
  for (const auto& robot : scenario.robots) identities.push_back(agent_identity(robot.id));
  return identities;
}

}  // namespace vantage
