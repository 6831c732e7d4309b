// Stress tests of the EETS fast paths against the reference definitions, bit for bit:
//  - the field-of-view sign test with its rounding band (accumulate_information_fast) against
//    accumulate_information, with targets placed within ulps of the boundary;
//  - build_candidates (shared runs, cos/sin memo, clearance skipping) against
//    simulate_sequence for every sequence, at every step multiplier;
//  - the joint search (exact none/single target bounds, viability, the tie-break bound)
//    against vantage::reference_search on boundary-hugging, symmetric (exact ties) and
//    one-robot-per-target layouts, for every objective.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "candidate_tree.hpp"
#include "fast_visibility.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/planning/reference_search.hpp"
#include "vantage/problems/random_problems.hpp"

using namespace vantage;
using vantage::testing::random_problem;

namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

bool same_bits(const Sym2& a, const Sym2& b) {
  return bits(a.xx) == bits(b.xx) && bits(a.xy) == bits(b.xy) && bits(a.yy) == bits(b.yy);
}

bool silent(const RobotPlan& p) { return p.step_multiplier != 1 || p.turned_to_nearest; }

/// Compares the planner with the naive reference: objective and tie-break sum bit for bit,
/// option indices for every robot that the zero-information rule left alone.
void expect_matches_reference(const PlanningProblem& p, const std::string& where) {
  const ReferenceResult ref = reference_search(p);
  const PlanResult r =
      make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
  ASSERT_EQ(r.status, PlanStatus::optimal) << where << ": " << r.message;
  EXPECT_EQ(bits(r.objective), bits(ref.objective))
      << where << ": " << r.objective << " vs " << ref.objective;
  EXPECT_EQ(bits(r.tiebreak), bits(ref.tiebreak))
      << where << ": " << r.tiebreak << " vs " << ref.tiebreak;
  ASSERT_EQ(r.robots.size(), p.robots.size()) << where;
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    if (silent(r.robots[i])) continue;
    EXPECT_EQ(r.robots[i].option_indices, ref.options[i]) << where << " robot " << i;
  }
  EXPECT_EQ(bits(evaluate_plan(p, r.sequences()).objective), bits(r.objective)) << where;
}

/// Every sequence of every robot's candidate set against simulate_sequence, bit for bit.
void expect_candidates_match_simulation(const PlanningProblem& p, int multiplier,
                                        const std::string& where) {
  const auto seqs = all_option_sequences(p.turn_rate_options, p.lookahead);
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    const detail::CandidateSet set = detail::build_candidates(p, i, multiplier);
    ASSERT_EQ(set.count, seqs.size()) << where;
    for (std::size_t s = 0; s < seqs.size(); ++s) {
      TurnRatePlan rs;
      rs.step_multiplier = multiplier;
      for (int o : seqs[s])
        rs.controls.push_back(
            turn_rate_option(o, p.turn_rate_options, p.robots[i].spec.max_turn_rate));
      const SequenceOutcome ref = simulate_sequence(p, i, rs);
      ASSERT_EQ(bits(set.clearance[s]), bits(ref.clearance))
          << where << " robot " << i << " sequence " << s;
      ASSERT_EQ(set.informative[s] != 0, ref.informative)
          << where << " robot " << i << " sequence " << s;
      for (std::size_t j = 0; j < p.targets.size(); ++j)
        ASSERT_TRUE(same_bits(set.information[s * p.targets.size() + j], ref.information[j]))
            << where << " robot " << i << " sequence " << s << " target " << j;
    }
  }
}

/// Moves some targets onto the field-of-view boundary (within a few ulps, either side) of
/// poses that the robots really reach: the end of a random sequence's prediction steps.
void put_targets_on_fov_boundaries(PlanningProblem& p, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto seqs = all_option_sequences(p.turn_rate_options, p.lookahead);
  for (auto& t : p.targets) {
    if (u01(rng) < 0.25) continue;  // keep some targets where they are
    const std::size_t i = rng() % p.robots.size();
    const auto& seq = seqs[rng() % seqs.size()];
    TurnRatePlan rs;
    for (int o : seq)
      rs.controls.push_back(
          turn_rate_option(o, p.turn_rate_options, p.robots[i].spec.max_turn_rate));
    const SequenceOutcome out = simulate_sequence(p, i, rs);
    const std::size_t step = rng() % static_cast<std::size_t>(p.lookahead);
    const Pose pose = out.poses[(step + 1) * static_cast<std::size_t>(p.substeps) - 1];
    const double half = 0.5 * p.robots[i].spec.sensor.fov;
    const double side = (rng() % 2) ? 1.0 : -1.0;
    const double range = p.robots[i].spec.sensor.range;
    const double d = range * (0.2 + 0.7 * u01(rng));
    const double a = pose.phi + side * half;
    t.estimate = {pose.x + d * std::cos(a), pose.y + d * std::sin(a)};
    // Nudge by a handful of ulps so that both sides of the boundary occur.
    const int nudge = static_cast<int>(rng() % 9) - 4;
    for (int k = 0; k < std::abs(nudge); ++k)
      t.estimate.x() = std::nextafter(t.estimate.x(), nudge > 0 ? 1e300 : -1e300);
  }
}

}  // namespace

