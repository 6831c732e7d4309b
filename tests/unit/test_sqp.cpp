// EETS + SQP (docs/model.md §6): the continuous model's analytic Jacobian against finite
// differences, "never worse than EETS" on random problems, the default scenario, and the
// decentralised variant's objective.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "sqp.hpp"
#include "vantage/estimation/filter.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/problems/random_problems.hpp"
#include "vantage/problems/scenario_problems.hpp"

using namespace vantage;
using vantage::testing::default_problem;
using vantage::testing::random_problem;

namespace {

/// Random turn rates within each robot's bounds, one vector per robot.
std::vector<std::vector<double>> random_controls(const PlanningProblem& p, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<double>> out;
  for (const auto& r : p.robots) {
    std::vector<double> w;
    for (int s = 0; s < p.lookahead; ++s) w.push_back(u(rng) * r.spec.max_turn_rate);
    out.push_back(w);
  }
  return out;
}

struct JacobianCheck {
  int entries = 0;
  int skipped_rows = 0;  ///< bearing-angle rows straddling the wrap at +-pi (a true jump)
  double worst = 0.0;    ///< worst |analytic - fd| / tolerance
};

/// Compares every row of the analytic Jacobian at `x` with central differences.
void check_jacobian(const PlanningProblem& p, const detail::SqpModel& model,
                    const std::vector<double>& x0, JacobianCheck& out, const std::string& where) {
  const std::size_t n = model.dimension();
  const std::size_t c = model.constraint_count();
  // Row layout (common/planning/src/sqp.hpp): 2 per target, then one per (robot, substep, target)
  // when there are no-go zones, then per seed bearing: range and, unless every fov is a full
  // circle, the two field-of-view rows.
  const bool angle_limited =
      std::all_of(p.robots.begin(), p.robots.end(),
                  [](const PlanningRobot& r) { return r.spec.sensor.fov < kTwoPi; });
  const std::size_t m = p.targets.size();
  const std::size_t no_go =
      p.no_go_radius > 0.0
          ? p.robots.size() * static_cast<std::size_t>(p.lookahead * p.substeps) * m
          : 0;
  const std::size_t per_bearing = angle_limited ? 3 : 1;
  ASSERT_EQ(c, 2 * m + no_go + model.bearings().size() * per_bearing) << where;
  const auto angle_row = [&](std::size_t row) {
    return angle_limited && row >= 2 * m + no_go && (row - 2 * m - no_go) % 3 != 0;
  };
  std::vector<double> values(c), jac(c * n), plus(c), minus(c);
  model.constraints(x0.data(), values.data(), jac.data());
  // Analytic values must not depend on whether the Jacobian is requested.
  std::vector<double> values_only(c);
  model.constraints(x0.data(), values_only.data(), nullptr);
  for (std::size_t i = 0; i < c; ++i) ASSERT_EQ(values[i], values_only[i]) << where << " row " << i;

  // Central differences with h = 1e-6 (the reference step), and 1e-5, 1e-4 as fall-backs:
  // where a row is near zero by cancellation (the determinant row of the binding target at
  // t = lambda_min), the round-off of the h = 1e-6 quotient is eps * (size of the terms) / h,
  // far above 1e-5 relative. A wrong derivative matches at no step.
  constexpr std::array<double, 3> kSteps{1e-6, 1e-5, 1e-4};
  std::vector<std::vector<std::vector<double>>> fd(
      kSteps.size(), std::vector<std::vector<double>>(n, std::vector<double>(c)));
  std::vector<std::vector<std::vector<double>>> fmax = fd;
  for (std::size_t k = 0; k < kSteps.size(); ++k) {
    for (std::size_t v = 0; v < n; ++v) {
      const double h = kSteps[k] * std::max(1.0, std::fabs(x0[v]));
      std::vector<double> xp = x0, xm = x0;
      xp[v] += h;
      xm[v] -= h;
      model.constraints(xp.data(), plus.data(), nullptr);
      model.constraints(xm.data(), minus.data(), nullptr);
      for (std::size_t i = 0; i < c; ++i) {
        fd[k][v][i] = (plus[i] - minus[i]) / (xp[v] - xm[v]);
        fmax[k][v][i] = std::max({std::fabs(plus[i]), std::fabs(minus[i]), std::fabs(values[i])});
      }
    }
  }
  for (std::size_t i = 0; i < c; ++i) {
    // A bearing-angle row jumps by 2 pi when the bearing crosses +-pi: no derivative there.
    bool jump = false;
    if (angle_row(i))
      for (std::size_t v = 0; v < n; ++v)
        for (std::size_t k = 0; k < kSteps.size(); ++k)
          if (std::fabs(fd[k][v][i]) * 2.0 * kSteps[k] > 1.0) jump = true;
    if (jump) {
      ++out.skipped_rows;
      continue;
    }
    for (std::size_t v = 0; v < n; ++v) {
      const double a = jac[i * n + v];
      double best_ratio = std::numeric_limits<double>::infinity();
      std::size_t best_k = 0;
      for (std::size_t k = 0; k < kSteps.size(); ++k) {
        const double f = fd[k][v][i];
        // Relative 1e-5, plus the round-off of the difference quotient of the value itself
        // (~eps |c| / h), allowed 5x.
        const double tol =
            1e-5 * std::max(std::fabs(a), std::fabs(f)) + 1e-15 * fmax[k][v][i] / kSteps[k] + 1e-12;
        if (std::fabs(a - f) / tol < best_ratio) {
          best_ratio = std::fabs(a - f) / tol;
          best_k = k;
        }
      }
      out.worst = std::max(out.worst, best_ratio);
      ++out.entries;
      EXPECT_LE(best_ratio, 1.0) << where << " row " << i << " of " << c << " var " << v << " of "
                                 << n << ": analytic " << a << " fd(h=1e-6) " << fd[0][v][i]
                                 << " best fd " << fd[best_k][v][i];
    }
  }
}

}  // namespace

