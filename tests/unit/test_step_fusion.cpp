// StepFusion (fusion_center.hpp): the fusing side of the planner and of every agent. Steps
// are fused strictly in order, however the samples arrive; a node that joins late rebuilds
// the earlier steps from the history, or starts from a fused state; only the steps kept are
// remembered; a shadow fuses exactly what the planner listed.
// Also held_controls() (turn_rate_plan.hpp), the plan a robot keeps to when it has none.
#include <gtest/gtest.h>

#include "vantage/estimation/filter.hpp"
#include "vantage/estimation/fusion_center.hpp"
#include "vantage/io/scenario.hpp"

using namespace vantage;

namespace {

Scenario two_robots() {
  return load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
}

/// A sample of robot `i` at step k, with one bearing to t1 (none at k = 0).
ObservationsMsg sample(const Scenario& s, std::size_t i, int k) {
  ObservationsMsg m{.robot_id = s.robots[i].id,
                    .k = k,
                    .pose = Pose{1.0 * k, 15.0 * static_cast<double>(i), 0.1},
                    .bearings = {}};
  if (k > 0) m.bearings.push_back({"t1", 0.05 * k + 0.3 * static_cast<double>(i)});
  return m;
}

/// The EIF by hand over the given samples of steps 1..last (each step from its samples).
FusedState by_hand(const Scenario& s, const std::vector<std::vector<ObservationsMsg>>& steps) {
  FusedState state = initial_state(s);
  for (std::size_t k = 1; k < steps.size(); ++k) {
    std::vector<FusionInput> inputs;
    for (const auto& m : steps[k]) {
      const auto i = static_cast<std::size_t>(robot_index(s, m.robot_id));
      for (const auto& b : m.bearings)
        inputs.push_back({i, 0, m.pose, s.robots[i].sensor.bearing_sigma, b.bearing});
    }
    state = fuse(state, inputs, static_cast<int>(k)).value();
  }
  return state;
}

const std::vector<std::string> kBoth{"r1", "r2"};

/// Step 0 of both robots opened and fused (the prior; bearings at k = 0 are refused).
void fuse_step_zero(const Scenario& s, StepFusion& f, RejectTally& tally) {
  f.open(0, kBoth, false, tally);
  f.add(sample(s, 0, 0), tally);
  f.add(sample(s, 1, 0), tally);
  ASSERT_TRUE(f.fuse_next(tally).has_value());
}

}  // namespace

TEST(StepFusion, FusesStepsInOrderWhateverOrderTheSamplesArriveIn) {
  const Scenario s = two_robots();
  StepFusion f(s, false);
  RejectTally tally;
  fuse_step_zero(s, f, tally);
  f.open(1, kBoth, false, tally);
  f.add(sample(s, 0, 1), tally);  // r2's sample of step 1 is late here...
  f.open(2, kBoth, true, tally);  // ...and the clock moves on
  f.add(sample(s, 0, 2), tally);
  f.add(sample(s, 1, 2), tally);
  EXPECT_FALSE(f.fuse_next(tally).has_value()) << "step 2 is complete but step 1 is not";
  f.add(sample(s, 1, 1), tally);  // not stale: step 1 is not fused yet
  const auto one = f.fuse_next(tally);
  ASSERT_TRUE(one.has_value());
  EXPECT_EQ(one->k, 1);
  EXPECT_FALSE(one->tag);
  const auto two = f.fuse_next(tally);
  ASSERT_TRUE(two.has_value());
  EXPECT_EQ(two->k, 2);
  EXPECT_TRUE(two->tag);
  EXPECT_EQ(two->fused, (std::vector<FusedSample>{{"r1", 2}, {"r2", 2}}));
  const FusedState expected =
      by_hand(s, {{}, {sample(s, 0, 1), sample(s, 1, 1)}, {sample(s, 0, 2), sample(s, 1, 2)}});
  EXPECT_EQ(f.state().targets[0].information, expected.targets[0].information);
  EXPECT_EQ(f.state().targets[0].estimate, expected.targets[0].estimate);
  EXPECT_EQ(tally.counts().total(), 0u);
  f.add(sample(s, 1, 1), tally);
  EXPECT_EQ(tally.counts().count(RejectReason::duplicate_sample), 1u);
}

