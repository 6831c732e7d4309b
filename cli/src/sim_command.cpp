#include "vantage/cli/sim_command.hpp"

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "vantage/agent/agent_node.hpp"
#include "vantage/estimation/ellipse.hpp"
#include "vantage/planner/planner_node.hpp"
#include "vantage/world/world_node.hpp"

namespace vantage::cli {

std::vector<RecordLine> simulate(const Scenario& scenario, Logger logger) {
  std::vector<RecordLine> record;
  world::WorldOptions wo;
  wo.mode = scenario.planner.mode;
  wo.logger = logger;
  wo.on_record = [&](const RecordLine& line) { record.push_back(line); };
  world::WorldNode world(scenario, wo);
  std::vector<Node*> nodes{&world};
  std::vector<std::string> names{kWorldParticipantName};
  std::unique_ptr<planner::PlannerNode> central;
  if (scenario.planner.mode == PlanningMode::centralised) {
    planner::PlannerOptions po;
    po.method = scenario.planner.method;
    po.logger = logger;
    central = std::make_unique<planner::PlannerNode>(scenario, po);
    nodes.push_back(central.get());
    names.emplace_back(kPlannerParticipantName);
  }
  std::vector<std::unique_ptr<agent::AgentNode>> agents;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    agent::AgentOptions ao;
    ao.mode = scenario.planner.mode;
    ao.method = scenario.planner.method;
    ao.logger = logger;
    agents.push_back(std::make_unique<agent::AgentNode>(scenario, i, ao));
    nodes.push_back(agents.back().get());
    names.push_back(agent_participant_name(scenario.robots[i].id));
  }
  if (const Status status = run_in_memory(nodes, names, world); !status.ok())
    throw std::runtime_error("in-process run failed: " + status.message());
  // In-process, every message is well formed and on time: a refusal or a failed plan is a bug.
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (const RejectCounts& rejected = nodes[i]->rejected(); rejected.total() != 0)
      throw std::runtime_error(names[i] + " rejected " + std::to_string(rejected.total()) +
                               " samples in an in-process run (a bug): " + rejected.summary());
    if (const std::uint64_t failed = nodes[i]->plan_failures(); failed != 0)
      throw std::runtime_error(names[i] + ": " + std::to_string(failed) +
                               " plans failed in an in-process run");
  }
  return record;
}

using world::fixed;

void print_summary(std::ostream& out, const Scenario& scenario,
                   const std::vector<RecordLine>& record, double wall_seconds,
                   const world::RunOutputs& outputs) {
  if (record.empty()) {
    out << "no record line was written\n";
    return;
  }
  const RecordLine& last = record.back();
  double planning = 0.0;
  for (const auto& l : record)
    if (l.plan) planning += l.plan->seconds;
  out << "\n"
      << scenario.name << ": " << last.k << " steps, " << to_string(scenario.planner.mode) << " "
      << to_string(scenario.planner.method) << ", " << scenario.robots.size() << " robots, "
      << scenario.targets.size() << " targets\n";
  out << "  target    lambda_min    error [m]   95% semi-axes [m]      estimate              "
         "truth\n";
  for (const auto& t : last.targets) {
    const ConfidenceEllipse e =
        confidence_ellipse_95(t.information[0], t.information[1], t.information[2]);
    const double major = e.major, minor = e.minor;
    out << "  " << std::left << std::setw(8) << t.id << std::right << std::setw(12)
        << fixed(min_eigenvalue(t), 4) << std::setw(13) << fixed((t.estimate - t.truth).norm(), 4)
        << "   " << std::setw(7) << fixed(major, 3) << " x " << std::setw(7) << fixed(minor, 3)
        << "   (" << fixed(t.estimate.x(), 3) << ", " << fixed(t.estimate.y(), 3) << ")   ("
        << fixed(t.truth.x(), 3) << ", " << fixed(t.truth.y(), 3) << ")\n";
  }
  out << "  planning " << fixed(planning, 4) << " s over " << (record.size() - 1)
      << " plans, total wall time " << fixed(wall_seconds, 3) << " s\n";
  PlanningRuns runs(scenario.planner.mode);  // who planned, when not the mode's planner throughout
  for (const auto& l : record) runs.add(l);
  if (!runs.as_the_mode_plans()) out << "  planned by step: " << runs.describe() << "\n";
  out << "  record " << outputs.record << "\n";
  if (!outputs.mcap.empty()) out << "  mcap   " << outputs.mcap << "\n";
  out << "  plot   " << outputs.plot << "\n";
}

}  // namespace vantage::cli
