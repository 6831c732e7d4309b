#pragma once
// Random small planning problems for property tests, and the naive brute force that the
// planners are checked against. Deterministic: every test seeds its own generator.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "vantage/model/angles.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/planning/problem.hpp"
#include "vantage/planning/reference_search.hpp"

namespace vantage::testing {

struct RandomProblemOptions {
  int max_robots = 2;
  int max_targets = 2;
  int max_lookahead = 3;
  int max_turn_rate_options = 3;
  double max_plans = 3000;  ///< cap on N_omega^(N n) so the brute force stays quick
  bool allow_no_go = true;
};

inline Eigen::Matrix2d random_spd(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> eig(0.2, 5.0), angle(-kPi, kPi);
  const double a = eig(rng), b = eig(rng), t = angle(rng);
  Eigen::Matrix2d rot;
  rot << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  Eigen::Matrix2d m = rot * Eigen::Vector2d(a, b).asDiagonal() * rot.transpose();
  m(1, 0) = m(0, 1);  // exactly symmetric
  return m;
}

inline PlanningProblem random_problem(std::mt19937_64& rng, const RandomProblemOptions& o = {}) {
  std::uniform_real_distribution<double> pos(0.0, 20.0), head(-kPi, kPi), u01(0.0, 1.0);
  PlanningProblem p;
  for (;;) {
    p = PlanningProblem{};
    const int n = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(o.max_robots));
    const int m = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(o.max_targets));
    p.lookahead = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(o.max_lookahead));
    p.turn_rate_options =
        1 + static_cast<int>(rng() % static_cast<std::uint64_t>(o.max_turn_rate_options));
    if (std::pow(p.turn_rate_options, p.lookahead * n) > o.max_plans) continue;
    p.substeps = 1 + static_cast<int>(rng() % 10);
    p.step_duration = 0.5 + u01(rng);
    p.no_go_radius = o.allow_no_go ? 3.0 * u01(rng) : 0.0;
    p.max_step_multiplier = 1 + static_cast<int>(rng() % 4);
    for (int i = 0; i < n; ++i) {
      PlanningRobot r;
      r.spec.id = "r" + std::to_string(i + 1);
      r.spec.speed = 0.5 + 1.5 * u01(rng);
      r.spec.max_turn_rate = 0.2 + u01(rng);
      r.spec.sensor = {kPi * (0.5 + 1.5 * u01(rng)), 8.0 + 15.0 * u01(rng), 0.02 + 0.1 * u01(rng)};
      r.pose = {pos(rng), pos(rng), head(rng)};
      p.robots.push_back(r);
    }
    for (int j = 0; j < m; ++j)
      p.targets.push_back({"t" + std::to_string(j + 1), {pos(rng), pos(rng)}, random_spd(rng)});
    return p;
  }
}

/// The naive reference solver lives in the core (vantage check uses it on records too).
using BruteForceResult = ReferenceResult;
inline BruteForceResult brute_force(const PlanningProblem& p) { return reference_search(p); }

/// A uniformly random option sequence per robot of `p`, as turn rates of its grid (e.g. a
/// warm start: the step before's EETS plans are on the grid).
inline std::vector<TurnRatePlan> random_plan(const PlanningProblem& p, std::mt19937_64& rng) {
  std::vector<TurnRatePlan> plan;
  for (const auto& r : p.robots) {
    TurnRatePlan s;
    for (int l = 0; l < p.lookahead; ++l) {
      const int o = static_cast<int>(rng() % static_cast<std::uint64_t>(p.turn_rate_options));
      s.controls.push_back(turn_rate_option(o, p.turn_rate_options, r.spec.max_turn_rate));
    }
    plan.push_back(s);
  }
  return plan;
}

}  // namespace vantage::testing