TEST(StepFusion, ANodeThatJoinsLateRebuildsTheEarlierStepsFromTheHistory) {
  const Scenario s = two_robots();
  StepFusion f(s, false);
  RejectTally tally;
  // The history arrives before the first clock, partly.
  for (int k = 0; k <= 2; ++k) f.add(sample(s, 0, k), tally);
  f.add(sample(s, 1, 0), tally);
  ObservationsMsg beyond = sample(s, 1, 9);  // beyond the next step of the clock to come
  f.add(beyond, tally);
  EXPECT_EQ(tally.counts().total(), 0u) << "held until the first clock";
  f.open(3, kBoth, true, tally);
  EXPECT_EQ(tally.counts().count(RejectReason::future_step), 1u) << "gated when the clock came";
  for (int k = 1; k <= 2; ++k) f.add(sample(s, 1, k), tally);
  f.add(sample(s, 0, 3), tally);
  EXPECT_FALSE(f.fuse_next(tally).has_value())
      << "history steps wait for the first step of the clock";
  f.add(sample(s, 1, 3), tally);
  std::vector<int> fused;
  while (const auto step = f.fuse_next(tally)) {
    fused.push_back(step->k);
    EXPECT_EQ(step->history, step->k < 3);
  }
  EXPECT_EQ(fused, (std::vector<int>{0, 1, 2, 3}));
  std::vector<std::vector<ObservationsMsg>> steps(4);
  for (int k = 1; k <= 3; ++k)
    steps[static_cast<std::size_t>(k)] = {sample(s, 0, k), sample(s, 1, k)};
  const FusedState expected = by_hand(s, steps);
  EXPECT_EQ(f.state().targets[0].information, expected.targets[0].information);
}

TEST(StepFusion, ANodeThatJoinsFromAFusedStateFusesOnlyTheStepsAfterIt) {
  // docs/protocol.md, "Planner failover": a restarted planner starts from the agents' state.
  const Scenario s = two_robots();
  std::vector<std::vector<ObservationsMsg>> steps(7);
  for (int k = 1; k <= 6; ++k)
    steps[static_cast<std::size_t>(k)] = {sample(s, 0, k), sample(s, 1, k)};
  const FusedState at4 = by_hand(s, {steps.begin(), steps.begin() + 5});
  StepFusion f(s, false);
  RejectTally tally;
  f.await_state();
  f.add(sample(s, 0, 3), tally);  // the bounded history: steps 3.. only
  f.open(5, kBoth, false, tally);
  for (int k = 4; k <= 5; ++k) f.add(sample(s, 0, k), tally);
  for (int k = 3; k <= 5; ++k) f.add(sample(s, 1, k), tally);
  EXPECT_FALSE(f.fuse_next(tally).has_value()) << "nothing is fused before the state arrives";
  f.restore(at4);
  EXPECT_FALSE(f.awaiting_state());
  const auto five = f.fuse_next(tally);
  ASSERT_TRUE(five.has_value());
  EXPECT_EQ(five->k, 5);
  EXPECT_EQ(five->fused, (std::vector<FusedSample>{{"r1", 5}, {"r2", 5}}));
  EXPECT_FALSE(f.fuse_next(tally).has_value());
  f.open(6, kBoth, false, tally);
  f.add(sample(s, 0, 6), tally);
  f.add(sample(s, 1, 6), tally);
  ASSERT_TRUE(f.fuse_next(tally).has_value());
  const FusedState expected = by_hand(s, steps);
  EXPECT_EQ(f.state().targets[0].information, expected.targets[0].information);
  EXPECT_EQ(f.state().targets[0].estimate, expected.targets[0].estimate);
  f.add(sample(s, 0, 2), tally);  // history before the state: of no use, not counted
  EXPECT_EQ(tally.counts().total(), 0u);
}

TEST(StepFusion, RemembersTheSamplesOfTheStepsKeptOnly) {
  // messages.hpp kObservationStepsKept: real time fuses late samples, but not forever.
  Scenario s = two_robots();
  const int last = kObservationStepsKept + 10;
  s.steps = last;
  StepFusion f(s, true);
  RejectTally tally;
  for (int k = 0; k <= last; ++k) {
    f.open(k, {"r1"}, false, tally);
    f.add(sample(s, 0, k), tally);
    ASSERT_TRUE(f.fuse_next(tally).has_value()) << k;
  }
  f.add(sample(s, 0, last), tally);
  EXPECT_EQ(tally.counts().count(RejectReason::duplicate_sample), 1u)
      << "a recent step is remembered";
  f.add(sample(s, 0, 5), tally);
  EXPECT_EQ(tally.counts().count(RejectReason::stale_step), 1u)
      << "further back than the steps kept";
}

