// The one vocabulary of refusals (vantage/protocol/reject.hpp) and the first gate of every node
// (admit() in vantage/protocol/node.hpp): typed reasons, counts, one log line per rejection.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "vantage/protocol/node.hpp"
#include "vantage/protocol/reject.hpp"
#include "vantage/protocol/validate.hpp"

namespace {

using namespace vantage;

struct CapturedLog final : LogSink {
  std::vector<std::pair<LogLevel, std::string>> lines;
  void write(LogLevel level, std::string_view message) override {
    lines.emplace_back(level, std::string(message));
  }
};

TEST(RejectCounts, SumsAndSummarisesMostFrequentFirst) {
  RejectCounts counts;
  EXPECT_EQ(counts.total(), 0u);
  EXPECT_EQ(counts.summary(), "");
  counts.add(RejectReason::non_finite);
  counts.add(RejectReason::future_step);
  counts.add(RejectReason::future_step);
  RejectCounts more;
  more.add(RejectReason::future_step);
  more.add(RejectReason::unknown_id);
  counts += more;
  EXPECT_EQ(counts.count(RejectReason::future_step), 3u);
  EXPECT_EQ(counts.count(RejectReason::stale_step), 0u);
  EXPECT_EQ(counts.total(), 5u);
  // Ties keep the order of the reasons.
  EXPECT_EQ(counts.summary(), "3 future step, 1 non-finite value, 1 unknown id");
}

TEST(RejectTally, CountsByReasonAndLogsOneWarningPerRejection) {
  CapturedLog log;
  RejectTally tally{Logger(log)};
  tally.reject("observations of 'r1' at k=7", RejectReason::stale_step);
  tally.reject("plan for 'r2' at k=3", {RejectReason::unexpected_sender, "not a live robot"});
  EXPECT_EQ(tally.counts().count(RejectReason::stale_step), 1u);
  EXPECT_EQ(tally.counts().count(RejectReason::unexpected_sender), 1u);
  EXPECT_EQ(tally.counts().total(), 2u);
  ASSERT_EQ(log.lines.size(), 2u);
  EXPECT_EQ(log.lines[0].first, LogLevel::warn);
  EXPECT_EQ(log.lines[0].second, "rejected observations of 'r1' at k=7: stale step");
  EXPECT_EQ(log.lines[1].second, "rejected plan for 'r2' at k=3: not a live robot");
}

TEST(RejectTally, WithoutALoggerStillCounts) {
  RejectTally tally;
  tally.reject("clock k=4", RejectReason::future_step);
  EXPECT_EQ(tally.counts().count(RejectReason::future_step), 1u);
}

TEST(Admit, RefusesWhatValidationRefusesNamingTheSample) {
  CapturedLog log;
  RejectTally tally{Logger(log)};
  const KnownIds known({"r1", "r2"}, {"t1"});
  EXPECT_TRUE(admit(
      Event{ObservationsMsg{.robot_id = "r1", .k = 2, .pose = Pose{}, .bearings = {{"t1", 0.5}}}},
      known, tally));
  EXPECT_TRUE(admit(Event{PeerLost{"agent/r9"}}, known, tally)) << "a lost peer is no sample";
  EXPECT_FALSE(
      admit(Event{ObservationsMsg{
                .robot_id = "r1", .k = 2, .pose = Pose{}, .bearings = {{"t1", std::nan("")}}}},
            known, tally));
  EXPECT_FALSE(admit(Event{DoneMsg{.robot_id = "r3",
                                   .k = 2,
                                   .omega = 0.0,
                                   .pose = Pose{},
                                   .plan_source = PlanSource::planner,
                                   .controls = {0.0}}},
                     known, tally));
  EXPECT_FALSE(admit(Event{ClockMsg{.k = -1, .finished = false, .live_robots = {}}}, known, tally));
  EXPECT_EQ(tally.counts().count(RejectReason::non_finite), 1u);
  EXPECT_EQ(tally.counts().count(RejectReason::unknown_id), 1u);
  EXPECT_EQ(tally.counts().count(RejectReason::negative_step), 1u);
  ASSERT_EQ(log.lines.size(), 3u);
  EXPECT_EQ(log.lines[0].second,
            "rejected observations of 'r1' at k=2: non-finite bearing to target 't1' (nan)");
  EXPECT_EQ(log.lines[1].second, "rejected done of 'r3' at k=2: unknown robot id 'r3'");
  EXPECT_EQ(log.lines[2].second, "rejected clock k=-1: negative step k = -1");
}

TEST(SampleName, NamesEveryKindOfEventWithPrintableIds) {
  EXPECT_EQ(sample_name(Event{TargetsMsg{.source = "planner", .k = 4, .targets = {}, .fused = {}}}),
            "targets from 'planner' at k=4");
  EXPECT_EQ(sample_name(Event{TruthMsg{.target_id = "t\n1", .position = Eigen::Vector2d::Zero()}}),
            "truth of 't?1'");
  EXPECT_EQ(sample_name(Event{PlanMsg{.robot_id = "r1",
                                      .k = 3,
                                      .plan = {.controls = {0.1}, .step_multiplier = 1},
                                      .objective = 0.0,
                                      .tiebreak = 0.0,
                                      .seconds = 0.0}}),
            "plan for 'r1' at k=3");
  EXPECT_EQ(sample_name(Event{PeerLost{"agent/r2"}}), "loss of participant 'agent/r2'");
}

}  // namespace
