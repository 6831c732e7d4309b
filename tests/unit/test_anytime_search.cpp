// The anytime and parallel exact search (docs/model.md §6):
//  - a search stopped by the node budget (deterministic) or a deadline returns a real plan
//    and a proven bound: bound >= the exact optimum (reference_search) >= objective;
//  - the warm start: a stopped search is never worse than the warm plan, and a complete
//    search returns the same plan bit for bit with or without it, exact ties included;
//  - threads: 1, 2 and 4 threads return the same plan bit for bit, exact ties included.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "vantage/model/motion.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/planning/reference_search.hpp"
#include "vantage/problems/random_problems.hpp"

using namespace vantage;
using vantage::testing::random_plan;
using vantage::testing::random_problem;

namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

ObjectiveKind objective_of(int trial) {
  return trial % 5 == 3   ? ObjectiveKind::logdet
         : trial % 5 == 4 ? ObjectiveKind::trace_cov
                          : ObjectiveKind::min_eig;
}

PlanResult plan_with(const PlanningProblem& p, const PlanningOptions& options,
                     const Deadline& deadline = Deadline::none()) {
  return make_planner(PlanningMode::centralised, PlanningMethod::eets, options)->plan(p, deadline);
}

PlanResult plan_with_budget(const PlanningProblem& p, std::uint64_t budget) {
  PlanningOptions options;
  options.node_budget = budget;
  return plan_with(p, options);
}

/// The same plan bit for bit: every robot's turn rates, options and multiplier, J and the
/// tie-break sum.
void expect_same_plan(const PlanResult& a, const PlanResult& b, const std::string& where) {
  EXPECT_EQ(a.status, b.status) << where;
  EXPECT_EQ(bits(a.objective), bits(b.objective))
      << where << ": " << a.objective << " vs " << b.objective;
  EXPECT_EQ(bits(a.tiebreak), bits(b.tiebreak)) << where;
  EXPECT_EQ(bits(a.bound), bits(b.bound)) << where;
  ASSERT_EQ(a.robots.size(), b.robots.size()) << where;
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].option_indices, b.robots[i].option_indices) << where << " robot " << i;
    EXPECT_EQ(a.robots[i].controls, b.robots[i].controls) << where << " robot " << i;
    EXPECT_EQ(a.robots[i].step_multiplier, b.robots[i].step_multiplier) << where << " robot " << i;
  }
}

/// Random problems small enough for the naive reference search: up to 3 robots and targets.
vantage::testing::RandomProblemOptions up_to_three_robots() {
  vantage::testing::RandomProblemOptions o;
  o.max_robots = 3;
  o.max_targets = 3;
  o.max_plans = 5000;
  return o;
}

/// Robots on the x axis heading along it, targets on it, isotropic priors: left and right
/// turns tie exactly in J and the tie-break sum, so the lexicographic rule decides.
PlanningProblem symmetric_problem(int variant) {
  PlanningProblem p;
  p.lookahead = 2 + variant % 2;
  p.turn_rate_options = 3;
  p.substeps = 1 + variant % 4;
  const int n = 2 + variant % 3;
  if (std::pow(p.turn_rate_options, p.lookahead * n) > 2e4) p.lookahead = 2;
  for (int i = 0; i < n; ++i) {
    PlanningRobot r;
    r.spec.id = "r" + std::to_string(i);
    r.spec.speed = 1.0;
    r.spec.max_turn_rate = 0.6;
    r.spec.sensor = {variant % 2 == 0 ? kPi : 0.5 * kPi, 20.0, 0.05};
    r.pose = {-5.0 * i, 0.0, 0.0};
    p.robots.push_back(r);
  }
  p.targets.push_back({"t1", {10.0, 0.0}, Eigen::Matrix2d::Identity()});
  if (variant % 2 == 1)
    p.targets.push_back({"t2", {-30.0, 0.0}, 2.0 * Eigen::Matrix2d::Identity()});
  return p;
}

