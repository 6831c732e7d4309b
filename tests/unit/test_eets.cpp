// EETS (docs/model.md §5-6) against the naive brute force, tie-breaking, no-go zones, fallback and
// the zero-information rule.
#include <gtest/gtest.h>

#include <random>

#include "candidate_tree.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/problems/random_problems.hpp"
#include "vantage/problems/scenario_problems.hpp"

using namespace vantage;
using vantage::testing::brute_force;
using vantage::testing::default_problem;
using vantage::testing::random_problem;

namespace {

bool silent(const RobotPlan& p) { return p.step_multiplier != 1 || p.turned_to_nearest; }

PlanningProblem one_robot_problem(Pose pose, std::vector<Eigen::Vector2d> targets) {
  PlanningProblem p;
  PlanningRobot r;
  r.spec.id = "r1";
  r.spec.speed = 1.0;
  r.spec.max_turn_rate = 0.6;
  r.spec.sensor = {kPi, 20.0, 0.05};
  r.pose = pose;
  p.robots.push_back(r);
  int j = 0;
  for (const auto& t : targets)
    p.targets.push_back({"t" + std::to_string(++j), t, Eigen::Matrix2d::Identity()});
  return p;
}

}  // namespace

TEST(Eets, CentralisedMatchesBruteForceOnRandomProblems) {
  std::mt19937_64 rng(21);
  const auto planner = make_planner(PlanningMode::centralised, PlanningMethod::eets);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 3;
    o.max_targets = 3;
    const PlanningProblem p = random_problem(rng, o);
    const auto bf = brute_force(p);
    const PlanResult r = planner->plan(p, Deadline::none());
    ASSERT_EQ(r.status, PlanStatus::optimal) << r.message;
    EXPECT_NEAR(r.objective, bf.objective, 1e-12 * (1.0 + std::fabs(bf.objective)))
        << "trial " << trial;
    EXPECT_EQ(r.objective, bf.objective) << "fast path must reproduce evaluate_plan bit for bit";
    EXPECT_EQ(r.tiebreak, bf.tiebreak);
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      if (silent(r.robots[i])) continue;  // zero-information rule chose among exact ties
      EXPECT_EQ(r.robots[i].option_indices, bf.options[i]) << "trial " << trial << " robot " << i;
    }
    // The plan returned really has the objective it claims.
    EXPECT_EQ(evaluate_plan(p, r.sequences()).objective, r.objective) << "trial " << trial;
    ++compared;
  }
  EXPECT_EQ(compared, 300);
}

TEST(Eets, DecentralisedMatchesPerRobotBruteForce) {
  std::mt19937_64 rng(22);
  const auto planner = make_planner(PlanningMode::decentralised, PlanningMethod::eets);
  for (int trial = 0; trial < 200; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 3;
    o.max_targets = 3;
    const PlanningProblem p = random_problem(rng, o);
    const PlanResult r = planner->plan(p, Deadline::none());
    ASSERT_TRUE(r.ok());
    std::vector<TurnRatePlan> combined;
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      PlanningProblem alone = p;
      alone.robots = {p.robots[i]};
      const auto bf = brute_force(alone);
      if (!silent(r.robots[i])) {
        EXPECT_EQ(r.robots[i].option_indices, bf.options[0]) << "trial " << trial;
      }
      combined.push_back({r.robots[i].controls, 1});
    }
    const PlanEvaluation ev = evaluate_plan(p, combined);
    EXPECT_EQ(r.objective, ev.objective);  // J of all robots' plans taken together
    EXPECT_EQ(r.tiebreak, ev.tiebreak);
  }
}

TEST(Eets, TwoRobotsPaperSettingsMatchBruteForce) {
  // The default scenario's step-0 problem, N = 3, N_omega = 3: 729 joint plans.
  const PlanningProblem p = default_problem();
  ASSERT_EQ(p.robots.size(), 2u);
  ASSERT_EQ(p.lookahead, 3);
  ASSERT_EQ(p.turn_rate_options, 3);
  const auto bf = brute_force(p);
  const PlanResult r =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  EXPECT_EQ(r.objective, bf.objective);
  EXPECT_EQ(r.robots[0].option_indices, bf.options[0]);
  EXPECT_EQ(r.robots[1].option_indices, bf.options[1]);
  EXPECT_GT(r.objective, lambda_min(Sym2::from(p.targets[0].information)) - 1e-12);
}

