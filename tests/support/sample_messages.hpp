#pragma once
// Sample core messages with awkward but valid values (denormals, -0.0, values next to pi),
// shared by the validation unit tests and the DDS round-trip tests.

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "vantage/protocol/messages.hpp"

namespace vantage::test {

/// prefix + number, built by appending: `"t" + std::to_string(i)` trips GCC 12's false
/// -Wrestrict (PR 105329).
inline std::string numbered(const char* prefix, long long number) {
  std::string out(prefix);
  out += std::to_string(number);
  return out;
}

// Awkward but valid values: every double must cross bit for bit.
inline const double kTiny = std::numeric_limits<double>::denorm_min();
inline const double kHuge = std::numeric_limits<double>::max();
inline const double kAlmostPi = std::nextafter(std::numbers::pi, 0.0);

inline RobotSpec sample_robot() {
  return RobotSpec{"r1", Pose{0.1, -0.0, kAlmostPi}, 1.0 / 3.0, 0.6,
                   SensorSpec{std::numbers::pi, 20.000000000000004, 0.05}};
}

inline ObservationsMsg sample_observations() {
  return ObservationsMsg{.robot_id = "r1",
                         .k = 3,
                         .pose = Pose{-1e-300, kHuge, -kAlmostPi},
                         .bearings = {{"t1", kTiny}, {"t2", -std::numbers::pi}, {"t3", -0.0}}};
}

inline PlanMsg sample_plan() {
  return PlanMsg{.robot_id = "r2",
                 .k = 4,
                 .plan = {.controls = {-0.6, 0.0, 0.6000000000000001}, .step_multiplier = 2},
                 .objective = 1.2345678901234567e-5,
                 .tiebreak = -0.0,
                 .seconds = 0.015625,
                 .source = PlanSource::agent,
                 .bound = 1.2345678901234569e-5};
}

/// r1 hands the descent of step 6 among three robots to r2 (whose turn it is).
inline ProposalMsg sample_proposal() {
  ProposalMsg m;
  m.to_robot_id = "r2";
  m.from_robot_id = "r1";
  m.k = 6;
  m.negotiators = 3;
  m.round = 2;
  m.turn = 1;
  m.finished = false;
  m.warm = true;  // not the default: the conversion must carry it
  m.improvements = 1;
  m.moves = 2;
  m.alone = {
      {{0.6, -0.0, -0.6000000000000001}, 1}, {{-0.4, 0.4, 0.0}, 3}, {{1e-300, -1e-300, 0.25}, 1}};
  m.current = {{{0.6, -0.0, 0.6}, 1}, {{-0.4, 0.4, 0.0}, 3}, {{0.0, 0.0, -0.0}, 2}};
  m.searched_at = {1, -1, 0};
  m.changed_at = {1, 0, 2};
  return m;
}

inline TargetsMsg sample_targets() {
  TargetsMsg msg{.source = "planner", .k = 5, .targets = {}, .fused = {{"r1", 5}, {"r2", 4}}};
  TargetBelief t1;
  t1.id = "t1";
  t1.estimate = Eigen::Vector2d(9.000000000000002, -6.0);
  t1.information << 1.0, 1.4142135623730951, 1.4142135623730951, 4.0;
  TargetBelief t2;
  t2.id = "t2";
  t2.estimate = Eigen::Vector2d(kTiny, 1e300);
  t2.information << 1e-3, -kTiny, -kTiny, 7.5;
  msg.targets = {t1, t2};
  return msg;
}

inline ClockMsg sample_clock() {
  return ClockMsg{.k = 80, .finished = true, .live_robots = {"r1", "r2"}, .planner_plans = false};
}

inline TruthMsg sample_truth() {
  TruthMsg msg;
  msg.target_id = "t2";
  msg.position = Eigen::Vector2d(10.0, 0.30000000000000004);
  return msg;
}

inline DoneMsg sample_done() {
  return DoneMsg{.robot_id = "r1",
                 .k = 6,
                 .omega = -0.3,
                 .pose = Pose{1.5, 2.5, -3.0},
                 .plan_source = PlanSource::held,
                 .controls = {-0.3, -0.0, kTiny}};
}

}  // namespace vantage::test