TEST(EetsExactness, FastFieldOfViewTestMatchesReferenceNearTheBoundary) {
  std::mt19937_64 rng(101);
  std::uniform_real_distribution<double> u01(0.0, 1.0), head(-kPi, kPi);
  const double deltas[] = {0.0,    1e-17, -1e-17, 1e-16, -1e-16, 4e-16, -4e-16, 1e-15,
                           -1e-15, 1e-13, -1e-13, 1e-11, -1e-11, 5e-10, -5e-10, 1e-9,
                           -1e-9,  2e-9,  -2e-9,  1e-6,  -1e-6,  0.3,   -0.3};
  long cases = 0, visible = 0, hidden = 0, in_band = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    double half = kPi * u01(rng);
    switch (trial % 10) {
      case 0:
        half = 0.5 * kPi;
        break;
      case 1:
        half = kPi;
        break;  // fov = 2 pi: everything
      case 2:
        half = std::nextafter(kPi, 0.0);
        break;  // just below pi
      case 3:
        half = 1e-6 * u01(rng) + 1e-300;
        break;  // very narrow
      case 4:
        half = 3.0 + 2.0 * u01(rng);
        break;  // fov/2 > pi
      default:
        break;
    }
    const double range = 1.0 + 30.0 * u01(rng);
    const double sigma = 0.01 + 0.2 * u01(rng);
    const double rx = 50.0 * (u01(rng) - 0.5), ry = 50.0 * (u01(rng) - 0.5);
    double rphi = head(rng);
    if (trial % 7 == 0) rphi = kPi;  // heading on the wrap point
    if (trial % 7 == 1) rphi = std::nextafter(-kPi, 0.0);
    const double ch = std::cos(rphi), sh = std::sin(rphi);
    const detail::FieldOfView fov(half);
    for (double delta : deltas) {
      for (double side : {1.0, -1.0}) {
        double d =
            range * (trial % 13 == 0 ? 1.0 : 1.2 * u01(rng));  // also beyond range, and at it
        if (trial % 17 == 0) d = 1e-7 * u01(rng);              // very close
        const double a = rphi + side * (half + delta);
        const double tx = rx + d * std::cos(a), ty = ry + d * std::sin(a);
        {  // coverage: how often the band sends the decision to the reference expression
          const double dx = tx - rx, dy = ty - ry, r = std::sqrt(dx * dx + dy * dy);
          const double g =
              fov.cos_half * std::fabs(ch * dy - sh * dx) - fov.sin_half * (ch * dx + sh * dy);
          if (!fov.everything && r > 0.0 && r <= range && std::fabs(g) <= detail::kFovBand * r)
            ++in_band;
        }
        Sym2 ref{1.0, 0.25, 2.0}, fast = ref;
        const bool vr = accumulate_information(rx, ry, rphi, tx, ty, half, range, sigma, ref);
        const bool vf = detail::accumulate_information_fast(rx, ry, rphi, ch, sh, tx, ty, fov,
                                                            range, sigma, fast);
        ASSERT_EQ(vr, vf) << "trial " << trial << " delta " << delta << " half " << half << " phi "
                          << rphi;
        ASSERT_TRUE(same_bits(ref, fast)) << "trial " << trial;
        ++cases;
        (vr ? visible : hidden) += 1;
      }
    }
  }
  // Exactly on the robot: r = 0 is never visible.
  Sym2 acc;
  EXPECT_FALSE(detail::accumulate_information_fast(1.0, 2.0, 0.3, std::cos(0.3), std::sin(0.3), 1.0,
                                                   2.0, detail::FieldOfView(1.0), 10.0, 0.1, acc));
  EXPECT_GT(visible, cases / 10);
  EXPECT_GT(hidden, cases / 10);
  EXPECT_GT(in_band, cases / 5) << "the reference fallback must be exercised";
  RecordProperty("in_band", static_cast<int>(in_band));
}

