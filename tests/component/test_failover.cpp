// Planner failover (docs/protocol.md, "Planner failover"), and a robot lost during a
// coordinated negotiation (docs/protocol.md, "Coordinated"), with the node logic of the
// processes over an in-memory FIFO, as in `vantage sim`, with faults injected by hand: a
// node is killed (its queued samples are dropped, every other node gets the PeerLost the
// Bus reports after the lease) or starts during the run (it first receives what a late
// DDS reader gets from transient-local writers: the latest clock, the observations and the
// agents' fused states written so far). The records must pass `vantage check`, and the steps
// planned by a restarted planner must be exactly what a planner computes on the recorded state.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "vantage/agent/agent_node.hpp"
#include "vantage/cli/check_command.hpp"
#include "vantage/cli/sim_command.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/planner/planner_node.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/planning/problem.hpp"
#include "vantage/problems/record_problem.hpp"
#include "vantage/world/world_node.hpp"

using namespace vantage;

namespace {

struct CapturedLog final : LogSink {
  std::vector<std::string> lines;
  void write(LogLevel /*level*/, std::string_view message) override { lines.emplace_back(message); }
  [[nodiscard]] bool has_prefix(const std::string& prefix) const {
    return std::any_of(lines.begin(), lines.end(),
                       [&](const std::string& l) { return l.rfind(prefix, 0) == 0; });
  }
};

/// The in-memory runner with faults. Every message a node sends is delivered to every other
/// live node in FIFO order, unless a drop rule says otherwise.
class FaultyRun {
 public:
  /// Whether to drop `message` from `sender` on its way to `receiver` (a lost packet the
  /// dead writer can no longer repair).
  using DropRule = std::function<bool(const std::string& sender, const Message& message,
                                      const std::string& receiver)>;

  /// A node of the start-up: it gets every message, queued before it or not.
  void add(Node& node, const std::string& name) {
    nodes_.push_back({&node, name, 0});
    Sink sink(*this, name);
    node.start(sink);
  }

  /// A node that starts during the run gets the durable history first: the latest clock,
  /// then the observations and the agents' targets of every writer still alive (a dead
  /// writer's history is gone).
  void add_late(Node& node, const std::string& name) {
    nodes_.push_back({&node, name, next_seq_});
    Sink sink(*this, name);
    node.start(sink);
    if (last_clock_) node.handle(to_event(*last_clock_), sink);
    for (const auto& [sender, obs] : observations_)
      if (!dead_.count(sender)) node.handle(obs, sink);
    for (const auto& [sender, targets] : agents_targets_)
      if (!dead_.count(sender)) node.handle(targets, sink);
  }

  /// The process dies: its samples still queued never arrive; the others learn of it.
  void kill(const std::string& name) {
    dead_.insert(name);
    std::erase_if(nodes_, [&](const Entry& e) { return e.name == name; });
    std::erase_if(queue_, [&](const Queued& q) { return q.sender == name; });
    for (const Entry& e : nodes_) {
      Sink sink(*this, e.name);
      e.node->handle(PeerLost{name}, sink);
    }
  }

  void drop(DropRule rule) { drop_ = std::move(rule); }

  /// Delivers messages until `until()` holds or nothing is left. Returns `until()`.
  bool run(const std::function<bool()>& until) {
    while (!until() && !queue_.empty()) {
      Queued q = std::move(queue_.front());
      queue_.pop_front();
      const Event event = to_event(q.message);
      for (std::size_t i = 0; i < nodes_.size(); ++i) {
        const Entry e = nodes_[i];  // handle() may kill nothing here, but copy for safety
        if (e.name == q.sender || q.seq < e.joined_at) continue;
        if (drop_ && drop_(q.sender, q.message, e.name)) continue;
        Sink sink(*this, e.name);
        e.node->handle(event, sink);
      }
    }
    return until();
  }

 private:
  struct Entry {
    Node* node;
    std::string name;
    std::uint64_t joined_at;  // messages queued before are its history, not delivered again
  };
  struct Queued {
    std::string sender;
    Message message;
    std::uint64_t seq;
  };
  class Sink final : public Outbox {
   public:
    Sink(FaultyRun& run, std::string name) : run_(run), name_(std::move(name)) {}
    void send(const Message& message) override {
      if (const auto* c = std::get_if<ClockMsg>(&message)) run_.last_clock_ = *c;
      if (const auto* o = std::get_if<ObservationsMsg>(&message))
        run_.observations_.emplace_back(name_, *o);
      if (const auto* t = std::get_if<TargetsMsg>(&message);
          t && t->source != kPlannerParticipantName)
        run_.agents_targets_.emplace_back(name_, *t);
      run_.queue_.push_back({name_, message, run_.next_seq_++});
    }

