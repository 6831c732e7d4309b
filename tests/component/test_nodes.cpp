// Node logic without DDS: messages delivered by hand, time from a fake clock. Covers the
// lockstep gates (bad samples rejected, never fused) and the real-time rules (late
// observations fused at the next step, a robot without a plan keeps to its last one, the
// world writes a line with what arrived by the deadline).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>

#include "vantage/agent/agent_node.hpp"
#include "vantage/cli/check_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/estimation/filter.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/planner/planner_node.hpp"
#include "vantage/plot/plot.hpp"
#include "vantage/world/run_output.hpp"
#include "vantage/world/world_node.hpp"

using namespace vantage;
using Clock = Node::Clock;

namespace {

struct Capture final : Outbox {
  std::vector<Message> sent;
  void send(const Message& m) override { sent.push_back(m); }
  template <class T>
  std::vector<T> all() const {
    std::vector<T> out;
    for (const auto& m : sent)
      if (const auto* v = std::get_if<T>(&m)) out.push_back(*v);
    return out;
  }
  void clear() { sent.clear(); }
};

struct FakeClock {
  Clock::time_point t = Clock::time_point{} + std::chrono::hours(1);
  std::function<Clock::time_point()> fn() {
    return [this] { return t; };
  }
  void advance(double seconds) {
    t += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }
};

Scenario default_scenario() {
  return load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
}

struct CapturedLog final : LogSink {
  std::vector<std::string> lines;
  void write(LogLevel /*level*/, std::string_view message) override { lines.emplace_back(message); }
  [[nodiscard]] bool has(const std::string& line) const {
    return std::find(lines.begin(), lines.end(), line) != lines.end();
  }
};

ObservationsMsg observation(const Scenario&, const std::string& robot, int k, Pose pose) {
  ObservationsMsg m{.robot_id = robot, .k = k, .pose = pose, .bearings = {}};
  if (k > 0) m.bearings.push_back({"t1", 0.1 * k});
  return m;
}

/// Planner options with the logger writing into `log`.
planner::PlannerOptions logging_to(CapturedLog& log) {
  planner::PlannerOptions options;
  options.logger = Logger(log);
  return options;
}

/// clock(0) and both robots' observations of step 0: the planner fuses and plans step 0.
void run_step_zero(planner::PlannerNode& node, const Scenario& s, Capture& out) {
  node.handle(ClockMsg{.k = 0, .finished = false, .live_robots = {"r1", "r2"}}, out);
  node.handle(observation(s, "r1", 0, s.robots[0].pose), out);
  node.handle(observation(s, "r2", 0, s.robots[1].pose), out);
}

}  // namespace

TEST(PlannerNode, BadSamplesAreRejectedAndNeverFused) {
  const Scenario s = default_scenario();
  Capture out;
  CapturedLog log;
  planner::PlannerNode node(s, logging_to(log));
  run_step_zero(node, s, out);
  ASSERT_EQ(out.all<TargetsMsg>().size(), 1u);
  ASSERT_EQ(out.all<PlanMsg>().size(), 2u);
  const FusedState before = node.state();
  out.clear();
  node.handle(ClockMsg{.k = 1, .finished = false, .live_robots = {"r1", "r2"}}, out);
  ObservationsMsg nan = observation(s, "r1", 1, {1, 0, 0});
  nan.bearings[0].bearing = std::nan("");
  node.handle(nan, out);                                        // non-finite
  node.handle(observation(s, "intruder", 1, {1, 0, 0}), out);   // unknown robot
  node.handle(observation(s, "r1", 0, s.robots[0].pose), out);  // stale (already fused)
  node.handle(observation(s, "r2", 5, {1, 0, 0}), out);         // future
  EXPECT_EQ(node.rejected().total(), 4u);
  EXPECT_EQ(node.rejected().count(RejectReason::non_finite), 1u);
  EXPECT_EQ(node.rejected().count(RejectReason::unknown_id), 1u);
  EXPECT_EQ(node.rejected().count(RejectReason::duplicate_sample), 1u);
  EXPECT_EQ(node.rejected().count(RejectReason::future_step), 1u);
  EXPECT_EQ(log.lines.size(), 4u) << "one line per rejection";
  EXPECT_TRUE(log.has("rejected observations of 'intruder' at k=1: unknown robot id 'intruder'"));
  EXPECT_TRUE(log.has("rejected observations of 'r2' at k=5: future step"));
  EXPECT_TRUE(out.sent.empty()) << "nothing is fused or planned from bad samples";
  EXPECT_EQ(node.state().targets[0].information, before.targets[0].information);
  // The real samples of step 1 are then fused as usual.
  node.handle(observation(s, "r1", 1, {1, 0, 0}), out);
  node.handle(observation(s, "r2", 1, {1, 15, 0}), out);
  ASSERT_EQ(out.all<TargetsMsg>().size(), 1u);
  EXPECT_EQ(out.all<TargetsMsg>()[0].fused, (std::vector<FusedSample>{{"r1", 1}, {"r2", 1}}));
}

