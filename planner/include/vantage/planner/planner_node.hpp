#pragma once
// The central planner (centralised mode): fuses every live robot's observations of step k
// with the EIF, publishes targets(k), and (k < T) solves the N-step problem for all live
// robots jointly and publishes one plan(k) per robot. Transport-free node logic.
//
// Failover (docs/protocol.md, "Planner failover"): the world's clock says whether the
// planner plans each step. A planner that joins a run in progress (restarted after a crash)
// starts from the agents' fused state and the observations since, follows the steps the agents
// plan, publishing its fused state of each as an offer to take over, and plans again once the
// world, having found that state equal to the agents', says so in a clock.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/estimation/fusion_center.hpp"
#include "vantage/planning/planner.hpp"
#include "vantage/protocol/log.hpp"
#include "vantage/protocol/node.hpp"

namespace vantage::planner {

struct PlannerOptions {
  PlanningMethod method = PlanningMethod::eets;
  /// Budget of one plan; nullopt = unlimited (exact) in lockstep, and in real time the rest
  /// of the step (see below). A budget trades exactness for latency.
  std::optional<double> plan_budget_seconds;
  /// Threads and node budget of the exact search (`--threads`, `--node-budget`).
  PlanningOptions planning;
  Logger logger;  ///< rejections, plan failures, failover
  /// Real time (`--realtime`): step k is fused when every live robot's observations(k)
  /// are in or `fusion_window` (a fraction of step_duration) after clock(k), whichever is
  /// first; late observations are fused at the next step. Plans get until
  /// `plan_deadline` (fraction of step_duration after clock(k)).
  bool realtime = false;
  double fusion_window = 0.4;
  double plan_deadline = 0.8;
  std::function<Node::Clock::time_point()> now = [] { return Node::Clock::now(); };
  /// This planner process's incarnation (new_incarnation(), run_id.hpp), stamped on its
  /// samples; it plans only the steps whose clock names it (or names none: 0, step 0 and in
  /// memory). docs/protocol.md, "Planner failover".
  std::uint64_t incarnation = 0;
};

/// Where the planner stands in the run.
enum class PlannerStanding {
  starting,   ///< no clock yet
  active,     ///< plans the steps whose clock names the planner
  following,  ///< the agents plan: fuses every step and offers its state to take over
  waiting,    ///< the clock names another planner: the one it replaces (whose loss the world
              ///< has not noticed yet), or one whose offer the world accepted: fuses, neither
              ///< plans nor offers
};

class PlannerNode final : public Node {
 public:
  PlannerNode(const Scenario& scenario, PlannerOptions options);
  void start(Outbox&) override {}
  void handle(const Event& event, Outbox& out) override;
  void tick(Clock::time_point now, Outbox& out) override;
  [[nodiscard]] bool finished() const override { return finished_; }
  /// Fails when its filter did (fusion_center.hpp).
  [[nodiscard]] Status status() const override { return fusion_.status(); }
  [[nodiscard]] const RejectCounts& rejected() const override { return rejected_.counts(); }
  [[nodiscard]] std::uint64_t plan_failures() const override { return plan_failures_; }
  [[nodiscard]] const FusedState& state() const { return fusion_.state(); }
  [[nodiscard]] int step() const { return k_; }
  [[nodiscard]] PlannerStanding standing() const { return standing_; }

 private:
  void on_clock(const ClockMsg& clock, const Event& event, Outbox& out);
  /// Fuses what is ready; publishes targets (and plans) of the steps fused.
  void try_step(Outbox& out, bool deadline_passed);
  void plan(const FusedStep& step, Outbox& out);
  /// targets(step.k) of this planner (its incarnation stamped).
  [[nodiscard]] TargetsMsg targets_msg(const FusedStep& step) const;
  /// An agent's fused state: a planner that joined the run starts from it.
  void on_agents_state(const TargetsMsg& targets, const Event& event, Outbox& out);
  /// Joined the run: starts from the newest state of the agent it follows, of the step before
  /// its first clock or later (the observations since are in the bounded history).
  void try_restore();
  /// Real time, not planning: each step is fused exactly as the agent it follows listed it.
  void follow_leader();

  const Scenario& scenario_;
  PlannerOptions options_;
  KnownIds known_;
  RejectTally rejected_;
  std::uint64_t plan_failures_ = 0;
  StepFusion fusion_;
  std::unique_ptr<Planner> planner_;
  /// Per robot (scenario order): the plan this planner made for it and its step, the warm
  /// start of the next step's search (docs/model.md §6).
  struct LastPlan {
    int k = -1;
    TurnRatePlan sequence;
  };
  std::vector<LastPlan> last_plans_;
  int k_ = -1;                  // step announced by the clock
  bool planner_plans_ = false;  // the clock of step k_ names the planner
  PlannerStanding standing_ = PlannerStanding::starting;
  bool offered_ = false;  // published a fused state while following
  int revised_ = -1;      // the step whose clock the world revised (it took this planner for lost)
  int joined_at_ = -1;    // the first clock's step, when this planner joined a run in progress
  /// The agent whose chain of fused states the world records while the agents plan: the
  /// first live robot (docs/protocol.md, "Planner failover"). A planner that offers to take
  /// over starts from its state and, in real time, fuses each step as it did, so that its
  /// offers equal the recorded state whatever reached the planner when.
  std::string leader_;
  /// The agents' targets by source and step, newer than the planner's state (bounded: the
  /// last kTargetsKept steps of each).
  std::map<std::string, std::map<int, TargetsMsg>> agents_targets_;
  Clock::time_point clock_received_{};
  bool finished_ = false;
};

}  // namespace vantage::planner
