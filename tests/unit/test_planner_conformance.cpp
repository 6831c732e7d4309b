// The one conformance suite every Planner passes (planner.hpp): centralised, decentralised
// and coordinated, EETS and EETS + SQP. Properties of the result that hold whatever the
// algorithm: its shape, the bounds, that it claims exactly the objective it has, no-go
// feasibility, determinism, refusal of invalid problems, and a complete plan at an expired
// deadline.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "candidate_tree.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/problems/random_problems.hpp"
#include "vantage/problems/scenario_problems.hpp"

using namespace vantage;
using vantage::testing::random_problem;

namespace {

struct PlannerKind {
  PlanningMode mode;
  PlanningMethod method;
  const char* label;  ///< gtest parameter name
};

std::ostream& operator<<(std::ostream& os, const PlannerKind& k) { return os << k.label; }

/// Statuses a planner of this kind may return for a valid problem.
bool status_allowed(const PlannerKind& k, PlanStatus s, bool deadline_may_bind) {
  if (s == PlanStatus::invalid_problem) return false;
  if (s == PlanStatus::stopped) return deadline_may_bind;
  if (k.method == PlanningMethod::eets) return s == PlanStatus::optimal;
  return s == PlanStatus::refined || s == PlanStatus::seed_kept;
}

bool every_robot_can_be_feasible(const PlanningProblem& p) {
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    const auto set = detail::build_candidates(p, i, 1);
    bool any = false;
    for (double c : set.clearance) any = any || c >= 0.0;
    if (!any) return false;
  }
  return true;
}

/// scenarios/default.yaml at k = 0 (two robots, two targets).
PlanningProblem small_valid_problem() { return vantage::testing::default_problem(); }

class PlannerConformance : public ::testing::TestWithParam<PlannerKind> {
 protected:
  void SetUp() override { planner_ = make_planner(GetParam().mode, GetParam().method); }

  /// The checks on the result of a valid problem shared by every test.
  void check_plan(const PlanningProblem& p, const PlanResult& r, const std::string& where,
                  bool deadline_may_bind) const {
    ASSERT_TRUE(r.ok()) << where << ": " << r.message;
    EXPECT_TRUE(status_allowed(GetParam(), r.status, deadline_may_bind))
        << where << ": status " << to_string(r.status) << " (" << r.message << ")";
    ASSERT_EQ(r.robots.size(), p.robots.size()) << where;
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      const double lim = p.robots[i].spec.max_turn_rate;
      ASSERT_EQ(r.robots[i].controls.size(), static_cast<std::size_t>(p.lookahead))
          << where << " robot " << i;
      for (double w : r.robots[i].controls) {
        EXPECT_TRUE(std::isfinite(w)) << where;
        EXPECT_GE(w, -lim) << where << " robot " << i;
        EXPECT_LE(w, lim) << where << " robot " << i;
      }
      EXPECT_GE(r.robots[i].step_multiplier, 1) << where;
      EXPECT_LE(r.robots[i].step_multiplier, p.max_step_multiplier) << where;
    }
    const PlanEvaluation ev = evaluate_plan(p, r.sequences());
    EXPECT_EQ(r.objective, ev.objective)
        << where << ": the plan must have exactly the objective it claims";
    EXPECT_EQ(r.tiebreak, ev.tiebreak) << where;
    EXPECT_GE(r.seconds, 0.0) << where;
    EXPECT_GT(r.evaluations, 0u) << where;
  }

  std::unique_ptr<Planner> planner_;
};

TEST_P(PlannerConformance, HasAName) { EXPECT_FALSE(planner_->name().empty()); }

TEST_P(PlannerConformance, RandomProblems) {
  std::mt19937_64 rng(41);
  int constrained = 0;
  for (int trial = 0; trial < 100; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 3;
    o.max_targets = 3;
    o.max_plans = 2e4;
    const PlanningProblem p = random_problem(rng, o);
    const std::string where = "trial " + std::to_string(trial);
    const PlanResult r = planner_->plan(p, Deadline::none());
    check_plan(p, r, where, false);
    if (HasFatalFailure()) return;
    if (every_robot_can_be_feasible(p)) {
      EXPECT_TRUE(evaluate_plan(p, r.sequences()).feasible()) << where;
      if (p.no_go_radius > 0.0) ++constrained;
    }
    // Deterministic: the same problem gives the same plan.
    const PlanResult again = planner_->plan(p, Deadline::none());
    ASSERT_EQ(again.robots.size(), r.robots.size()) << where;
    for (std::size_t i = 0; i < r.robots.size(); ++i) {
      EXPECT_EQ(again.robots[i].controls, r.robots[i].controls) << where << " robot " << i;
      EXPECT_EQ(again.robots[i].option_indices, r.robots[i].option_indices)
          << where << " robot " << i;
    }
    EXPECT_EQ(again.objective, r.objective) << where;
    EXPECT_EQ(again.status, r.status) << where;
  }
  EXPECT_GT(constrained, 30) << "the no-go property must be exercised";
}