TEST(AnytimeSearch, StoppedSearchBoundsTheExactOptimum) {
  std::mt19937_64 rng(1001);
  const vantage::testing::RandomProblemOptions o = up_to_three_robots();
  int stopped = 0, loose = 0;
  for (int trial = 0; trial < 150; ++trial) {
    PlanningProblem p = random_problem(rng, o);
    p.objective = objective_of(trial);
    const ReferenceResult exact = reference_search(p);
    for (const std::uint64_t budget : {1u, 2u, 7u, 40u, 300u, 2000u}) {
      const std::string where =
          "trial " + std::to_string(trial) + " budget " + std::to_string(budget);
      const PlanResult r = plan_with_budget(p, budget);
      ASSERT_TRUE(r.ok()) << where << ": " << r.message;
      EXPECT_GE(r.bound, exact.objective) << where;
      EXPECT_GE(exact.objective, r.objective) << where;
      // The plan is a real one: its controls achieve its objective.
      EXPECT_EQ(bits(evaluate_plan(p, r.sequences()).objective), bits(r.objective)) << where;
      if (r.status == PlanStatus::optimal) {
        EXPECT_EQ(bits(r.bound), bits(r.objective)) << where;
        EXPECT_EQ(bits(r.objective), bits(exact.objective)) << where;
      } else {
        ASSERT_EQ(r.status, PlanStatus::stopped) << where;
        EXPECT_EQ(std::string(to_string(r.status)), "stopped");
        EXPECT_NE(r.message.find("node budget"), std::string::npos) << r.message;
        ++stopped;
        if (r.gap() > 0.0) ++loose;
      }
    }
  }
  EXPECT_GT(stopped, 100) << "the budgets must really stop searches";
  EXPECT_GT(loose, 20) << "some stopped searches must report a positive gap";
}

TEST(AnytimeSearch, NodeBudgetStopIsDeterministic) {
  std::mt19937_64 rng(1002);
  const vantage::testing::RandomProblemOptions o = up_to_three_robots();
  for (int trial = 0; trial < 40; ++trial) {
    const PlanningProblem p = random_problem(rng, o);
    const PlanResult a = plan_with_budget(p, 25);
    const PlanResult b = plan_with_budget(p, 25);
    expect_same_plan(a, b, "trial " + std::to_string(trial));
    EXPECT_EQ(a.evaluations, b.evaluations);
  }
}

TEST(AnytimeSearch, StoppedSearchIsNeverWorseThanTheWarmStart) {
  std::mt19937_64 rng(1003);
  const vantage::testing::RandomProblemOptions o = up_to_three_robots();
  int used = 0;
  for (int trial = 0; trial < 150; ++trial) {
    PlanningProblem p = random_problem(rng, o);
    p.objective = objective_of(trial);
    p.warm_start = random_plan(p, rng);
    const PlanEvaluation warm = evaluate_plan(p, p.warm_start);
    if (!warm.feasible()) continue;  // not an allowed plan: the search starts cold
    ++used;
    for (const std::uint64_t budget : {1u, 5u, 50u}) {
      const PlanResult r = plan_with_budget(p, budget);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_GE(r.objective, warm.objective) << "trial " << trial << " budget " << budget;
      EXPECT_GE(r.bound, r.objective);
    }
  }
  EXPECT_GT(used, 50);
}

TEST(AnytimeSearch, WarmStartChangesNoCompleteResult) {
  std::mt19937_64 rng(1004);
  const vantage::testing::RandomProblemOptions o = up_to_three_robots();
  for (int trial = 0; trial < 200; ++trial) {
    PlanningProblem p = trial < 24 ? symmetric_problem(trial) : random_problem(rng, o);
    if (trial >= 24) p.objective = objective_of(trial);
    const PlanResult cold = plan_with(p, {});
    // Warm starts: random plans (often tying with the optimum in the symmetric layouts) and
    // the optimum's mirror image, which ties exactly there.
    for (int warm = 0; warm < 3; ++warm) {
      PlanningProblem w = p;
      w.warm_start = random_plan(p, rng);
      if (warm == 2)
        for (auto& s : w.warm_start)
          for (double& omega : s.controls) omega = -omega;
      expect_same_plan(plan_with(w, {}), cold,
                       "trial " + std::to_string(trial) + " warm " + std::to_string(warm));
    }
  }
}

TEST(ParallelSearch, ThreadsReturnTheSamePlanBitForBit) {
  std::mt19937_64 rng(1005);
  vantage::testing::RandomProblemOptions o;
  o.max_robots = 4;
  o.max_targets = 4;
  o.max_lookahead = 3;
  o.max_turn_rate_options = 5;
  o.max_plans = 2e6;
  for (int trial = 0; trial < 160; ++trial) {
    PlanningProblem p = trial < 24 ? symmetric_problem(trial) : random_problem(rng, o);
    if (trial >= 24) p.objective = objective_of(trial);
    if (trial % 4 == 1) p.warm_start = random_plan(p, rng);
    const PlanResult one = plan_with(p, {});
    ASSERT_EQ(one.status, PlanStatus::optimal) << one.message;
    for (const int threads : {2, 4}) {
      PlanningOptions options;
      options.threads = threads;
      options.work_before_threads = trial % 2 == 0 ? 0 : 64;  // parallel from the start, or soon
      expect_same_plan(plan_with(p, options), one,
                       "trial " + std::to_string(trial) + " threads " + std::to_string(threads));
    }
  }
}

