// `vantage check` on plans it does not re-solve (cli/src/check_command.cpp, docs/record.md):
// beyond the exact-search budget (docs/model.md §6, "Search size") a plan is still checked
// for its objective, its turn rates and the no-go zones, and the report says for how many
// steps optimality was not re-proven. The budget is lowered here so that a small record
// (which the same check does re-solve) stands for a large one.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "vantage/cli/check_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/planning/problem.hpp"
#include "vantage/planning/reference_search.hpp"

namespace vantage::cli {
namespace {

Scenario scenario(const std::string& file) {
  return load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/" + file);
}

CheckOptions nothing_resolved() {
  CheckOptions o;
  o.exact_search_budget = 0.0;
  return o;
}

bool names(const CheckReport& report, const std::string& text) {
  for (const auto& p : report.problems)
    if (p.find(text) != std::string::npos) return true;
  return false;
}

TEST(CheckBeyondBudget, PassesAndSaysHowManyPlansWereNotReproven) {
  const Scenario s = scenario("default.yaml");
  const auto record = simulate(s);
  const CheckReport full = check_record(s, record);
  ASSERT_TRUE(full.ok()) << full.summary();
  EXPECT_TRUE(full.not_reproven_steps.empty());
  EXPECT_EQ(full.summary().find("NOT re-proven"), std::string::npos) << full.summary();

  const CheckReport partial = check_record(s, record, nothing_resolved());
  EXPECT_TRUE(partial.ok()) << partial.summary();
  EXPECT_EQ(partial.not_reproven_steps.size(), static_cast<std::size_t>(s.steps));
  EXPECT_EQ(partial.plans_by_reference, 0);
  EXPECT_NE(partial.summary().find("optimality NOT re-proven for 80 plans (steps 0-79)"),
            std::string::npos)
      << partial.summary();
}

TEST(CheckBeyondBudget, PlansOfAgentsAreAlwaysReproven) {
  const Scenario s = scenario("decentralised.yaml");
  const CheckReport report = check_record(s, simulate(s), nothing_resolved());
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_TRUE(report.not_reproven_steps.empty());
}

TEST(CheckBeyondBudget, AChangedObjectiveOrTurnRateStillFails) {
  const Scenario s = scenario("default.yaml");
  const auto record = simulate(s);
  auto objective = record;
  objective[5].plan->objective += 0.5;
  EXPECT_TRUE(names(check_record(s, objective, nothing_resolved()), "k=5: plan objective"));
  auto turn_rate = record;
  turn_rate[7].plan->controls[1].second.back() = 2.0 * s.robots[1].max_turn_rate;
  EXPECT_TRUE(names(check_record(s, turn_rate, nothing_resolved()),
                    "k=7: a planned turn rate of 'r2' is beyond max_turn_rate"));
}

TEST(CheckBeyondBudget, ARecordedBoundIsCheckedAgainstTheObjectiveAndTheOptimum) {
  // plan.bound (docs/record.md): a stopped search's proven upper bound on the optimum. Above
  // the objective it says the plan was not proven optimal; below the objective, or (where the
  // check re-solves) below the optimum, it is a false claim.
  const Scenario s = scenario("default.yaml");
  const auto record = simulate(s);
  auto stopped = record;
  stopped[4].plan->bound = stopped[4].plan->objective + 1.0;  // a loose, still valid bound
  EXPECT_TRUE(check_record(s, stopped).ok());
  EXPECT_TRUE(check_record(s, stopped, nothing_resolved()).ok());
  auto below_objective = record;
  below_objective[4].plan->bound = below_objective[4].plan->objective - 1.0;
  EXPECT_TRUE(names(check_record(s, below_objective, nothing_resolved()), "k=4: plan bound"));
  EXPECT_TRUE(names(check_record(s, below_objective), "k=4: plan bound"));
}

// Replaces the later controls of one robot (its applied first one kept, so the motion still
// replays) by a sequence of its grid that enters a no-go zone while another stays out, with
// the objective that plan achieves: only the no-go check can catch it. The line's k.
std::optional<int> plan_into_a_no_go_zone(const Scenario& s, std::vector<RecordLine>& record) {
  const auto sequences = all_option_sequences(s.planner.turn_rate_options, s.planner.lookahead);
  std::optional<int> tampered;
  for (std::size_t li = 0; li + 1 < record.size() && !tampered; ++li) {
    RecordLine& line = record[li];
    std::vector<Pose> poses(s.robots.size());
    std::vector<std::size_t> live;
    for (const auto& r : line.robots) {
      const auto i = static_cast<std::size_t>(robot_index(s, r.id));
      poses[i] = r.pose;
      live.push_back(i);
    }
    const PlanningProblem p = make_problem(s, live, poses, recorded_state(line));
    std::vector<TurnRatePlan> plan;
    for (const auto& [id, controls] : line.plan->controls) plan.push_back({controls, 1});
    for (std::size_t r = 0; r < plan.size() && !tampered; ++r) {
      for (const auto& options : sequences) {
        TurnRatePlan candidate{{}, 1};
        for (int o : options)
          candidate.controls.push_back(
              turn_rate_option(o, p.turn_rate_options, p.robots[r].spec.max_turn_rate));
        if (candidate.controls.front() != plan[r].controls.front()) continue;
        if (simulate_sequence(p, r, candidate).clearance >= 0.0) continue;
        auto changed = plan;
        changed[r] = candidate;
        line.plan->controls[r].second = candidate.controls;
        line.plan->objective = evaluate_plan(p, changed).objective;
        tampered = line.k;
        break;
      }
    }
  }
  return tampered;
}

TEST(CheckBeyondBudget, APlanIntoANoGoZoneFailsWhereAWayOutExists) {
  const Scenario s = scenario("default.yaml");
  auto record = simulate(s);
  const std::optional<int> tampered = plan_into_a_no_go_zone(s, record);
  ASSERT_TRUE(tampered) << "no line of the default run has a plan that could enter a no-go zone";
  const CheckReport report = check_record(s, record, nothing_resolved());
  EXPECT_TRUE(names(report, "k=" + std::to_string(*tampered) + ": plan of '")) << report.summary();
  EXPECT_TRUE(names(report, "enters a no-go zone")) << report.summary();
  EXPECT_FALSE(names(report, "plan objective")) << "the objective was made to match";
}

TEST(CheckBeyondBudget, PartOfAJointPlanIsNotHeldToTheLeastViolationRule) {
  // A robot's part of a planner's joint plan made from another pose (real time, plan.partial):
  // the least violation holds for the pose the plan started from, not the line's, so only
  // the turn-rate bound is checked (a real-time record was refused for a clearance 4e-6 m
  // short of the best from the recorded pose). Read as lockstep, plan.partial is refused.
  const Scenario s = scenario("default.yaml");
  auto record = simulate(s);
  const std::optional<int> tampered = plan_into_a_no_go_zone(s, record);
  ASSERT_TRUE(tampered) << "no line of the default run has a plan that could enter a no-go zone";
  RecordLine& line = record[static_cast<std::size_t>(*tampered)];
  for (const auto& [id, controls] : line.plan->controls) line.plan->partial.push_back(id);
  line.plan->bound.reset();
  CheckOptions realtime;
  realtime.realtime = true;
  const CheckReport report = check_record(s, record, realtime);
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(report.plans_partial, static_cast<int>(line.plan->controls.size()));

  const CheckReport lockstep = check_record(s, record);
  EXPECT_TRUE(names(lockstep, "plan.partial")) << lockstep.summary();
}

}  // namespace
}  // namespace vantage::cli