   private:
    FaultyRun& run_;
    std::string name_;
  };

  std::vector<Entry> nodes_;
  std::deque<Queued> queue_;
  std::uint64_t next_seq_ = 0;
  std::optional<ClockMsg> last_clock_;
  std::vector<std::pair<std::string, ObservationsMsg>> observations_;  // with their writer
  std::vector<std::pair<std::string, TargetsMsg>> agents_targets_;     // with their writer
  std::set<std::string> dead_;
  DropRule drop_;
};

Scenario scenario_file(const std::string& path, int steps) {
  Scenario s = load_scenario(std::string(VANTAGE_SOURCE_DIR) + "/" + path);
  s.steps = steps;
  return s;
}

/// World, planner and one agent per robot of `s`, wired into a FaultyRun.
struct Mission {
  const Scenario& s;
  CapturedLog world_log, planner_log;
  std::vector<RecordLine> record;
  std::unique_ptr<world::WorldNode> world;
  std::unique_ptr<planner::PlannerNode> planner;
  std::vector<std::unique_ptr<agent::AgentNode>> agents;
  FaultyRun run;

  explicit Mission(const Scenario& scenario) : s(scenario) {
    world::WorldOptions wo;
    wo.mode = s.planner.mode;
    wo.logger = Logger(world_log);
    wo.on_record = [this](const RecordLine& line) { record.push_back(line); };
    world = std::make_unique<world::WorldNode>(s, wo);
    run.add(*world, kWorldParticipantName);
    if (s.planner.mode == PlanningMode::centralised) {  // the other modes start none
      planner = make_planner_node();
      run.add(*planner, kPlannerParticipantName);
    }
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      agent::AgentOptions ao;
      ao.mode = s.planner.mode;
      ao.method = s.planner.method;
      agents.push_back(std::make_unique<agent::AgentNode>(s, i, ao));
      run.add(*agents.back(), agent_participant_name(s.robots[i].id));
    }
  }
  std::unique_ptr<planner::PlannerNode> make_planner_node() {
    planner::PlannerOptions po;
    po.method = s.planner.method;
    po.logger = Logger(planner_log);
    return std::make_unique<planner::PlannerNode>(s, po);
  }
  bool lines_written(std::size_t n) {
    return run.run([&] { return record.size() >= n; });
  }
  bool finish() {
    return run.run([&] { return world->finished(); }) && world->status().ok();
  }
};

/// "planner", "agents", "held", "mixed" per line with a plan.
std::vector<std::string> planned_by_lines(const std::vector<RecordLine>& record,
                                          PlanningMode mode) {
  std::vector<std::string> out;
  for (const auto& l : record)
    if (l.plan) out.push_back(planned_by(*l.plan, mode));
  return out;
}

void expect_accepted(const Scenario& s, const std::vector<RecordLine>& record) {
  const cli::CheckReport report = cli::check_record(s, record);
  EXPECT_TRUE(report.ok()) << report.summary()
                           << (report.problems.empty() ? "" : "\n" + report.problems[0]);
}

}  // namespace

