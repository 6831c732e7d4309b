#include "vantage/planning/problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "vantage/model/motion.hpp"
#include "vantage/model/scenario_bounds.hpp"

namespace vantage {

namespace {

template <typename T>
std::string describe(const char* what, const T& value) {
  std::ostringstream os;
  os << what << ", got " << value;
  return os.str();
}

bool finite_sym(const Eigen::Matrix2d& m) { return m.allFinite(); }

}  // namespace

Status PlanningProblem::validate() const {
  if (lookahead < 1) return Status::invalid_input(describe("lookahead must be >= 1", lookahead));
  if (turn_rate_options < 1)
    return Status::invalid_input(describe("turn_rate_options must be >= 1", turn_rate_options));
  if (substeps < 1) return Status::invalid_input(describe("substeps must be >= 1", substeps));
  if (max_step_multiplier < 1)
    return Status::invalid_input(describe("max_step_multiplier must be >= 1", max_step_multiplier));
  if (!(step_duration > 0.0) || !std::isfinite(step_duration))
    return Status::invalid_input(describe("step_duration must be finite and > 0", step_duration));
  if (!(no_go_radius >= 0.0) || !std::isfinite(no_go_radius))
    return Status::invalid_input(describe("no_go_radius must be finite and >= 0", no_go_radius));
  if (robots.empty()) return Status::invalid_input("at least one robot is required");
  if (targets.empty()) return Status::invalid_input("at least one target is required");
  // N_omega^N sequences per robot are enumerated and stored; refuse sizes that cannot fit.
  double sequences = std::pow(static_cast<double>(turn_rate_options), lookahead);
  if (sequences > scenario_bounds::kMaxSequencesPerRobot)
    return Status::invalid_input(
        describe("turn_rate_options^lookahead (sequences per robot) must be <= 4e6", sequences));
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto& r = robots[i];
    const std::string who = "robot '" + r.spec.id + "': ";
    if (!std::isfinite(r.pose.x) || !std::isfinite(r.pose.y) || !std::isfinite(r.pose.phi))
      return Status::invalid_input(who + "pose must be finite");
    if (!(r.spec.speed > 0.0) || !std::isfinite(r.spec.speed))
      return Status::invalid_input(who + describe("speed must be finite and > 0", r.spec.speed));
    if (!(r.spec.max_turn_rate >= 0.0) || !std::isfinite(r.spec.max_turn_rate))
      return Status::invalid_input(
          who + describe("max_turn_rate must be finite and >= 0", r.spec.max_turn_rate));
    if (!(r.spec.sensor.fov > 0.0) || !std::isfinite(r.spec.sensor.fov))
      return Status::invalid_input(
          who + describe("sensor.fov must be finite and > 0", r.spec.sensor.fov));
    if (!(r.spec.sensor.range > 0.0) || !std::isfinite(r.spec.sensor.range))
      return Status::invalid_input(
          who + describe("sensor.range must be finite and > 0", r.spec.sensor.range));
    if (!(r.spec.sensor.bearing_sigma > 0.0) || !std::isfinite(r.spec.sensor.bearing_sigma))
      return Status::invalid_input(who + describe("sensor.bearing_sigma must be finite and > 0",
                                                  r.spec.sensor.bearing_sigma));
  }
  for (const auto& t : targets) {
    const std::string who = "target '" + t.id + "': ";
    if (!t.estimate.allFinite()) return Status::invalid_input(who + "estimate must be finite");
    if (!finite_sym(t.information))
      return Status::invalid_input(who + "information must be finite");
    if (t.information(0, 1) != t.information(1, 0))
      return Status::invalid_input(who + "information must be symmetric");
    const Sym2 s = Sym2::from(t.information);
    if (!(s.xx > 0.0) || !(s.xx * s.yy - s.xy * s.xy > 0.0))
      return Status::invalid_input(who + "information must be positive definite");
  }
  if (!warm_start.empty()) {
    if (warm_start.size() != robots.size())
      return Status::invalid_input(
          describe(("warm_start must be empty or have one sequence per robot (" +
                    std::to_string(robots.size()) + ")")
                       .c_str(),
                   warm_start.size()));
    for (std::size_t i = 0; i < warm_start.size(); ++i) {
      const TurnRatePlan& w = warm_start[i];
      const std::string who = "warm_start of robot '" + robots[i].spec.id + "': ";
      if (w.step_multiplier != 1)
        return Status::invalid_input(who +
                                     describe("step_multiplier must be 1", w.step_multiplier));
      if (w.controls.size() != static_cast<std::size_t>(lookahead))
        return Status::invalid_input(
            who +
            describe(("must have lookahead (" + std::to_string(lookahead) + ") turn rates").c_str(),
                     w.controls.size()));
      for (const double omega : w.controls)
        if (!std::isfinite(omega)) return Status::invalid_input(who + "turn rates must be finite");
    }
  }
  return {};
}

