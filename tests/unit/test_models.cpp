// Motion model, bearing sensor and angle wrapping (docs/model.md §2-3): the definitions
// against the formulas written out independently, and every analytic derivative against
// central differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vantage/model/angles.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/model/sensor.hpp"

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

TEST(Unicycle, SubstepIsTheSpecFormulaBitForBit) {
  // docs/model.md §2 written out here independently: x += (v dt) cos(phi), y += (v dt) sin(phi)
  // with the old heading, phi = wrap(phi + omega dt). Every path that moves a robot uses
  // unicycle_substep or its two parts, so this pins the model for all of them.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> pos(-50.0, 50.0), head(-kPi, kPi), speed(0.1, 3.0),
      omega(-1.5, 1.5), dt(0.01, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const Pose p{pos(rng), pos(rng), head(rng)};
    const double v = speed(rng), w = omega(rng), h = dt(rng);
    const Pose next = unicycle_substep(p, v, w, h);
    EXPECT_EQ(next.x, p.x + (v * h) * std::cos(p.phi));
    EXPECT_EQ(next.y, p.y + (v * h) * std::sin(p.phi));
    EXPECT_EQ(next.phi, wrap_angle(p.phi + w * h));
    // The two parts the fast paths call, with precomputed cos/sin, give the same bits.
    double x = p.x, y = p.y;
    unicycle_advance(x, y, v * h, std::cos(p.phi), std::sin(p.phi));
    EXPECT_EQ(x, next.x);
    EXPECT_EQ(y, next.y);
    EXPECT_EQ(unicycle_heading(p.phi, w, h), next.phi);
  }
}

TEST(Unicycle, PropagateIteratesTheSubstep) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-50.0, 50.0), head(-kPi, kPi), u01(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    RobotSpec robot;
    robot.speed = 0.1 + 2.0 * u01(rng);
    const Pose start{pos(rng), pos(rng), head(rng)};
    const double w = 2.0 * u01(rng) - 1.0, tau = 0.2 + 2.0 * u01(rng);
    const int substeps = 1 + static_cast<int>(rng() % 20);
    const double dt = tau / substeps;
    Pose expected = start;
    for (int q = 0; q < substeps; ++q) {
      expected = {expected.x + (robot.speed * dt) * std::cos(expected.phi),
                  expected.y + (robot.speed * dt) * std::sin(expected.phi),
                  wrap_angle(expected.phi + w * dt)};
    }
    EXPECT_EQ(propagate_unicycle(robot, start, w, tau, substeps), expected);
  }
}

TEST(Unicycle, SubstepDerivativeMatchesCentralDifferences) {
  // A parameter theta moves the start pose along (ex, ey, ephi) and the turn rate by eomega;
  // the derivative carried through a whole planning step (as the SQP model does) must match
  // central differences of propagate_unicycle.
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> pos(-20.0, 20.0), head(-kPi, kPi), u11(-1.0, 1.0),
      u01(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    RobotSpec robot;
    robot.speed = 0.2 + 2.0 * u01(rng);
    const Pose start{pos(rng), pos(rng), head(rng)};
    const double w = u11(rng), tau = 0.2 + 2.0 * u01(rng);
    const int substeps = 1 + static_cast<int>(rng() % 12);
    const double ex = u11(rng), ey = u11(rng), ephi = u11(rng), eomega = u11(rng);
    const double dt = tau / substeps;
    PoseDerivative d{ex, ey, ephi};
    Pose pose = start;
    for (int q = 0; q < substeps; ++q) {
      unicycle_substep_derivative(d, robot.speed * dt, std::cos(pose.phi), std::sin(pose.phi), dt,
                                  eomega);
      pose = unicycle_substep(pose, robot.speed, w, dt);
    }
    const auto at = [&](double theta) {
      return propagate_unicycle(
          robot, {start.x + theta * ex, start.y + theta * ey, start.phi + theta * ephi},
          w + theta * eomega, tau, substeps);
    };
    const double h = 1e-6;
    const Pose plus = at(h), minus = at(-h);
    const double nx = (plus.x - minus.x) / (2 * h), ny = (plus.y - minus.y) / (2 * h);
    const double nphi = wrap_angle(plus.phi - minus.phi) / (2 * h);
    EXPECT_NEAR(d.x, nx, 1e-6 * (1.0 + std::fabs(nx))) << "case " << i;
    EXPECT_NEAR(d.y, ny, 1e-6 * (1.0 + std::fabs(ny))) << "case " << i;
    EXPECT_NEAR(d.phi, nphi, 1e-6 * (1.0 + std::fabs(nphi))) << "case " << i;
  }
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

namespace {

/// Random robot pose and target at least 0.5 m apart (the model is singular at r = 0).
void random_robot_and_target(std::mt19937_64& rng, Pose& robot, Eigen::Vector2d& target) {
  std::uniform_real_distribution<double> u(-10.0, 10.0), a(-kPi, kPi);
  do {
    robot = {u(rng), u(rng), a(rng)};
    target = {u(rng), u(rng)};
  } while ((target - Eigen::Vector2d(robot.x, robot.y)).norm() < 0.5);
}

/// H^T H / sigma^2 with the robot at (rx, ry), whatever the field of view.
Sym2 information_at(double rx, double ry, const Eigen::Vector2d& target, double sigma) {
  const double dx = target.x() - rx, dy = target.y() - ry;
  Sym2 info;
  add_bearing_information(dx, dy, dx * dx + dy * dy, sigma, info);
  return info;
}

constexpr double kStep = 1e-6;  // central differences: error ~ h^2 |f'''| + eps |f| / h

bool near(double analytic, double numeric) {
  return std::fabs(analytic - numeric) <= 1e-6 * (1.0 + std::fabs(numeric));
}

}  // namespace

TEST(BearingSensor, JacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 5000; ++i) {
    Pose robot;
    Eigen::Vector2d target;
    random_robot_and_target(rng, robot, target);
    const Eigen::RowVector2d H = bearing_jacobian(robot, target);
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d plus = target, minus = target;
      plus(c) += kStep;
      minus(c) -= kStep;
      const double numeric = wrap_angle(bearing(robot, plus) - bearing(robot, minus)) / (2 * kStep);
      EXPECT_TRUE(near(H(c), numeric))
          << "case " << i << " coordinate " << c << ": " << H(c) << " vs " << numeric;
    }
  }
}

