// The trial generator of `vantage compare`, the scenario writer, the statistics, and the exact
// one-shot properties on generated trials (docs/results.md).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario_equality.hpp"
#include "vantage/analysis/statistics.hpp"
#include "vantage/analysis/trials.hpp"
#include "vantage/estimation/filter.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/io/scenario_writer.hpp"
#include "vantage/planning/planner.hpp"

namespace {

using namespace vantage;

Eigen::Vector2d eigenvalues(const Eigen::Matrix2d& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(m).eigenvalues();
}

using vantage::test::expect_same_scenario;

// ------------------------------------------------------------------------------ generator

TEST(TrialGenerator, IsAPureFunctionOfOptionsSeedAndIndex) {
  const TrialOptions options;
  // Trial 5 drawn first, or after others, or again: the same file text.
  const std::string first = format_scenario_yaml(generate_trial(options, 42, 5).value());
  for (int i = 0; i < 5; ++i) (void)generate_trial(options, 42, i).value();
  EXPECT_EQ(format_scenario_yaml(generate_trial(options, 42, 5).value()), first);
  EXPECT_NE(format_scenario_yaml(generate_trial(options, 43, 5).value()), first);
  EXPECT_NE(format_scenario_yaml(generate_trial(options, 42, 6).value()), first);
}

TEST(TrialGenerator, TheTwoLayoutsShareTargetsPriorsAndNoise) {
  TrialOptions spread, together;
  together.layout = StartLayout::together;
  for (int i = 0; i < 20; ++i) {
    const Scenario a = generate_trial(spread, 3, i).value(),
                   b = generate_trial(together, 3, i).value();
    EXPECT_EQ(a.seed, b.seed);
    ASSERT_EQ(a.targets.size(), b.targets.size());
    for (std::size_t j = 0; j < a.targets.size(); ++j) {
      EXPECT_EQ(a.targets[j].position, b.targets[j].position);
      EXPECT_EQ(a.targets[j].estimate, b.targets[j].estimate);
      EXPECT_EQ(a.targets[j].information, b.targets[j].information);
    }
    EXPECT_EQ(a.robots.front().pose, b.robots.front().pose)
        << "robot 1 is placed the same way in both layouts";
  }
}

TEST(TrialGenerator, DrawsWithinTheDocumentedRanges) {
  for (const StartLayout layout : {StartLayout::spread, StartLayout::together}) {
    TrialOptions o = heterogeneous(TrialOptions{});
    o.robots = 3;
    o.targets = 4;
    o.layout = layout;
    for (int i = 0; i < 50; ++i) {
      const Scenario s = generate_trial(o, 11, i).value();
      EXPECT_TRUE(validate_scenario(s).ok()) << validate_scenario(s).message();
      EXPECT_EQ(s.name, "trial-" + trial_number(i));
      EXPECT_EQ(s.steps, o.steps);
      EXPECT_EQ(s.planner.lookahead, 3);
      EXPECT_EQ(s.planner.turn_rate_options, 3);
      EXPECT_EQ(s.no_go_radius, 2.0);
      ASSERT_EQ(s.robots.size(), 3u);
      ASSERT_EQ(s.targets.size(), 4u);
      for (std::size_t j = 0; j < s.targets.size(); ++j) {
        const auto& t = s.targets[j];
        EXPECT_GE(t.position.x(), 0.25 * o.area);
        EXPECT_LE(t.position.x(), o.area);
        EXPECT_GE(t.position.y(), 0.0);
        EXPECT_LE(t.position.y(), o.area);
        for (std::size_t k = 0; k < j; ++k)
          EXPECT_GE((s.targets[k].position - t.position).norm(), o.target_separation);
        // The paper's eigenvalues, at some orientation.
        const EigenPair expected = paper_prior_eigenvalues(static_cast<int>(j));
        const Eigen::Vector2d e = eigenvalues(t.information);
        EXPECT_NEAR(e(0), expected.small, 1e-12);
        EXPECT_NEAR(e(1), expected.large, 1e-12);
        EXPECT_EQ(t.information(0, 1), t.information(1, 0));
      }
      for (std::size_t r = 0; r < s.robots.size(); ++r) {
        const auto& robot = s.robots[r];
        const Eigen::Vector2d p(robot.pose.x, robot.pose.y);
        for (const auto& t : s.targets) EXPECT_GE((t.estimate - p).norm(), o.no_go_radius + 1.0);
        EXPECT_GE(robot.speed, 0.8);
        EXPECT_LE(robot.speed, 1.2);
        EXPECT_GE(robot.max_turn_rate, 0.4);
        EXPECT_LE(robot.max_turn_rate, 0.8);
        EXPECT_GE(robot.sensor.range, 15.0);
        EXPECT_LE(robot.sensor.range, 25.0);
        EXPECT_GE(robot.sensor.bearing_sigma, 0.03);
        EXPECT_LE(robot.sensor.bearing_sigma, 0.08);
        EXPECT_EQ(robot.sensor.fov, std::numbers::pi);
        const Pose& first = s.robots.front().pose;
        const double to_first = std::hypot(robot.pose.x - first.x, robot.pose.y - first.y);
        if (layout == StartLayout::together) {
          EXPECT_LE(to_first, 1.0);
          EXPECT_EQ(robot.pose.phi, first.phi);
        } else {
          EXPECT_GE(robot.pose.x, -0.25 * o.area);
          EXPECT_LE(robot.pose.x, 0.0);
          for (std::size_t q = 0; q < r; ++q) {
            const Pose& other = s.robots[q].pose;
            EXPECT_GE(std::hypot(robot.pose.x - other.x, robot.pose.y - other.y),
                      o.robot_separation);
          }
        }
      }
    }
  }
}

// Issue 21: the layout that reproduces the paper's Table I (docs/results.md, "The paper's
// layout"): its area, sigma and prior scale; deterministic per seed; spread otherwise.
TEST(TrialGenerator, PaperLayoutDrawsItsSetting) {
  const TrialOptions o = with_layout(TrialOptions{}, StartLayout::paper);
  EXPECT_EQ(o.layout, StartLayout::paper);
  EXPECT_EQ(o.area, 10.0);
  EXPECT_EQ(o.bearing_sigma.lo, 0.0846);
  EXPECT_EQ(o.bearing_sigma.hi, 0.0846);
  EXPECT_EQ(o.prior_scale, 0.175);
  EXPECT_EQ(with_layout(TrialOptions{}, StartLayout::spread).area, TrialOptions{}.area);
  const std::string first = format_scenario_yaml(generate_trial(o, 42, 5).value());
  for (int i = 0; i < 5; ++i) (void)generate_trial(o, 42, i).value();
  EXPECT_EQ(format_scenario_yaml(generate_trial(o, 42, 5).value()), first);
  EXPECT_NE(format_scenario_yaml(generate_trial(o, 43, 5).value()), first);
  TrialOptions spread = o;
  spread.layout = StartLayout::spread;
  int starts_moved = 0;
  for (int i = 0; i < 100; ++i) {
    const Scenario s = generate_trial(o, 7, i).value();
    // The targets, priors and noise are those of the spread layout with the same settings.
    const Scenario t = generate_trial(spread, 7, i).value();
    EXPECT_EQ(s.seed, t.seed);
    for (std::size_t j = 0; j < s.targets.size(); ++j) {
      const auto& target = s.targets[j];
      EXPECT_EQ(target.position, t.targets[j].position);
      EXPECT_EQ(target.information, t.targets[j].information);
      EXPECT_GE(target.position.x(), 2.5);
      EXPECT_LE(target.position.x(), 10.0);
      EXPECT_GE(target.position.y(), 0.0);
      EXPECT_LE(target.position.y(), 10.0);
      const EigenPair paper = paper_prior_eigenvalues(static_cast<int>(j));
      const Eigen::Vector2d e = eigenvalues(target.information);
      EXPECT_NEAR(e(0), 0.175 * paper.small, 1e-12);
      EXPECT_NEAR(e(1), 0.175 * paper.large, 1e-12);
    }
    for (const auto& robot : s.robots) {
      EXPECT_GE(robot.pose.x, -2.5);
      EXPECT_LE(robot.pose.x, 0.0);
      EXPECT_GE(robot.pose.y, 0.0);
      EXPECT_LE(robot.pose.y, 10.0);
      EXPECT_EQ(robot.sensor.bearing_sigma, 0.0846);
    }
    starts_moved += s.robots.front().pose == t.robots.front().pose ? 0 : 1;
  }
  EXPECT_GT(starts_moved, 0) << "the no-go check of the paper layout never moved a start";
}

// Every robot of every paper-layout trial has a feasible plan at k = 0: it starts where
// circling at the bound keeps it out of the no-go zones, so every method's first plan is
// feasible (the spread layout at the same density has trials where a robot cannot escape).
TEST(TrialGenerator, PaperLayoutKeepsEveryTrialFeasible) {
  const TrialOptions o = with_layout(TrialOptions{}, StartLayout::paper);
  TrialOptions spread = o;
  spread.layout = StartLayout::spread;
  int spread_infeasible = 0, spread_refused = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    for (int i = 0; i < 200; ++i) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " trial " + std::to_string(i));
      const Scenario s = generate_trial(o, seed, i).value();
      ASSERT_TRUE(validate_scenario(s).ok()) << validate_scenario(s).message();
      std::vector<Pose> poses;
      for (const auto& r : s.robots) poses.push_back(r.pose);
      const PlanningProblem problem = make_problem(s, poses, initial_state(s));
      for (const auto& r : s.robots) {
        const Eigen::Vector2d p(r.pose.x, r.pose.y);
        for (const auto& t : s.targets) EXPECT_GE((t.estimate - p).norm(), s.no_go_radius + 1.0);
      }
      for (const PlanningMode mode : {PlanningMode::centralised, PlanningMode::decentralised}) {
        const PlanResult plan =
            make_planner(mode, PlanningMethod::eets)->plan(problem, Deadline::none());
        ASSERT_TRUE(plan.ok()) << plan.message;
        EXPECT_TRUE(evaluate_plan(problem, plan.sequences()).feasible()) << to_string(mode);
      }
      try {
        const Scenario t = generate_trial(spread, seed, i).value();
        std::vector<Pose> spread_poses;
        for (const auto& r : t.robots) spread_poses.push_back(r.pose);
        const PlanningProblem q = make_problem(t, spread_poses, initial_state(t));
        const PlanResult plan = make_planner(PlanningMode::centralised, PlanningMethod::eets)
                                    ->plan(q, Deadline::none());
        spread_infeasible += evaluate_plan(q, plan.sequences()).feasible() ? 0 : 1;
      } catch (const std::invalid_argument&) {
        ++spread_refused;
      }
    }
  }
  EXPECT_GT(spread_infeasible, 0) << "the check must be needed for the test to mean anything";
  RecordProperty("spread_infeasible", spread_infeasible);
  RecordProperty("spread_refused", spread_refused);
}