TEST_P(PlannerConformance, DefaultScenarioLayout) {
  const PlanningProblem p = small_valid_problem();
  const PlanResult r = planner_->plan(p, Deadline::none());
  check_plan(p, r, "default layout", false);
  EXPECT_TRUE(evaluate_plan(p, r.sequences()).feasible());
  // Better than doing nothing: the prior alone has J = lambda_min of t1's prior.
  EXPECT_GT(r.objective, lambda_min(Sym2::from(p.targets[0].information)));
}

struct InvalidCase {
  const char* what;
  const char* must_mention;
  void (*breaks)(PlanningProblem&);
};

TEST_P(PlannerConformance, RefusesInvalidProblemsNamingTheConstraint) {
  const InvalidCase cases[] = {
      {"lookahead 0", "lookahead", [](PlanningProblem& p) { p.lookahead = 0; }},
      {"no robots", "robot", [](PlanningProblem& p) { p.robots.clear(); }},
      {"NaN pose", "pose",
       [](PlanningProblem& p) { p.robots[1].pose.y = std::numeric_limits<double>::quiet_NaN(); }},
      {"non-PD information", "positive definite",
       [](PlanningProblem& p) { p.targets[0].information << 1.0, 2.0, 2.0, 1.0; }},
      {"sigma 0", "bearing_sigma",
       [](PlanningProblem& p) { p.robots[0].spec.sensor.bearing_sigma = 0.0; }},
  };
  for (const auto& c : cases) {
    PlanningProblem p = small_valid_problem();
    c.breaks(p);
    ASSERT_FALSE(p.validate().ok()) << c.what;
    const PlanResult r = planner_->plan(p, Deadline::none());
    EXPECT_EQ(r.status, PlanStatus::invalid_problem) << c.what << ": " << to_string(r.status);
    EXPECT_FALSE(r.ok()) << c.what;
    EXPECT_TRUE(r.robots.empty()) << c.what;
    EXPECT_NE(r.message.find(c.must_mention), std::string::npos)
        << c.what << ": message \"" << r.message << "\" must name " << c.must_mention;
  }
}

TEST_P(PlannerConformance, ExpiredDeadlineStillGivesACompletePlan) {
  const Deadline expired(Deadline::Clock::now() - std::chrono::seconds(1));
  ASSERT_TRUE(expired.expired());
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 50; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 3;
    o.max_targets = 3;
    o.max_plans = 2e4;
    const PlanningProblem p = random_problem(rng, o);
    check_plan(p, planner_->plan(p, expired), "trial " + std::to_string(trial), true);
    if (HasFatalFailure()) return;
  }
  // A problem far too large to finish: 3 robots, 5 options, N = 3 (5^9 ~ 2e6 joint plans).
  PlanningProblem big = small_valid_problem();
  PlanningRobot third = big.robots[0];
  third.spec.id = "r3";
  third.pose = {0.0, -10.0, 0.3};
  big.robots.push_back(third);
  big.turn_rate_options = 5;
  const PlanResult r = planner_->plan(big, expired);
  check_plan(big, r, "large problem", true);
  if (GetParam().mode == PlanningMode::centralised) {
    EXPECT_EQ(r.status, PlanStatus::stopped) << "the deadline must really have cut the search";
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllPlanners, PlannerConformance,
    ::testing::Values(
        PlannerKind{PlanningMode::centralised, PlanningMethod::eets, "centralised_eets"},
        PlannerKind{PlanningMode::centralised, PlanningMethod::eets_sqp, "centralised_eets_sqp"},
        PlannerKind{PlanningMode::decentralised, PlanningMethod::eets, "decentralised_eets"},
        PlannerKind{PlanningMode::decentralised, PlanningMethod::eets_sqp,
                    "decentralised_eets_sqp"},
        PlannerKind{PlanningMode::coordinated, PlanningMethod::eets, "coordinated_eets"},
        PlannerKind{PlanningMode::coordinated, PlanningMethod::eets_sqp, "coordinated_eets_sqp"}),
    [](const ::testing::TestParamInfo<PlannerKind>& param_info) {
      return std::string(param_info.param.label);
    });

}  // namespace