TEST(StepFusion, AShadowFusesWhatThePlannerListed) {
  const Scenario s = two_robots();
  for (const bool realtime : {false, true}) {
    SCOPED_TRACE(realtime ? "real time" : "lockstep");
    StepFusion f(s, realtime);
    RejectTally tally;
    f.open(0, kBoth, false, tally, true);
    f.add(sample(s, 0, 0), tally);
    f.add(sample(s, 1, 0), tally);
    EXPECT_FALSE(f.fuse_next(tally, 5).has_value())
        << "waits for the planner's list, deadline or not";
    f.follow(0, {{"r1", 0}, {"r2", 0}});
    ASSERT_TRUE(f.fuse_next(tally).has_value());
    f.open(1, kBoth, false, tally, true);
    f.add(sample(s, 0, 1), tally);
    f.add(sample(s, 1, 1), tally);
    f.follow(1, {{"r1", 1}});  // the planner fused r1's only (r2's was late for it)
    const auto one = f.fuse_next(tally);
    ASSERT_TRUE(one.has_value());
    EXPECT_EQ(one->fused, (std::vector<FusedSample>{{"r1", 1}}));
    // Step 2: the planner is lost before it lists anything; step 3 the agents fuse.
    f.open(2, kBoth, false, tally, true);
    f.add(sample(s, 0, 2), tally);
    f.add(sample(s, 1, 2), tally);
    f.open(3, kBoth, true, tally);
    f.stop_following(3);
    f.add(sample(s, 0, 3), tally);
    f.add(sample(s, 1, 3), tally);
    const auto two = f.fuse_next(tally);
    ASSERT_TRUE(two.has_value());
    const auto three = f.fuse_next(tally);
    ASSERT_TRUE(three.has_value());
    std::vector<std::vector<ObservationsMsg>> steps(4);
    steps[1] = {sample(s, 0, 1)};
    if (realtime) {
      // Step 2 is fused empty (the world recorded it without a fused state); its samples and
      // r2's late one of step 1 go into step 3.
      EXPECT_TRUE(two->fused.empty());
      EXPECT_EQ(three->fused,
                (std::vector<FusedSample>{{"r2", 1}, {"r1", 2}, {"r2", 2}, {"r1", 3}, {"r2", 3}}));
    } else {
      EXPECT_EQ(two->fused, (std::vector<FusedSample>{{"r1", 2}, {"r2", 2}}));
      steps[2] = {sample(s, 0, 2), sample(s, 1, 2)};
      steps[3] = {sample(s, 0, 3), sample(s, 1, 3)};
      const FusedState expected = by_hand(s, steps);
      EXPECT_EQ(f.state().targets[0].information, expected.targets[0].information);
    }
  }
}

TEST(StepFusion, ALostRobotIsNotWaitedForInStepsOpenedLater) {
  const Scenario s = two_robots();
  StepFusion f(s, false);
  RejectTally tally;
  f.drop("r2");  // its loss is known before a clock that still names it
  f.open(0, kBoth, false, tally);
  f.add(sample(s, 0, 0), tally);
  const auto zero = f.fuse_next(tally);
  ASSERT_TRUE(zero.has_value());
  EXPECT_EQ(zero->live, std::vector<std::string>{"r1"});
}

TEST(HeldControls, TheRestOfThePreviousPlanWithItsLastTurnRateRepeated) {
  EXPECT_EQ(held_controls({0.6, -0.6, 0.0}, 3), (std::vector<double>{-0.6, 0.0, 0.0}));
  EXPECT_EQ(held_controls(held_controls({0.6, -0.6, 0.3}, 3), 3),
            (std::vector<double>{0.3, 0.3, 0.3}));
  EXPECT_EQ(held_controls({0.2}, 3), (std::vector<double>{0.2}));
  EXPECT_EQ(held_controls({}, 4), (std::vector<double>{0.0, 0.0, 0.0, 0.0}))
      << "straight ahead without a plan";
}

TEST(StepFusion, AFilterThatLosesItsPrecisionFailsTheNodeAndFusesNothingMore) {
  // A prior far flatter than the scenario bounds allow and one bearing far more precise
  // (test_filter.cpp): the fused information of t1 loses its precision at step 1. The
  // failure is a value (docs/architecture.md, "The error rule"): the step is not handed out,
  // status() names the target and step, and the state stays the prior.
  Scenario s = two_robots();
  s.targets[0].information = 1e-20 * Eigen::Matrix2d::Identity();
  s.robots[0].sensor.bearing_sigma = 1e-12;
  StepFusion f(s, false);
  RejectTally tally;
  fuse_step_zero(s, f, tally);
  EXPECT_TRUE(f.status().ok());
  f.open(1, kBoth, false, tally);
  f.add(sample(s, 0, 1), tally);
  ObservationsMsg blind = sample(s, 1, 1);  // one bearing only: r1's
  blind.bearings.clear();
  f.add(blind, tally);
  EXPECT_FALSE(f.fuse_next(tally).has_value());
  ASSERT_FALSE(f.status().ok());
  EXPECT_EQ(f.status().code(), StatusCode::failed);
  EXPECT_NE(f.status().message().find("target 't1' at step 1: its information lost its precision"),
            std::string::npos)
      << f.status().message();
  EXPECT_EQ(f.state().k, 0);
  f.open(2, kBoth, false, tally);
  f.add(sample(s, 0, 2), tally);
  f.add(sample(s, 1, 2), tally);
  EXPECT_FALSE(f.fuse_next(tally).has_value()) << "nothing is fused after the failure";
}