TEST(SqpModel, AnalyticJacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(31);
  JacobianCheck check;
  int with_bearings = 0, with_no_go = 0, full_circle = 0;
  for (int trial = 0; trial < 200; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 3;
    o.max_targets = 3;
    o.max_plans = 1e9;  // no brute force here: any size
    PlanningProblem p = random_problem(rng, o);
    if (trial % 5 == 0) {  // also exercise the branch without angle constraints (fov = 2 pi)
      for (auto& r : p.robots) r.spec.sensor.fov = kTwoPi;
      ++full_circle;
    }
    if (trial % 7 == 0) p.no_go_radius = 0.0;  // and the one without no-go rows
    // Seed: the EETS plan (the planner's case) or random turn rates (more bearing sets).
    std::vector<std::vector<double>> seed;
    if (trial % 2 == 0) {
      const PlanResult r =
          make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
      ASSERT_TRUE(r.ok()) << r.message;
      for (const auto& rp : r.robots) seed.push_back(rp.controls);
    } else {
      seed = random_controls(p, rng);
    }
    const detail::SqpModel model(p, seed);
    ASSERT_EQ(model.dimension(), p.robots.size() * static_cast<std::size_t>(p.lookahead) + 1);
    if (!model.bearings().empty()) ++with_bearings;
    if (p.no_go_radius > 0.0) ++with_no_go;
    for (int point = 0; point < 4; ++point) {
      // Points anywhere within the bounds; point 0 is the seed itself.
      const auto w = point == 0 ? seed : random_controls(p, rng);
      std::vector<double> x;
      for (const auto& rw : w) x.insert(x.end(), rw.begin(), rw.end());
      const double j0 = model.model_objective(x.data());
      std::uniform_real_distribution<double> t_dist(-1.0, 1.0);
      x.push_back(point == 0 ? j0 : j0 * (1.0 + t_dist(rng)) + t_dist(rng));
      check_jacobian(p, model, x, check,
                     "trial " + std::to_string(trial) + " point " + std::to_string(point));
    }
  }
  EXPECT_GT(with_bearings, 100) << "the visibility and information rows must be exercised";
  EXPECT_GT(with_no_go, 100);
  EXPECT_GT(full_circle, 10);
  EXPECT_GT(check.entries, 10000);
  EXPECT_LT(check.skipped_rows, check.entries / 100);
  RecordProperty("jacobian_entries", check.entries);
  RecordProperty("skipped_rows", check.skipped_rows);
}

