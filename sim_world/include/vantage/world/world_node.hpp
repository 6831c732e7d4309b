#pragma once
// The simulated world: ground truth of the targets, the lockstep step clock, and the run
// record. Transport-free node logic.
//
// Step k (lockstep): publish clock(k) naming the live robots; wait for observations(k) of
// every live robot, targets(k) (from the planner, or from every live agent when
// decentralised), and for k < T a plan(k) and done(k) per live robot; write record line k;
// publish clock(k+1). After line T: clock(finished). Nothing depends on timing, so a run is
// reproducible; only timeouts (tick) look at the clock, to fail loudly instead of hanging.
//
// Planner failover (docs/protocol.md): the world decides who plans each step and says so in
// its clock. When the planner is lost it revises the current step's clock (the robots
// without a plan keep to their previous one; every agent reports its fused state) and gives
// the following steps to the agents; a planner that joins again offers its fused state,
// and plans again from the step after the world found it equal to the agents'.

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "vantage/io/record.hpp"
#include "vantage/model/types.hpp"
#include "vantage/protocol/log.hpp"
#include "vantage/protocol/node.hpp"

namespace vantage::world {

struct WorldOptions {
  PlanningMode mode = PlanningMode::centralised;
  std::function<void(const RecordLine&)> on_record;  ///< every line, in order
  Logger logger;  ///< rejections, lost robots, startup timeout, disagreements
  /// Waiting for robots to announce: after this, start with those present (or fail if none).
  std::chrono::milliseconds startup_timeout{30000};
  /// A step that does not complete in this time fails the run, naming what is missing.
  std::chrono::milliseconds step_timeout{60000};
  /// Real time (`--realtime`): step 0 runs lockstep (it absorbs discovery); then clock(k)
  /// is published at start + k * step_duration whatever
  /// has arrived; line k is written when step k is complete or `grace` (fraction of
  /// step_duration) after clock(k+1), with what arrived by then (a robot whose observations
  /// are missing is absent from the line, a turn rate that did not arrive is null).
  bool realtime = false;
  double grace = 0.5;
  /// Bearings that reached the world but were never fused into any record line (real time:
  /// late beyond the last step, or fused by nobody) fail the run at its end when there are
  /// more than this many (`--allow-unfused N`; docs/protocol.md, real time).
  std::uint64_t unfused_tolerance = 0;
  std::function<Node::Clock::time_point()> now = [] { return Node::Clock::now(); };
};

class WorldNode final : public Node {
 public:
  WorldNode(const Scenario& scenario, WorldOptions options);
  void start(Outbox& out) override;
  void handle(const Event& event, Outbox& out) override;
  void tick(Clock::time_point now, Outbox& out) override;
  void watch_peers(PeerQuery present) override { peers_ = std::move(present); }
  [[nodiscard]] bool finished() const override { return finished_; }
  [[nodiscard]] Status status() const override {
    return failure_.empty() ? Status{} : Status::failure(failure_);
  }
  [[nodiscard]] const RejectCounts& rejected() const override { return rejected_.counts(); }
  [[nodiscard]] int step() const { return k_; }
  /// What the run is still waiting for (for timeouts and progress messages): the robots'
  /// descriptions before step 0, then what the oldest unwritten step lacks.
  [[nodiscard]] std::string missing() const;

 private:
  /// Who plans a step: its clock's word, and whether the world revised it.
  enum class Planning {
    planner,       ///< the clock named the planner
    agents,        ///< every live agent its own robot (decentralised mode, or failover)
    planner_lost,  ///< the clock named the planner, which was lost during the step
  };
  struct StepData {
    Clock::time_point clock_sent{};
    std::vector<std::string> live;  // at clock(k)
    Planning planning = Planning::planner;
    std::map<std::string, TargetsMsg> targets;  // by source
    std::map<std::string, PlanMsg> plans;
    std::map<std::string, DoneMsg> done;
    std::set<std::string> lost;  // lost during the step
  };
  /// The plan a robot applied at a step, as far as the world knows it.
  struct Applied {
    std::vector<double> controls;
    PlanSource source = PlanSource::planner;
    const PlanMsg* plan = nullptr;  ///< its plan sample, when the world has it
  };

