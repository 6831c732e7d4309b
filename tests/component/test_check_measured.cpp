// `vantage check` on measured poses (a ROS 2 robot's odometry, docs/record.md, docs/ros2.md):
// taken as recorded in a real-time record, an error in a lockstep one. That a real-time
// record of ROS 2 robots, whose poses do not follow the motion model, is accepted only for
// the mark is Ros2.Mission's (tests/integration/ros2_mission.sh).
#include <gtest/gtest.h>

#include <string>

#include "vantage/cli/check_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/io/scenario.hpp"

namespace vantage::cli {
namespace {

TEST(CheckMeasured, MeasuredPosesAreARealTimeRecordsOnly) {
  const Scenario s = load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
  auto record = simulate(s);
  for (auto& line : record) line.robots[0].measured = true;
  CheckOptions lockstep;
  const CheckReport refused = check_record(s, record, lockstep);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.problems[0].find("measured pose of 'r1' in a lockstep record"),
            std::string::npos)
      << refused.problems[0];
  CheckOptions realtime;
  realtime.realtime = true;
  const CheckReport accepted = check_record(s, record, realtime);
  EXPECT_TRUE(accepted.ok()) << accepted.summary();
}

}  // namespace
}  // namespace vantage::cli