TEST(EetsExactness, FastFieldOfViewTestMatchesReferenceOnRandomGeometry) {
  std::mt19937_64 rng(102);
  std::uniform_real_distribution<double> u01(0.0, 1.0), head(-kPi, kPi);
  for (int trial = 0; trial < 300000; ++trial) {
    const double half = (trial % 5 == 0) ? 0.5 * kPi : kPi * u01(rng);
    const double rx = 40.0 * u01(rng), ry = 40.0 * u01(rng), rphi = head(rng);
    const double tx = 40.0 * u01(rng), ty = 40.0 * u01(rng);
    Sym2 ref, fast;
    const bool vr = accumulate_information(rx, ry, rphi, tx, ty, half, 25.0, 0.05, ref);
    const bool vf =
        detail::accumulate_information_fast(rx, ry, rphi, std::cos(rphi), std::sin(rphi), tx, ty,
                                            detail::FieldOfView(half), 25.0, 0.05, fast);
    ASSERT_EQ(vr, vf) << "trial " << trial;
    ASSERT_TRUE(same_bits(ref, fast)) << "trial " << trial;
  }
}

TEST(EetsExactness, CandidateSetsMatchSimulationBitForBit) {
  std::mt19937_64 rng(103);
  for (int trial = 0; trial < 600; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 3;
    o.max_targets = 4;
    o.max_lookahead = 3;
    o.max_turn_rate_options = 5;
    o.max_plans = 1e12;  // no joint search here
    PlanningProblem p = random_problem(rng, o);
    if (trial % 2 == 0) put_targets_on_fov_boundaries(p, rng);
    if (trial % 5 == 0) p.no_go_radius = 6.0;                  // clearance binds often
    if (trial % 7 == 0) p.robots[0].spec.sensor.fov = kTwoPi;  // everything in view
    if (trial % 11 == 0) {                                     // far from the origin
      for (auto& r : p.robots) r.pose.x += 1e6;
      for (auto& t : p.targets) t.estimate.x() += 1e6;
    }
    const int multiplier = 1 + trial % 3;
    expect_candidates_match_simulation(p, multiplier, "trial " + std::to_string(trial));
  }
}

TEST(EetsExactness, CandidateSetsDoNotDependOnWhatWasBuiltBefore) {
  // The cos/sin memo is shared by the trees of one plan; trees built in any order, alone or
  // inside a plan, must be the same.
  std::mt19937_64 rng(104);
  for (int trial = 0; trial < 40; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 3;
    o.max_targets = 3;
    o.max_plans = 1e12;
    PlanningProblem p = random_problem(rng, o);
    for (auto& r : p.robots) r.pose.phi = p.robots[0].pose.phi;  // shared headings
    std::vector<detail::CandidateSet> first;
    for (std::size_t i = 0; i < p.robots.size(); ++i)
      first.push_back(detail::build_candidates(p, i, 1));
    (void)make_planner(PlanningMode::centralised, PlanningMethod::eets)->plan(p, Deadline::none());
    for (std::size_t i = p.robots.size(); i-- > 0;) {
      const detail::CandidateSet again = detail::build_candidates(p, i, 1);
      ASSERT_EQ(again.information.size(), first[i].information.size());
      for (std::size_t k = 0; k < again.information.size(); ++k)
        ASSERT_TRUE(same_bits(again.information[k], first[i].information[k])) << "trial " << trial;
      for (std::size_t k = 0; k < again.count; ++k)
        ASSERT_EQ(bits(again.clearance[k]), bits(first[i].clearance[k]));
    }
  }
}

TEST(EetsExactness, TargetsOnFieldOfViewBoundariesMatchReference) {
  std::mt19937_64 rng(105);
  for (int trial = 0; trial < 400; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 3;
    o.max_targets = 3;
    o.max_plans = 3000;
    PlanningProblem p = random_problem(rng, o);
    put_targets_on_fov_boundaries(p, rng);
    expect_matches_reference(p, "trial " + std::to_string(trial));
  }
}