TEST(Failover, PlannerLostBetweenStepsAgentsHoldOneStepThenPlanThemselves) {
  const Scenario s = scenario_file("scenarios/default.yaml", 30);
  const std::vector<RecordLine> reference = cli::simulate(s);
  Mission m(s);
  ASSERT_TRUE(m.lines_written(11));  // line 10 written, clock(11) queued
  m.run.kill(kPlannerParticipantName);
  ASSERT_TRUE(m.finish()) << m.world->status().message();
  ASSERT_EQ(m.record.size(), 31u);

  std::vector<std::string> expected(11, "planner");
  expected.push_back("held");
  expected.resize(30, "agents");
  EXPECT_EQ(planned_by_lines(m.record, s.planner.mode), expected);
  EXPECT_TRUE(m.world_log.has_prefix("planner lost at step 11:"));
  EXPECT_TRUE(m.world_log.has_prefix("planned by step: planner 0-10, held 11, agents 12-29"));
  std::ostringstream summary;
  cli::print_summary(summary, s, m.record, 1.0,
                     world::RunOutputs{"run.jsonl", "run.mcap", "plot.svg"});
  EXPECT_NE(summary.str().find("\n  planned by step: planner 0-10, held 11, agents 12-29\n"),
            std::string::npos)
      << summary.str();
  std::ostringstream plain;
  cli::print_summary(plain, s, reference, 1.0,
                     world::RunOutputs{"run.jsonl", "run.mcap", "plot.svg"});
  EXPECT_EQ(plain.str().find("planned by"), std::string::npos)
      << "only when someone else than the planner planned";
  // Until the planner was lost, and in the step it was lost (same poses, same bearings),
  // everything equals the uninterrupted run: line 11's fused state is the agents' shadow.
  for (std::size_t k = 0; k <= 11; ++k) {
    RecordLine a = m.record[k], b = reference[k];
    a.plan.reset();
    b.plan.reset();
    if (k == 11) {  // the robots held instead of following the planner's plan(11)
      for (auto& r : a.robots) r.omega.reset();
      for (auto& r : b.robots) r.omega.reset();
    }
    EXPECT_EQ(to_json_line(a), to_json_line(b)) << "line " << k;
  }
  EXPECT_EQ(cli::without_timing({m.record[10]})[0].plan->controls,
            cli::without_timing({reference[10]})[0].plan->controls);
  // Held: the rest of the plan of step 10, shifted, last turn rate repeated.
  const auto& held = m.record[11].plan->controls;
  for (std::size_t r = 0; r < held.size(); ++r) {
    EXPECT_EQ(held[r].second,
              held_controls(m.record[10].plan->controls[r].second, s.planner.lookahead));
    EXPECT_EQ(*m.record[11].robots[r].omega, held[r].second.front());
  }
  expect_accepted(s, m.record);
}

TEST(Failover, PlannerLostWhileSendingItsStepRobotsWithoutTheirPlanHold) {
  const Scenario s = scenario_file("scenarios/default.yaml", 20);
  // How far the planner got with step 6 before it died: nothing of it went out (it had
  // fused every robot's observations, which every agent has too); its plan for r1 went out
  // (to everyone, or to r1 only), not the one for r2.
  enum class Sent { nothing, r1_plan, r1_plan_to_r1_only };
  for (const Sent sent : {Sent::nothing, Sent::r1_plan, Sent::r1_plan_to_r1_only}) {
    SCOPED_TRACE(static_cast<int>(sent));
    Mission m(s);
    ASSERT_TRUE(m.lines_written(6));
    bool dead = false;
    m.run.drop([&](const std::string& sender, const Message& message, const std::string& receiver) {
      if (sender != kPlannerParticipantName) return false;
      const auto* plan = std::get_if<PlanMsg>(&message);
      const bool of_step = plan ? plan->k == 6 : std::get_if<TargetsMsg>(&message) != nullptr;
      if (!of_step) return false;
      if (sent == Sent::nothing || (plan && plan->robot_id == "r2")) dead = true;
      if (dead) return true;
      return sent == Sent::r1_plan_to_r1_only &&
             (!plan || receiver != agent_participant_name("r1"));
    });
    ASSERT_TRUE(m.run.run([&] { return dead; }));
    m.run.drop({});
    m.run.kill(kPlannerParticipantName);
    ASSERT_TRUE(m.finish()) << m.world->status().message();
    ASSERT_TRUE(m.record[6].plan.has_value());
    const RecordPlan& lost = *m.record[6].plan;
    const PlanSource r1 = sent == Sent::nothing ? PlanSource::held : PlanSource::planner;
    EXPECT_EQ(lost.by, (std::vector<std::pair<std::string, PlanSource>>{{"r1", r1},
                                                                        {"r2", PlanSource::held}}));
    EXPECT_EQ(planned_by(lost, s.planner.mode), sent == Sent::nothing ? "held" : "mixed");
    EXPECT_EQ(planned_by(*m.record[7].plan, s.planner.mode), "agents");
    expect_accepted(s, m.record);
    if (sent == Sent::nothing) continue;
    // The checker tells a held robot that did not keep to its plan, and a planner part that
    // is not the planner's joint plan.
    auto tampered = m.record;
    tampered[6].plan->controls[1].second[2] += 0.1;
    EXPECT_FALSE(cli::check_record(s, tampered).ok());
    tampered = m.record;
    tampered[6].plan->controls[0].second[2] = -tampered[6].plan->controls[0].second[2] + 0.1;
    EXPECT_FALSE(cli::check_record(s, tampered).ok());
  }
}

