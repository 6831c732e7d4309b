// Validation of single samples (vantage/protocol/validate.hpp): what every receiver (the DDS
// Bus, node logic) refuses, with which reason, before any protocol gate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "sample_messages.hpp"
#include "vantage/protocol/validate.hpp"

namespace {

using namespace vantage;
using namespace vantage::test;
constexpr double kPi = std::numbers::pi;

RejectReason reason_of(const std::optional<Rejection>& rejection) {
  return rejection ? rejection->reason : RejectReason::bad_id;
}

TEST(Validate, AcceptsTheSampleMessages) {
  EXPECT_FALSE(validate(sample_robot()));
  EXPECT_FALSE(validate(sample_observations()));
  EXPECT_FALSE(validate(sample_plan()));
  EXPECT_FALSE(validate(sample_targets()));
  EXPECT_FALSE(validate(sample_clock()));
  EXPECT_FALSE(validate(sample_truth()));
  EXPECT_FALSE(validate(sample_done()));
  EXPECT_FALSE(validate(sample_proposal()));
  EXPECT_FALSE(validate(ObservationsMsg{.robot_id = "r1", .k = 0, .pose = Pose{}, .bearings = {}}))
      << "k = 0 carries no bearings";
}

TEST(Validate, RejectsBadProposals) {
  auto proposal = sample_proposal();
  proposal.current[2].controls[1] = std::numeric_limits<double>::quiet_NaN();
  auto rejection = validate(proposal);
  EXPECT_EQ(reason_of(rejection), RejectReason::non_finite);
  ASSERT_TRUE(rejection);
  EXPECT_NE(rejection->detail.find("current[2]"), std::string::npos) << rejection->detail;
  proposal = sample_proposal();
  proposal.alone[0].controls[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(reason_of(validate(proposal)), RejectReason::non_finite);
  proposal = sample_proposal();
  proposal.current[1].step_multiplier = 0;
  EXPECT_EQ(reason_of(validate(proposal)), RejectReason::out_of_range);
  proposal = sample_proposal();
  proposal.current.pop_back();
  EXPECT_EQ(reason_of(validate(proposal)), RejectReason::out_of_range) << "a plan per negotiator";
  proposal = sample_proposal();
  proposal.changed_at.push_back(0);
  EXPECT_EQ(reason_of(validate(proposal)), RejectReason::out_of_range);
  proposal = sample_proposal();
  proposal.negotiators = 0;
  EXPECT_EQ(reason_of(validate(proposal)), RejectReason::out_of_range);
  proposal = sample_proposal();
  proposal.round = 0;
  EXPECT_EQ(reason_of(validate(proposal)), RejectReason::out_of_range);
  proposal = sample_proposal();
  proposal.moves = -1;
  EXPECT_EQ(reason_of(validate(proposal)), RejectReason::out_of_range);
  proposal = sample_proposal();
  proposal.from_robot_id = proposal.to_robot_id;
  EXPECT_EQ(reason_of(validate(proposal)), RejectReason::out_of_range) << "handed to itself";
  proposal = sample_proposal();
  proposal.current[0].controls.clear();
  EXPECT_FALSE(validate(proposal)) << "a robot without a plan yet (its greedy turn to come)";
  proposal = sample_proposal();
  proposal.k = -2;
  EXPECT_TRUE(validate(proposal));
  proposal = sample_proposal();
  proposal.to_robot_id = "r9";
  EXPECT_EQ(reason_of(validate(proposal, KnownIds({"r1", "r2"}, {"t1"}))),
            RejectReason::unknown_id);
  proposal = sample_proposal();
  proposal.from_robot_id = "r9";
  EXPECT_EQ(reason_of(validate(proposal, KnownIds({"r1", "r2"}, {"t1"}))),
            RejectReason::unknown_id);
}

TEST(Validate, RejectsNonFiniteNumbersAnywhere) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  auto obs = sample_observations();
  obs.bearings[2].bearing = nan;
  auto rejection = validate(obs);
  ASSERT_TRUE(rejection);
  EXPECT_EQ(rejection->reason, RejectReason::non_finite);
  EXPECT_NE(rejection->detail.find("bearing to target 't3'"), std::string::npos)
      << rejection->detail;

  obs = sample_observations();
  obs.pose.phi = -inf;
  EXPECT_EQ(reason_of(validate(obs)), RejectReason::non_finite);

  auto robot = sample_robot();
  robot.sensor.range = inf;
  EXPECT_EQ(reason_of(validate(robot)), RejectReason::non_finite);

  auto plan = sample_plan();
  plan.plan.controls[1] = nan;
  EXPECT_EQ(reason_of(validate(plan)), RejectReason::non_finite);
  plan = sample_plan();
  plan.objective = inf;
  EXPECT_EQ(reason_of(validate(plan)), RejectReason::non_finite);

  auto targets = sample_targets();
  targets.targets[1].information(1, 1) = nan;
  EXPECT_EQ(reason_of(validate(targets)), RejectReason::non_finite);
  targets = sample_targets();
  targets.targets[0].estimate.y() = inf;
  EXPECT_EQ(reason_of(validate(targets)), RejectReason::non_finite);

  auto truth = sample_truth();
  truth.position.x() = nan;
  EXPECT_EQ(reason_of(validate(truth)), RejectReason::non_finite);

  auto done = sample_done();
  done.omega = nan;
  EXPECT_EQ(reason_of(validate(done)), RejectReason::non_finite);
}

TEST(Validate, RejectsBadIds) {
  auto obs = sample_observations();
  obs.robot_id = "";
  EXPECT_EQ(reason_of(validate(obs)), RejectReason::bad_id);
  obs.robot_id = std::string(kMaxIdLength, 'r');
  EXPECT_FALSE(validate(obs)) << "64 characters are fine";
  obs.robot_id = std::string(kMaxIdLength + 1, 'r');
  EXPECT_EQ(reason_of(validate(obs)), RejectReason::bad_id);
  obs.robot_id = "r\n1";
  EXPECT_EQ(reason_of(validate(obs)), RejectReason::bad_id);

  obs = sample_observations();
  obs.bearings[0].target_id = "";
  EXPECT_EQ(reason_of(validate(obs)), RejectReason::bad_id);

  auto targets = sample_targets();
  targets.source = std::string(100, 's');
  EXPECT_EQ(reason_of(validate(targets)), RejectReason::bad_id);

  auto truth = sample_truth();
  truth.target_id = "";
  EXPECT_EQ(reason_of(validate(truth)), RejectReason::bad_id);
}

TEST(Validate, RejectsOversizeSequences) {
  ObservationsMsg obs{.robot_id = "r1", .k = 1, .pose = Pose{}, .bearings = {}};
  for (std::size_t i = 0; i < kMaxSequenceLength; ++i) {
    obs.bearings.push_back({numbered("t", static_cast<long long>(i)), 0.0});
  }
  EXPECT_FALSE(validate(obs)) << "4096 bearings are fine";
  obs.bearings.push_back({"extra", 0.0});
  EXPECT_EQ(reason_of(validate(obs)), RejectReason::oversize);

  PlanMsg plan = sample_plan();
  plan.plan.controls.assign(kMaxSequenceLength + 1, 0.0);
  EXPECT_EQ(reason_of(validate(plan)), RejectReason::oversize);
}

TEST(Validate, RejectsNegativeSteps) {
  auto obs = sample_observations();
  obs.k = -1;
  EXPECT_EQ(reason_of(validate(obs)), RejectReason::negative_step);
  EXPECT_EQ(reason_of(validate(ClockMsg{.k = -3, .finished = false, .live_robots = {}})),
            RejectReason::negative_step);
  auto done = sample_done();
  done.k = -1;
  EXPECT_EQ(reason_of(validate(done)), RejectReason::negative_step);
  auto plan = sample_plan();
  plan.k = -1;
  EXPECT_EQ(reason_of(validate(plan)), RejectReason::negative_step);
  auto targets = sample_targets();
  targets.k = -1;
  EXPECT_EQ(reason_of(validate(targets)), RejectReason::negative_step);
}

TEST(Validate, RejectsValuesOutOfRange) {
  auto robot = sample_robot();
  robot.speed = 0.0;
  EXPECT_EQ(reason_of(validate(robot)), RejectReason::out_of_range);
  robot = sample_robot();
  robot.sensor.bearing_sigma = -0.05;
  EXPECT_EQ(reason_of(validate(robot)), RejectReason::out_of_range);
  robot = sample_robot();
  robot.sensor.range = 0.0;
  EXPECT_EQ(reason_of(validate(robot)), RejectReason::out_of_range);
  robot = sample_robot();
  robot.sensor.fov = 7.0;
  EXPECT_EQ(reason_of(validate(robot)), RejectReason::out_of_range);
  robot = sample_robot();
  robot.max_turn_rate = -0.1;
  EXPECT_EQ(reason_of(validate(robot)), RejectReason::out_of_range);
  robot = sample_robot();
  robot.max_turn_rate = 0.0;
  EXPECT_FALSE(validate(robot)) << "a robot that cannot turn is fine";

  auto obs = sample_observations();
  obs.bearings[0].bearing = 3.5;
  EXPECT_EQ(reason_of(validate(obs)), RejectReason::out_of_range);

  auto plan = sample_plan();
  plan.plan.step_multiplier = 0;
  EXPECT_EQ(reason_of(validate(plan)), RejectReason::out_of_range);
  plan = sample_plan();
  plan.plan.controls.clear();
  EXPECT_EQ(reason_of(validate(plan)), RejectReason::out_of_range);
  plan = sample_plan();
  plan.seconds = -1.0;
  EXPECT_EQ(reason_of(validate(plan)), RejectReason::out_of_range);
  plan = sample_plan();
  plan.bound = plan.objective * 0.5;  // a bound below the plan's own J proves nothing
  EXPECT_EQ(reason_of(validate(plan)), RejectReason::out_of_range);
  plan.bound = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(reason_of(validate(plan)), RejectReason::out_of_range);
  plan.bound = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(validate(plan)) << "+infinity: no bound known";
  plan.bound = plan.objective;
  EXPECT_FALSE(validate(plan)) << "a complete search: bound == objective";

  auto targets = sample_targets();
  targets.targets[0].information << 1.0, 2.0, 2.0, 1.0;  // indefinite
  EXPECT_EQ(reason_of(validate(targets)), RejectReason::out_of_range);
  targets = sample_targets();
  targets.targets[0].information(1, 0) = 0.0;  // not symmetric
  EXPECT_EQ(reason_of(validate(targets)), RejectReason::out_of_range);
}

TEST(Validate, PlanSourcesAndTheControlsADoneReports) {
  auto plan = sample_plan();
  plan.source = PlanSource::held;
  ASSERT_TRUE(validate(plan));
  EXPECT_EQ(validate(plan)->detail, "plan source 'held' (a held plan is never sent)");
  plan.source = static_cast<PlanSource>(7);
  EXPECT_EQ(validate(plan)->detail, "unknown plan source 7");
  auto done = sample_done();
  done.plan_source = static_cast<PlanSource>(3);
  EXPECT_EQ(validate(done)->detail, "unknown plan source 3");
  done = sample_done();
  done.controls.clear();
  EXPECT_EQ(validate(done)->detail, "empty controls");
  done = sample_done();
  done.controls[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(reason_of(validate(done)), RejectReason::non_finite);
  done = sample_done();
  done.omega = 0.25;
  EXPECT_EQ(validate(done)->detail, "omega 0.25 is not the first of its controls (-0.3)");
  done = sample_done();
  done.controls.assign(kMaxSequenceLength + 1, done.omega);
  EXPECT_EQ(reason_of(validate(done)), RejectReason::oversize);
}

TEST(Validate, RejectsDuplicateTargets) {
  auto obs = sample_observations();
  obs.bearings.push_back({"t2", 0.5});
  EXPECT_EQ(reason_of(validate(obs)), RejectReason::duplicate_id);
  auto targets = sample_targets();
  targets.targets.push_back(targets.targets[0]);
  EXPECT_EQ(reason_of(validate(targets)), RejectReason::duplicate_id);
  EXPECT_EQ(
      reason_of(validate(ClockMsg{.k = 3, .finished = false, .live_robots = {"r1", "r2", "r1"}})),
      RejectReason::duplicate_id);
}

TEST(Validate, ClockLiveRobotsAreCheckedIds) {
  EXPECT_FALSE(validate(ClockMsg{.k = 3, .finished = false, .live_robots = {}}))
      << "no live robot is a valid clock";
  EXPECT_EQ(reason_of(validate(ClockMsg{.k = 3, .finished = false, .live_robots = {""}})),
            RejectReason::bad_id);
  const KnownIds known({"r1", "r2"}, {});
  EXPECT_FALSE(validate(sample_clock(), known));
  EXPECT_EQ(
      reason_of(validate(ClockMsg{.k = 3, .finished = false, .live_robots = {"r1", "r3"}}, known)),
      RejectReason::unknown_id);
  ClockMsg crowded{.k = 3, .finished = false, .live_robots = {}};
  for (std::size_t i = 0; i <= kMaxSequenceLength; ++i) {
    crowded.live_robots.push_back(numbered("r", static_cast<long long>(i)));
  }
  EXPECT_EQ(reason_of(validate(crowded)), RejectReason::oversize);
}

TEST(Validate, KnownIdsFilterRobotsAndTargets) {
  const KnownIds known({"r2", "r1"}, {"t3", "t1", "t2"});
  EXPECT_FALSE(validate(sample_observations(), known));

  auto obs = sample_observations();
  obs.robot_id = "x";
  auto rejection = validate(obs, known);
  ASSERT_TRUE(rejection);
  EXPECT_EQ(rejection->reason, RejectReason::unknown_id);
  EXPECT_EQ(rejection->detail, "unknown robot id 'x'");

  obs = sample_observations();
  obs.bearings[0].target_id = "t9";
  rejection = validate(obs, known);
  ASSERT_TRUE(rejection);
  EXPECT_EQ(rejection->detail, "unknown target id 't9'");

  auto targets = sample_targets();
  EXPECT_FALSE(validate(targets, known)) << "source 'planner' is always accepted";
  targets.source = "r9";
  EXPECT_EQ(reason_of(validate(targets, known)), RejectReason::unknown_id);

  auto truth = sample_truth();
  truth.target_id = "t7";
  EXPECT_EQ(reason_of(validate(truth, known)), RejectReason::unknown_id);
  auto robot = sample_robot();
  robot.id = "r7";
  EXPECT_EQ(reason_of(validate(robot, known)), RejectReason::unknown_id);

  EXPECT_FALSE(validate(robot)) << "no known ids: every well-formed id passes";
}

TEST(Validate, PrintableIdIsSafeForLogs) {
  EXPECT_EQ(printable_id(""), "<empty>");
  EXPECT_EQ(printable_id("a\tb"), "a?b");
  EXPECT_EQ(printable_id(std::string(70, 'x')), std::string(64, 'x') + "...");
}

}  // namespace
