// The objectives' table (objective.hpp, docs/model.md §5): names round-trip, every score
// matches a direct computation, and the properties the joint branch and bound relies on
// hold for the objectives that claim them.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>

#include "vantage/model/objective.hpp"
#include "vantage/model/sym2.hpp"
#include "vantage/problems/random_problems.hpp"

using namespace vantage;
using vantage::testing::random_spd;

namespace {

/// Random SPD matrices over many orders of magnitude and conditions.
Sym2 random_information(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> exponent(-3.0, 3.0);
  const Eigen::Matrix2d m = std::pow(10.0, exponent(rng)) * random_spd(rng);
  return Sym2::from(m);
}

}  // namespace

TEST(Objective, TableIsInEnumOrderWithDistinctNonEmptyNamesAndDescriptions) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kObjectives.size(); ++i) {
    const ObjectiveTraits& row = kObjectives[i];
    EXPECT_EQ(static_cast<std::size_t>(row.kind), i);
    EXPECT_EQ(&objective_traits(row.kind), &row);
    ASSERT_NE(row.name, nullptr);
    EXPECT_FALSE(std::string(row.name).empty());
    ASSERT_NE(row.description, nullptr);
    EXPECT_FALSE(std::string(row.description).empty());
    EXPECT_TRUE(names.insert(row.name).second) << "duplicate name " << row.name;
  }
  EXPECT_EQ(std::string(to_string(ObjectiveKind::min_eig)), "min_eig");
}

TEST(Objective, EveryNameRoundTripsAndUnknownNamesAreRefused) {
  for (const ObjectiveTraits& row : kObjectives) {
    const Expected<ObjectiveKind> parsed = parse_objective(row.name);
    ASSERT_TRUE(parsed.ok()) << row.name;
    EXPECT_EQ(parsed.value(), row.kind);
    EXPECT_EQ(std::string(to_string(parsed.value())), row.name);
  }
  for (const char* bad : {"", "MIN_EIG", "min-eig", "min_eig ", "trace", "det"}) {
    const Expected<ObjectiveKind> refused = parse_objective(bad);
    ASSERT_FALSE(refused.ok()) << "'" << bad << "'";
    EXPECT_EQ(refused.status().code(), StatusCode::invalid_input);
    EXPECT_EQ(refused.status().message(),
              "expected min_eig, logdet or trace_cov, got '" + std::string(bad) + "'");
  }
}

TEST(Objective, NameListsFollowTheTable) {
  EXPECT_EQ(objective_names(" | "), "min_eig | logdet | trace_cov");
  EXPECT_EQ(objective_names(", ", " or "), "min_eig, logdet or trace_cov");
}

TEST(Objective, ScoresMatchDirectComputationsOnRandomSpdMatrices) {
  std::mt19937_64 rng(51);
  for (int i = 0; i < 5000; ++i) {
    const Sym2 s = random_information(rng);
    const Eigen::Matrix2d m = s.matrix();
    const Eigen::Vector2d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(m).eigenvalues();
    const double size = eig.cwiseAbs().maxCoeff();
    EXPECT_NEAR(target_score(ObjectiveKind::min_eig, s), eig.minCoeff(), 1e-12 * size)
        << "case " << i;
    EXPECT_NEAR(target_score(ObjectiveKind::logdet, s), std::log(m.determinant()), 1e-9)
        << "case " << i;
    const double trace_cov = -m.inverse().trace();
    EXPECT_NEAR(target_score(ObjectiveKind::trace_cov, s), trace_cov, 1e-9 * std::fabs(trace_cov))
        << "case " << i;
    // The run-time dispatch, the table's function and the template are one definition.
    for (const ObjectiveTraits& row : kObjectives) {
      EXPECT_EQ(target_score(row.kind, s), row.score(s)) << row.name;
      with_objective(row.kind, [&](auto kind) {
        EXPECT_EQ(objective_score<decltype(kind)::value>(s), row.score(s)) << row.name;
      });
    }
  }
}

TEST(Objective, RayleighBoundHoldsWhereClaimed) {
  // The directional bound of the joint search: score(M) <= v'Mv for every unit v. It must
  // hold for every objective that claims it, up to rounding, and be tight (the minimum over
  // v is lambda_min).
  std::mt19937_64 rng(52);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  int claimed = 0;
  for (const ObjectiveTraits& row : kObjectives) {
    if (!row.rayleigh_bound) continue;
    ++claimed;
    for (int i = 0; i < 2000; ++i) {
      const Sym2 s = random_information(rng);
      const double score = row.score(s);
      const double size = s.xx + s.yy;
      double smallest = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 64; ++k) {
        const double t = k < 63 ? angle(rng) : 0.0;
        const double c = std::cos(t), sn = std::sin(t);
        const double quad = c * c * s.xx + 2.0 * c * sn * s.xy + sn * sn * s.yy;
        EXPECT_LE(score, quad + 1e-13 * size) << row.name << " case " << i;
        smallest = std::min(smallest, quad);
      }
      // At the eigenvector of the smallest eigenvalue the bound is attained.
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(s.matrix());
      const Eigen::Vector2d v = solver.eigenvectors().col(0);
      EXPECT_NEAR(score, v.dot(s.matrix() * v), 1e-12 * size) << row.name << " case " << i;
      EXPECT_LE(score, smallest + 1e-13 * size);
    }
  }
  EXPECT_GE(claimed, 1) << "min_eig at least relies on the directional bound";
  EXPECT_TRUE(objective_traits(ObjectiveKind::min_eig).rayleigh_bound);
}

TEST(Objective, TraceBoundHoldsWhereClaimed) {
  // The rounding margin of the bound on the tie-break sum assumes 0 <= score(M) <= trace(M).
  std::mt19937_64 rng(53);
  for (const ObjectiveTraits& row : kObjectives) {
    if (!row.trace_bounded) continue;
    for (int i = 0; i < 5000; ++i) {
      const Sym2 s = random_information(rng);
      EXPECT_GE(row.score(s), 0.0) << row.name << " case " << i;
      EXPECT_LE(row.score(s), s.xx + s.yy) << row.name << " case " << i;
    }
  }
}

TEST(Objective, ScoresNeverDecreaseWhenInformationIsAdded) {
  // More information never lowers a score: what makes a plan that sees more at least as
  // good, for every objective (and the SQP model's fixed set of bearings a lower bound).
  std::mt19937_64 rng(54);
  for (const ObjectiveTraits& row : kObjectives) {
    for (int i = 0; i < 5000; ++i) {
      const Sym2 prior = random_information(rng);
      Sym2 added = random_information(rng);
      if (i % 2 == 0) {  // rank one, like a single bearing: H^T H
        const double hx = added.xx, hy = added.xy;
        added = {hx * hx, hx * hy, hy * hy};
      }
      const double before = row.score(prior);
      EXPECT_GE(row.score(prior + added), before - 1e-12 * (1.0 + std::fabs(before)))
          << row.name << " case " << i;
    }
  }
}