TEST(Failover, RestartedPlannerRebuildsItsFilterAndTakesOver) {
  const Scenario s = scenario_file("scenarios/default.yaml", 40);
  Mission m(s);
  ASSERT_TRUE(m.lines_written(8));
  m.run.kill(kPlannerParticipantName);
  ASSERT_TRUE(m.lines_written(16));  // the agents plan steps 9..
  auto restarted = m.make_planner_node();
  m.run.add_late(*restarted, kPlannerParticipantName);
  ASSERT_TRUE(m.finish()) << m.world->status().message();
  ASSERT_EQ(m.record.size(), 41u);
  EXPECT_TRUE(m.planner_log.has_prefix("joined the run at step 16"));
  EXPECT_TRUE(m.world_log.has_prefix(
      "the planner's fused state of step 17 equals the agents': it plans again from step 18"));
  EXPECT_TRUE(
      m.world_log.has_prefix("planned by step: planner 0-7, held 8, agents 9-17, planner 18-39"));
  EXPECT_EQ(restarted->standing(), planner::PlannerStanding::active);
  expect_accepted(s, m.record);
  // Each step the restarted planner planned is exactly the plan of a planner on the
  // recorded state (poses and fused targets of the line).
  const auto eets = make_planner(PlanningMode::centralised, s.planner.method);
  for (std::size_t k = 18; k < 40; ++k) {
    const RecordLine& line = m.record[k];
    ASSERT_TRUE(line.plan && line.plan->by.empty()) << "line " << k;
    std::vector<Pose> poses;
    for (const auto& r : line.robots) poses.push_back(r.pose);
    const PlanResult expected =
        eets->plan(make_problem(s, poses, recorded_state(line)), Deadline::none());
    ASSERT_TRUE(expected.ok());
    for (std::size_t r = 0; r < expected.robots.size(); ++r)
      EXPECT_EQ(line.plan->controls[r].second, expected.robots[r].controls) << "line " << k;
    EXPECT_EQ(line.plan->objective, expected.objective) << "line " << k;
  }
  // The rebuilt filter is the agents' shadow bit for bit.
  EXPECT_EQ(restarted->state().targets[0].information, m.agents[0]->state().targets[0].information);
  EXPECT_EQ(restarted->state().targets[1].estimate, m.agents[1]->state().targets[1].estimate);
}

TEST(Failover, RobotLostAfterItObservedIsLeftOutOfThePlannersPlan) {
  // r3 dies during step 8 after its observations reached the world but before they reached
  // the planner: the planner drops it on the loss and plans for r1 and r2 alone. Line 8 has
  // r3 (it observed) with a null turn rate and no controls, which the checker accepts in
  // every mode (a robot that stopped reporting during the step).
  const Scenario s = scenario_file("tests/integration/scenarios/three-robots-kill.yaml", 20);
  Mission m(s);
  ASSERT_TRUE(m.lines_written(8));
  bool observed = false;
  m.run.drop([&](const std::string& sender, const Message& message, const std::string& receiver) {
    const auto* obs = std::get_if<ObservationsMsg>(&message);
    if (!obs || obs->k != 8 || sender != agent_participant_name("r3")) return false;
    observed = true;
    return receiver == kPlannerParticipantName;
  });
  ASSERT_TRUE(m.run.run([&] { return observed; }));
  m.run.drop({});
  m.run.kill(agent_participant_name("r3"));
  ASSERT_TRUE(m.finish()) << m.world->status().message();
  ASSERT_EQ(m.record.size(), 21u);
  const RecordLine& lost = m.record[8];
  ASSERT_EQ(lost.robots.size(), 3u);
  EXPECT_FALSE(lost.robots[2].omega.has_value());
  ASSERT_TRUE(lost.plan);
  EXPECT_EQ(lost.plan->controls.size(), 2u) << "the planner planned for r1 and r2";
  expect_accepted(s, m.record);
}