TEST(SqpModel, ConstraintsAtTheSeedDescribeTheSeed) {
  // At the seed with t = model objective, the lambda_min rows are <= 0 (tight for the
  // worst target) and every visibility row holds.
  std::mt19937_64 rng(32);
  for (int trial = 0; trial < 100; ++trial) {
    const PlanningProblem p = random_problem(rng);
    const PlanResult r =
        make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
    std::vector<std::vector<double>> seed;
    std::vector<double> x;
    for (const auto& rp : r.robots) {
      seed.push_back(rp.controls);
      x.insert(x.end(), rp.controls.begin(), rp.controls.end());
    }
    const detail::SqpModel model(p, seed);
    x.push_back(model.model_objective(x.data()) / model.information_scale());  // u = t / s
    std::vector<double> values(model.constraint_count());
    model.constraints(x.data(), values.data(), nullptr);
    const std::size_t m = p.targets.size();
    for (std::size_t j = 0; j < m; ++j) {
      EXPECT_LE(values[2 * j], 1e-9 * (1.0 + std::fabs(x.back()))) << "trial " << trial;
      EXPECT_LE(values[2 * j + 1], 1e-9 * (1.0 + x.back() * x.back())) << "trial " << trial;
    }
    // The visibility rows are the last ones: each seed bearing is visible at the seed.
    const std::size_t per = 3;  // random problems have fov < 2 pi
    const std::size_t first = model.constraint_count() - model.bearings().size() * per;
    for (std::size_t i = first; i < model.constraint_count(); ++i)
      EXPECT_LE(values[i], 0.0) << "trial " << trial;
    // Model objective = true objective at the seed (a silent robot's sequence adds nothing
    // on the normal horizon, in the model as in truth).
    EXPECT_NEAR(model.model_objective(x.data()), r.objective,
                1e-9 * (1.0 + std::fabs(r.objective)));
  }
}

TEST(EetsSqp, NeverBelowEetsOnRandomProblems) {
  std::mt19937_64 rng(33);
  const auto eets = make_planner(PlanningMode::centralised, PlanningMethod::eets);
  const auto sqp = make_planner(PlanningMode::centralised, PlanningMethod::eets_sqp);
  int refined = 0, kept = 0;
  for (int trial = 0; trial < 300; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 2;
    o.max_targets = 3;
    o.max_lookahead = 3;
    o.max_plans = 1e5;
    const PlanningProblem p = random_problem(rng, o);
    const PlanResult e = eets->plan(p, Deadline::none());
    const PlanResult s = sqp->plan(p, Deadline::none());
    ASSERT_EQ(e.status, PlanStatus::optimal) << e.message;
    ASSERT_TRUE(s.status == PlanStatus::refined || s.status == PlanStatus::seed_kept)
        << "trial " << trial << ": " << to_string(s.status) << " " << s.message;
    EXPECT_GE(s.objective, e.objective) << "trial " << trial;  // exact: never worse
    ASSERT_EQ(s.robots.size(), p.robots.size());
    const PlanEvaluation ev = evaluate_plan(p, s.sequences());
    EXPECT_EQ(ev.objective, s.objective) << "trial " << trial;
    EXPECT_EQ(ev.tiebreak, s.tiebreak) << "trial " << trial;
    const bool eets_feasible = evaluate_plan(p, e.sequences()).feasible();
    if (eets_feasible) {
      EXPECT_TRUE(ev.feasible()) << "trial " << trial;
    }
    if (s.status == PlanStatus::refined) {
      ++refined;
      EXPECT_GT(s.objective, e.objective)
          << "trial " << trial << ": refined must be strictly better";
      EXPECT_TRUE(ev.feasible()) << "trial " << trial;
      for (std::size_t i = 0; i < p.robots.size(); ++i) {
        const double lim = p.robots[i].spec.max_turn_rate;
        ASSERT_EQ(s.robots[i].controls.size(), static_cast<std::size_t>(p.lookahead));
        for (double w : s.robots[i].controls) {
          EXPECT_GE(w, -lim) << "trial " << trial;
          EXPECT_LE(w, lim) << "trial " << trial;
        }
        EXPECT_EQ(s.robots[i].step_multiplier, 1);
      }
    } else {
      ++kept;
      EXPECT_EQ(s.objective, e.objective) << "trial " << trial;
      for (std::size_t i = 0; i < p.robots.size(); ++i)
        EXPECT_EQ(s.robots[i].controls, e.robots[i].controls)
            << "trial " << trial << ": the seed is kept as is";
      EXPECT_FALSE(s.message.empty());
    }
    EXPECT_GE(s.evaluations, e.evaluations);
  }
  // Both outcomes must occur for the test to mean anything.
  EXPECT_GT(refined, 30);
  EXPECT_GT(kept, 10);
  RecordProperty("refined", refined);
  RecordProperty("seed_kept", kept);
}

