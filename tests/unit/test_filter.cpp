// The Extended Information Filter (docs/model.md §4) against an equivalent covariance-form
// EKF; the 95 % confidence constant and the smallest eigenvalue of the information.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "vantage/estimation/filter.hpp"
#include "vantage/model/angles.hpp"
#include "vantage/model/sensor.hpp"
#include "vantage/model/sym2.hpp"
#include "vantage/problems/random_problems.hpp"

using namespace vantage;

namespace {

FusedState random_state(std::mt19937_64& rng, int m) {
  std::uniform_real_distribution<double> pos(0.0, 20.0);
  FusedState s;
  for (int j = 0; j < m; ++j)
    s.targets.push_back(
        {"t" + std::to_string(j), {pos(rng), pos(rng)}, vantage::testing::random_spd(rng)});
  return s;
}

std::vector<FusionInput> random_inputs(std::mt19937_64& rng, const FusedState& s, int robots) {
  std::uniform_real_distribution<double> pos(-5.0, 25.0), ang(-kPi, kPi), noise(-0.2, 0.2),
      sig(0.01, 0.2);
  std::vector<FusionInput> in;
  for (int i = 0; i < robots; ++i) {
    const Pose pose{pos(rng), pos(rng), ang(rng)};
    const double sigma = sig(rng);
    for (std::size_t j = 0; j < s.targets.size(); ++j) {
      if (rng() % 4 == 0) continue;  // not every robot sees every target
      const double z = wrap_angle(bearing(pose, s.targets[j].estimate) + noise(rng));
      in.push_back({static_cast<std::size_t>(i), j, pose, sigma, z});
    }
  }
  return in;
}

}  // namespace

TEST(Eif, MatchesCovarianceFormEkfBatchUpdate) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 500; ++trial) {
    const FusedState prior = random_state(rng, 1 + static_cast<int>(rng() % 3));
    const auto inputs = random_inputs(rng, prior, 1 + static_cast<int>(rng() % 4));
    const FusedState post = fuse(prior, inputs, 1).value();
    ASSERT_EQ(post.k, 1);
    for (std::size_t j = 0; j < prior.targets.size(); ++j) {
      // Stack this target's observations: EKF with P = I^-1, H at the prior estimate.
      std::vector<const FusionInput*> obs;
      for (const auto& in : inputs)
        if (in.target == j) obs.push_back(&in);
      const auto& t = prior.targets[j];
      if (obs.empty()) {
        EXPECT_EQ(post.targets[j].estimate, t.estimate);
        EXPECT_EQ(post.targets[j].information, t.information);
        continue;
      }
      const Eigen::Index q = static_cast<Eigen::Index>(obs.size());
      Eigen::MatrixXd H(q, 2), R = Eigen::MatrixXd::Zero(q, q);
      Eigen::VectorXd mu(q);
      for (Eigen::Index r = 0; r < q; ++r) {
        H.row(r) = bearing_jacobian(obs[static_cast<std::size_t>(r)]->pose, t.estimate);
        R(r, r) = obs[static_cast<std::size_t>(r)]->sigma * obs[static_cast<std::size_t>(r)]->sigma;
        mu(r) = wrap_angle(obs[static_cast<std::size_t>(r)]->bearing -
                           bearing(obs[static_cast<std::size_t>(r)]->pose, t.estimate));
      }
      const Eigen::Matrix2d P = t.information.inverse();
      const Eigen::MatrixXd S = H * P * H.transpose() + R;
      const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
      const Eigen::Vector2d x = t.estimate + K * mu;
      const Eigen::Matrix2d Ppost = (Eigen::Matrix2d::Identity() - K * H) * P;
      const Eigen::Matrix2d Ipost = post.targets[j].information;
      EXPECT_LT((Ipost.inverse() - Ppost).norm(), 1e-8 * (1.0 + Ppost.norm())) << "trial " << trial;
      EXPECT_LT((post.targets[j].estimate - x).norm(), 1e-8 * (1.0 + x.norm()))
          << "trial " << trial;
      EXPECT_EQ(Ipost(0, 1), Ipost(1, 0));
    }
  }
}

TEST(Eif, FusionIsOrderIndependentBitForBit) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 200; ++trial) {
    const FusedState prior = random_state(rng, 3);
    auto inputs = random_inputs(rng, prior, 4);
    const FusedState a = fuse(prior, inputs, 5).value();
    std::shuffle(inputs.begin(), inputs.end(), rng);
    const FusedState b = fuse(prior, inputs, 5).value();
    for (std::size_t j = 0; j < prior.targets.size(); ++j) {
      EXPECT_EQ(a.targets[j].estimate, b.targets[j].estimate);
      EXPECT_EQ(a.targets[j].information, b.targets[j].information);
    }
  }
}