TEST(EetsExactness, SymmetricLayoutsWithExactTiesMatchReference) {
  // Robots on the x axis heading along it, targets on the axis, isotropic priors: turning
  // left and right tie exactly (antisymmetric options), in J and in the tie-break sum, so the
  // lexicographically smallest options must win; several robots multiply the ties.
  int ties = 0;
  for (int variant = 0; variant < 24; ++variant) {
    PlanningProblem p;
    p.lookahead = 2 + variant % 2;
    p.turn_rate_options = 3 + 2 * (variant % 2 == 0 && variant % 3 == 0);
    p.substeps = 1 + variant % 4;
    p.no_go_radius = (variant % 3) * 0.5;
    const int n = 1 + variant % 3;
    if (std::pow(p.turn_rate_options, p.lookahead * n) > 2e4) p.turn_rate_options = 3;
    if (std::pow(p.turn_rate_options, p.lookahead * n) > 2e4) p.lookahead = 2;
    for (int i = 0; i < n; ++i) {
      PlanningRobot r;
      r.spec.id = "r" + std::to_string(i);
      r.spec.speed = 1.0;
      r.spec.max_turn_rate = 0.6;
      r.spec.sensor = {variant % 4 == 0 ? kPi : 0.5 * kPi, 20.0, 0.05};
      r.pose = {-5.0 * i, 0.0, 0.0};
      p.robots.push_back(r);
    }
    p.targets.push_back({"t1", {10.0, 0.0}, Eigen::Matrix2d::Identity()});
    if (variant % 2 == 1)
      p.targets.push_back({"t2", {-30.0, 0.0}, 2.0 * Eigen::Matrix2d::Identity()});
    if (variant % 5 == 2) p.targets.push_back({"far", {500.0, 0.0}, Eigen::Matrix2d::Identity()});
    const ReferenceResult ref = reference_search(p);
    if (ref.ties >= 2) ++ties;
    expect_matches_reference(p, "variant " + std::to_string(variant));
  }
  EXPECT_GT(ties, 12) << "the layouts must produce exact ties";
}

TEST(EetsExactness, TargetsSeenByOneRobotOnlyMatchReference) {
  // Robots far apart, each with its own targets (and some that nobody sees): the exact
  // per-target caps, the viability of candidates and the tie-break bound all apply. The
  // binding target is often seen by the last robot only, so J ties across all the other
  // robots' choices and the tie-break sum decides (the n = 4 "east" situation).
  std::mt19937_64 rng(106);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int capped_layouts = 0;
  for (int trial = 0; trial < 60; ++trial) {
    PlanningProblem p;
    const int n = 2 + trial % 3;
    p.lookahead = 2;
    p.turn_rate_options = 3;
    p.substeps = 1 + trial % 3;
    p.no_go_radius = (trial % 4 == 0) ? 3.0 : 0.5 * u01(rng);
    p.objective = trial % 6 == 4   ? ObjectiveKind::logdet
                  : trial % 6 == 5 ? ObjectiveKind::trace_cov
                                   : ObjectiveKind::min_eig;
    for (int i = 0; i < n; ++i) {
      PlanningRobot r;
      r.spec.id = "r" + std::to_string(i);
      r.spec.speed = 0.8 + 0.4 * u01(rng);
      r.spec.max_turn_rate = 0.3 + 0.5 * u01(rng);
      r.spec.sensor = {kPi * (0.6 + 0.8 * u01(rng)), 12.0, 0.05};
      r.pose = {200.0 * i, 0.0, 0.4 * (u01(rng) - 0.5)};
      p.robots.push_back(r);
      const int own = 1 + static_cast<int>(rng() % 2);
      for (int k = 0; k < own; ++k) {
        // The last robot's first target gets a weak prior: it binds J.
        const double w = (i == n - 1 && k == 0) ? 0.2 : 1.0 + 3.0 * u01(rng);
        p.targets.push_back({"t" + std::to_string(i) + "_" + std::to_string(k),
                             {200.0 * i + 6.0 + 4.0 * u01(rng), 6.0 * (u01(rng) - 0.5)},
                             w * Eigen::Matrix2d::Identity()});
      }
    }
    if (trial % 3 == 0)
      p.targets.push_back({"nobody", {-1000.0, 5.0}, 3.0 * Eigen::Matrix2d::Identity()});
    if (trial % 5 == 1) {  // a target two robots share
      p.robots[1].pose = {6.0, 30.0, -1.2};
    }
    if (p.objective == ObjectiveKind::min_eig) ++capped_layouts;
    expect_matches_reference(p, "trial " + std::to_string(trial));
  }
  EXPECT_GT(capped_layouts, 30);
}

TEST(EetsExactness, RandomProblemsWithManyRobotsMatchReference) {
  std::mt19937_64 rng(107);
  for (int trial = 0; trial < 120; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 4;
    o.max_targets = 4;
    o.max_lookahead = 2;
    o.max_turn_rate_options = 3;
    o.max_plans = 7000;
    PlanningProblem p = random_problem(rng, o);
    if (trial % 4 == 1) p.objective = ObjectiveKind::logdet;
    if (trial % 4 == 2) p.objective = ObjectiveKind::trace_cov;
    if (trial % 3 == 0) put_targets_on_fov_boundaries(p, rng);
    expect_matches_reference(p, "trial " + std::to_string(trial));
  }
}