TEST(TrialGenerator, DefaultsAreThePapersSetting) {
  const Scenario s = generate_trial(TrialOptions{}, 1, 0).value();
  EXPECT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.targets.size(), 2u);
  EXPECT_EQ(s.planner.lookahead, 3);
  EXPECT_EQ(s.substeps, 10);
  EXPECT_EQ(s.no_go_radius, 2.0);
  for (const auto& r : s.robots) {
    EXPECT_EQ(r.sensor.fov, std::numbers::pi);
    EXPECT_EQ(r.sensor.range, 20.0);
    EXPECT_EQ(r.speed, 1.0);
    EXPECT_EQ(r.max_turn_rate, 0.6);
    EXPECT_EQ(r.sensor.bearing_sigma, 0.05);
  }
  EXPECT_NEAR(paper_prior_eigenvalues(0).small, 0.4384, 5e-5);
  EXPECT_NEAR(paper_prior_eigenvalues(0).large, 4.5616, 5e-5);
  EXPECT_NEAR(paper_prior_eigenvalues(1).small, 0.6972, 5e-5);
  EXPECT_NEAR(paper_prior_eigenvalues(1).large, 4.3028, 5e-5);
}

TEST(TrialGenerator, RefusesBadOptionsNamingTheConstraint) {
  TrialOptions o;
  o.robots = 0;
  EXPECT_NE(o.validate().message().find("robots must be >= 1"), std::string::npos);
  o = TrialOptions{};
  o.speed = {1.2, 0.8};
  EXPECT_NE(o.validate().message().find("speed"), std::string::npos);
  EXPECT_EQ(generate_trial(o, 1, 0).status().code(), StatusCode::invalid_input);
  o = TrialOptions{};
  o.targets = 200;  // cannot be 5 m apart in 15 x 20 m
  const Expected<Scenario> crowded = generate_trial(o, 1, 0);
  ASSERT_FALSE(crowded.ok()) << "200 targets placed";
  EXPECT_EQ(crowded.status().code(), StatusCode::invalid_input);
  EXPECT_NE(crowded.status().message().find("cannot place 200 targets"), std::string::npos)
      << crowded.status().message();
}

