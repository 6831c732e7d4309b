#pragma once
// One robot: its simulated body (unicycle + bearing sensor) and, in decentralised mode, its
// own fusion and planning. Transport-free node logic (see vantage/core/node.hpp).
//
// Lockstep protocol of one step k (centralised):
//   clock(k) -> observe at pose(k), publish observations(k) -> plan(k) for this robot ->
//   apply its first turn rate over Delta substeps -> publish done(k) with pose(k+1).
// Decentralised: after publishing observations(k), wait for every live robot's
// observations(k), fuse them (the same EIF, so every agent holds the same state), publish
// targets(k), plan its own motion (a one-robot problem on the shared fused state) and
// publish plan(k), then apply and publish done(k).

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/fusion_center.hpp"
#include "vantage/core/log.hpp"
#include "vantage/core/node.hpp"
#include "vantage/core/planner.hpp"
#include "vantage/core/types.hpp"

namespace vantage::agent {

/// The robot's body: kinematics and the simulated sensor. Noise is a pure function of
/// (scenario seed, robot id, k, target id), see vantage/core/noise.hpp.
class RobotBody {
 public:
  RobotBody(const Scenario& scenario, std::size_t robot_index);
  [[nodiscard]] const RobotSpec& spec() const { return spec_; }
  [[nodiscard]] const Pose& pose() const { return pose_; }
  /// Bearings of step k taken at the current pose to every target visible in truth
  /// (`truth` in scenario target order). None at k = 0 (docs/model.md §1).
  [[nodiscard]] ObservationsMsg observe(int k, const std::vector<Eigen::Vector2d>& truth) const;
  /// Applies `omega` for one step (Delta substeps) and reports pose(k+1).
  DoneMsg apply(int k, double omega);

 private:
  const Scenario& scenario_;
  RobotSpec spec_;
  Pose pose_;
};

struct AgentOptions {
  PlanningMode mode = PlanningMode::centralised;
  PlanningMethod method = PlanningMethod::eets;
  Logger logger;  ///< rejections, late plans, plan failures
  /// Real time (`--realtime`): the world's clock does not wait. If plan(k) has not arrived
  /// when clock(k+1) does, the robot keeps to its last plan (its next planned turn rate, or
  /// straight ahead if it has none) for step k. Decentralised agents fuse what arrived
  /// `fusion_window` (fraction of step_duration) after clock(k); late bearings are fused at
  /// the next step.
  bool realtime = false;
  double fusion_window = 0.4;
  double plan_deadline = 0.8;
  std::function<Node::Clock::time_point()> now = [] { return Node::Clock::now(); };
};

class AgentNode final : public Node {
 public:
  AgentNode(const Scenario& scenario, std::size_t robot_index, AgentOptions options);
  void start(Outbox& out) override;
  void handle(const Event& event, Outbox& out) override;
  void tick(Clock::time_point now, Outbox& out) override;
  [[nodiscard]] bool finished() const override { return finished_; }
  [[nodiscard]] const RejectCounts& rejected() const override { return rejected_.counts(); }
  [[nodiscard]] std::uint64_t plan_failures() const override { return plan_failures_; }
  [[nodiscard]] const RobotBody& body() const { return body_; }
  [[nodiscard]] int step() const { return k_; }
  [[nodiscard]] std::uint64_t bearings_taken() const { return bearings_taken_; }

 private:
  void try_begin_step(Outbox& out);
  void try_fuse_and_plan(Outbox& out, bool deadline_passed);  // decentralised
  void apply_plan(const PlanMsg& plan, Outbox& out);
  void apply_fallback(Outbox& out);  // real time: plan(k) missed its step

  const Scenario& scenario_;
  std::size_t index_;
  AgentOptions options_;
  RobotBody body_;
  KnownIds known_;
  RejectTally rejected_;
  std::uint64_t plan_failures_ = 0;
  std::vector<std::optional<Eigen::Vector2d>> truth_;
  std::optional<ClockMsg> pending_clock_;  // clock received, step not begun (truth missing)
  int k_ = -1;                             // step in progress
  enum class Phase { idle, awaiting_plan, awaiting_observations, done_step } phase_ = Phase::idle;
  std::vector<std::string> live_;
  ObservationBuffer observations_;         // decentralised
  std::unique_ptr<FusionCenter> fusion_;   // decentralised
  std::unique_ptr<Planner> planner_;       // decentralised
  std::optional<PlanMsg> last_plan_;       // the latest plan applied (real-time fallback)
  Clock::time_point clock_received_{};
  std::uint64_t samples_taken_ = 0;   // observation samples published (logged at the end)
  std::uint64_t bearings_taken_ = 0;  // bearings in them
  bool finished_ = false;
};

}  // namespace vantage::agent