TEST(EetsExactness, DecentralisedMatchesPerRobotReference) {
  std::mt19937_64 rng(108);
  const auto planner = make_planner(PlanningMode::decentralised, PlanningMethod::eets);
  for (int trial = 0; trial < 60; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 3;
    o.max_targets = 3;
    o.max_turn_rate_options = 5;
    o.max_plans = 1e9;
    PlanningProblem p = random_problem(rng, o);
    if (trial % 2 == 0) put_targets_on_fov_boundaries(p, rng);
    const PlanResult r = planner->plan(p, Deadline::none());
    ASSERT_TRUE(r.ok());
    for (std::size_t i = 0; i < p.robots.size(); ++i) {
      PlanningProblem alone = p;
      alone.robots = {p.robots[i]};
      const ReferenceResult ref = reference_search(alone);
      if (!silent(r.robots[i])) {
        EXPECT_EQ(r.robots[i].option_indices, ref.options[0]) << "trial " << trial;
      }
    }
  }
}

TEST(EetsExactness, TinyTieBreakDifferencesUnderACappedObjectiveMatchReference) {
  // J is capped by a target nobody sees, so every plan ties on J and the tie-break sum
  // decides; the robots see far targets with a huge sigma, so the candidates' tie-break sums
  // differ by ~1e-11, far below the pruning margin but far above rounding. Only a bound that
  // keeps its margin on the safe side finds the reference's plan.
  std::mt19937_64 rng(109);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int distinct = 0;
  for (int trial = 0; trial < 24; ++trial) {
    PlanningProblem p;
    const int n = 2 + trial % 2;
    p.lookahead = 2;
    p.turn_rate_options = 3;
    p.substeps = 2;
    p.no_go_radius = 0.0;
    for (int i = 0; i < n; ++i) {
      PlanningRobot r;
      r.spec.id = "r" + std::to_string(i);
      r.spec.speed = 1.0 + u01(rng);
      r.spec.max_turn_rate = 0.6;
      r.spec.sensor = {kPi * (0.6 + 0.3 * u01(rng)), 1000.0, 100.0};
      r.pose = {0.0, 3000.0 * i, 0.5 * (u01(rng) - 0.5)};  // out of each other's range
      p.robots.push_back(r);
      Eigen::Matrix2d prior;
      prior << 1.0 + u01(rng), 0.1 * u01(rng), 0.1 * u01(rng), 3.0;
      prior(1, 0) = prior(0, 1);
      const double a = 0.8 * (u01(rng) - 0.5);
      p.targets.push_back({"far" + std::to_string(i),
                           {300.0 * std::cos(a), 3000.0 * i + 300.0 * std::sin(a)},
                           prior});
    }
    p.targets.insert(p.targets.begin() + trial % 2,
                     TargetBelief{"nobody", {-5000.0, 0.0}, 0.5 * Eigen::Matrix2d::Identity()});
    const ReferenceResult ref = reference_search(p);
    if (ref.ties == 1) ++distinct;
    expect_matches_reference(p, "trial " + std::to_string(trial));
  }
  EXPECT_GT(distinct, 12) << "the tie-break sums must differ";
}

TEST(EetsExactness, ManyCandidatesPerRobotMatchReference) {
  // >= 128 sequences for the last robot: its loop runs in directional order with an early
  // exit (the N_omega = 9 case). Two robots, so the reference stays affordable.
  std::mt19937_64 rng(110);
  int big = 0;
  for (int trial = 0; trial < 10; ++trial) {
    vantage::testing::RandomProblemOptions o;
    o.max_robots = 2;
    o.max_targets = 3;
    o.max_plans = 1e9;
    PlanningProblem p = random_problem(rng, o);
    p.robots.resize(1);
    PlanningRobot second = p.robots[0];
    second.spec.id = "r2";
    second.pose.x += 4.0;
    second.pose.phi = -second.pose.phi;
    p.robots.push_back(second);
    p.lookahead = 3;
    p.turn_rate_options = 5 + trial % 2;  // 125 or 216 sequences per robot
    if (trial % 2 == 0) p.turn_rate_options = 6;
    if (trial % 3 == 0) put_targets_on_fov_boundaries(p, rng);
    if (std::pow(p.turn_rate_options, p.lookahead) >= 128) ++big;
    expect_matches_reference(p, "trial " + std::to_string(trial));
  }
  EXPECT_GE(big, 5);
}
