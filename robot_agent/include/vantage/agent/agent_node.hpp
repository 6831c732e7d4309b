#pragma once
// One robot: its body (RobotIo: simulated, or a ROS 2 robot, docs/ros2.md), its own fusion of every
// robot's bearings, and its own planning when nobody plans for it. Transport-free node
// logic (see vantage/protocol/node.hpp).
//
// Lockstep protocol of one step k (centralised):
//   clock(k) -> observe at pose(k), publish observations(k) -> plan(k) for this robot ->
//   apply its first turn rate over Delta substeps -> publish done(k) with pose(k+1).
// Meanwhile the agent fuses every live robot's observations(k) itself (the same EIF, so it
// holds the planner's state bit for bit): the shadow from which it takes over.
// Decentralised, and in the steps the world gives the agents after the planner was lost
// (clock.planner_plans false): after publishing observations(k), wait for every live
// robot's observations(k), fuse them, publish targets(k), plan its own motion (a one-robot
// problem on the shared fused state) and publish plan(k), then apply and publish done(k).
// A step whose clock the world revises (the planner was lost during it) is held: a robot
// still without its plan keeps to the rest of its previous one; every agent publishes its
// fused state of the step (docs/protocol.md, "Planner failover").

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/agent/robot_io.hpp"
#include "vantage/estimation/fusion_center.hpp"
#include "vantage/model/types.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/protocol/log.hpp"
#include "vantage/protocol/node.hpp"

namespace vantage::agent {

struct AgentOptions {
  PlanningMode mode = PlanningMode::centralised;
  PlanningMethod method = PlanningMethod::eets;
  Logger logger;  ///< rejections, late plans, plan failures, held steps
  /// Real time (`--realtime`): the world's clock does not wait. If plan(k) has not arrived
  /// when clock(k+1) does, the robot keeps to its last plan (held_controls(), turn_rate_plan.hpp)
  /// for step k. The fusion of step k takes what arrived `fusion_window` (fraction of
  /// step_duration) after clock(k); late bearings are fused at the next step.
  bool realtime = false;
  double fusion_window = 0.4;
  double plan_deadline = 0.8;
  std::function<Node::Clock::time_point()> now = [] { return Node::Clock::now(); };
  /// Tests only (VANTAGE_TEST_IGNORE_PLAN, docs/failures.md): the planner's plan of this
  /// step is dropped on arrival, as if it came after the robot's deadline, so that the robot
  /// holds (real time) while the planner's plan of the others stands.
  std::optional<int> ignore_plan_of_step;
};

class AgentNode final : public Node {
 public:
  /// `robot`: how the agent reaches its robot; none: the body it simulates (SimulatedRobot).
  AgentNode(const Scenario& scenario, std::size_t robot_index, AgentOptions options,
            std::unique_ptr<RobotIo> robot = nullptr);
  ~AgentNode() override;
  void start(Outbox& out) override;
  void handle(const Event& event, Outbox& out) override;
  void tick(Clock::time_point now, Outbox& out) override;
  [[nodiscard]] bool finished() const override { return finished_; }
  [[nodiscard]] const RejectCounts& rejected() const override;
  /// The robot's fault, if it has one: the agent cannot drive it any more.
  [[nodiscard]] Status status() const override;
  [[nodiscard]] std::uint64_t plan_failures() const override { return plan_failures_; }
  [[nodiscard]] const RobotIo& body() const { return *body_; }
  [[nodiscard]] int step() const { return k_; }
  [[nodiscard]] std::uint64_t bearings_taken() const { return bearings_taken_; }
  /// The agent's own fused state (centralised: the shadow of the planner's).
  [[nodiscard]] const FusedState& state() const { return fusion_.state(); }