  void begin_step(int k, Outbox& out);
  // One handler per message type (handle dispatches with std::visit; `event`: the sample,
  // for its name in a rejection).
  void on(const RobotSpec& robot, const Event& event, Outbox& out);
  void on(const PeerLost& lost, const Event& event, Outbox& out);
  void on(const ObservationsMsg& obs, const Event& event, Outbox& out);
  void on(const TargetsMsg& targets, const Event& event, Outbox& out);
  void on(const PlanMsg& plan, const Event& event, Outbox& out);
  void on(const DoneMsg& done, const Event& event, Outbox& out);
  // The world's own messages, and the agents' negotiation: nothing for the world to take.
  void on(const ClockMsg& /*clock*/, const Event& /*event*/, Outbox& /*out*/) {}
  void on(const TruthMsg& /*truth*/, const Event& /*event*/, Outbox& /*out*/) {}
  void on(const ProposalMsg& /*proposal*/, const Event& /*event*/, Outbox& /*out*/) {}
  /// The unwritten step k a sample `who` belongs to, or null (rejected: of a later step, or
  /// of one written already).
  [[nodiscard]] StepData* unwritten_step(int k, const std::string& who);
  /// The step of a robot's own sample (plan, done): unwritten, the robot live in it and
  /// `source` a maker the step allows; else null (rejected).
  [[nodiscard]] StepData* robot_sample_step(int k, const std::string& robot_id, PlanSource source,
                                            const std::string& who);
  void on_planner_lost(const PeerLost& lost, Outbox& out);
  /// Why a sample of the planner incarnation `incarnation` has no place in `step`, or nullopt:
  /// it is of a planner the world took for lost (and not an `offer` to take over again), or
  /// not of the planner the step's clock named.
  [[nodiscard]] std::optional<std::string> planner_sample_problem(std::uint64_t incarnation,
                                                                  const StepData& step,
                                                                  bool offer) const;
  /// Binds the planner the clocks name to the incarnation of its first sample in a step it plans.
  void bind_planner(std::uint64_t incarnation, const StepData& step);
  /// A source (the planner, an agent) reported its fused state of step k.
  void note_reported(const std::string& source, int k);
  /// Whether the planner's fused state of step k (its offer) equals the agents' recorded
  /// one; if so the planner plans from the next step on.
  void judge_offer(int k, const TargetsMsg& offer, const TargetsMsg& recorded);
  [[nodiscard]] std::optional<Applied> applied(const StepData& step, const std::string& id,
                                               bool last) const;
  /// Why a plan (or a done reporting one) by `source` has no place in a step planned so, or
  /// nullopt: the planner's in a step the agents plan, an agent's in one the planner plans.
  [[nodiscard]] static std::optional<std::string> wrong_maker(PlanSource source, Planning planning);
  /// A plan sample is needed for robot `id` before line k is written.
  [[nodiscard]] bool plan_needed(const StepData& step, const std::string& id) const;
  void try_complete(Outbox& out);
  /// Step 0 with the live robots, once the planner of a centralised run is present (when
  /// the runner can tell): a planner that died before the world ever saw it would leave
  /// step 0 waiting for plans until the step timeout. Past the startup timeout without
  /// one, the agents plan every step (docs/protocol.md, "Start-up").
  void begin_mission(Clock::time_point t, Outbox& out);
  /// Writes record line k: gathers the step's fused state (fused_state), builds the line
  /// (make_line) and hands it on (emit).
  void write_line(int k, Outbox& out);
  [[nodiscard]] const TargetsMsg* fused_state(const StepData& step, int k) const;
  [[nodiscard]] RecordLine make_line(int k, const StepData& step, const TargetsMsg* targets) const;
  /// The agents whose fused state of step k differs from the recorded `targets` (logged).
  [[nodiscard]] std::vector<std::string> agents_apart(const StepData& step, int k,
                                                      const TargetsMsg* targets) const;
  [[nodiscard]] std::vector<RecordTarget> recorded_targets() const;
  /// Lockstep: the planner planned a robot lost during the step that is not in the line.
  [[nodiscard]] bool planned_a_lost_robot_left_out(const StepData& step,
                                                   const std::vector<std::size_t>& planned) const;
  /// Real time: whether the line's planner robots hold the planner's whole joint plan of
  /// step k, made on the line's poses and fused state (docs/record.md, plan.partial).
  [[nodiscard]] bool whole_planner_plan(const StepData& step, int k,
                                        const std::vector<std::size_t>& planned,
                                        const std::vector<Applied>& applied_plans) const;
  /// `whole_planner_plan`: the line holds every robot the planner planned (its J is the line's).
  [[nodiscard]] RecordPlan recorded_plan(int k, const std::vector<std::size_t>& planned,
                                         const std::vector<Applied>& applied,
                                         const std::vector<Pose>& poses,
                                         bool whole_planner_plan) const;
  void emit(const RecordLine& line, Outbox& out);
  [[nodiscard]] bool complete(int k) const;
  [[nodiscard]] std::string missing(int k) const;
  /// Robots of the scenario that have not announced themselves, in scenario order.
  [[nodiscard]] std::vector<std::string> unannounced() const;
  [[nodiscard]] bool is_live(const std::string& id) const;
  /// Real time: the source the record follows (the planner; the agent recorded so far, while
  /// it is live) has reported step k or a later one (it skips the steps whose clock it
  /// missed) and the world has every sample its targets(k) names, so line k can be recorded
  /// consistently with the lines after it.
  [[nodiscard]] bool fused_state_settled(int k) const;
  /// The account of the bearings at the end of the run (logged; a failure when bearings
  /// that reached the world were never fused beyond `unfused_tolerance`).
  void account_bearings();
  [[nodiscard]] Clock::time_point now() const { return options_.now(); }