TEST(PlannerNode, AStoppedSearchStartsFromThePreviousPlanShifted) {
  // A node budget of one: the search stops at its first look, so step 1's plan is the warm
  // start itself, step 0's plan shifted by one step (holding course), with a proven bound.
  const Scenario s = default_scenario();
  Capture out;
  CapturedLog log;
  planner::PlannerOptions options = logging_to(log);
  options.planning.node_budget = 1;
  planner::PlannerNode node(s, options);
  run_step_zero(node, s, out);
  const auto first = out.all<PlanMsg>();
  ASSERT_EQ(first.size(), 2u);
  out.clear();
  node.handle(ClockMsg{.k = 1, .finished = false, .live_robots = {"r1", "r2"}}, out);
  node.handle(observation(s, "r1", 1, {1, 0, 0}), out);
  node.handle(observation(s, "r2", 1, {1, 15, 0}), out);
  const auto second = out.all<PlanMsg>();
  ASSERT_EQ(second.size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(second[r].plan.controls,
              warm_start_one_step_later(first[r].plan, s.planner.lookahead).controls)
        << "robot " << r;
    EXPECT_GE(second[r].bound, second[r].objective);
  }
  EXPECT_EQ(node.plan_failures(), 0u);
}

TEST(PlannerNode, AFailedPlanIsAPlanFailureNotARejectedSample) {
  Scenario s = default_scenario();
  s.planner.lookahead = 0;  // past the scenario checks: every planning problem is invalid
  Capture out;
  CapturedLog log;
  planner::PlannerNode node(s, logging_to(log));
  run_step_zero(node, s, out);
  EXPECT_EQ(out.all<TargetsMsg>().size(), 1u) << "the fused state is still published";
  EXPECT_TRUE(out.all<PlanMsg>().empty());
  EXPECT_EQ(node.plan_failures(), 1u);
  EXPECT_EQ(node.rejected().total(), 0u);
  ASSERT_EQ(log.lines.size(), 1u);
  EXPECT_EQ(log.lines[0].rfind("plan of step 0 failed: ", 0), 0u) << log.lines[0];
}

TEST(PlannerNode, RealTimeFusesLateObservationsAtTheNextStep) {
  const Scenario s = default_scenario();
  FakeClock clock;
  planner::PlannerOptions o;
  o.realtime = true;
  o.now = clock.fn();
  planner::PlannerNode node(s, o);
  Capture out;
  node.handle(ClockMsg{.k = 0, .finished = false, .live_robots = {"r1", "r2"}}, out);
  const ObservationsMsg r1_0 = observation(s, "r1", 0, s.robots[0].pose),
                        r2_0 = observation(s, "r2", 0, s.robots[1].pose);
  node.handle(r1_0, out);
  clock.advance(10.0);
  node.tick(clock.t, out);  // step 0 is lockstep: no deadline
  EXPECT_TRUE(out.all<TargetsMsg>().empty());
  node.handle(r2_0, out);
  ASSERT_EQ(out.all<PlanMsg>().size(), 2u);
  out.clear();

  // Step 1: r2's sample misses the fusion window.
  node.handle(ClockMsg{.k = 1, .finished = false, .live_robots = {"r1", "r2"}}, out);
  const ObservationsMsg r1_1 = observation(s, "r1", 1, {1.0, 0.0, 0.0});
  const ObservationsMsg r2_1 = observation(s, "r2", 1, {1.0, 15.2, 0.3});
  node.handle(r1_1, out);
  clock.advance(0.3 * s.step_duration);
  node.tick(clock.t, out);
  EXPECT_TRUE(out.all<TargetsMsg>().empty()) << "still inside the window";
  clock.advance(0.2 * s.step_duration);
  node.tick(clock.t, out);
  ASSERT_EQ(out.all<TargetsMsg>().size(), 1u);
  EXPECT_EQ(out.all<TargetsMsg>()[0].fused, (std::vector<FusedSample>{{"r1", 1}}));
  ASSERT_EQ(out.all<PlanMsg>().size(), 1u) << "only the robot whose pose is known is planned";
  EXPECT_EQ(out.all<PlanMsg>()[0].robot_id, "r1");
  out.clear();

  // The late sample arrives during step 2 and is fused with step 2's.
  node.handle(r2_1, out);
  node.handle(ClockMsg{.k = 2, .finished = false, .live_robots = {"r1", "r2"}}, out);
  const ObservationsMsg r1_2 = observation(s, "r1", 2, {2.0, 0.0, 0.0});
  const ObservationsMsg r2_2 = observation(s, "r2", 2, {1.9, 15.5, 0.6});
  node.handle(r1_2, out);
  node.handle(r2_2, out);
  ASSERT_EQ(out.all<TargetsMsg>().size(), 1u);
  EXPECT_EQ(out.all<TargetsMsg>()[0].fused,
            (std::vector<FusedSample>{{"r2", 1}, {"r1", 2}, {"r2", 2}}));
  EXPECT_EQ(out.all<PlanMsg>().size(), 2u);

  // Same numbers as the EIF by hand: step 1 = r1's; step 2 = r2's late one plus both of step 2.
  auto input = [&](const ObservationsMsg& m) {
    const auto i = static_cast<std::size_t>(robot_index(s, m.robot_id));
    return FusionInput{i, 0, m.pose, s.robots[i].sensor.bearing_sigma, m.bearings[0].bearing};
  };
  FusedState expected = fuse(initial_state(s), {input(r1_1)}, 1).value();
  expected = fuse(expected, {input(r2_1), input(r1_2), input(r2_2)}, 2).value();
  EXPECT_EQ(node.state().targets[0].estimate, expected.targets[0].estimate);
  EXPECT_EQ(node.state().targets[0].information, expected.targets[0].information);
  EXPECT_EQ(node.rejected().total(), 0u);
}