TEST(TrialGenerator, PaperDefaultScenarioIsScenariosDefaultYaml) {
  const Scenario file = load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
  expect_same_scenario(paper_default_scenario(file.steps), file);
}

TEST(TrialGenerator, RotatedInformationKeepsEigenvalues) {
  const Scenario s = paper_default_scenario(10);
  for (const auto& t : s.targets) {
    EXPECT_EQ(rotated_information(t.information, 0.0), t.information);
    const Eigen::Vector2d before = eigenvalues(t.information);
    for (const double theta : {std::numbers::pi / 3.0, 2.0 * std::numbers::pi / 3.0, 1.0}) {
      const Eigen::Matrix2d r = rotated_information(t.information, theta);
      EXPECT_EQ(r(0, 1), r(1, 0));
      EXPECT_NEAR(eigenvalues(r)(0), before(0), 1e-12);
      EXPECT_NEAR(eigenvalues(r)(1), before(1), 1e-12);
      EXPECT_GT((r - t.information).norm(), 0.1) << "a rotation that changes nothing";
    }
  }
}

// ------------------------------------------------------------------------------ writer

TEST(ScenarioWriter, RoundTripsBitForBit) {
  std::vector<Scenario> scenarios;
  for (int i = 0; i < 10; ++i)
    scenarios.push_back(generate_trial(heterogeneous(TrialOptions{}), 9, i).value());
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(VANTAGE_SOURCE_DIR) + "/scenarios"))
    if (entry.path().extension() == ".yaml")
      scenarios.push_back(load_scenario(entry.path().string()));
  Scenario odd = scenarios.front();
  odd.name = "a: name, with \"quotes\" and # hash";
  odd.robots[0].id = "007";  // must stay a string, not become the number 7
  odd.planner.objective = ObjectiveKind::trace_cov;
  odd.planner.mode = PlanningMode::decentralised;
  scenarios.push_back(odd);
  for (const auto& s : scenarios) {
    SCOPED_TRACE(s.name);
    const std::string text = format_scenario_yaml(s, "a comment\n\nover lines");
    expect_same_scenario(parse_scenario(text, "written"), s);
  }
}