TEST(Failover, RobotLostAfterOnlyThePlannerHadItsObservationsGivesARebasedLineOfTheOthers) {
  // The mirror case: r3's observations of step 8 reach the planner but never the world (its
  // writer dies before the repair), and the planner plans all three. Line 8 is rebased on the
  // planner's state, holds r1 and r2, and its J is theirs, not the planner's joint J with r3
  // (which `vantage check` rejected: the fault campaign's "exit 0 with a record check rejects").
  const Scenario s = scenario_file("tests/integration/scenarios/three-robots-kill.yaml", 20);
  Mission m(s);
  ASSERT_TRUE(m.lines_written(8));
  bool planned = false;
  m.run.drop([&](const std::string& sender, const Message& message, const std::string& receiver) {
    if (const auto* plan = std::get_if<PlanMsg>(&message); plan && plan->k == 8)
      planned = planned || plan->robot_id == "r3";
    const auto* obs = std::get_if<ObservationsMsg>(&message);
    return obs && obs->k == 8 && sender == agent_participant_name("r3") &&
           receiver == kWorldParticipantName;
  });
  ASSERT_TRUE(m.run.run([&] { return planned; }));
  m.run.drop({});
  m.run.kill(agent_participant_name("r3"));
  ASSERT_TRUE(m.finish()) << m.world->status().message();
  ASSERT_EQ(m.record.size(), 21u);
  const RecordLine& line = m.record[8];
  EXPECT_TRUE(line.rebased.has_value());
  EXPECT_EQ(line.robots.size(), 2u);
  ASSERT_TRUE(line.plan);
  EXPECT_EQ(line.plan->controls.size(), 2u);
  EXPECT_TRUE(line.plan->partial.empty()) << "lockstep records no plan.partial";
  expect_accepted(s, m.record);
}

TEST(Failover, RestartedPlannerAfterARobotDiedStartsFromTheAgentsStateAndTakesOver) {
  // r3's agent dies first: its observations die with its writer, so a planner started later
  // could not rebuild the steps r3 took part in from the history. It needs none of them: it
  // starts from the agents' fused state and the observations since (docs/protocol.md,
  // "Planner failover").
  const Scenario s = scenario_file("tests/integration/scenarios/three-robots-kill.yaml", 30);
  Mission m(s);
  ASSERT_TRUE(m.lines_written(5));
  m.run.kill(agent_participant_name("r3"));
  ASSERT_TRUE(m.lines_written(8));
  m.run.kill(kPlannerParticipantName);
  ASSERT_TRUE(m.lines_written(12));
  auto restarted = m.make_planner_node();
  m.run.add_late(*restarted, kPlannerParticipantName);
  ASSERT_TRUE(m.finish()) << m.world->status().message();
  EXPECT_TRUE(m.world_log.has_prefix("robot 'r3' lost at step 5"));
  EXPECT_TRUE(m.planner_log.has_prefix(
      "starting from the agents' fused state of step 11 and the observations since"));
  EXPECT_TRUE(m.world_log.has_prefix(
      "the planner's fused state of step 13 equals the agents': it plans again from step 14"));
  EXPECT_TRUE(
      m.world_log.has_prefix("planned by step: planner 0-7, held 8, agents 9-13, planner 14-29"));
  EXPECT_EQ(restarted->standing(), planner::PlannerStanding::active);
  expect_accepted(s, m.record);
  EXPECT_EQ(restarted->state().targets[0].information, m.agents[0]->state().targets[0].information);
}

TEST(Failover, RestartedPlannerTakesNoAgentsStateOfAnEarlierFailover) {
  // The agents' states of the first failover (steps 4..) are still in their history when the
  // planner that took over dies and another starts: it must wait for a state of the step
  // before its first clock or later, whose observations since are kept.
  const Scenario s = scenario_file("scenarios/default.yaml", 40);
  Mission m(s);
  ASSERT_TRUE(m.lines_written(4));
  m.run.kill(kPlannerParticipantName);
  ASSERT_TRUE(m.lines_written(8));
  auto second = m.make_planner_node();
  m.run.add_late(*second, kPlannerParticipantName);
  ASSERT_TRUE(m.run.run([&] { return second->standing() == planner::PlannerStanding::active; }));
  ASSERT_TRUE(m.lines_written(20));
  m.run.kill(kPlannerParticipantName);
  ASSERT_TRUE(m.lines_written(24));
  auto third = m.make_planner_node();
  m.run.add_late(*third, kPlannerParticipantName);
  ASSERT_TRUE(m.finish()) << m.world->status().message();
  EXPECT_EQ(third->standing(), planner::PlannerStanding::active);
  // The second planner started from step 7's state, the third from that of step 23 (its
  // first clock is of step 24), not from the earlier failover's.
  std::vector<std::string> starts;
  for (const auto& l : m.planner_log.lines)
    if (l.rfind("starting from the agents' fused state of step ", 0) == 0) starts.push_back(l);
  ASSERT_EQ(starts.size(), 2u);
  EXPECT_EQ(starts[0],
            "starting from the agents' fused state of step 7 and the observations since");
  EXPECT_EQ(starts[1],
            "starting from the agents' fused state of step 23 and the observations since");
  expect_accepted(s, m.record);
  EXPECT_EQ(third->state().targets[1].estimate, m.agents[1]->state().targets[1].estimate);
}