TEST(PlannerNode, RealTimeJoinsAtTheNextClockAfterMissingOne) {
  // The wedge seen under UDP loss: the planner missed clock(1) and then refused every step
  // as out of order. Now it joins at clock(2), fusing step 1's samples with their own k.
  const Scenario s = default_scenario();
  FakeClock clock;
  planner::PlannerOptions o;
  o.realtime = true;
  o.now = clock.fn();
  planner::PlannerNode node(s, o);
  Capture out;
  node.handle(ClockMsg{.k = 0, .finished = false, .live_robots = {"r1", "r2"}}, out);
  node.handle(observation(s, "r1", 0, s.robots[0].pose), out);
  node.handle(observation(s, "r2", 0, s.robots[1].pose), out);
  ASSERT_EQ(out.all<TargetsMsg>().size(), 1u);
  out.clear();

  // clock(1) never arrives; step 1's samples do, and one of step 2 before clock(2).
  const ObservationsMsg r1_1 = observation(s, "r1", 1, {1.0, 0.0, 0.0});
  const ObservationsMsg r2_1 = observation(s, "r2", 1, {1.0, 15.2, 0.3});
  const ObservationsMsg r1_2 = observation(s, "r1", 2, {2.0, 0.0, 0.0});
  const ObservationsMsg r2_2 = observation(s, "r2", 2, {1.9, 15.5, 0.6});
  node.handle(r1_1, out);
  node.handle(r2_1, out);
  node.handle(r1_2, out);  // ahead of the planner's clock: it must wait, not be refused
  EXPECT_TRUE(out.all<TargetsMsg>().empty());
  node.handle(ClockMsg{.k = 2, .finished = false, .live_robots = {"r1", "r2"}}, out);
  node.handle(r2_2, out);
  // Step 1 is fused empty (its state is step 0's; the list tells the agents' shadows so),
  // step 2 with step 1's samples late.
  ASSERT_EQ(out.all<TargetsMsg>().size(), 2u);
  EXPECT_EQ(out.all<TargetsMsg>()[0].k, 1);
  EXPECT_TRUE(out.all<TargetsMsg>()[0].fused.empty());
  EXPECT_EQ(out.all<TargetsMsg>()[0].targets[0].estimate, initial_state(s).targets[0].estimate);
  EXPECT_EQ(out.all<TargetsMsg>()[1].k, 2);
  EXPECT_EQ(out.all<TargetsMsg>()[1].fused,
            (std::vector<FusedSample>{{"r1", 1}, {"r2", 1}, {"r1", 2}, {"r2", 2}}));
  EXPECT_EQ(out.all<PlanMsg>().size(), 2u);
  auto input = [&](const ObservationsMsg& m) {
    const auto i = static_cast<std::size_t>(robot_index(s, m.robot_id));
    return FusionInput{i, 0, m.pose, s.robots[i].sensor.bearing_sigma, m.bearings[0].bearing};
  };
  // Skipped step 1 holds the prior (fusing nothing changes nothing): what check replays.
  const FusedState expected =
      fuse(initial_state(s), {input(r1_1), input(r2_1), input(r1_2), input(r2_2)}, 2).value();
  EXPECT_EQ(node.state().k, 2);
  EXPECT_EQ(node.state().targets[0].estimate, expected.targets[0].estimate);
  EXPECT_EQ(node.state().targets[0].information, expected.targets[0].information);
  EXPECT_EQ(node.rejected().total(), 0u);
  out.clear();

  // The world dropped r2 at step 3: its samples of step 3 on are never fused.
  node.handle(ClockMsg{.k = 3, .finished = false, .live_robots = {"r1"}}, out);
  node.handle(observation(s, "r2", 3, {2.0, 15.8, 0.6}), out);
  node.handle(observation(s, "r1", 3, {3.0, 0.0, 0.0}), out);
  ASSERT_EQ(out.all<TargetsMsg>().size(), 1u);
  EXPECT_EQ(out.all<TargetsMsg>()[0].fused, (std::vector<FusedSample>{{"r1", 3}}));
  EXPECT_EQ(node.rejected().total(), 1u);
  EXPECT_EQ(node.rejected().count(RejectReason::unexpected_sender), 1u);
}