TEST(ScenarioWriter, RefusesAnInvalidScenario) {
  Scenario s = paper_default_scenario(10);
  s.robots[0].sensor.bearing_sigma = -1.0;
  try {
    (void)format_scenario_yaml(s);
    ADD_FAILURE() << "an invalid scenario was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robots[0].sensor.bearing_sigma"), std::string::npos)
        << e.what();
  }
}

// ------------------------------------------------------------------------------ statistics

TEST(Statistics, IncompleteBetaSpecialCases) {
  for (const double x : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(regularized_incomplete_beta(1.0, 1.0, x), x, 1e-14);
    EXPECT_NEAR(regularized_incomplete_beta(3.0, 1.0, x), x * x * x, 1e-14);
    EXPECT_NEAR(regularized_incomplete_beta(2.5, 4.0, x),
                1.0 - regularized_incomplete_beta(4.0, 2.5, 1.0 - x), 1e-13);
  }
  // I_x(a, b) with integer a, b: a binomial tail. I_0.3(2, 3) = P(Bin(4, 0.3) >= 2).
  const double p = 0.3;
  const double tail = 6 * p * p * 0.49 + 4 * p * p * p * 0.7 + p * p * p * p;
  EXPECT_NEAR(regularized_incomplete_beta(2.0, 3.0, p), tail, 1e-14);
  EXPECT_THROW((void)regularized_incomplete_beta(0.0, 1.0, 0.5), std::invalid_argument);
}

TEST(Statistics, StudentTQuantileMatchesClosedFormsAndTables) {
  // dof 1 (Cauchy) and 2 have closed forms.
  for (const double p : {0.55, 0.75, 0.9, 0.95, 0.975, 0.995, 0.9995}) {
    EXPECT_NEAR(student_t_quantile(p, 1.0), std::tan(std::numbers::pi * (p - 0.5)),
                1e-9 * std::tan(std::numbers::pi * (p - 0.5)));
    const double two = (2.0 * p - 1.0) / std::sqrt(2.0 * p * (1.0 - p));
    EXPECT_NEAR(student_t_quantile(p, 2.0), two, 1e-10 * two);
    EXPECT_NEAR(student_t_quantile(1.0 - p, 2.0), -two, 1e-10 * two);
  }
  // Published values (e.g. NIST/SEMATECH e-Handbook, Table 1.4.2.6).
  EXPECT_NEAR(student_t_quantile(0.975, 1.0), 12.706204736, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 3.0), 3.182446305, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 9.0), 2.262157163, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 30.0), 2.042272456, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.95, 5.0), 2.015048373, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.995, 10.0), 3.169272673, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 100.0), 1.983971519, 1e-8);
  // Large dof: the Cornish-Fisher expansion around the normal quantile z (Abramowitz and
  // Stegun 26.7.5), accurate to far better than 1e-9 from dof 1000 on.
  const double z = 1.959963984540054;
  for (const double dof : {1e3, 1e4, 1e5, 1e6}) {
    const double cf = z + (z * z * z + z) / (4 * dof) +
                      (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * dof * dof) +
                      (3 * std::pow(z, 7) + 19 * std::pow(z, 5) + 17 * z * z * z - 15 * z) /
                          (384 * dof * dof * dof);
    EXPECT_NEAR(student_t_quantile(0.975, dof), cf, 1e-9) << "dof " << dof;
  }
  EXPECT_EQ(student_t_quantile(0.5, 7.0), 0.0);
  for (const double dof : {1.0, 4.0, 199.0})
    for (const double t : {-3.0, -0.2, 0.0, 1.1, 5.0})
      EXPECT_NEAR(student_t_quantile(student_t_cdf(t, dof), dof), t, 1e-9);
  EXPECT_THROW((void)student_t_quantile(1.0, 3.0), std::invalid_argument);
  EXPECT_THROW((void)student_t_quantile(0.9, 0.0), std::invalid_argument);
}

