#include "vantage/cli/check_command.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "vantage/core/angles.hpp"
#include "vantage/core/filter.hpp"
#include "vantage/core/motion.hpp"
#include "vantage/core/planner.hpp"
#include "vantage/core/problem.hpp"
#include "vantage/core/reference_search.hpp"
#include "vantage/core/scenario.hpp"

namespace vantage::cli {

namespace {

bool close(double a, double b, double tol) { return std::fabs(a - b) <= tol * (1.0 + std::fabs(a) + std::fabs(b)); }

std::string at(int k) { return "k=" + std::to_string(k) + ": "; }

}  // namespace

std::string CheckReport::summary() const {
  std::ostringstream os;
  os << (ok() ? "record OK: " : "record INCONSISTENT: ") << lines << " lines, " << poses << " poses, " << bearings
     << " bearings, " << plans << " plans (" << plans_by_reference << " against the naive reference search)";
  if (!ok()) os << ", " << problems.size() << " problems";
  return os.str();
}

std::vector<RecordLine> without_timing(std::vector<RecordLine> record) {
  for (auto& l : record)
    if (l.plan) l.plan->seconds = 0.0;
  return record;
}

CheckReport check_record(const Scenario& scenario, const std::vector<RecordLine>& record, const CheckOptions& o) {
  CheckReport rep;
  auto problem = [&](const std::string& p) {
    if (rep.problems.size() < 50) rep.problems.push_back(p);
  };
  if (record.size() != static_cast<std::size_t>(scenario.steps) + 1)
    problem("expected " + std::to_string(scenario.steps + 1) + " lines, found " + std::to_string(record.size()));
  FusedState state = initial_state(scenario);
  std::vector<std::optional<Pose>> last_pose(scenario.robots.size());
  std::vector<std::optional<double>> last_omega(scenario.robots.size());
  std::map<std::pair<int, int>, Pose> pose_at;  // (robot, k): for late bearings (real time)
  for (std::size_t li = 0; li < record.size(); ++li) {
    const RecordLine& line = record[li];
    ++rep.lines;
    if (line.k != static_cast<int>(li)) problem("line " + std::to_string(li + 1) + " has k=" + std::to_string(line.k));
    // Poses follow the motion model from the previous pose and the applied turn rate.
    std::vector<Pose> poses(scenario.robots.size());
    std::vector<std::size_t> live;
    for (const auto& r : line.robots) {
      const int i = robot_index(scenario, r.id);
      if (i < 0) { problem(at(line.k) + "unknown robot '" + r.id + "'"); continue; }
      const auto ui = static_cast<std::size_t>(i);
      ++rep.poses;
      live.push_back(ui);
      poses[ui] = r.pose;
      pose_at[{i, line.k}] = r.pose;
      Pose expected = scenario.robots[ui].pose;
      if (line.k > 0) {
        if (last_pose[ui] && last_omega[ui]) {
          expected = propagate_unicycle(scenario.robots[ui], *last_pose[ui], *last_omega[ui], scenario.step_duration,
                                        scenario.substeps);
        } else {
          // Absent at k-1 (a late sample in a real-time run, or a null turn rate): the pose
          // cannot be replayed from the record, only the next ones.
          continue;
        }
      }
      if (!close(expected.x, r.pose.x, o.tolerance) || !close(expected.y, r.pose.y, o.tolerance) ||
          !close(wrap_angle(expected.phi - r.pose.phi), 0.0, o.tolerance))
        problem(at(line.k) + "pose of '" + r.id + "' does not follow the motion model");
      if (r.omega && std::fabs(*r.omega) > scenario.robots[ui].max_turn_rate)
        problem(at(line.k) + "turn rate of '" + r.id + "' beyond max_turn_rate");
      if (line.plan) {
        bool planned = false;
        for (const auto& [id, controls] : line.plan->controls)
          if (id == r.id) {
            planned = true;
            // A null turn rate: the robot stopped reporting during the step (lost, or late in
            // real time); what it did is unknown, so there is nothing to compare.
            if (r.omega && (controls.empty() || controls.front() != *r.omega))
              problem(at(line.k) + "'" + r.id + "' did not apply the first control of its plan");
          }
        if (!planned && !o.realtime) problem(at(line.k) + "no plan for live robot '" + r.id + "'");
      }
    }
    for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
      last_pose[i].reset();
      last_omega[i].reset();
    }
    for (const auto& r : line.robots) {
      const int i = robot_index(scenario, r.id);
      if (i < 0) continue;
      last_pose[static_cast<std::size_t>(i)] = r.pose;
      last_omega[static_cast<std::size_t>(i)] = r.omega;
    }
    // Estimates: the filter recomputed from the recorded bearings.
    if (line.k > 0) {
      std::vector<FusionInput> inputs;
      for (const auto& ob : line.observations) {
        ++rep.bearings;
        const int i = robot_index(scenario, ob.robot), j = target_index(scenario, ob.target);
        if (i < 0 || j < 0) { problem(at(line.k) + "observation names an unknown id"); continue; }
        const int taken = ob.taken_at.value_or(line.k);
        const auto pose = pose_at.find({i, taken});
        if (pose == pose_at.end()) {
          problem(at(line.k) + "bearing of '" + ob.robot + "' taken at k=" + std::to_string(taken) +
                  " where the record has no pose of it");
          continue;
        }
        inputs.push_back({static_cast<std::size_t>(i), static_cast<std::size_t>(j), pose->second,
                          scenario.robots[static_cast<std::size_t>(i)].sensor.bearing_sigma, ob.bearing});
      }
      try {
        state = fuse(state, inputs, line.k);
      } catch (const std::exception& e) {
        problem(at(line.k) + "observations cannot be fused: " + e.what());
      }
    } else if (!line.observations.empty()) {
      problem("k=0 carries observations (the prior stands at k=0)");
    }
    if (line.targets.size() != scenario.targets.size()) {
      problem(at(line.k) + "expected " + std::to_string(scenario.targets.size()) + " targets");
      continue;
    }
    for (std::size_t j = 0; j < scenario.targets.size(); ++j) {
      const auto& t = line.targets[j];
      const auto& s = state.targets[j];
      const bool same = close(t.estimate.x(), s.estimate.x(), o.tolerance) && close(t.estimate.y(), s.estimate.y(), o.tolerance) &&
                        close(t.information[0], s.information(0, 0), o.tolerance) &&
                        close(t.information[1], s.information(0, 1), o.tolerance) &&
                        close(t.information[2], s.information(1, 1), o.tolerance);
      if (!same) problem(at(line.k) + "target '" + t.id + "' differs from the filter recomputed from the bearings");
      if (t.truth != scenario.targets[j].position) problem(at(line.k) + "truth of '" + t.id + "' differs from the scenario");
    }
    // Plans: the recorded controls achieve the recorded objective, which is optimal.
    if (!line.plan || !o.check_plans) continue;
    ++rep.plans;
    FusedState recorded;
    recorded.k = line.k;
    for (const auto& t : line.targets) {
      Eigen::Matrix2d info;
      info << t.information[0], t.information[1], t.information[1], t.information[2];
      recorded.targets.push_back({t.id, t.estimate, info});
    }
    // The plan covers the robots it has controls for, in scenario order.
    std::vector<std::size_t> planned;
    std::vector<RobotSequence> sequences;
    for (std::size_t i : live)
      for (const auto& [id, controls] : line.plan->controls)
        if (id == scenario.robots[i].id) {
          planned.push_back(i);
          sequences.push_back({controls, 1});
        }
    if (planned.empty()) continue;
    live = planned;
    const PlanningProblem p = make_problem(scenario, live, poses, recorded);
    const PlanEvaluation ev = evaluate_plan(p, sequences);
    if (!close(ev.objective, line.plan->objective, o.tolerance))
      problem(at(line.k) + "plan objective " + std::to_string(line.plan->objective) +
              " is not what its controls achieve (" + std::to_string(ev.objective) + ")");
    if (scenario.planner.mode == PlanningMode::centralised) {
      const double joint = std::pow(scenario.planner.turn_rate_options, scenario.planner.lookahead * static_cast<double>(live.size()));
      double optimum;
      if (joint <= o.reference_limit) {
        optimum = reference_search(p).objective;
        ++rep.plans_by_reference;
      } else {
        optimum = make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none()).objective;
      }
      const bool sqp = scenario.planner.method == PlanningMethod::eets_sqp;
      if (sqp ? ev.objective < optimum - o.tolerance * (1.0 + std::fabs(optimum)) : !close(ev.objective, optimum, o.tolerance))
        problem(at(line.k) + "plan objective " + std::to_string(ev.objective) + " but the discrete optimum is " +
                std::to_string(optimum));
    } else {
      // Decentralised: each robot's plan is optimal for that robot alone.
      for (std::size_t r = 0; r < live.size(); ++r) {
        PlanningProblem alone = p;
        alone.robots = {p.robots[r]};
        const double own = evaluate_plan(alone, {sequences[r]}).objective;
        double optimum;
        if (std::pow(scenario.planner.turn_rate_options, scenario.planner.lookahead) <= o.reference_limit) {
          optimum = reference_search(alone).objective;
          ++rep.plans_by_reference;
        } else {
          optimum = make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(alone, Deadline::none()).objective;
        }
        const bool sqp = scenario.planner.method == PlanningMethod::eets_sqp;
        if (sqp ? own < optimum - o.tolerance * (1.0 + std::fabs(optimum)) : !close(own, optimum, o.tolerance))
          problem(at(line.k) + "plan of '" + p.robots[r].spec.id + "' is not optimal for it alone");
      }
    }
  }
  return rep;
}

}  // namespace vantage::cli
