// Ros2Gate (docs/ros2.md, "Faults"): what an agent accepts from a ROS 2 robot, without DDS.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vantage/agent/ros2_gate.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/angles.hpp"

namespace vantage::agent {
namespace {

struct CapturedLog final : LogSink {
  std::vector<std::string> lines;
  void write(LogLevel /*level*/, std::string_view message) override { lines.emplace_back(message); }
};

const Scenario& scenario() {
  static const Scenario s =
      load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
  return s;
}

OdometryReading at(double stamp, double x, double y, double yaw) {
  return {stamp, x, y, 0.0, 0.0, std::sin(yaw / 2.0), std::cos(yaw / 2.0)};
}

TEST(Ros2Gate, YawOfAQuaternionAboutZ) {
  for (const double yaw : {0.0, 0.5, -1.2, 3.0, kPi}) {
    const OdometryReading r = at(0.0, 0.0, 0.0, yaw);
    EXPECT_NEAR(wrap_angle(yaw_of(r.qx, r.qy, r.qz, r.qw) - yaw), 0.0, 1e-12) << yaw;
  }
}

TEST(Ros2Gate, RejectsEachKindOfBadOdometryCountedAndLoggedOnce) {
  CapturedLog log;
  Ros2Gate gate(scenario(), scenario().robots[0], Logger(log), "rt/r1/odom", "rt/r1/bearings");
  const double now = 1000.0;  // speed 1 m/s, step 1 s
  ASSERT_TRUE(gate.admit(at(now, 1.0, 2.0, 0.3), now));
  const auto good = gate.admit(at(now + 0.1, 1.1, 2.0, 0.3), now + 0.1);
  ASSERT_TRUE(good);
  EXPECT_NEAR(good->phi, 0.3, 1e-12);
  for (int i = 0; i < 5; ++i) {
    EXPECT_FALSE(
        gate.admit(at(now + 0.1, std::numeric_limits<double>::quiet_NaN(), 2.0, 0.3), now + 0.1));
    EXPECT_FALSE(gate.admit(at(now + 0.1, 50.0, 2.0, 0.3), now + 0.1));  // a jump
    EXPECT_FALSE(gate.admit(at(now + 60.0, 1.1, 2.0, 0.3), now + 0.1));  // the future
    EXPECT_FALSE(gate.admit(at(now - 10.0, 1.1, 2.0, 0.3), now + 0.1));  // far past
    EXPECT_FALSE(gate.admit(OdometryReading{now + 0.1, 1.1, 2.0, 0.0, 0.0, 0.0, 2.0},
                            now + 0.1));  // not a unit quaternion
  }
  EXPECT_EQ(gate.rejected_total(), 25u);
  EXPECT_EQ(log.lines.size(),
            4u);  // jump and quaternion are both out of range: once per topic and reason
  const RejectCounts counts = gate.take_rejected();
  EXPECT_EQ(counts.count(RejectReason::non_finite), 5u);
  EXPECT_EQ(counts.count(RejectReason::out_of_range), 10u);
  EXPECT_EQ(counts.count(RejectReason::future_step), 5u);
  EXPECT_EQ(counts.count(RejectReason::stale_step), 5u);
  EXPECT_EQ(gate.take_rejected().total(), 0u);
  // A robot that really moved as far as it can is accepted.
  EXPECT_TRUE(gate.admit(at(now + 1.1, 2.1, 2.0, 0.3), now + 1.1));
}

TEST(Ros2Gate, RejectsScansOfUnknownTargetsNonFiniteOrDuplicateBearings) {
  CapturedLog log;
  Ros2Gate gate(scenario(), scenario().robots[0], Logger(log), "rt/r1/odom", "rt/r1/bearings");
  const double now = 1000.0;
  EXPECT_TRUE(gate.admit(ScanReading{now, {{"t1", 0.5}, {"t2", -3.0}}}, now));
  EXPECT_FALSE(gate.admit(ScanReading{now, {{"t9", 0.5}}}, now));
  EXPECT_FALSE(gate.admit(ScanReading{now, {{"t1", std::nan("")}}}, now));
  EXPECT_FALSE(gate.admit(ScanReading{now, {{"t1", 4.0}}}, now));
  EXPECT_FALSE(gate.admit(ScanReading{now, {{"t1", 0.1}, {"t1", 0.2}}}, now));
  EXPECT_FALSE(gate.admit(ScanReading{now + 5.0, {{"t1", 0.1}}}, now));
  EXPECT_EQ(gate.rejected_total(), 5u);
  ASSERT_FALSE(log.lines.empty());
  EXPECT_NE(log.lines[0].find("rejected a sample of rt/r1/bearings: unknown target id 't9'"),
            std::string::npos)
      << log.lines[0];
}

}  // namespace
}  // namespace vantage::agent
