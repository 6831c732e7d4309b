#include "vantage/cli/check_command.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "vantage/estimation/filter.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/angles.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/planning/coordination.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/planning/problem.hpp"
#include "vantage/planning/reference_search.hpp"
#include "vantage/planning/search_size.hpp"
#include "vantage/protocol/messages.hpp"

namespace vantage::cli {

namespace {

bool close(double a, double b, double tol) {
  return std::fabs(a - b) <= tol * (1.0 + std::fabs(a) + std::fabs(b));
}

std::string at(int k) { return "k=" + std::to_string(k) + ": "; }

/// Steps as runs of consecutive ones: "0-9, 12, 14-15".
std::string step_runs(const std::vector<int>& steps) {
  std::string out;
  for (std::size_t i = 0; i < steps.size();) {
    std::size_t j = i;
    while (j + 1 < steps.size() && steps[j + 1] == steps[j] + 1) ++j;
    out += (out.empty() ? "" : ", ") + std::to_string(steps[i]) +
           (j > i ? "-" + std::to_string(steps[j]) : "");
    i = j + 1;
  }
  return out;
}

/// The proven upper bound on the optimum that a record's plan carries (docs/record.md,
/// `plan.bound`): the anytime search writes it; a plan without it claims to be optimal.
std::optional<double> recorded_bound(const RecordPlan& plan) { return plan.bound; }

}  // namespace

std::string CheckReport::summary() const {
  std::ostringstream os;
  os << (ok() ? "record OK: " : "record INCONSISTENT: ") << lines << " lines, " << poses
     << " poses, " << bearings << " bearings, " << plans << " plans (" << plans_by_reference
     << " against the naive reference search)";
  if (!planned_by.empty()) os << "; planned by: " << planned_by;
  if (rebased_lines != 0)
    os << "; " << rebased_lines
       << " lines rebased (their fused state taken as recorded: the record cannot show how it came "
          "about, "
          "docs/record.md), their plans not re-proven";
  if (plans_on_own_state != 0)
    os << "; " << plans_on_own_state
       << " robot plans made on the agent's own fused state (it differs from the recorded one: "
          "real time, or a robot lost during the step): objective and feasibility checked, "
          "optimality not re-proven";
  if (plans_cut_short != 0)
    os << "; " << plans_cut_short
       << " robot plans of negotiations stopped at their deadline (real time: the best plan so far "
          "applied): "
          "objective and feasibility checked, not replayed";
  if (plans_partial != 0)
    os << "; " << plans_partial
       << " robot plans that are part of a planner's plan for more robots than their line holds "
          "(real time: a plan reached its robot too late, or a planned robot is missing): "
          "objective and turn rates checked, optimality not re-proven";
  if (!not_reproven_steps.empty())
    os << "; optimality NOT re-proven for " << not_reproven_steps.size() << " plans (steps "
       << step_runs(not_reproven_steps) << "): their exact search is beyond the budget of "
       << exact_search_budget
       << " joint plans (docs/model.md section 6); their motion, filter, objective, turn rates and "
          "no-go zones "
          "were checked";
  if (!ok()) os << ", " << problems.size() << " problems";
  return os.str();
}

std::vector<RecordLine> without_timing(std::vector<RecordLine> record) {
  for (auto& l : record)
    if (l.plan) l.plan->seconds = 0.0;
  return record;
}

std::string record_difference(const std::vector<RecordLine>& a, const std::vector<RecordLine>& b) {
  const auto x = without_timing(a), y = without_timing(b);
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (to_json_line(x[i]) != to_json_line(y[i]))
      return "line k = " + std::to_string(i) + " differs";
  if (x.size() != y.size())
    return std::to_string(x.size()) + " lines against " + std::to_string(y.size());
  return {};
}

namespace {

/// What the replay carries from line to line.
class Replay {
 public:
  Replay(const Scenario& scenario, const CheckOptions& options)
      : scenario_(scenario),
        o_(options),
        state_(initial_state(scenario)),
        last_pose_(scenario.robots.size()),
        last_omega_(scenario.robots.size()),
        last_controls_(scenario.robots.size()),
        last_agent_controls_(scenario.robots.size()),
        planning_(scenario.planner.mode) {
    rep_.exact_search_budget = options.exact_search_budget;
  }

