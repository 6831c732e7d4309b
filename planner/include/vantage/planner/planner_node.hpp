#pragma once
// The central planner (centralised mode): fuses every live robot's observations of step k
// with the EIF, publishes targets(k), and (k < T) solves the N-step problem for all live
// robots jointly and publishes one plan(k) per robot. Transport-free node logic.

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

namespace vantage::planner {

struct PlannerOptions {
  PlanningMethod method = PlanningMethod::eets;
  /// Budget of one plan; nullopt = unlimited (exact) in lockstep, and in real time the rest
  /// of the step (see below). A budget trades exactness for latency.
  std::optional<double> plan_budget_seconds;
  Logger logger;  ///< rejections and plan failures
  /// Real time (`--realtime`): step k is fused when every live robot's observations(k)
  /// are in or `fusion_window` (a fraction of step_duration) after clock(k), whichever is
  /// first; late observations are fused at the next step. Plans get until
  /// `plan_deadline` (fraction of step_duration after clock(k)).
  bool realtime = false;
  double fusion_window = 0.4;
  double plan_deadline = 0.8;
  std::function<Node::Clock::time_point()> now = [] { return Node::Clock::now(); };
};

class PlannerNode final : public Node {
 public:
  PlannerNode(const Scenario& scenario, PlannerOptions options);
  void start(Outbox&) override {}
  void handle(const Event& event, Outbox& out) override;
  void tick(Clock::time_point now, Outbox& out) override;
  [[nodiscard]] bool finished() const override { return finished_; }
  [[nodiscard]] const RejectCounts& rejected() const override { return rejected_.counts(); }
  [[nodiscard]] std::uint64_t plan_failures() const override { return plan_failures_; }
  [[nodiscard]] const FusedState& state() const { return fusion_.state(); }
  [[nodiscard]] int step() const { return k_; }

 private:
  void try_step(Outbox& out, bool deadline_passed);

  const Scenario& scenario_;
  PlannerOptions options_;
  KnownIds known_;
  RejectTally rejected_;
  std::uint64_t plan_failures_ = 0;
  FusionCenter fusion_;
  std::unique_ptr<Planner> planner_;
  int k_ = -1;           // step announced by the clock
  int completed_ = -1;   // last step fused (and planned)
  std::vector<std::string> live_;
  ObservationBuffer observations_;
  Clock::time_point clock_received_{};
  bool finished_ = false;
};

}  // namespace vantage::planner