TEST(AgentNode, RealTimeKeepsToTheLastPlanWhenThePlanIsLate) {
  const Scenario s = default_scenario();
  FakeClock clock;
  agent::AgentOptions o;
  o.realtime = true;
  o.now = clock.fn();
  agent::AgentNode node(s, 0, o);
  Capture out;
  node.start(out);
  for (const auto& t : s.targets)
    node.handle(TruthMsg{.target_id = t.id, .position = t.position}, out);
  node.handle(ClockMsg{.k = 0, .finished = false, .live_robots = {"r1", "r2"}}, out);
  node.handle(PlanMsg{.robot_id = "r1",
                      .k = 0,
                      .plan = {.controls = {0.6, -0.6, 0.0}, .step_multiplier = 1},
                      .objective = 1.0,
                      .tiebreak = 2.0,
                      .seconds = 0.0},
              out);
  ASSERT_EQ(out.all<DoneMsg>().size(), 1u);
  EXPECT_EQ(out.all<DoneMsg>()[0].omega, 0.6);
  out.clear();
  node.handle(ClockMsg{.k = 1, .finished = false, .live_robots = {"r1", "r2"}}, out);
  ASSERT_EQ(out.all<ObservationsMsg>().size(), 1u);
  // No plan(1) arrives; clock(2) does: step 1 is flown with the plan of step 0's next rate.
  node.handle(ClockMsg{.k = 2, .finished = false, .live_robots = {"r1", "r2"}}, out);
  ASSERT_EQ(out.all<DoneMsg>().size(), 1u);
  EXPECT_EQ(out.all<DoneMsg>()[0].k, 1);
  EXPECT_EQ(out.all<DoneMsg>()[0].omega, -0.6);
  EXPECT_EQ(out.all<ObservationsMsg>().size(), 2u);
  // A plan(1) arriving now is stale.
  node.handle(PlanMsg{.robot_id = "r1",
                      .k = 1,
                      .plan = {.controls = {0.0, 0.0, 0.0}, .step_multiplier = 1},
                      .objective = 1.0,
                      .tiebreak = 2.0,
                      .seconds = 0.0},
              out);
  EXPECT_EQ(node.rejected().count(RejectReason::stale_step), 1u);
}

namespace {

/// A real-time world of the default scenario past step 0 (lockstep: everything arrived),
/// recording into `lines`; `out` then holds clock(0) and clock(1).
std::unique_ptr<world::WorldNode> realtime_world_after_step0(const Scenario& s, FakeClock& clock,
                                                             std::vector<RecordLine>& lines,
                                                             Capture& out) {
  world::WorldOptions o;
  o.realtime = true;
  o.now = clock.fn();
  o.on_record = [&lines](const RecordLine& l) { lines.push_back(l); };
  auto node = std::make_unique<world::WorldNode>(s, o);
  node->start(out);
  node->handle(s.robots[0], out);
  node->handle(s.robots[1], out);
  const FusedState st = initial_state(s);
  node->handle(ObservationsMsg{.robot_id = "r1", .k = 0, .pose = s.robots[0].pose, .bearings = {}},
               out);
  node->handle(ObservationsMsg{.robot_id = "r2", .k = 0, .pose = s.robots[1].pose, .bearings = {}},
               out);
  node->handle(
      TargetsMsg{
          .source = "planner", .k = 0, .targets = st.targets, .fused = {{"r1", 0}, {"r2", 0}}},
      out);
  for (const char* id : {"r1", "r2"}) {
    node->handle(PlanMsg{.robot_id = id,
                         .k = 0,
                         .plan = {.controls = {0.0, 0.0, 0.0}, .step_multiplier = 1},
                         .objective = 1.3,
                         .tiebreak = 7.0,
                         .seconds = 0.0},
                 out);
    node->handle(DoneMsg{.robot_id = id,
                         .k = 0,
                         .omega = 0.0,
                         .pose = {},
                         .plan_source = PlanSource::planner,
                         .controls = {0.0, 0.0, 0.0}},
                 out);
  }
  return node;
}

}  // namespace