  void line(const RecordLine& line, std::size_t index);
  CheckReport& report() {
    settle_own_state({});
    if (!planning_.as_the_mode_plans()) rep_.planned_by = planning_.describe();
    return rep_;
  }
  void problem(const std::string& p) {
    if (rep_.problems.size() < 50) rep_.problems.push_back(p);
  }

 private:
  /// Poses follow the motion model from the previous pose and the applied turn rate, and
  /// the turn rate applied is the first control of the robot's plan. Fills the poses and
  /// the robots present (scenario indices, record order).
  void check_motion(const RecordLine& line, std::vector<Pose>& poses,
                    std::vector<std::size_t>& live);
  /// The estimates equal the filter recomputed from the recorded bearings. False when the
  /// line's targets cannot be compared (nor its plan checked).
  bool check_filter(const RecordLine& line);
  /// The recorded controls achieve the recorded objective, and each robot's are what their
  /// maker (plan.by) would make: the planner's optimal jointly, an agent's optimal for its
  /// robot alone, a held plan the rest of the robot's previous one.
  void check_plan(const RecordLine& line, const std::vector<Pose>& poses,
                  std::vector<std::size_t> live);
  /// Every planned turn rate within the robot's bound, and the robot's sequence outside the
  /// no-go zones, or as far out as any of its sequences gets (docs/model.md §5). The latter
  /// only with `from_recorded_pose`: the least violation is a property of the pose a plan
  /// started from, which for part of a joint plan (plan.partial) need not be the line's.
  void check_feasible(const RecordLine& line, const PlanningProblem& p, std::size_t robot,
                      const std::vector<double>& controls, double clearance,
                      bool from_recorded_pose);
  /// The recorded bound (if any) is not below the objective, nor below the optimum when it is
  /// known (nor the objective above it). True when the bound says the search was stopped: its
  /// plan need not reach the optimum.
  [[nodiscard]] bool stopped_consistently(const RecordLine& line, double objective,
                                          std::optional<double> optimum);
  /// Held controls: the robot's controls in the line before, shifted (held_controls()).
  void check_held(const RecordLine& line, std::size_t robot, const std::vector<double>& controls);
  /// Coordinated: the agents' plans are the core coordinated planner's on their robots.
  void check_coordinated(const RecordLine& line, const PlanningProblem& in_line,
                         const PlanningProblem& p, const std::vector<PlanSource>& sources,
                         const std::vector<TurnRatePlan>& sequences);
  /// The planner's robots in a line where others held or planned alone: their controls are
  /// the planner's joint plan on the line's state, recomputed, and that plan is optimal.
  void check_planner_part(const RecordLine& line, const PlanningProblem& p,
                          const std::vector<std::size_t>& planner,
                          const std::vector<TurnRatePlan>& sequences);
  /// The discrete optimum of `p`: by the naive reference search when it has at most
  /// reference_limit joint plans, else by EETS.
  double discrete_optimum(const PlanningProblem& p, double joint_plans);
  /// Whether `achieved` is the optimum (EETS), or at least as good (EETS+SQP may refine it).
  [[nodiscard]] bool optimal(double achieved, double optimum) const;

  /// Lockstep: a robot of the line before that planned on its own fused state must have been
  /// lost during that step (absent from `robots`, the next line's): it fused a sample of its
  /// own that its packet, lost with its writer, never brought to the others.
  void settle_own_state(const std::vector<RecordRobot>& robots);