TEST(Eets, MirrorImageTiesGoToLexicographicallySmallestOptions) {
  // Target dead ahead on the x axis, isotropic prior: turning left or right is exactly
  // symmetric (antisymmetric options, odd sin), so J and the tie-break sum tie bit for bit.
  PlanningProblem p = one_robot_problem({0.0, 0.0, 0.0}, {{10.0, 0.0}});
  p.lookahead = 2;
  const auto bf = brute_force(p);
  ASSERT_GE(bf.ties, 2u) << "the mirror plan must tie exactly";
  const PlanResult a =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  const PlanResult b =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  EXPECT_EQ(a.robots[0].option_indices, bf.options[0]);
  EXPECT_EQ(a.robots[0].option_indices, b.robots[0].option_indices);
  // The smallest of the tied pair turns right (negative omega) first.
  EXPECT_LT(a.robots[0].controls[0], 0.0);
}

TEST(Eets, SumOfEigenvaluesBreaksTiesOnJ) {
  // Robot 2 cannot see target 1, which limits J: all of robot 2's choices tie on J and the
  // sum of lambda_min decides (robot 2 should maximise its view of target 2).
  PlanningProblem p;
  for (int i = 0; i < 2; ++i) {
    PlanningRobot r;
    r.spec.id = "r" + std::to_string(i + 1);
    r.spec.speed = 1.0;
    r.spec.max_turn_rate = 0.6;
    r.spec.sensor = {kPi, 10.0, 0.05};
    r.pose = i == 0 ? Pose{0.0, 0.0, 0.0} : Pose{0.0, 100.0, 0.0};
    p.robots.push_back(r);
  }
  p.targets = {{"t1", {200.0, 200.0}, Eigen::Matrix2d::Identity()},
               {"t2", {6.0, 101.0}, 50.0 * Eigen::Matrix2d::Identity()}};
  const auto bf = brute_force(p);
  const PlanResult r =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  EXPECT_EQ(r.objective, 1.0);  // nobody sees t1
  EXPECT_EQ(r.tiebreak, bf.tiebreak);
  EXPECT_GT(r.tiebreak, 1.0 + 50.0);  // robot 2 gained information on t2
  EXPECT_EQ(r.robots[1].option_indices, bf.options[1]);
}

TEST(Eets, NoGoZonesAreRespected) {
  std::mt19937_64 rng(23);
  int constrained = 0;
  for (int trial = 0; trial < 300; ++trial) {
    PlanningProblem p = random_problem(rng);
    p.no_go_radius = 4.0;
    const PlanResult r =
        make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      const auto set = detail::build_candidates(p, i, 1);
      bool any_feasible = false;
      bool any_infeasible = false;
      for (double c : set.clearance) (c >= 0.0 ? any_feasible : any_infeasible) = true;
      const double chosen = simulate_sequence(p, i, {r.robots[i].controls, 1}).clearance;
      if (any_feasible) {
        EXPECT_GE(chosen, 0.0) << "trial " << trial;
      }
      if (any_feasible && any_infeasible) ++constrained;
    }
  }
  EXPECT_GT(constrained, 10) << "the test must exercise zones that bind";
}

TEST(Eets, LeastViolationFallbackWhenNothingIsFeasible) {
  // Robot starts 3 m from the estimate, heading at it, with a 5 m no-go radius: every
  // sequence violates, turning hardest violates least.
  PlanningProblem p = one_robot_problem({7.0, 0.0, 0.0}, {{10.0, 0.0}});
  p.no_go_radius = 5.0;
  const auto set = detail::build_candidates(p, 0, 1);
  double best = -1e300;
  for (double c : set.clearance) {
    EXPECT_LT(c, 0.0);
    best = std::max(best, c);
  }
  const PlanResult r =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  EXPECT_EQ(simulate_sequence(p, 0, {r.robots[0].controls, 1}).clearance, best);
  const auto bf = brute_force(p);
  ASSERT_FALSE(silent(r.robots[0]));
  EXPECT_EQ(r.robots[0].option_indices, bf.options[0]);
  EXPECT_NE(r.robots[0].option_indices, (std::vector<int>{1, 1, 1}));  // not straight at it
}

