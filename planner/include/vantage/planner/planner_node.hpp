#pragma once
// The central planner (centralised mode): fuses every live robot's observations of step k
// with the EIF, publishes targets(k), and (k < T) solves the N-step problem for all live
// robots jointly and publishes one plan(k) per robot. Transport-free node logic.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/fusion_center.hpp"
#include "vantage/core/node.hpp"
#include "vantage/core/planner.hpp"

namespace vantage::planner {

struct PlannerOptions {
  PlanningMethod method = PlanningMethod::eets;
  /// Budget of one plan; nullopt = unlimited (exact). A budget trades exactness for latency.
  std::optional<double> plan_budget_seconds;
  RejectTally::Logger logger;
};

class PlannerNode final : public Node {
 public:
  PlannerNode(const Scenario& scenario, PlannerOptions options);
  void start(Outbox&) override {}
  void handle(const Event& event, Outbox& out) override;
  [[nodiscard]] bool finished() const override { return finished_; }
  [[nodiscard]] const RejectTally& rejected() const override { return rejected_; }
  [[nodiscard]] const FusedState& state() const { return fusion_.state(); }
  [[nodiscard]] int step() const { return k_; }

 private:
  void try_step(Outbox& out);

  const Scenario& scenario_;
  PlannerOptions options_;
  RejectTally rejected_;
  FusionCenter fusion_;
  std::unique_ptr<Planner> planner_;
  int k_ = -1;           // step announced by the clock
  int completed_ = -1;   // last step fused (and planned)
  std::vector<std::string> live_;
  std::map<int, std::map<std::string, ObservationsMsg>> observations_;
  bool finished_ = false;
};

}  // namespace vantage::planner