  const Scenario& scenario_;
  WorldOptions options_;
  KnownIds known_;
  RejectTally rejected_;
  std::set<std::string> announced_;
  std::set<std::string> measured_;  // robots whose poses are measured (ROS 2 robots, docs/ros2.md)
  std::vector<std::string> live_;   // scenario order
  int k_ = -1;                      // latest clock published
  int written_ = -1;                // latest record line written
  Clock::time_point started_{};
  PeerQuery peers_;  ///< watch_peers(): DDS runs; empty in memory (the planner is there)
  /// Centralised: every robot announced, the planner not yet seen (begin_mission()).
  bool awaiting_planner_ = false;
  Clock::time_point planner_wait_from_{};
  bool started_clock_ = false;
  // (robot, k): the last kObservationStepsKept steps', and those never recorded (write_line)
  std::map<std::pair<std::string, int>, ObservationsMsg> observations_;
  std::map<int, StepData> steps_;  // steps not yet written
  std::optional<TargetsMsg> last_targets_;
  /// Centralised, real time: the recorded fused states of the last lines the agents planned.
  /// A planner catching up may offer its state of a step after its line was written (past the
  /// line's grace); it is judged against the line's state (docs/protocol.md, "Planner failover").
  std::map<int, TargetsMsg> agents_lines_;
  std::map<int, std::vector<std::string>> live_at_;  // clock(k)'s live robots, the steps kept
  std::map<std::string, int>
      reported_;                // latest step of each source's targets (the planner, agents)
  std::string recorded_agent_;  // the agent whose fused states the record follows
  // Real time: a line was recorded without its fused state (it never arrived), so the next
  // fused state builds on states the record does not hold (write_line rebases it).
  bool state_unrecorded_ = false;
  std::map<std::string, TargetsMsg>
      agent_states_;  // each agent's fused state of the last line written
  std::set<std::pair<std::string, int>> recorded_;  // (robot, k) of the samples kept in the record
  std::uint64_t bearings_recorded_ = 0, bearings_late_ = 0;  // late: recorded at a later line
  std::uint64_t bearings_received_ = 0;                      // in the samples accepted
  std::uint64_t bearings_too_late_ = 0;  // real time: in samples older than the steps kept
  std::vector<std::string> dropped_;     // "r2 at step 29"
  bool planner_active_ = false;          // centralised: the steps begun now are the planner's
  bool offer_waited_ = false;   // a planner that joins again offered: its offers are waited for
  bool offer_refused_ = false;  // ... and one of them differed from the agents' state
  int planner_lost_at_ = -1;    // the step during which the planner was last lost
  std::uint64_t planner_incarnation_ = 0;  // the planner the clocks name (0: not bound yet)
  std::uint64_t offer_incarnation_ = 0;    // the planner whose offers are waited for
  std::set<std::uint64_t> fenced_;         // planners taken for lost: their samples are dropped
  PlanningRuns planning_runs_;
  bool finished_ = false;
  std::string failure_;
};

}  // namespace vantage::world