  const Scenario& scenario_;
  const CheckOptions& o_;
  std::vector<std::pair<int, std::string>> lockstep_own_state_;  // (k, robot) to settle
  CheckReport rep_;
  FusedState state_;
  std::vector<std::optional<Pose>> last_pose_;
  std::vector<std::optional<double>> last_omega_;
  std::vector<std::string> previous_robots_;                       // the robots of the line before
  std::vector<std::optional<std::vector<double>>> last_controls_;  // in the previous line's plan
  /// Of the previous line's controls, those its robots' own agents made (coordinated: the
  /// negotiated ones, the next step's warm start).
  std::vector<std::optional<std::vector<double>>> last_agent_controls_;
  std::map<std::pair<int, int>, Pose> pose_at_;  // (robot, k): for late bearings (real time)
  PlanningRuns planning_;
};

void Replay::settle_own_state(const std::vector<RecordRobot>& robots) {
  for (const auto& [k, id] : lockstep_own_state_)
    if (std::any_of(robots.begin(), robots.end(),
                    [&](const RecordRobot& r) { return r.id == id; }) ||
        robots.empty())
      problem(at(k) + "'" + id +
              "' planned on a fused state other than the recorded one, which lockstep never does "
              "but for a robot lost during the step");
  lockstep_own_state_.clear();
}

void Replay::line(const RecordLine& line, std::size_t index) {
  ++rep_.lines;
  if (line.k != static_cast<int>(index))
    problem("line " + std::to_string(index + 1) + " has k=" + std::to_string(line.k));
  std::vector<Pose> poses(scenario_.robots.size());
  std::vector<std::size_t> live;
  settle_own_state(line.robots);
  check_motion(line, poses, live);
  if (check_filter(line) && line.plan && o_.check_plans) check_plan(line, poses, std::move(live));
  previous_robots_.clear();
  for (const auto& r : line.robots) previous_robots_.push_back(r.id);
  planning_.add(line);
  for (auto& c : last_controls_) c.reset();
  for (auto& c : last_agent_controls_) c.reset();
  if (!line.plan) return;
  for (const auto& [id, controls] : line.plan->controls) {
    const int i = robot_index(scenario_, id);
    if (i < 0) continue;
    last_controls_[static_cast<std::size_t>(i)] = controls;
    bool by_agent =
        scenario_.planner.mode != PlanningMode::centralised;  // plan.by absent: the mode's maker
    for (const auto& [robot, source] : line.plan->by)
      if (robot == id) by_agent = source == PlanSource::agent;
    if (by_agent) last_agent_controls_[static_cast<std::size_t>(i)] = controls;
  }
}

void Replay::check_motion(const RecordLine& line, std::vector<Pose>& poses,
                          std::vector<std::size_t>& live) {
  for (const auto& r : line.robots) {
    const int i = robot_index(scenario_, r.id);
    if (i < 0) {
      problem(at(line.k) + "unknown robot '" + r.id + "'");
      continue;
    }
    const auto ui = static_cast<std::size_t>(i);
    ++rep_.poses;
    live.push_back(ui);
    poses[ui] = r.pose;
    pose_at_[{i, line.k}] = r.pose;
    Pose expected = scenario_.robots[ui].pose;
    if (r.measured) {
      // A ROS 2 robot's pose is its odometry (docs/ros2.md): the filter and the plans are
      // checked on it as recorded; there is no motion to replay. Only real time has them.
      if (!o_.realtime)
        problem(at(line.k) + "measured pose of '" + r.id + "' in a lockstep record");
    } else if (line.k > 0) {
      if (last_pose_[ui] && last_omega_[ui]) {
        expected = propagate_unicycle(scenario_.robots[ui], *last_pose_[ui], *last_omega_[ui],
                                      scenario_.step_duration, scenario_.substeps);
      } else {
        // Absent at k-1 (a late sample in a real-time run, or a null turn rate): the pose
        // cannot be replayed from the record, only the next ones. In lockstep only a lost
        // robot stops reporting, and the world never takes it back.
        if (!o_.realtime)
          problem(at(line.k) + "'" + r.id +
                  "' is in the line after it stopped reporting (lockstep never takes a lost robot "
                  "back)");
        continue;
      }
    }
    if (!r.measured &&
        (!close(expected.x, r.pose.x, o_.tolerance) || !close(expected.y, r.pose.y, o_.tolerance) ||
         !close(wrap_angle(expected.phi - r.pose.phi), 0.0, o_.tolerance)))
      problem(at(line.k) + "pose of '" + r.id + "' does not follow the motion model");
    if (r.omega && std::fabs(*r.omega) > scenario_.robots[ui].max_turn_rate)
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
      // A robot lost during the step (a null turn rate: it stopped reporting) may have
      // observations and no plan: in coordinated mode its turn never came, and a planner
      // that noticed the loss before its observations arrived planned without it.
      const bool lost_during_step = !r.omega;
      if (!planned && !o_.realtime && !lost_during_step)
        problem(at(line.k) + "no plan for live robot '" + r.id + "'");
    }
  }
  for (std::size_t i = 0; i < scenario_.robots.size(); ++i) {
    last_pose_[i].reset();
    last_omega_[i].reset();
  }
  for (const auto& r : line.robots) {
    const int i = robot_index(scenario_, r.id);
    if (i < 0) continue;
    last_pose_[static_cast<std::size_t>(i)] = r.pose;
    last_omega_[static_cast<std::size_t>(i)] = r.omega;
  }
}

bool Replay::check_filter(const RecordLine& line) {
  if (line.k > 0) {
    std::vector<FusionInput> inputs;
    for (const auto& ob : line.observations) {
      ++rep_.bearings;
      const int i = robot_index(scenario_, ob.robot), j = target_index(scenario_, ob.target);
      if (i < 0 || j < 0) {
        problem(at(line.k) + "observation names an unknown id");
        continue;
      }
      const int taken = ob.taken_at.value_or(line.k);
      const auto recorded = pose_at_.find({i, taken});
      // A late bearing carries its pose (docs/record.md); where the line of its step has one
      // too, they must be the same.
      if (recorded != pose_at_.end() && ob.pose && !(*ob.pose == recorded->second)) {
        problem(at(line.k) + "bearing of '" + ob.robot + "' taken at k=" + std::to_string(taken) +
                " carries another pose than the record's line of that step");
        continue;
      }
      if (recorded == pose_at_.end() && !ob.pose) {
        problem(at(line.k) + "bearing of '" + ob.robot + "' taken at k=" + std::to_string(taken) +
                " where the record has no pose of it");
        continue;
      }
      const Pose& pose = recorded != pose_at_.end() ? recorded->second : *ob.pose;
      inputs.push_back({static_cast<std::size_t>(i), static_cast<std::size_t>(j), pose,
                        scenario_.robots[static_cast<std::size_t>(i)].sensor.bearing_sigma,
                        ob.bearing});
    }
    if (line.rebased) {
      // Another agent's chain of fused states from here on: its state of the step before is
      // not in the record, so this line's is taken as it is (docs/record.md, "rebased").
      // Lockstep: only where a robot was lost (its last samples reached the fusing node, not
      // the world); lockstep nodes otherwise always agree.
      bool robot_lost = false;
      for (const auto& id : previous_robots_)
        robot_lost = robot_lost || std::none_of(line.robots.begin(), line.robots.end(),
                                                [&](const RecordRobot& r) { return r.id == id; });
      if (!o_.realtime && !robot_lost)
        problem(at(line.k) + "a lockstep line can be rebased only where a robot was lost");
      ++rep_.rebased_lines;
      for (std::size_t j = 0; j < scenario_.targets.size() && j < line.targets.size(); ++j) {
        state_.targets[j].estimate = line.targets[j].estimate;
        state_.targets[j].information << line.targets[j].information[0],
            line.targets[j].information[1], line.targets[j].information[1],
            line.targets[j].information[2];
      }
      state_.k = line.k;
    } else {
      if (Expected<FusedState> next = fuse(state_, inputs, line.k); next.ok()) {
        state_ = std::move(next).value();
      } else {
        problem(at(line.k) + "observations cannot be fused: " + next.status().message());
      }
    }
  } else if (!line.observations.empty()) {
    problem("k=0 carries observations (the prior stands at k=0)");
  }
  if (line.targets.size() != scenario_.targets.size()) {
    problem(at(line.k) + "expected " + std::to_string(scenario_.targets.size()) + " targets");
    return false;
  }
  for (std::size_t j = 0; j < scenario_.targets.size(); ++j) {
    const auto& t = line.targets[j];
    const auto& s = state_.targets[j];
    const bool same = close(t.estimate.x(), s.estimate.x(), o_.tolerance) &&
                      close(t.estimate.y(), s.estimate.y(), o_.tolerance) &&
                      close(t.information[0], s.information(0, 0), o_.tolerance) &&
                      close(t.information[1], s.information(0, 1), o_.tolerance) &&
                      close(t.information[2], s.information(1, 1), o_.tolerance);
    if (!same)
      problem(at(line.k) + "target '" + t.id +
              "' differs from the filter recomputed from the bearings");
    if (t.truth != scenario_.targets[j].position)
      problem(at(line.k) + "truth of '" + t.id + "' differs from the scenario");
  }
  return true;
}

double Replay::discrete_optimum(const PlanningProblem& p, double joint_plans) {
  if (joint_plans <= o_.reference_limit) {
    ++rep_.plans_by_reference;
    return reference_search(p).objective;
  }
  return make_planner(PlanningMode::centralised, PlanningMethod::eets)
      ->plan(p, Deadline::none())
      .objective;
}

bool Replay::optimal(double achieved, double optimum) const {
  if (scenario_.planner.method == PlanningMethod::eets_sqp)
    return !(achieved < optimum - o_.tolerance * (1.0 + std::fabs(optimum)));
  return close(achieved, optimum, o_.tolerance);
}

void Replay::check_plan(const RecordLine& given, const std::vector<Pose>& poses,
                        std::vector<std::size_t> live) {
  ++rep_.plans;
  // A rebased line (docs/record.md): its plans were made on a state, and with robots, the
  // record cannot show (a lost robot's pose and bearings never reached it), so they are
  // checked in the objective and their feasibility, not re-proven optimal.
  RecordLine relaxed;
  if (given.rebased && given.plan) {
    relaxed = given;
    relaxed.plan->own_state.clear();
    for (const auto& [id, controls] : relaxed.plan->controls) relaxed.plan->own_state.push_back(id);
  }
  const RecordLine& line = given.rebased && given.plan ? relaxed : given;
  const FusedState recorded = recorded_state(line);
  // Who made each robot's controls: plan.by, else the mode's own planner.
  const PlanSource own =
      scenario_.planner.mode == PlanningMode::centralised ? PlanSource::planner : PlanSource::agent;
  for (const auto& [id, source] : line.plan->by) {
    bool has_controls = false;
    for (const auto& entry : line.plan->controls) has_controls = has_controls || entry.first == id;
    if (!has_controls) problem(at(line.k) + "plan.by names '" + id + "', which has no controls");
  }
  auto source_of = [&](const std::string& id) {
    for (const auto& [robot, source] : line.plan->by)
      if (robot == id) return source;
    if (!line.plan->by.empty())
      problem(at(line.k) + "plan.by does not say who made the controls of '" + id + "'");
    return own;
  };
  // The plan covers the robots it has controls for, in scenario order.
  std::vector<std::size_t> planned;
  std::vector<TurnRatePlan> sequences;
  std::vector<PlanSource> sources;
  for (std::size_t i : live)
    for (const auto& [id, controls] : line.plan->controls)
      if (id == scenario_.robots[i].id) {
        planned.push_back(i);
        sequences.push_back({controls, 1});
        sources.push_back(source_of(id));
      }
  if (planned.empty()) return;
  const std::vector<std::size_t> in_line = live;
  live = planned;
  const PlanningProblem p = make_problem(scenario_, live, poses, recorded);
  const PlanEvaluation ev = evaluate_plan(p, sequences);
  if (!close(ev.objective, line.plan->objective, o_.tolerance))
    problem(at(line.k) + "plan objective " + std::to_string(line.plan->objective) +
            " is not what its controls achieve (" + std::to_string(ev.objective) + ")");
  const int options = scenario_.planner.turn_rate_options;
  const int lookahead = scenario_.planner.lookahead;
  if (scenario_.planner.mode == PlanningMode::coordinated)
    check_coordinated(line, make_problem(scenario_, in_line, poses, recorded), p, sources,
                      sequences);
  std::vector<std::size_t> by_planner;  // positions in `planned`
  for (std::size_t r = 0; r < live.size(); ++r) {
    if (sources[r] != PlanSource::held) {
      const auto& partial = line.plan->partial;
      const bool part_of_joint_plan =
          o_.realtime && sources[r] == PlanSource::planner &&
          std::find(partial.begin(), partial.end(), p.robots[r].spec.id) != partial.end();
      check_feasible(line, p, r, sequences[r].controls, ev.robots[r].clearance,
                     !part_of_joint_plan);
    }
    switch (sources[r]) {
      case PlanSource::planner:
        by_planner.push_back(r);
        break;
      case PlanSource::held:
        check_held(line, live[r], sequences[r].controls);
        break;
      case PlanSource::agent: {  // optimal for that robot alone
        const auto& on_own_state = line.plan->own_state;
        if (std::find(on_own_state.begin(), on_own_state.end(), p.robots[r].spec.id) !=
            on_own_state.end()) {
          // Planned on its own fused state, which the record does not hold (docs/record.md).
          if (!o_.realtime && !line.rebased)
            lockstep_own_state_.emplace_back(line.k, p.robots[r].spec.id);
          ++rep_.plans_on_own_state;
          break;
        }
        if (scenario_.planner.mode == PlanningMode::coordinated) break;  // check_coordinated
        PlanningProblem alone = p;
        alone.robots = {p.robots[r]};
        const double own_j = evaluate_plan(alone, {sequences[r]}).objective;
        if (!optimal(own_j, discrete_optimum(alone, exact_joint_plans(options, lookahead, 1))))
          problem(at(line.k) + "plan of '" + p.robots[r].spec.id + "' is not optimal for it alone");
        break;
      }
    }
  }
  if (by_planner.empty()) return;
  if (line.rebased) {
    rep_.plans_on_own_state += static_cast<int>(by_planner.size());
    return;
  }
  if (!line.plan->partial.empty()) {
    // Real time: the planner's joint plan was for more robots than the line holds, or on
    // another state (docs/record.md, plan.partial): its part here is no optimum of the line's
    // robots, so only its objective (above) and feasibility are checked.
    const auto& partial = line.plan->partial;
    for (const std::size_t r : by_planner)
      if (std::find(partial.begin(), partial.end(), p.robots[r].spec.id) == partial.end())
        problem(at(line.k) + "plan.partial leaves out '" + p.robots[r].spec.id +
                "', which the planner planned too");
    if (!o_.realtime)
      problem(at(line.k) +
              "a planner's plan for robots missing from the line (plan.partial), which lockstep "
              "never records");
    rep_.plans_partial += static_cast<int>(by_planner.size());
    return;
  }
  const double joint_plans = exact_joint_plans(options, lookahead, live.size());
  if (joint_plans > o_.exact_search_budget) {
    // Not re-solved: the bound, if any, is checked against the objective alone.
    (void)stopped_consistently(line, ev.objective, std::nullopt);
    rep_.not_reproven_steps.push_back(line.k);
    return;
  }
  if (by_planner.size() < live.size()) return check_planner_part(line, p, by_planner, sequences);
  const double optimum = discrete_optimum(p, joint_plans);
  if (stopped_consistently(line, ev.objective, optimum)) return;
  if (!optimal(ev.objective, optimum))
    problem(at(line.k) + "plan objective " + std::to_string(ev.objective) +
            " but the discrete optimum is " + std::to_string(optimum));
}

void Replay::check_feasible(const RecordLine& line, const PlanningProblem& p, std::size_t robot,
                            const std::vector<double>& controls, double clearance,
                            bool from_recorded_pose) {
  const PlanningRobot& r = p.robots[robot];
  for (double omega : controls)
    if (!(std::fabs(omega) <= r.spec.max_turn_rate)) {
      problem(at(line.k) + "a planned turn rate of '" + r.spec.id + "' is beyond max_turn_rate");
      break;
    }
  if (clearance >= 0.0 || controls.size() != static_cast<std::size_t>(p.lookahead) ||
      !from_recorded_pose)
    return;
  // Inside a no-go zone: allowed only when every sequence of the robot's grid is, and none
  // stays farther out (the least-violation rule). Continuous (SQP) plans are always outside.
  double best = -std::numeric_limits<double>::infinity();
  TurnRatePlan sequence{std::vector<double>(controls.size()), 1};
  for (const std::vector<int>& options : all_option_sequences(p.turn_rate_options, p.lookahead)) {
    for (std::size_t s = 0; s < options.size(); ++s)
      sequence.controls[s] =
          turn_rate_option(options[s], p.turn_rate_options, r.spec.max_turn_rate);
    best = std::max(best, simulate_sequence(p, robot, sequence).clearance);
  }
  if (clearance < best - o_.tolerance * (1.0 + std::fabs(best)))
    problem(at(line.k) + "plan of '" + r.spec.id + "' enters a no-go zone (clearance " +
            std::to_string(clearance) + " m) although a sequence of clearance " +
            std::to_string(best) + " m exists");
}

bool Replay::stopped_consistently(const RecordLine& line, double objective,
                                  std::optional<double> optimum) {
  const std::optional<double> bound = recorded_bound(*line.plan);
  if (!bound) return false;
  const double slack = o_.tolerance * (1.0 + std::fabs(objective));
  // The bound is the discrete search's; a continuous refinement (EETS + SQP) may pass it.
  const bool discrete = scenario_.planner.method == PlanningMethod::eets;
  if (discrete && *bound < objective - slack)
    problem(at(line.k) + "plan bound " + std::to_string(*bound) + " is below its objective " +
            std::to_string(objective));
  // A bound above the objective: the search stopped before proving its plan optimal.
  const bool stopped = discrete && *bound > objective + slack;
  if (!optimum) return stopped;
  if (*bound < *optimum - slack)
    problem(at(line.k) + "plan bound " + std::to_string(*bound) +
            " is below the discrete optimum " + std::to_string(*optimum));
  if (discrete && objective > *optimum + slack)
    problem(at(line.k) + "plan objective " + std::to_string(objective) +
            " is above the discrete optimum " + std::to_string(*optimum));
  return stopped;
}

void Replay::check_coordinated(const RecordLine& line, const PlanningProblem& in_line,
                               const PlanningProblem& p, const std::vector<PlanSource>& sources,
                               const std::vector<TurnRatePlan>& sequences) {
  // The agents negotiated among themselves: the core coordinated planner on the same robots
  // and state gives their plans bit for bit (docs/protocol.md, "Coordinated"). Those robots
  // are the line's, or, when the world revised the step after a robot was lost during it,
  // the ones left (the robots with a plan).
  if (!line.plan->cut_short.empty()) {
    // Real time: the turns stopped at the plan deadline, each agent applying the best plan
    // it had then (docs/protocol.md, "Coordinated"); what it had is not in the record.
    if (!o_.realtime)
      problem(at(line.k) +
              "a negotiation stopped at its deadline (plan.cut_short), which lockstep never does");
    for (std::size_t r = 0; r < p.robots.size(); ++r)
      if (sources[r] == PlanSource::agent) ++rep_.plans_cut_short;
    return;
  }
  if (!line.plan->own_state.empty()) {
    // Real time: the negotiation ran on states that differ, one of them not in the record,
    // so no agent's plan of the line can be replayed. The robots named in own_state are
    // counted below; the others are counted here (objective and feasibility still checked).
    for (std::size_t r = 0; r < p.robots.size(); ++r) {
      const auto& own = line.plan->own_state;
      if (sources[r] == PlanSource::agent &&
          std::find(own.begin(), own.end(), p.robots[r].spec.id) == own.end())
        ++rep_.plans_on_own_state;
    }
    return;
  }
  std::vector<std::string> agents;
  std::vector<const TurnRatePlan*> theirs;
  for (std::size_t r = 0; r < p.robots.size(); ++r) {
    if (sources[r] != PlanSource::agent) continue;
    agents.push_back(p.robots[r].spec.id);
    theirs.push_back(&sequences[r]);
  }
  if (agents.empty()) return;
  // Warm start (docs/model.md §6, "Coordinated"): robot 1 begins the greedy pass from the
  // step before's negotiated plans when it was handed them for the same robots. Whether it
  // was (a robot lost after that negotiation but before its plan was recorded, a revised
  // step) is not in the record, so both starts are tried, the warm one first.
  auto warm_start_of = [&](const PlanningProblem& negotiators) {
    std::vector<std::vector<double>> previous;
    for (const PlanningRobot& r : negotiators.robots) {
      const int i = robot_index(scenario_, r.spec.id);
      if (i < 0 || !last_agent_controls_[static_cast<std::size_t>(i)])
        return std::vector<TurnRatePlan>{};
      previous.push_back(*last_agent_controls_[static_cast<std::size_t>(i)]);
    }
    return warm_start_from(previous, negotiators.lookahead);
  };
  // The agents' plans are the core coordinated planner's on `negotiators`.
  auto same_plans = [&](const PlanningProblem& negotiators) {
    const PlanResult replanned = make_planner(PlanningMode::coordinated, scenario_.planner.method,
                                              scenario_.planner.coordination_rounds)
                                     ->plan(negotiators, Deadline::none());
    if (!replanned.ok()) return false;
    for (std::size_t a = 0; a < agents.size(); ++a) {
      std::size_t r = 0;
      while (r < negotiators.robots.size() && negotiators.robots[r].spec.id != agents[a]) ++r;
      if (r == negotiators.robots.size()) return false;
      const std::vector<double>& mine = theirs[a]->controls;
      const std::vector<double>& again = replanned.robots[r].controls;
      if (mine.size() != again.size()) return false;
      for (std::size_t s = 0; s < mine.size(); ++s)
        if (!close(mine[s], again[s], o_.tolerance)) return false;
    }
    return true;
  };
  auto negotiated_among = [&](PlanningProblem negotiators) {
    std::erase_if(negotiators.robots, [&](const PlanningRobot& r) {
      return std::find(agents.begin(), agents.end(), r.spec.id) == agents.end() &&
             std::find_if(p.robots.begin(), p.robots.end(), [&](const PlanningRobot& q) {
               return q.spec.id == r.spec.id;
             }) != p.robots.end();  // planned, but not by its agent: not a negotiator
    });
    if (line.k > 0) {
      negotiators.warm_start = warm_start_of(negotiators);
      if (!negotiators.warm_start.empty() && same_plans(negotiators)) return true;
      negotiators.warm_start.clear();
    }
    return same_plans(negotiators);
  };
  PlanningProblem planned_only = p;
  std::erase_if(planned_only.robots, [&](const PlanningRobot& r) {
    return std::find(agents.begin(), agents.end(), r.spec.id) == agents.end();
  });
  if (negotiated_among(in_line) || negotiated_among(planned_only)) return;
  problem(at(line.k) +
          "the agents' controls are not the coordinated plan of the robots on this state");
}

void Replay::check_held(const RecordLine& line, std::size_t robot,
                        const std::vector<double>& controls) {
  const std::string& id = scenario_.robots[robot].id;
  const std::optional<std::vector<double>>& previous = last_controls_[robot];
  if (line.k > 0 && !previous) {
    problem(at(line.k) + "'" + id +
            "' kept to a previous plan, but the line before has none for it");
    return;
  }
  if (controls !=
      held_controls(previous.value_or(std::vector<double>{}), scenario_.planner.lookahead))
    problem(at(line.k) + "held controls of '" + id + "' are not the rest of its previous plan");
}

void Replay::check_planner_part(const RecordLine& line, const PlanningProblem& p,
                                const std::vector<std::size_t>& planner,
                                const std::vector<TurnRatePlan>& sequences) {
  // The planner planned every robot of the step jointly; some then did not get its plan.
  // (Called within the exact-search budget only.)
  const PlanResult replanned =
      make_planner(PlanningMode::centralised, scenario_.planner.method)->plan(p, Deadline::none());
  if (!replanned.ok()) {
    problem(at(line.k) + "the planner's plan cannot be recomputed: " + replanned.message);
    return;
  }
  for (std::size_t r : planner) {
    const std::vector<double>& mine = sequences[r].controls;
    const std::vector<double>& theirs = replanned.robots[r].controls;
    bool same = mine.size() == theirs.size();
    for (std::size_t s = 0; same && s < mine.size(); ++s)
      same = close(mine[s], theirs[s], o_.tolerance);
    if (!same)
      problem(at(line.k) + "controls of '" + p.robots[r].spec.id +
              "' are not the planner's joint plan on this state");
  }
  const double optimum =
      discrete_optimum(p, exact_joint_plans(scenario_.planner.turn_rate_options,
                                            scenario_.planner.lookahead, p.robots.size()));
  if (!optimal(replanned.objective, optimum))
    problem(at(line.k) + "the planner's joint plan has objective " +
            std::to_string(replanned.objective) + " but the discrete optimum is " +
            std::to_string(optimum));
}

}  // namespace

CheckReport check_record(const Scenario& scenario, const std::vector<RecordLine>& record,
                         const CheckOptions& o) {
  Replay replay(scenario, o);
  if (record.size() != static_cast<std::size_t>(scenario.steps) + 1)
    replay.problem("expected " + std::to_string(scenario.steps + 1) + " lines, found " +
                   std::to_string(record.size()));
  for (std::size_t li = 0; li < record.size(); ++li) replay.line(record[li], li);
  return replay.report();
}

}  // namespace vantage::cli