PlanningProblem make_problem(const Scenario& scenario,
                             const std::vector<std::size_t>& robot_indices,
                             const std::vector<Pose>& poses, const FusedState& state) {
  PlanningProblem p;
  for (std::size_t i : robot_indices) p.robots.push_back({scenario.robots.at(i), poses.at(i)});
  p.targets = state.targets;
  p.lookahead = scenario.planner.lookahead;
  p.turn_rate_options = scenario.planner.turn_rate_options;
  p.substeps = scenario.substeps;
  p.step_duration = scenario.step_duration;
  p.no_go_radius = scenario.no_go_radius;
  p.max_step_multiplier = scenario.planner.max_step_multiplier;
  p.objective = scenario.planner.objective;
  return p;
}

PlanningProblem make_problem(const Scenario& scenario, const std::vector<Pose>& poses,
                             const FusedState& state) {
  std::vector<std::size_t> all(scenario.robots.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return make_problem(scenario, all, poses, state);
}

SequenceOutcome simulate_sequence(const PlanningProblem& problem, std::size_t robot,
                                  const TurnRatePlan& sequence) {
  const PlanningRobot& r = problem.robots.at(robot);
  const std::size_t m = problem.targets.size();
  const double dt = problem.step_duration / problem.substeps;
  const int per_step = problem.substeps * sequence.step_multiplier;
  SequenceOutcome out;
  out.information.assign(m, Sym2{});
  double min_d2 = std::numeric_limits<double>::infinity();
  Pose pose = r.pose;
  for (double omega : sequence.controls) {
    for (int q = 0; q < per_step; ++q) {
      pose = unicycle_substep(pose, r.spec.speed, omega, dt);
      out.poses.push_back(pose);
      for (const auto& t : problem.targets) {
        const double dx = pose.x - t.estimate.x();
        const double dy = pose.y - t.estimate.y();
        min_d2 = std::min(min_d2, dx * dx + dy * dy);
      }
    }
    for (std::size_t j = 0; j < m; ++j) {
      const auto& e = problem.targets[j].estimate;
      if (accumulate_information(pose.x, pose.y, pose.phi, e.x(), e.y(), 0.5 * r.spec.sensor.fov,
                                 r.spec.sensor.range, r.spec.sensor.bearing_sigma,
                                 out.information[j])) {
        out.informative = true;
      }
    }
  }
  // sqrt is monotone, so sqrt(min d^2) - r == min(sqrt(d^2) - r) exactly.
  out.clearance = std::sqrt(min_d2) - problem.no_go_radius;
  return out;
}

bool PlanEvaluation::feasible() const {
  return std::all_of(robots.begin(), robots.end(),
                     [](const SequenceOutcome& o) { return o.clearance >= 0.0; });
}

PlanEvaluation evaluate_plan(const PlanningProblem& problem,
                             const std::vector<TurnRatePlan>& plan) {
  PlanEvaluation ev;
  const std::size_t m = problem.targets.size();
  ev.terminal_information.resize(m);
  for (std::size_t j = 0; j < m; ++j)
    ev.terminal_information[j] = Sym2::from(problem.targets[j].information);
  for (std::size_t i = 0; i < problem.robots.size(); ++i) {
    ev.robots.push_back(simulate_sequence(problem, i, plan.at(i)));
    for (std::size_t j = 0; j < m; ++j)
      ev.terminal_information[j] += ev.robots.back().information[j];
  }
  score_terminal_information(problem.objective, ev);
  return ev;
}

void score_terminal_information(ObjectiveKind kind, PlanEvaluation& ev) {
  ev.objective = std::numeric_limits<double>::infinity();
  ev.tiebreak = 0.0;
  for (const Sym2& information : ev.terminal_information) {
    const double s = target_score(kind, information);
    ev.objective = std::min(ev.objective, s);
    ev.tiebreak += s;
  }
}

}  // namespace vantage