 private:
  // One handler per message type (handle dispatches with std::visit; `event`: the sample,
  // for its name in a rejection).
  void on(const TruthMsg& truth, const Event& event, Outbox& out);
  void on(const ClockMsg& clock, const Event& event, Outbox& out);
  void on(const PlanMsg& plan, const Event& event, Outbox& out);
  void on(const ObservationsMsg& obs, const Event& event, Outbox& out);
  void on(const ProposalMsg& proposal, const Event& event, Outbox& out);
  void on(const TargetsMsg& targets, const Event& event, Outbox& out);
  void on(const PeerLost& lost, const Event& event, Outbox& out);
  // The robots' announcements and the world's step reports: nothing for an agent to take.
  void on(const RobotSpec& /*robot*/, const Event& /*event*/, Outbox& /*out*/) {}
  void on(const DoneMsg& /*done*/, const Event& /*event*/, Outbox& /*out*/) {}
  /// The world revised the current step: the planner was lost during it.
  void on_revision(Outbox& out);
  void try_begin_step(Outbox& out);
  /// Fuses what is ready (every step up to `deadline_through` whatever arrived, in real
  /// time); publishes the targets of the steps it must and plans its own robot.
  void try_fuse(Outbox& out, bool deadline_passed);
  void apply_plan(const PlanMsg& plan, Outbox& out);
  /// Seconds until the plan deadline of the current step (real time; negative once past).
  [[nodiscard]] double plan_time_left() const;
  /// The plan deadline of the current step (real time), else none.
  [[nodiscard]] Deadline plan_deadline() const;
  /// Keeps to the rest of the previous plan for step k (`why` for the log).
  void hold(Outbox& out, const std::string& why);
  /// The plan of step k_ is the planner's (FollowPlanner).
  [[nodiscard]] bool awaits_planner() const;
  /// This robot's step k_ is over (its plan applied or its course held).
  [[nodiscard]] bool step_done() const { return awaiting_ == nullptr && k_ >= 0; }
  /// A planner sample of this incarnation is of the planner the latest clock named.
  [[nodiscard]] bool named_planner(std::uint64_t incarnation) const {
    return planner_incarnation_ == 0 || incarnation == planner_incarnation_;
  }

  const Scenario& scenario_;
  std::size_t index_;
  AgentOptions options_;
  std::unique_ptr<RobotIo> body_;
  KnownIds known_;
  RejectTally rejected_;
  mutable RejectCounts robot_rejected_;  // the robot's own samples refused (RobotIo::take_rejected)
  mutable RejectCounts all_rejected_;    // rejected_ and robot_rejected_, for rejected()
  std::uint64_t plan_failures_ = 0;
  std::vector<std::optional<Eigen::Vector2d>> truth_;
  std::optional<ClockMsg> pending_clock_;  // clock received, step not begun (truth missing)
  bool pending_revised_ = false;           // ... and revised before it began
  int k_ = -1;                             // step in progress
  bool planner_plans_ = false;             // the clock of step k_ names the planner
  std::uint64_t planner_incarnation_ = 0;  // ... this one (the latest clock that named one; 0: any)
  bool revised_ = false;                   // the world revised step k_ (planner lost)
  std::vector<std::string> live_;
  StepFusion fusion_;
  int last_fused_ = -1;  // the latest step fused, and its samples
  std::vector<FusedSample> last_fused_samples_;
  std::vector<double> last_controls_;  // of the latest plan applied (held ones included)
  Clock::time_point clock_received_{};
  std::vector<std::string> negotiators_;               // coordinated: the robots clock(k_) names
  std::map<std::pair<std::string, int>, Pose> poses_;  // x_r(k) from the observations (robot, k)
  std::vector<ProposalMsg> proposals_;  // received, not yet taken (this or a later step)
  // How this robot gets its plan of a step, one strategy per planning mode (step_planning.hpp).
  class StepPlanning;
  class FollowPlanner;
  class PlanAlone;
  class Negotiate;
  std::unique_ptr<FollowPlanner> follow_planner_;  // centralised: the planner's steps
  std::unique_ptr<StepPlanning> own_planning_;     // the agents' steps: PlanAlone or Negotiate
  Negotiate* negotiate_ = nullptr;                 // own_planning_ when coordinated, else null
  StepPlanning* awaiting_ = nullptr;  // the plan of step k_ awaited from it; null: none
  std::uint64_t samples_taken_ = 0;   // observation samples published (logged at the end)
  std::uint64_t bearings_taken_ = 0;  // bearings in them
  bool joined_late_ = false;          // the first clock was of a step after 0: sits the run out
  bool finished_ = false;
};

}  // namespace vantage::agent