TEST(WorldNode, RealTimeWritesWhatArrivedByTheDeadline) {
  const Scenario s = default_scenario();
  FakeClock clock;
  std::vector<RecordLine> lines;
  Capture out;
  const auto world = realtime_world_after_step0(s, clock, lines, out);
  world::WorldNode& node = *world;
  const FusedState st = initial_state(s);
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_EQ(out.all<ClockMsg>().size(), 2u) << "clock(1) follows line 0 at once";
  // Step 1: r2 never reports; its line is written grace after clock(2).
  node.handle(ObservationsMsg{.robot_id = "r1", .k = 1, .pose = {1, 0, 0}, .bearings = {}}, out);
  node.handle(TargetsMsg{.source = "planner", .k = 1, .targets = st.targets, .fused = {{"r1", 1}}},
              out);
  node.handle(PlanMsg{.robot_id = "r1",
                      .k = 1,
                      .plan = {.controls = {0.0, 0.0, 0.0}, .step_multiplier = 1},
                      .objective = 1.4,
                      .tiebreak = 7.0,
                      .seconds = 0.0},
              out);
  clock.advance(0.9 * s.step_duration);
  node.tick(clock.t, out);
  EXPECT_EQ(out.all<ClockMsg>().size(), 2u);
  clock.advance(0.2 * s.step_duration);
  node.tick(clock.t, out);
  EXPECT_EQ(out.all<ClockMsg>().size(), 3u) << "clock(2) on time, whatever arrived";
  EXPECT_EQ(lines.size(), 1u) << "line 1 waits for the grace period";
  clock.advance(0.5 * s.step_duration);
  node.tick(clock.t, out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1].robots.size(), 1u) << "r2's observations never came: absent";
  EXPECT_FALSE(lines[1].robots[0].omega.has_value()) << "r1's done never came: null";
  ASSERT_TRUE(lines[1].plan.has_value());
  EXPECT_EQ(lines[1].plan->controls.size(), 1u);
}