TEST(Eif, IsFunctionalAndInformationOnlyGrows) {
  std::mt19937_64 rng(13);
  const FusedState prior = random_state(rng, 2);
  const FusedState copy = prior;
  const auto inputs = random_inputs(rng, prior, 3);
  const FusedState post = fuse(prior, inputs, 1).value();
  for (std::size_t j = 0; j < prior.targets.size(); ++j) {
    EXPECT_EQ(prior.targets[j].information, copy.targets[j].information);  // input untouched
    const Eigen::Matrix2d gained = post.targets[j].information - prior.targets[j].information;
    EXPECT_GE(gained.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff(), -1e-9);
  }
}

TEST(Eif, ZeroInnovationLeavesEstimate) {
  FusedState prior;
  prior.targets.push_back({"t1", {10.0, 5.0}, Eigen::Matrix2d::Identity()});
  const Pose pose{0, 0, 0.1};
  const FusedState post = fuse(prior, {{0, 0, pose, 0.05, bearing(pose, {10.0, 5.0})}}, 1).value();
  EXPECT_NEAR((post.targets[0].estimate - prior.targets[0].estimate).norm(), 0.0, 1e-15);
  EXPECT_GT(post.targets[0].information.trace(), prior.targets[0].information.trace());
}

TEST(Eif, RejectsBadInput) {
  FusedState prior;
  prior.targets.push_back({"t1", {10.0, 5.0}, Eigen::Matrix2d::Identity()});
  const std::vector<std::vector<FusionInput>> bad = {
      {{0, 1, {0, 0, 0}, 0.05, 0.1}},           // no target 1
      {{0, 0, {0, 0, 0}, 0.05, std::nan("")}},  // a bearing that is not finite
      {{0, 0, {0, 0, 0}, 0.0, 0.1}},            // sigma not positive
      {{0, 0, {10, 5, 0}, 0.05, 0.1}}};         // the observer at the estimate
  for (const auto& inputs : bad) {
    const Expected<FusedState> next = fuse(prior, inputs, 1);
    ASSERT_FALSE(next.ok());
    EXPECT_EQ(next.status().code(), StatusCode::invalid_input) << next.status().message();
    EXPECT_EQ(next.status().message().rfind("fuse: ", 0), 0u) << next.status().message();
  }
}

TEST(Eif, FailsNamingTheTargetWhenItsInformationLosesItsPrecision) {
  // A flat prior and one bearing far more precise: the determinant of I is the difference of
  // two products of 1e24 whose exact value is 1e-20 * 1e12; what rounding leaves is noise.
  FusedState prior;
  prior.targets.push_back({"t1", {10.0, 5.0}, 1e-20 * Eigen::Matrix2d::Identity()});
  prior.targets.push_back({"t2", {10.0, -5.0}, Eigen::Matrix2d::Identity()});
  const Pose pose{0.0, 0.0, 0.0};
  const double z = bearing(pose, {10.3, 5.0});
  const Expected<FusedState> lost =
      fuse(prior, {{0, 0, pose, 1e-12, z}, {0, 1, pose, 0.05, 0.1}}, 1);
  ASSERT_FALSE(lost.ok()) << "fused a state that lost its precision";
  EXPECT_EQ(lost.status().code(), StatusCode::failed);
  EXPECT_NE(
      lost.status().message().find("target 't1' at step 1: its information lost its precision"),
      std::string::npos)
      << lost.status().message();
  // The same bearing on a prior the scenario bounds accept is fused.
  prior.targets[0].information = Eigen::Matrix2d::Identity();
  const FusedState next = fuse(prior, {{0, 0, pose, 1e-5, z}}, 1).value();
  EXPECT_TRUE(next.targets[0].estimate.allFinite());
}

TEST(Confidence, ChiSquareConstantIsTheTwoDofQuantile) {
  // Chi-square with 2 degrees of freedom has CDF 1 - exp(-x/2): the 0.95 quantile is
  // -2 ln 0.05 = 2 ln 20.
  EXPECT_NEAR(kChiSquare95TwoDof, 2.0 * std::log(20.0), 1e-14 * kChiSquare95TwoDof);
  EXPECT_NEAR(1.0 - std::exp(-0.5 * kChiSquare95TwoDof), 0.95, 1e-15);
}

TEST(Sym2, LambdaMinIsTheSmallerEigenvalue) {
  std::mt19937_64 rng(12);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Matrix2d m = vantage::testing::random_spd(rng);
    const Eigen::Vector2d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(m).eigenvalues();
    EXPECT_NEAR(lambda_min(Sym2::from(m)), eig.minCoeff(), 1e-12 * eig.maxCoeff()) << "case " << i;
  }
}