namespace {

/// `p` with sigma -> c sigma and I_0 -> I_0 / c^2 (docs/model.md §6, "Units"): every
/// information matrix of the problem scales by 1/c^2.
PlanningProblem rescaled(PlanningProblem p, double c) {
  for (auto& r : p.robots) r.spec.sensor.bearing_sigma *= c;
  for (auto& t : p.targets) {
    t.information /= c * c;
    t.information(1, 0) = t.information(0, 1);
  }
  return p;
}

/// How the EETS + SQP plans of random problems compare with those of the same problems
/// transformed.
struct ScaleComparison {
  int problems = 0, refined = 0;
  int differ = 0;  ///< plans that differ beyond rounding: another status, a turn rate by more
                   ///< than 1e-6 omega_max or J by more than 1e-9 (relative)
  int bitwise_differ = 0;  ///< plans that differ at all
};

/// Plans `problems` random problems as they are and transformed by `transform(p, rng)`,
/// which returns the transformed problem and c (its J is the original's / c^2), and compares.
/// EETS must be unchanged in every case (it compares information only with information).
template <class Transform>
ScaleComparison compare_scales(std::uint64_t seed, int problems, Transform transform) {
  std::mt19937_64 rng(seed);
  const auto eets = make_planner(PlanningMode::centralised, PlanningMethod::eets);
  const auto sqp = make_planner(PlanningMode::centralised, PlanningMethod::eets_sqp);
  ScaleComparison out;
  for (int trial = 0; trial < problems; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 2;
    o.max_targets = 3;
    o.max_plans = 1e5;
    const PlanningProblem p = random_problem(rng, o);
    const auto [q, c] = transform(p, rng);
    const std::string where = "trial " + std::to_string(trial) + ", c = " + std::to_string(c);
    const PlanResult e1 = eets->plan(p, Deadline::none()), ec = eets->plan(q, Deadline::none());
    for (std::size_t i = 0; i < p.robots.size(); ++i)
      EXPECT_EQ(e1.robots[i].controls, ec.robots[i].controls) << where;
    const PlanResult s1 = sqp->plan(p, Deadline::none()), sc = sqp->plan(q, Deadline::none());
    ++out.problems;
    out.refined += s1.status == PlanStatus::refined ? 1 : 0;
    bool beyond = s1.status != sc.status, any = beyond;
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      const auto &w1 = s1.robots[i].controls, &wc = sc.robots[i].controls;
      any = any || w1 != wc;
      for (std::size_t k = 0; k < std::min(w1.size(), wc.size()); ++k)
        beyond = beyond || std::fabs(w1[k] - wc[k]) > 1e-6 * p.robots[i].spec.max_turn_rate;
    }
    any = any || c * c * sc.objective != s1.objective;
    beyond = beyond || std::fabs(c * c * sc.objective / s1.objective - 1.0) > 1e-9;
    out.differ += beyond ? 1 : 0;
    out.bitwise_differ += any ? 1 : 0;
  }
  return out;
}