TEST(Eets, ZeroInformationUsesLongerSteps) {
  // 31.5 m from the target, range 20: nothing is visible within 3 steps of 1 m, nor with
  // c = 2 or 3; with c = 4 a straight run of 12 m brings it to 19.5 m, in range.
  PlanningProblem p = one_robot_problem({-12.0, 0.0, 0.0}, {{19.5, 0.0}});
  p.max_step_multiplier = 4;
  const PlanResult r =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  EXPECT_EQ(r.robots[0].step_multiplier, 4);
  EXPECT_FALSE(r.robots[0].turned_to_nearest);
  EXPECT_EQ(r.robots[0].option_indices, (std::vector<int>{1, 1, 1}));  // straight ahead
  EXPECT_EQ(r.objective, 1.0);  // the normal-horizon objective is untouched by the rule
  // With c <= 3 nothing is reachable: turn towards the nearest target.
  p.max_step_multiplier = 3;
  p.robots[0].pose.phi = 2.0;  // facing away-ish: must turn right (negative) towards +x
  const PlanResult t =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  EXPECT_TRUE(t.robots[0].turned_to_nearest);
  EXPECT_LT(t.robots[0].controls[0], 0.0);
}

TEST(Eets, ZeroInformationRuleHoldsOthersFixed) {
  PlanningProblem p = one_robot_problem({0.0, 0.0, 0.0}, {{8.0, 2.0}});
  PlanningRobot far = p.robots[0];
  far.spec.id = "r2";
  far.pose = {-24.0, 2.0, 0.0};
  p.robots.push_back(far);
  const PlanResult r =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  EXPECT_EQ(r.robots[0].step_multiplier, 1);
  EXPECT_GT(r.robots[1].step_multiplier, 1);
  EXPECT_EQ(evaluate_plan(p, r.sequences()).objective, r.objective);
}

TEST(Eets, DeadlineReturnsBestSoFar) {
  std::mt19937_64 rng(24);
  vantage::testing::RandomProblemOptions o;
  o.max_robots = 3;
  o.max_plans = 1e6;
  PlanningProblem p = random_problem(rng, o);
  p.robots.resize(1);
  while (p.robots.size() < 3) {
    auto r = p.robots[0];
    r.spec.id = "r" + std::to_string(p.robots.size() + 1);
    r.pose.x += 3.0 * static_cast<double>(p.robots.size());
    p.robots.push_back(r);
  }
  p.lookahead = 3;
  p.turn_rate_options = 5;  // 5^9 ~ 2e6 joint plans
  const PlanResult r = make_planner(PlanningMode::centralised, PlanningMethod::eets)
                           ->plan(p, Deadline(Deadline::Clock::now()));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.robots.size(), 3u);
  EXPECT_EQ(evaluate_plan(p, r.sequences()).objective, r.objective);
}

TEST(Eets, OtherObjectivesMatchBruteForce) {
  std::mt19937_64 rng(25);
  for (ObjectiveKind kind : {ObjectiveKind::logdet, ObjectiveKind::trace_cov}) {
    for (int trial = 0; trial < 100; ++trial) {
      PlanningProblem p = random_problem(rng);
      p.objective = kind;
      const auto bf = brute_force(p);
      const PlanResult r =
          make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
      EXPECT_EQ(r.objective, bf.objective);
      for (std::size_t i = 0; i < p.robots.size(); ++i) {
        if (!silent(r.robots[i])) {
          EXPECT_EQ(r.robots[i].option_indices, bf.options[i]);
        }
      }
    }
  }
}