TEST(BearingSensor, JacobianDerivativeWrtRobotMatchesCentralDifferences) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 5000; ++i) {
    Pose robot;
    Eigen::Vector2d target;
    random_robot_and_target(rng, robot, target);
    const double dx = target.x() - robot.x, dy = target.y() - robot.y;
    const BearingJacobianDerivative dh = bearing_jacobian_wrt_robot(dx, dy, dx * dx + dy * dy);
    const auto jacobian_at = [&](double rx, double ry) {
      const double ox = target.x() - rx, oy = target.y() - ry;
      return bearing_jacobian(ox, oy, ox * ox + oy * oy);
    };
    const BearingJacobian px_plus = jacobian_at(robot.x + kStep, robot.y);
    const BearingJacobian px_minus = jacobian_at(robot.x - kStep, robot.y);
    const BearingJacobian py_plus = jacobian_at(robot.x, robot.y + kStep);
    const BearingJacobian py_minus = jacobian_at(robot.x, robot.y - kStep);
    EXPECT_TRUE(near(dh.x_px, (px_plus.x - px_minus.x) / (2 * kStep))) << "case " << i;
    EXPECT_TRUE(near(dh.y_px, (px_plus.y - px_minus.y) / (2 * kStep))) << "case " << i;
    EXPECT_TRUE(near(dh.x_py, (py_plus.x - py_minus.x) / (2 * kStep))) << "case " << i;
    EXPECT_TRUE(near(dh.y_py, (py_plus.y - py_minus.y) / (2 * kStep))) << "case " << i;
  }
}

TEST(BearingSensor, BearingDerivativeAlongARobotMotionMatchesCentralDifferences) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u11(-1.0, 1.0);
  for (int i = 0; i < 5000; ++i) {
    Pose robot;
    Eigen::Vector2d target;
    random_robot_and_target(rng, robot, target);
    const double px = u11(rng), py = u11(rng), dphi = u11(rng);
    const double dx = target.x() - robot.x, dy = target.y() - robot.y;
    const double analytic =
        bearing_derivative(bearing_jacobian(dx, dy, dx * dx + dy * dy), px, py, dphi);
    const auto moved = [&](double theta) {
      return Pose{robot.x + theta * px, robot.y + theta * py, robot.phi + theta * dphi};
    };
    const double numeric =
        wrap_angle(bearing(moved(kStep), target) - bearing(moved(-kStep), target)) / (2 * kStep);
    EXPECT_TRUE(near(analytic, numeric)) << "case " << i << ": " << analytic << " vs " << numeric;
  }
}

TEST(BearingSensor, InformationDerivativeAlongARobotMotionMatchesCentralDifferences) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u11(-1.0, 1.0), sigma_dist(0.02, 0.2);
  for (int i = 0; i < 5000; ++i) {
    Pose robot;
    Eigen::Vector2d target;
    random_robot_and_target(rng, robot, target);
    const double px = u11(rng), py = u11(rng), sigma = sigma_dist(rng);
    const double dx = target.x() - robot.x, dy = target.y() - robot.y, r2 = dx * dx + dy * dy;
    const Sym2 analytic = bearing_information_derivative(
        bearing_jacobian(dx, dy, r2), bearing_jacobian_wrt_robot(dx, dy, r2), sigma, px, py);
    const Sym2 plus = information_at(robot.x + kStep * px, robot.y + kStep * py, target, sigma);
    const Sym2 minus = information_at(robot.x - kStep * px, robot.y - kStep * py, target, sigma);
    // The information is ~ 1 / (r sigma)^2, up to 1e4 here: relative to its size.
    const Sym2 here = information_at(robot.x, robot.y, target, sigma);
    const double tolerance = 1e-6 * (1.0 + here.xx + here.yy);
    EXPECT_NEAR(analytic.xx, (plus.xx - minus.xx) / (2 * kStep), tolerance) << "case " << i;
    EXPECT_NEAR(analytic.xy, (plus.xy - minus.xy) / (2 * kStep), tolerance) << "case " << i;
    EXPECT_NEAR(analytic.yy, (plus.yy - minus.yy) / (2 * kStep), tolerance) << "case " << i;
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