/// sigma -> c sigma and I_0 -> I_0 / c^2 with c drawn by `draw_c`.
template <class DrawC>
auto rescaling(DrawC draw_c) {
  return [draw_c](const PlanningProblem& p, std::mt19937_64& rng) {
    const double c = draw_c(rng);
    return std::pair{rescaled(p, c), c};
  };
}

double power_of_two(std::mt19937_64& rng) {
  const int k = static_cast<int>(rng() % 12) - 6;  // 2^-6 .. 2^6 without 2^0
  return std::ldexp(1.0, k >= 0 ? k + 1 : k);
}

double log_uniform(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> log_c(std::log(0.05), std::log(20.0));
  return std::exp(log_c(rng));
}

}  // namespace

// Issue 21: SQP's rows and tolerances are relative to the problem's scale, so rescaling the
// units of the information leaves its plan as it was (docs/model.md §6, "Units"). By a power
// of two every operation scales exactly: every plan must be identical bit for bit (with the
// absolute tolerances of before, most refined plans changed).
TEST(SqpScale, PowerOfTwoRescalingLeavesEveryPlanIdentical) {
  const ScaleComparison r = compare_scales(41, 200, rescaling(power_of_two));
  EXPECT_EQ(r.bitwise_differ, 0);
  EXPECT_GT(r.refined, 30) << "SQP must refine some plans for the test to mean anything";
  RecordProperty("refined", r.refined);
}

// Any other factor rounds the rescaled problem's sigma and priors, and SLSQP, like any
// iterative solver, can turn a rounding difference into another iterate path. Rescaling must
// then change no more plans than a rounding of the input does: sigma and I_0 changed by one
// ulp, on the same problems.
TEST(SqpScale, AnyRescalingChangesNoMoreThanRounding) {
  const ScaleComparison scaled = compare_scales(42, 200, rescaling(log_uniform));
  const ScaleComparison rounded =
      compare_scales(42, 200, [](const PlanningProblem& p, std::mt19937_64& rng) {
        (void)log_uniform(rng);  // the same problems as above
        PlanningProblem q = p;
        for (auto& robot : q.robots)
          robot.spec.sensor.bearing_sigma = std::nextafter(robot.spec.sensor.bearing_sigma, 1.0);
        for (auto& t : q.targets) {
          t.information(0, 0) = std::nextafter(t.information(0, 0), 0.0);
          t.information(1, 1) = std::nextafter(t.information(1, 1), 0.0);
        }
        return std::pair{q, 1.0};
      });
  EXPECT_GT(scaled.refined, 30);
  EXPECT_LE(scaled.differ, rounded.differ + 2)
      << "rescaled: " << scaled.differ << " plans beyond rounding, one ulp: " << rounded.differ;
  EXPECT_LE(scaled.differ, scaled.problems / 20);
  RecordProperty("refined", scaled.refined);
  RecordProperty("differ_rescaled", scaled.differ);
  RecordProperty("differ_one_ulp", rounded.differ);
  std::printf("rescaled: %d of %d differ beyond rounding (%d at all); one ulp: %d (%d)\n",
              scaled.differ, scaled.problems, scaled.bitwise_differ, rounded.differ,
              rounded.bitwise_differ);
}

TEST(EetsSqp, RefinesTheDefaultScenarioAtStepZero) {
  const PlanningProblem p = default_problem();
  ASSERT_EQ(p.robots.size(), 2u);
  ASSERT_EQ(p.targets.size(), 2u);
  ASSERT_EQ(p.lookahead, 3);
  ASSERT_EQ(p.turn_rate_options, 3);
  const PlanResult e =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  const PlanResult s =
      make_planner(PlanningMode::centralised, PlanningMethod::eets_sqp)->plan(p, Deadline::none());
  ASSERT_EQ(e.status, PlanStatus::optimal);
  EXPECT_EQ(s.status, PlanStatus::refined) << s.message;
  EXPECT_GT(s.objective, e.objective);
  const PlanEvaluation ev = evaluate_plan(p, s.sequences());
  EXPECT_EQ(ev.objective, s.objective);
  EXPECT_TRUE(ev.feasible());
  RecordProperty("eets_objective", std::to_string(e.objective));
  RecordProperty("sqp_objective", std::to_string(s.objective));
}