TEST(WorldNode, RealTimeLineWaitsForThePlannersFusedState) {
  // A line written before the planner's targets of its step would leave the next line's
  // state with bearings the record never shows: the line waits for targets(k) or a later one.
  const Scenario s = default_scenario();
  FakeClock clock;
  std::vector<RecordLine> lines;
  Capture out;
  const auto world = realtime_world_after_step0(s, clock, lines, out);
  world::WorldNode& node = *world;
  const FusedState st = initial_state(s);
  ASSERT_EQ(lines.size(), 1u);
  // Step 1: the planner missed clock(1) and reports only at step 2, with step 1's samples.
  const ObservationsMsg r1_1{
      .robot_id = "r1", .k = 1, .pose = {1, 0, 0}, .bearings = {{"t1", 0.5}}};
  node.handle(r1_1, out);
  clock.advance(2.0 * s.step_duration);
  node.tick(clock.t, out);
  EXPECT_EQ(lines.size(), 1u) << "past its grace, line 1 still waits for the planner";
  node.handle(TargetsMsg{.source = "planner", .k = 2, .targets = st.targets, .fused = {{"r1", 1}}},
              out);
  node.tick(clock.t, out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_TRUE(lines[1].observations.empty()) << "the planner skipped step 1: nothing fused there";
}

TEST(WorldNode, RealTimeRecordsWhichAgentsPlannedOnTheirOwnFusedState) {
  // Decentralised real time: r2's fusion missed r1's bearing that r1 fused, so their states
  // differ; the line records r1's (the first live agent's) and says r2 planned on its own.
  Scenario s = default_scenario();
  s.planner.mode = PlanningMode::decentralised;
  FakeClock clock;
  std::vector<RecordLine> lines;
  Capture out;
  CapturedLog log;
  world::WorldOptions o;
  o.realtime = true;
  o.mode = PlanningMode::decentralised;
  o.now = clock.fn();
  o.logger = Logger(log);
  o.on_record = [&lines](const RecordLine& l) { lines.push_back(l); };
  world::WorldNode node(s, o);
  node.start(out);
  node.handle(s.robots[0], out);
  node.handle(s.robots[1], out);
  const FusedState st = initial_state(s);
  node.handle(ObservationsMsg{.robot_id = "r1", .k = 0, .pose = s.robots[0].pose, .bearings = {}},
              out);
  node.handle(ObservationsMsg{.robot_id = "r2", .k = 0, .pose = s.robots[1].pose, .bearings = {}},
              out);
  TargetsMsg r2_state{
      .source = "r2", .k = 0, .targets = st.targets, .fused = {{"r2", 0}}};  // missed r1's sample
  node.handle(
      TargetsMsg{.source = "r1", .k = 0, .targets = st.targets, .fused = {{"r1", 0}, {"r2", 0}}},
      out);
  node.handle(r2_state, out);
  for (const char* id : {"r1", "r2"}) {
    node.handle(PlanMsg{.robot_id = id,
                        .k = 0,
                        .plan = {.controls = {0.0, 0.0, 0.0}, .step_multiplier = 1},
                        .objective = 1.3,
                        .tiebreak = 7.0,
                        .seconds = 0.0,
                        .source = PlanSource::agent},
                out);
    node.handle(DoneMsg{.robot_id = id,
                        .k = 0,
                        .omega = 0.0,
                        .pose = {},
                        .plan_source = PlanSource::agent,
                        .controls = {0.0, 0.0, 0.0}},
                out);
  }
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_TRUE(lines[0].plan);
  EXPECT_EQ(lines[0].plan->own_state, std::vector<std::string>{"r2"});
  EXPECT_TRUE(
      log.has("agents disagree on the fused state at step 0: 'r2' vs 'r1' (real time: a sample "
              "reached them "
              "at different times)"));
}

TEST(WorldNode, StepZeroWaitsForThePlannerThenTheAgentsPlan) {
  // Centralised over DDS: step 0 begins once the planner is present; without one by the
  // startup timeout (it died before the world ever saw it), the agents plan every step.
  const Scenario s = default_scenario();
  for (bool planner_appears : {true, false}) {
    FakeClock clock;
    CapturedLog log;
    world::WorldOptions o;
    o.now = clock.fn();
    o.logger = Logger(log);
    world::WorldNode node(s, o);
    bool planner_present = false;
    node.watch_peers([&](std::string_view name) { return planner_present && name == "planner"; });
    Capture out;
    node.start(out);
    node.handle(s.robots[0], out);
    node.handle(s.robots[1], out);
    EXPECT_TRUE(out.all<ClockMsg>().empty()) << "no planner seen yet";
    EXPECT_TRUE(log.has("every robot announced itself; step 0 waits for the planner"));
    clock.advance(1.0);
    node.tick(clock.t, out);
    EXPECT_TRUE(out.all<ClockMsg>().empty());
    planner_present = planner_appears;
    clock.advance(planner_appears ? 0.1 : std::chrono::duration<double>(o.startup_timeout).count());
    node.tick(clock.t, out);
    const auto clocks = out.all<ClockMsg>();
    ASSERT_EQ(clocks.size(), 1u);
    EXPECT_EQ(clocks[0].k, 0);
    EXPECT_EQ(clocks[0].planner_plans, planner_appears);
    EXPECT_EQ(
        log.has(
            "no planner appeared within the startup timeout of 30 s: the agents plan every step"),
        !planner_appears);
  }
}

TEST(WorldNode, StartupTimeoutNamesTheRobotsThatNeverAnnounced) {
  const Scenario s = load_scenario(std::string(VANTAGE_SOURCE_DIR) +
                                   "/tests/integration/scenarios/three-robots-short.yaml");
  FakeClock clock;
  CapturedLog log;
  world::WorldOptions o;
  o.now = clock.fn();
  o.logger = Logger(log);
  world::WorldNode node(s, o);
  Capture out;
  node.start(out);
  node.handle(s.robots[1], out);
  EXPECT_EQ(node.missing(), "robot descriptions from " + s.robots[0].id + " " + s.robots[2].id);
  clock.advance(std::chrono::duration<double>(o.startup_timeout).count() + 1.0);
  node.tick(clock.t, out);
  EXPECT_TRUE(
      log.has("startup timeout: starting without " + s.robots[0].id + " " + s.robots[2].id));
  const auto clocks = out.all<ClockMsg>();
  ASSERT_EQ(clocks.size(), 1u);
  EXPECT_EQ(clocks[0].live_robots, std::vector<std::string>{s.robots[1].id});
}

TEST(WorldNode, AnAgentThatLeavesBeforeStepZeroIsNoRobotOfTheMission) {
  // A world started as a dying run's agents leave (restarted at the run's end) hears their
  // descriptions, then their losses: the mission starts without them, or fails at the
  // startup timeout when none is left, instead of waiting out the step timeout at step 0.
  const Scenario s = load_scenario(std::string(VANTAGE_SOURCE_DIR) +
                                   "/tests/integration/scenarios/three-robots-short.yaml");
  for (bool one_stays : {true, false}) {
    FakeClock clock;
    CapturedLog log;
    world::WorldOptions o;
    o.now = clock.fn();
    o.logger = Logger(log);
    world::WorldNode node(s, o);
    Capture out;
    node.start(out);
    node.handle(s.robots[0], out);
    node.handle(s.robots[1], out);
    node.handle(PeerLost{agent_participant_name(s.robots[0].id)}, out);
    if (!one_stays) node.handle(PeerLost{agent_participant_name(s.robots[1].id)}, out);
    EXPECT_TRUE(log.has("the agent of '" + s.robots[0].id + "' left before step 0"));
    clock.advance(std::chrono::duration<double>(o.startup_timeout).count() + 1.0);
    node.tick(clock.t, out);
    const auto clocks = out.all<ClockMsg>();
    if (one_stays) {
      ASSERT_EQ(clocks.size(), 1u);
      EXPECT_EQ(clocks[0].live_robots, std::vector<std::string>{s.robots[1].id});
      EXPECT_TRUE(node.status().ok()) << node.status().message();
    } else {
      EXPECT_TRUE(clocks.empty());
      EXPECT_EQ(node.status().message(), "no robot announced itself within the startup timeout");
    }
  }
}

TEST(InProcess, AStalledRunFailsNamingWhy) {
  const Scenario s = default_scenario();
  world::WorldNode world(s, {});
  const Status status = run_in_memory({&world}, {"world"}, world);
  EXPECT_FALSE(status.ok());
  EXPECT_EQ(status.message(), "in-memory run stalled: no message left to deliver");
}

TEST(RunWriter, WritesEachLineAtOnceAndThePlotAtTheEnd) {
  Scenario s = default_scenario();
  s.steps = 3;
  const auto record = cli::simulate(s);
  const std::string dir = ::testing::TempDir() + "/vantage-run-writer";
  std::filesystem::remove_all(dir);
  world::RunWriter writer(s, dir);
  writer.append(record[0]);
  EXPECT_EQ(read_record(dir + "/run.jsonl").size(), 1u) << "flushed line by line";
  for (std::size_t i = 1; i < record.size(); ++i) writer.append(record[i]);
  EXPECT_FALSE(std::filesystem::exists(dir + "/plot.svg"));
  const world::RunOutputs paths = writer.finish();
  EXPECT_EQ(paths.record, dir + "/run.jsonl");
  std::ifstream plot(paths.plot);
  const std::string svg((std::istreambuf_iterator<char>(plot)), std::istreambuf_iterator<char>());
  EXPECT_EQ(svg, render_svg_plot(s, record) + "\n");
  // The whole-record path writes the same bytes.
  const world::RunOutputs again = world::write_outputs(s, record, dir + "/again");
  std::ifstream a(paths.record), b(again.record);
  const std::string text_a((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string text_b((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text_a, text_b);
  EXPECT_EQ(std::count(text_a.begin(), text_a.end(), '\n'), 4);
}

TEST(InProcess, SimulationRecordPassesTheChecker) {
  Scenario s = default_scenario();
  s.steps = 25;
  for (PlanningMode mode : {PlanningMode::centralised, PlanningMode::decentralised}) {
    s.planner.mode = mode;
    const auto record = cli::simulate(s);
    ASSERT_EQ(record.size(), 26u);
    const auto report = cli::check_record(s, record);
    EXPECT_TRUE(report.ok()) << report.summary()
                             << (report.problems.empty() ? "" : "\n" + report.problems[0]);
    // Determinism: the same scenario gives the same record (timings aside).
    const auto again = cli::simulate(s);
    const auto a = cli::without_timing(record), b = cli::without_timing(again);
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(to_json_line(a[i]), to_json_line(b[i]));
  }
}

TEST(InProcess, CheckerTakesOwnStatePlansOnlyInRealTime) {
  // plan.own_state: the robot planned on a fused state the record does not hold. Real time
  // (where arrival decides what each agent fused) checks its objective and feasibility but
  // cannot re-prove optimality; lockstep agents always agree, so there it is a problem.
  Scenario s = default_scenario();
  s.steps = 8;
  s.planner.mode = PlanningMode::decentralised;
  auto record = cli::simulate(s);
  record[3].plan->own_state = {"r2"};
  const auto lockstep = cli::check_record(s, record);
  ASSERT_FALSE(lockstep.ok());
  EXPECT_EQ(
      lockstep.problems[0],
      "k=3: 'r2' planned on a fused state other than the recorded one, which lockstep never does "
      "but for a robot lost during the step");
  // Lockstep, a robot lost during the step (absent from the next line) may have: it fused a
  // sample of its own that never reached the others (its packet lost with its writer).
  auto lost = record;
  for (std::size_t i = 4; i < lost.size(); ++i)
    std::erase_if(lost[i].robots, [](const RecordRobot& r) { return r.id == "r2"; });
  const auto lost_report = cli::check_record(s, lost);
  for (const auto& problem : lost_report.problems)
    EXPECT_EQ(problem.find("planned on a fused state"), std::string::npos) << problem;
  cli::CheckOptions realtime;
  realtime.realtime = true;
  const auto report = cli::check_record(s, record, realtime);
  EXPECT_TRUE(report.ok()) << (report.problems.empty() ? "" : report.problems[0]);
  EXPECT_EQ(report.plans_on_own_state, 1);
  EXPECT_NE(report.summary().find("1 robot plans made on the agent's own fused state"),
            std::string::npos);
  auto tampered = record;  // its objective is still checked
  tampered[3].plan->objective *= 1.001;
  EXPECT_FALSE(cli::check_record(s, tampered, realtime).ok());
}

TEST(InProcess, CheckerTakesPartialPlannerPlansOnlyInRealTime) {
  // plan.partial: the line holds part of a planner's joint plan for more robots (real time:
  // it reached one robot too late). Its objective and feasibility are checked, its optimality
  // is not re-proven; a lockstep plan always reaches its robots, so there it is a problem.
  Scenario s = default_scenario();
  s.steps = 8;
  auto record = cli::simulate(s);
  record[3].plan->partial = {"r1", "r2"};
  const auto lockstep = cli::check_record(s, record);
  ASSERT_FALSE(lockstep.ok());
  EXPECT_EQ(lockstep.problems[0],
            "k=3: a planner's plan for robots missing from the line (plan.partial), which "
            "lockstep never records");
  cli::CheckOptions realtime;
  realtime.realtime = true;
  const auto report = cli::check_record(s, record, realtime);
  EXPECT_TRUE(report.ok()) << (report.problems.empty() ? "" : report.problems[0]);
  EXPECT_EQ(report.plans_partial, 2);
  EXPECT_NE(report.summary().find("2 robot plans that are part of a planner's plan"),
            std::string::npos);
  auto tampered = record;  // its objective is still checked
  tampered[3].plan->objective *= 1.001;
  EXPECT_FALSE(cli::check_record(s, tampered, realtime).ok());
  auto one_left_out = record;  // every planner robot of the line, or none
  one_left_out[3].plan->partial = {"r1"};
  const auto left_out = cli::check_record(s, one_left_out, realtime);
  ASSERT_FALSE(left_out.ok());
  EXPECT_EQ(left_out.problems[0],
            "k=3: plan.partial leaves out 'r2', which the planner planned too");
  // The key reads back as written.
  const RecordLine again = parse_record_line(to_json_line(record[3])).value();
  ASSERT_TRUE(again.plan);
  EXPECT_EQ(again.plan->partial, (std::vector<std::string>{"r1", "r2"}));
}

TEST(InProcess, CoordinatedLinesWithOwnStateAreNotReplayed) {
  // One agent of a coordinated real-time line fused another state: the negotiation cannot be
  // replayed from the record, so none of that line's agent plans is re-proven, and each is
  // counted; the rest of the record is replayed as ever.
  Scenario s = load_scenario(std::string(VANTAGE_SOURCE_DIR) +
                             "/tests/integration/scenarios/three-robots-short.yaml");
  s.planner.mode = PlanningMode::coordinated;
  auto record = cli::simulate(s);
  ASSERT_TRUE(record[3].plan);
  const auto planned = static_cast<int>(record[3].plan->controls.size());
  record[3].plan->own_state = {record[3].plan->controls[1].first};
  cli::CheckOptions realtime;
  realtime.realtime = true;
  const auto report = cli::check_record(s, record, realtime);
  EXPECT_TRUE(report.ok()) << (report.problems.empty() ? "" : report.problems[0]);
  EXPECT_EQ(report.plans_on_own_state, planned);
}

TEST(InProcess, CheckerCatchesATamperedRecord) {
  Scenario s = default_scenario();
  s.steps = 10;
  auto record = cli::simulate(s);
  auto bad_pose = record;
  bad_pose[5].robots[0].pose.x += 1e-6;
  EXPECT_FALSE(cli::check_record(s, bad_pose).ok());
  auto bad_estimate = record;
  bad_estimate[6].targets[1].estimate.y() += 1e-6;
  EXPECT_FALSE(cli::check_record(s, bad_estimate).ok());
  auto bad_plan = record;
  bad_plan[3].plan->controls[0].second[1] = -bad_plan[3].plan->controls[0].second[1] + 0.01;
  EXPECT_FALSE(cli::check_record(s, bad_plan).ok());
  auto bad_objective = record;
  bad_objective[4].plan->objective *= 1.001;
  EXPECT_FALSE(cli::check_record(s, bad_objective).ok());
  // A robot made to look lost during step 5 (null turn rate, no plan) that goes on in line 6:
  // lockstep never takes a lost robot back.
  auto made_lost = record;
  made_lost[5].robots[1].omega.reset();
  std::erase_if(made_lost[5].plan->controls,
                [&](const auto& c) { return c.first == made_lost[5].robots[1].id; });
  const auto report = cli::check_record(s, made_lost);
  ASSERT_FALSE(report.ok());
  EXPECT_NE(std::find(report.problems.begin(), report.problems.end(),
                      "k=6: '" + made_lost[5].robots[1].id +
                          "' is in the line after it stopped reporting (lockstep never takes a "
                          "lost robot back)"),
            report.problems.end())
      << report.problems[0];
}

// A loss of precision the scenario bounds cannot exclude (docs/scenario.md, "Bounds"): the
// fusing node's filter reports it as a value, the node fails with it (Node::status()), and
// the run fails naming the node, the target and the step (docs/architecture.md, "The error
// rule"; the processes exit 1 with the same message).
TEST(InMemoryRun, AFilterThatLosesItsPrecisionFailsTheRunNamingTheTarget) {
  for (const auto& [mode, node] : {std::pair{PlanningMode::centralised, "planner"},
                                   std::pair{PlanningMode::decentralised, "agent/r1"}}) {
    SCOPED_TRACE(node);
    Scenario s = load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/scenarios/default.yaml");
    s.planner.mode = mode;
    s.robots.resize(1);  // one bearing per target and step: nothing else conditions I
    s.robots[0].sensor = {6.28, 1e6, 1e-12};  // sees both targets from anywhere, far too precisely
    try {
      (void)cli::simulate(s);
      ADD_FAILURE() << "the run completed";
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_EQ(
          message.rfind("in-process run failed: " + std::string(node) + ": fuse: target '", 0), 0u)
          << message;
      EXPECT_NE(message.find("' at step 1: its information lost its precision"), std::string::npos)
          << message;
    }
  }
}