using vantage::testing::problem_of;
using vantage::testing::with_warm_start;

namespace {

/// Line `line`'s controls are, bit for bit, the core coordinated planner's on `problem`.
void expect_core_plan(const Scenario& s, const RecordLine& line, const PlanningProblem& problem) {
  ASSERT_TRUE(line.plan.has_value());
  const PlanResult core =
      make_planner(PlanningMode::coordinated, s.planner.method, s.planner.coordination_rounds)
          ->plan(problem, Deadline::none());
  ASSERT_TRUE(core.ok()) << core.message;
  ASSERT_EQ(line.plan->controls.size(), problem.robots.size()) << "k=" << line.k;
  for (std::size_t r = 0; r < problem.robots.size(); ++r) {
    EXPECT_EQ(line.plan->controls[r].first, problem.robots[r].spec.id);
    EXPECT_EQ(line.plan->controls[r].second, core.robots[r].controls)
        << "k=" << line.k << " robot " << r;
  }
}

}  // namespace

TEST(Coordinated, AgentsNegotiateExactlyTheCorePlannersPlan) {
  Scenario s = scenario_file("scenarios/three-robots.yaml", 25);
  s.planner.mode = PlanningMode::coordinated;
  Mission m(s);
  ASSERT_TRUE(m.finish()) << m.world->status().message();
  ASSERT_EQ(m.record.size(), 26u);
  // Every step after the first starts warm, from the step before's negotiated plans.
  for (std::size_t k = 0; k < m.record.size(); ++k) {
    const RecordLine& line = m.record[k];
    if (!line.plan) continue;
    const PlanningProblem problem =
        k == 0 ? problem_of(s, line) : with_warm_start(problem_of(s, line), m.record[k - 1]);
    EXPECT_EQ(problem.warm_start.empty(), k == 0) << "k=" << k;
    expect_core_plan(s, line, problem);
  }
  expect_accepted(s, m.record);
  for (const auto& a : m.agents) EXPECT_EQ(a->rejected().total(), 0u);
}

TEST(Coordinated, RobotLostMidNegotiationTheOthersNegotiateTheStepAgain) {
  Scenario s = scenario_file("scenarios/three-robots.yaml", 20);
  s.planner.mode = PlanningMode::coordinated;
  Mission m(s);
  ASSERT_TRUE(m.lines_written(8));
  // Step 8: once r1 has handed the negotiation to r2 (its greedy turn), r2 dies holding it,
  // before it hands it on.
  bool handed_to_r2 = false;
  m.run.drop(
      [&](const std::string& /*sender*/, const Message& message, const std::string& /*receiver*/) {
        const auto* p = std::get_if<ProposalMsg>(&message);
        if (p && p->k == 8 && p->to_robot_id == "r2" && p->round == 1) handed_to_r2 = true;
        return false;
      });
  ASSERT_TRUE(m.run.run([&] { return handed_to_r2; }));
  m.run.drop({});
  m.run.kill(agent_participant_name("r2"));
  ASSERT_TRUE(m.finish()) << m.world->status().message();
  ASSERT_EQ(m.record.size(), 21u);
  // r2 is in line 8 (it observed) without a turn rate or a plan; r1 and r3 negotiated the
  // step again between themselves.
  const RecordLine& lost = m.record[8];
  ASSERT_EQ(lost.robots.size(), 3u);
  EXPECT_FALSE(lost.robots[1].omega.has_value());
  // Negotiated again cold (the robots of the step before's negotiation were three), then
  // warm from step 9 on.
  expect_core_plan(s, lost, problem_of(s, lost, {"r1", "r3"}));
  for (std::size_t k = 9; k < m.record.size(); ++k) {
    EXPECT_EQ(m.record[k].robots.size(), 2u);
    if (m.record[k].plan)
      expect_core_plan(s, m.record[k],
                       with_warm_start(problem_of(s, m.record[k]), m.record[k - 1]));
  }
  expect_accepted(s, m.record);
  // The checker tells plans that are not the negotiation's.
  auto tampered = m.record;
  tampered[8].plan->controls[0].second[1] = -tampered[8].plan->controls[0].second[1] + 0.1;
  EXPECT_FALSE(cli::check_record(s, tampered).ok());
}
