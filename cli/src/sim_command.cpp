#include "vantage/cli/sim_command.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "vantage/agent/agent_node.hpp"
#include "vantage/core/filter.hpp"
#include "vantage/core/plot.hpp"
#include "vantage/planner/planner_node.hpp"
#include "vantage/world/world_node.hpp"

namespace vantage::cli {

std::vector<RecordLine> simulate(const Scenario& scenario) {
  std::vector<RecordLine> record;
  world::WorldOptions wo;
  wo.mode = scenario.planner.mode;
  wo.on_record = [&](const RecordLine& line) { record.push_back(line); };
  world::WorldNode world(scenario, wo);
  std::vector<Node*> nodes{&world};
  std::vector<std::string> names{kWorldParticipantName};
  std::unique_ptr<planner::PlannerNode> central;
  if (scenario.planner.mode == PlanningMode::centralised) {
    planner::PlannerOptions po;
    po.method = scenario.planner.method;
    central = std::make_unique<planner::PlannerNode>(scenario, po);
    nodes.push_back(central.get());
    names.emplace_back(kPlannerParticipantName);
  }
  std::vector<std::unique_ptr<agent::AgentNode>> agents;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    agent::AgentOptions ao;
    ao.mode = scenario.planner.mode;
    ao.method = scenario.planner.method;
    agents.push_back(std::make_unique<agent::AgentNode>(scenario, i, ao));
    nodes.push_back(agents.back().get());
    names.push_back(agent_participant_name(scenario.robots[i].id));
  }
  if (std::string failure = run_in_memory(nodes, names, world); !failure.empty())
    throw std::runtime_error("in-process run failed: " + failure);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i]->rejected().total() != 0)
      throw std::runtime_error(names[i] + " rejected " + std::to_string(nodes[i]->rejected().total()) +
                               " samples in an in-process run (a bug)");
  return record;
}

RunOutputs write_outputs(const Scenario& scenario, const std::vector<RecordLine>& record, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory " + dir + ": " + ec.message());
  RunOutputs out{(std::filesystem::path(dir) / "run.jsonl").string(), (std::filesystem::path(dir) / "plot.svg").string()};
  std::ofstream file(out.record);
  if (!file) throw std::runtime_error("cannot write " + out.record);
  write_record(file, record);
  file.close();
  if (!file) throw std::runtime_error("cannot write " + out.record);
  write_svg_plot(scenario, record, out.plot);
  return out;
}

namespace {

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

}  // namespace

std::string progress_line(const Scenario& scenario, const RecordLine& line) {
  std::ostringstream os;
  os << "k=" << std::setw(3) << line.k << "/" << scenario.steps;
  double j = std::numeric_limits<double>::infinity();
  for (const auto& t : line.targets) j = std::min(j, min_eigenvalue(t));
  os << "  min lambda_min " << std::setw(10) << fixed(j, 3);
  os << "  bearings " << line.observations.size();
  if (line.plan) os << "  plan J " << fixed(line.plan->objective, 3) << " in " << fixed(line.plan->seconds * 1e3, 3) << " ms";
  if (line.robots.size() != scenario.robots.size())
    os << "  (" << line.robots.size() << "/" << scenario.robots.size() << " robots live)";
  return os.str();
}

void print_summary(std::ostream& out, const Scenario& scenario, const std::vector<RecordLine>& record,
                   double wall_seconds, const RunOutputs& outputs) {
  if (record.empty()) {
    out << "no record line was written\n";
    return;
  }
  const RecordLine& last = record.back();
  double planning = 0.0;
  for (const auto& l : record)
    if (l.plan) planning += l.plan->seconds;
  out << "\n" << scenario.name << ": " << last.k << " steps, " << to_string(scenario.planner.mode) << " "
      << to_string(scenario.planner.method) << ", " << scenario.robots.size() << " robots, "
      << scenario.targets.size() << " targets\n";
  out << "  target    lambda_min    error [m]   95% semi-axes [m]      estimate              truth\n";
  for (const auto& t : last.targets) {
    Eigen::Matrix2d info;
    info << t.information[0], t.information[1], t.information[1], t.information[2];
    const Eigen::Vector2d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(info).eigenvalues();
    const double major = std::sqrt(kChiSquare95TwoDof / eig(0)), minor = std::sqrt(kChiSquare95TwoDof / eig(1));
    out << "  " << std::left << std::setw(8) << t.id << std::right << std::setw(12) << fixed(min_eigenvalue(t), 4)
        << std::setw(13) << fixed((t.estimate - t.truth).norm(), 4) << "   " << std::setw(7) << fixed(major, 3) << " x "
        << std::setw(7) << fixed(minor, 3) << "   (" << fixed(t.estimate.x(), 3) << ", " << fixed(t.estimate.y(), 3)
        << ")   (" << fixed(t.truth.x(), 3) << ", " << fixed(t.truth.y(), 3) << ")\n";
  }
  out << "  planning " << fixed(planning, 4) << " s over " << (record.size() - 1) << " plans, total wall time "
      << fixed(wall_seconds, 3) << " s\n";
  out << "  record " << outputs.record << "\n  plot   " << outputs.plot << "\n";
}

}  // namespace vantage::cli