TEST(ParallelSearch, StoppedParallelSearchBoundsTheExactOptimum) {
  std::mt19937_64 rng(1006);
  const vantage::testing::RandomProblemOptions o = up_to_three_robots();
  for (int trial = 0; trial < 80; ++trial) {
    PlanningProblem p = random_problem(rng, o);
    p.objective = objective_of(trial);
    const ReferenceResult exact = reference_search(p);
    for (const std::uint64_t budget : {1u, 20u, 500u}) {
      PlanningOptions options;
      options.threads = 2;
      options.work_before_threads = trial % 2 == 0 ? 0 : 8;
      options.node_budget = budget;
      const PlanResult r = plan_with(p, options);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_GE(r.bound, exact.objective) << "trial " << trial;
      EXPECT_GE(exact.objective, r.objective) << "trial " << trial;
      if (r.status == PlanStatus::optimal) {
        EXPECT_EQ(bits(r.bound), bits(r.objective));
      }
    }
  }
}

TEST(AnytimeSearch, ExpiredDeadlineStopsAtTheFirstCheck) {
  // Far too large to finish: 4 robots, 5 options, N = 3 (5^12 joint plans). An expired
  // deadline stops the search at its first look at the clock (after 1024 nodes and leaves).
  std::mt19937_64 rng(1007);
  vantage::testing::RandomProblemOptions o;
  o.max_robots = 1;
  o.max_targets = 3;
  PlanningProblem p = random_problem(rng, o);
  p.turn_rate_options = 5;
  p.lookahead = 3;
  for (int i = 1; i < 4; ++i) {
    PlanningRobot r = p.robots[0];
    r.spec.id = "r" + std::to_string(i + 1);
    r.pose.x += 3.0 * i;
    p.robots.push_back(r);
  }
  for (const int threads : {1, 2, 3}) {
    PlanningOptions options;
    options.threads = std::min(threads, 2);
    if (threads == 2) options.work_before_threads = 0;  // 3: the default, alone at first
    const PlanResult r = plan_with(p, options, Deadline::in(std::chrono::nanoseconds(0)));
    ASSERT_EQ(r.status, PlanStatus::stopped) << r.message;
    EXPECT_NE(r.message.find("deadline"), std::string::npos) << r.message;
    EXPECT_LE(r.evaluations, 2048u);
    EXPECT_GT(r.gap(), 0.0) << "stopped after a few hundred of 5^12 plans: nothing is proven";
  }
}

TEST(PlanningOptions, ValidateNamesTheBrokenConstraint) {
  PlanningOptions options;
  EXPECT_TRUE(options.validate().ok());
  options.threads = 0;
  EXPECT_NE(options.validate().message().find("threads must be 1..256, got 0"), std::string::npos)
      << options.validate().message();
  EXPECT_THROW((void)make_planner(PlanningMode::centralised, PlanningMethod::eets, options),
               std::invalid_argument);
}

TEST(WarmStart, ShiftedByOneStepHoldsTheLastTurnRate) {
  EXPECT_EQ(warm_start_one_step_later({{0.1, 0.2, 0.3}, 1}, 3).controls,
            (std::vector<double>{0.2, 0.3, 0.3}));
  // Each turn rate of a zero-information plan spans c planning steps.
  EXPECT_EQ(warm_start_one_step_later({{0.1, 0.2, 0.3}, 2}, 3).controls,
            (std::vector<double>{0.1, 0.2, 0.2}));
  EXPECT_TRUE(warm_start_one_step_later({{}, 1}, 3).controls.empty());
}

TEST(WarmStart, ProblemValidateChecksItsShape) {
  std::mt19937_64 rng(1008);
  PlanningProblem p = random_problem(rng);
  p.warm_start = {TurnRatePlan{{0.0}, 1}};
  p.warm_start.resize(p.robots.size() + 1);
  EXPECT_NE(p.validate().message().find("warm_start must be empty or have one sequence per robot"),
            std::string::npos)
      << p.validate().message();
  p.warm_start.assign(
      p.robots.size(),
      TurnRatePlan{std::vector<double>(static_cast<std::size_t>(p.lookahead) + 1), 1});
  EXPECT_NE(p.validate().message().find("must have lookahead"), std::string::npos)
      << p.validate().message();
  const PlanResult r =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  EXPECT_EQ(r.status, PlanStatus::invalid_problem);
}

}  // namespace