TEST(Statistics, MeanIntervalAndPairedComparison) {
  const MeanInterval m = mean_interval({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(m.n, 4u);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.stddev, std::sqrt(5.0 / 3.0), 1e-15);
  const double half = 3.182446305284263 * std::sqrt(5.0 / 3.0) / 2.0;
  EXPECT_NEAR(m.lo, 2.5 - half, 1e-9);
  EXPECT_NEAR(m.hi, 2.5 + half, 1e-9);
  EXPECT_TRUE(std::isnan(mean_interval({1.0}).lo));
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 2.0, 3.0}), 2.5);

  // Method against baseline: +10 %, tie, -50 %, +1e-12 relative (a tie).
  const PairedSummary p = compare_paired({1.1, 2.0, 1.0, 1.0 + 1e-12}, {1.0, 2.0, 2.0, 1.0},
                                         {2.0, 3.0, 4.0, 1.0}, {1.0, 1.0, 1.0, 1.0});
  EXPECT_EQ(p.wins, 1);
  EXPECT_EQ(p.ties, 2);
  EXPECT_EQ(p.losses, 1);
  EXPECT_NEAR(p.relative.mean, (0.1 + 0.0 - 0.5 + 1e-12) / 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.median_time_ratio, 2.5);
  EXPECT_THROW((void)compare_paired({1.0}, {1.0, 2.0}, {1.0}, {1.0}), std::invalid_argument);
}

// ------------------------------------------------------------------------------ exact properties

/// The k = 0 plan's J of a trial under a planner setting.
struct OneShot {
  double j;
  bool feasible;
};
OneShot plan_once(Scenario s, PlanningMode mode, PlanningMethod method, int options) {
  s.planner.turn_rate_options = options;
  std::vector<Pose> poses;
  for (const auto& r : s.robots) poses.push_back(r.pose);
  const PlanningProblem problem = make_problem(s, poses, initial_state(s));
  const PlanResult result = make_planner(mode, method)->plan(problem, Deadline::none());
  EXPECT_TRUE(result.ok()) << result.message;
  return {result.objective, evaluate_plan(problem, result.sequences()).feasible()};
}

TEST(ExactProperties, HoldOnEveryGeneratedTrial) {
  int fine_checked = 0;
  for (const StartLayout layout :
       {StartLayout::spread, StartLayout::together, StartLayout::paper}) {
    const TrialOptions o = with_layout(TrialOptions{}, layout);
    for (int i = 0; i < 25; ++i) {
      SCOPED_TRACE(std::string(to_string(layout)) + " trial " + std::to_string(i));
      const Scenario s = generate_trial(o, 5, i).value();
      const OneShot eets = plan_once(s, PlanningMode::centralised, PlanningMethod::eets, 3);
      const OneShot sqp = plan_once(s, PlanningMode::centralised, PlanningMethod::eets_sqp, 3);
      const OneShot dec = plan_once(s, PlanningMode::decentralised, PlanningMethod::eets, 3);
      const OneShot fine = plan_once(s, PlanningMode::centralised, PlanningMethod::eets, 9);
      EXPECT_GE(sqp.j, eets.j);
      EXPECT_GE(eets.j, dec.j);
      if (eets.feasible) {
        EXPECT_GE(fine.j, eets.j);
        ++fine_checked;
      }
    }
  }
  EXPECT_GT(fine_checked, 25) << "the N_omega = 9 property was hardly ever checked";
}

}  // namespace