TEST(EetsSqp, DecentralisedObjectiveIsJOfAllPlansTogether) {
  std::mt19937_64 rng(34);
  const auto planner = make_planner(PlanningMode::decentralised, PlanningMethod::eets_sqp);
  int refined = 0;
  for (int trial = 0; trial < 150; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 3;
    o.max_targets = 3;
    o.max_plans = 1e9;  // each robot plans alone: K^N sequences each
    const PlanningProblem p = random_problem(rng, o);
    const PlanResult r = planner->plan(p, Deadline::none());
    ASSERT_TRUE(r.status == PlanStatus::refined || r.status == PlanStatus::seed_kept)
        << to_string(r.status);
    ASSERT_EQ(r.robots.size(), p.robots.size());
    const PlanEvaluation ev = evaluate_plan(p, r.sequences());
    EXPECT_EQ(r.objective, ev.objective) << "trial " << trial;
    EXPECT_EQ(r.tiebreak, ev.tiebreak) << "trial " << trial;
    // Every robot's own plan is at least as good for itself as its own EETS plan.
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      PlanningProblem alone = p;
      alone.robots = {p.robots[i]};
      const PlanResult own_eets = make_planner(PlanningMode::centralised, PlanningMethod::eets)
                                      ->plan(alone, Deadline::none());
      const double own = evaluate_plan(alone, {{r.robots[i].controls, 1}}).objective;
      EXPECT_GE(own, own_eets.objective) << "trial " << trial << " robot " << i;
      if (r.robots[i].option_indices.front() == -1) ++refined;
    }
  }
  EXPECT_GT(refined, 20);
}

TEST(EetsSqp, DecentralisedDefaultScenario) {
  const PlanningProblem p = default_problem();
  const PlanResult r = make_planner(PlanningMode::decentralised, PlanningMethod::eets_sqp)
                           ->plan(p, Deadline::none());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.objective, evaluate_plan(p, r.sequences()).objective);
  const PlanResult e =
      make_planner(PlanningMode::decentralised, PlanningMethod::eets)->plan(p, Deadline::none());
  EXPECT_EQ(e.objective, evaluate_plan(p, e.sequences()).objective);
}

TEST(EetsSqp, RefinesOnlyTheObjectivesItSupports) {
  int supported = 0, unsupported = 0;
  for (const ObjectiveTraits& row : kObjectives) {
    PlanningProblem p = default_problem();
    p.objective = row.kind;
    const PlanResult e =
        make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
    const PlanResult s = make_planner(PlanningMode::centralised, PlanningMethod::eets_sqp)
                             ->plan(p, Deadline::none());
    ASSERT_EQ(e.status, PlanStatus::optimal) << row.name;
    if (row.sqp_supported) {
      ++supported;
      EXPECT_EQ(s.status, PlanStatus::refined) << row.name << ": " << s.message;
      EXPECT_GT(s.objective, e.objective) << row.name;
    } else {
      ++unsupported;
      EXPECT_EQ(s.status, PlanStatus::seed_kept) << row.name;
      EXPECT_NE(s.message.find("min_eig only"), std::string::npos) << row.name << ": " << s.message;
      EXPECT_EQ(s.objective, e.objective) << row.name;
      ASSERT_EQ(s.robots.size(), e.robots.size());
      for (std::size_t i = 0; i < s.robots.size(); ++i)
        EXPECT_EQ(s.robots[i].controls, e.robots[i].controls) << row.name;
    }
  }
  EXPECT_GE(supported, 1);
  EXPECT_GE(unsupported, 1);
}
