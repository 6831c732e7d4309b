// Motion model, bearing sensor and angle wrapping (SPEC §2-3).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vantage/core/angles.hpp"
#include "vantage/core/motion.hpp"
#include "vantage/core/sensor.hpp"

using namespace vantage;

TEST(WrapAngle, KeepsInRangeAnglesBitForBit) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int i = 0; i < 10000; ++i) {
    const double a = u(rng);
    if (a == -kPi) continue;
    EXPECT_EQ(wrap_angle(a), a);
  }
}

TEST(WrapAngle, MapsToHalfOpenInterval) {
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_EQ(wrap_angle(-kPi), kPi);  // -pi is excluded: (-pi, pi]
  EXPECT_DOUBLE_EQ(wrap_angle(1.5 * kPi), -0.5 * kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-1.5 * kPi), 0.5 * kPi);
  EXPECT_NEAR(wrap_angle(7.0 * kPi + 0.25), -kPi + 0.25, 1e-12);
  EXPECT_NEAR(wrap_angle(-9.0 * kPi - 0.25), kPi - 0.25, 1e-12);
  EXPECT_EQ(wrap_angle(3.0 * kPi), kPi);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = u(rng);
    const double w = wrap_angle(a);
    ASSERT_GT(w, -kPi);
    ASSERT_LE(w, kPi);
    ASSERT_NEAR(std::remainder(a - w, kTwoPi), 0.0, 1e-12);
  }
}

TEST(Unicycle, HandComputedSubsteps) {
  // v = 1, omega = 0.5, tau = 1, Delta = 2 -> dt = 0.5, position first with the old heading.
  RobotSpec robot;
  robot.speed = 1.0;
  const Pose p = propagate_unicycle(robot, {0.0, 0.0, 0.0}, 0.5, 1.0, 2);
  EXPECT_DOUBLE_EQ(p.x, 0.5 + 0.5 * std::cos(0.25));
  EXPECT_DOUBLE_EQ(p.y, 0.5 * std::sin(0.25));
  EXPECT_DOUBLE_EQ(p.phi, 0.5);
}

TEST(Unicycle, StraightLineAndFullCircle) {
  RobotSpec robot;
  robot.speed = 2.0;
  const Pose straight = propagate_unicycle(robot, {1.0, 2.0, kPi / 2}, 0.0, 3.0, 10);
  EXPECT_NEAR(straight.x, 1.0, 1e-12);
  EXPECT_NEAR(straight.y, 8.0, 1e-12);
  EXPECT_EQ(straight.phi, kPi / 2);
  // Heading crosses +pi and wraps to the negative side.
  const Pose turned = propagate_unicycle(robot, {0.0, 0.0, 3.0}, 1.0, 1.0, 10);
  EXPECT_NEAR(turned.phi, 4.0 - kTwoPi, 1e-12);
}

TEST(Unicycle, InterfaceMatchesFreeFunction) {
  UnicycleModel model(1.3);
  RobotSpec robot;
  robot.speed = 1.3;
  const Pose a = propagate(model, {1.0, -2.0, 0.3}, -0.4, 1.0, 10);
  const Pose b = propagate_unicycle(robot, {1.0, -2.0, 0.3}, -0.4, 1.0, 10);
  EXPECT_EQ(a, b);
}

TEST(TurnRateOptions, EvenlySpacedAndAntisymmetric) {
  EXPECT_EQ(turn_rate_option(0, 1, 0.6), 0.0);
  EXPECT_EQ(turn_rate_option(0, 3, 0.6), -0.6);
  EXPECT_EQ(turn_rate_option(1, 3, 0.6), 0.0);
  EXPECT_EQ(turn_rate_option(2, 3, 0.6), 0.6);
  for (int n : {2, 3, 5, 7, 9, 129})
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(turn_rate_option(n - 1 - i, n, 0.7), -turn_rate_option(i, n, 0.7));
      if (i > 0) {
        EXPECT_LT(turn_rate_option(i - 1, n, 0.7), turn_rate_option(i, n, 0.7));
      }
    }
}

TEST(BearingSensor, BearingRelativeToHeading) {
  EXPECT_DOUBLE_EQ(bearing({0, 0, 0}, {1, 1}), kPi / 4);
  EXPECT_DOUBLE_EQ(bearing({0, 0, kPi / 2}, {1, 1}), -kPi / 4);
  EXPECT_EQ(bearing({0, 0, 0}, {-1, 0}), kPi);
  // Wraps across the back of the robot.
  EXPECT_NEAR(bearing({0, 0, -3.0}, {-1, 0.1}), wrap_angle(std::atan2(0.1, -1.0) + 3.0), 1e-15);
}

TEST(BearingSensor, JacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-10.0, 10.0), a(-kPi, kPi);
  for (int i = 0; i < 1000; ++i) {
    const Pose robot{u(rng), u(rng), a(rng)};
    const Eigen::Vector2d target(u(rng), u(rng));
    if ((target - Eigen::Vector2d(robot.x, robot.y)).norm() < 0.5) continue;
    const Eigen::RowVector2d H = bearing_jacobian(robot, target);
    for (int c = 0; c < 2; ++c) {
      const double h = 1e-6;
      Eigen::Vector2d plus = target, minus = target;
      plus(c) += h;
      minus(c) -= h;
      const double numeric = wrap_angle(bearing(robot, plus) - bearing(robot, minus)) / (2 * h);
      EXPECT_NEAR(H(c), numeric, 1e-6 * (1.0 + std::fabs(numeric)));
    }
  }
}

TEST(BearingSensor, VisibilityFieldOfViewAndRange) {
  const SensorSpec s{kPi, 20.0, 0.05};
  EXPECT_TRUE(is_visible(s, {0, 0, 0}, {10, 0}));
  EXPECT_TRUE(is_visible(s, {0, 0, 0}, {0, 5}));    // exactly at +fov/2
  EXPECT_TRUE(is_visible(s, {0, 0, 0}, {0, -5}));   // exactly at -fov/2
  EXPECT_FALSE(is_visible(s, {0, 0, 0}, {-1, 5}));  // behind
  EXPECT_TRUE(is_visible(s, {0, 0, 0}, {20, 0}));   // exactly at range
  EXPECT_FALSE(is_visible(s, {0, 0, 0}, {20.000001, 0}));
  EXPECT_FALSE(is_visible(s, {3, 4, 0}, {3, 4}));  // r = 0 is never visible
  const SensorSpec narrow{0.2, 20.0, 0.05};
  EXPECT_FALSE(is_visible(narrow, {0, 0, 0}, {10, 2}));
  EXPECT_TRUE(is_visible(narrow, {0, 0, 0}, {10, 0.5}));
}

TEST(BearingSensor, InformationIsRankOneHtHOverSigmaSquared) {
  const SensorSpec s{kPi, 20.0, 0.05};
  const Pose robot{1, 2, 0.3};
  const Eigen::Vector2d target(8, 5);
  const Sym2 info = observation_information(s, robot, target);
  const Eigen::RowVector2d H = bearing_jacobian(robot, target);
  const Eigen::Matrix2d expected = H.transpose() * H / (0.05 * 0.05);
  EXPECT_NEAR(info.xx, expected(0, 0), 1e-9);
  EXPECT_NEAR(info.xy, expected(0, 1), 1e-9);
  EXPECT_NEAR(info.yy, expected(1, 1), 1e-9);
  EXPECT_NEAR(info.xx * info.yy - info.xy * info.xy, 0.0, 1e-9 * info.xx * info.yy);
  EXPECT_TRUE(observation_information(s, {0, 0, kPi}, target).is_zero());  // behind: zero
}
