#pragma once
// How an agent gets its robot's plan of a step: one strategy per planning mode
// (docs/protocol.md). Centralised: the planner's plan (FollowPlanner), and the robot's own
// in the steps the world gives the agents after the planner was lost (PlanAlone);
// decentralised: the robot's own (PlanAlone); coordinated: the negotiation's (Negotiate).
// Not part of the public API.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "vantage/agent/agent_node.hpp"
#include "vantage/planning/coordination.hpp"

namespace vantage::agent {

/// The plan of step k_ awaited from here (AgentNode::awaiting_): a strategy makes it, or
/// holds course, and so ends the robot's step (AgentNode::apply_plan, AgentNode::hold).
class AgentNode::StepPlanning {
 public:
  explicit StepPlanning(AgentNode& node) : node_(node) {}
  virtual ~StepPlanning() = default;
  StepPlanning(const StepPlanning&) = delete;
  StepPlanning& operator=(const StepPlanning&) = delete;

  /// Step k_ is fused: this robot's plan of it can be made.
  virtual void step_fused(Outbox& out) = 0;
  /// Real time: the next step's clock came before this robot's plan of step k_.
  virtual void deadline_passed(Outbox& out);
  /// Real time, between samples.
  virtual void tick(Outbox& /*out*/) {}

 protected:
  AgentNode& node_;
};

/// Centralised, the planner's steps: the planner's plan for this robot (AgentNode::handle).
class AgentNode::FollowPlanner final : public StepPlanning {
 public:
  using StepPlanning::StepPlanning;
  void step_fused(Outbox& /*out*/) override {}  // the planner plans
};

/// This robot plans its own motion: a one-robot problem on the shared fused state.
class AgentNode::PlanAlone final : public StepPlanning {
 public:
  explicit PlanAlone(AgentNode& node);
  void step_fused(Outbox& out) override;

 private:
  std::unique_ptr<Planner> planner_;  // the agent's own (one-robot) plans
};

/// Coordinated (docs/protocol.md, "Coordinated"): the negotiation of the step among the
/// robots the clock names, its turns and its proposals handed on (agent_negotiation.cpp).
class AgentNode::Negotiate final : public StepPlanning {
 public:
  using StepPlanning::StepPlanning;
  void step_fused(Outbox& out) override { begin(out); }
  /// The best plan so far, if this robot has one; else holds course.
  void deadline_passed(Outbox& out) override;
  /// Real time: the turns stop at the plan deadline; the best plan so far holds.
  void tick(Outbox& out) override;
  /// Step k_ begins: no negotiation of it yet.
  void begin_step() { negotiation_.reset(); }
  void on_proposal(const ProposalMsg& proposal, const Event& event, Outbox& out);
  /// The world revised step k_ with fewer robots (one was lost): negotiate among them anew.
  void on_revision(const ClockMsg& clock, Outbox& out);

 private:
  /// Starts the negotiation of step k_ once the step is fused and every negotiator's pose is
  /// known.
  void begin(Outbox& out);
  /// Takes the negotiation handed to this robot, plays its turns and hands it on; applies the
  /// result when done.
  void negotiate(Outbox& out);
  /// Applies this robot's plan of the negotiation (its result, or its best so far).
  void apply(Outbox& out);

  std::optional<Negotiation> negotiation_;  // of step k_, once begun
  std::size_t own_turn_index_ = 0;          // this robot's index in the negotiation
  RobotPlan own_alone_;                     // this robot's plan alone of the negotiation
  double negotiation_seconds_ = 0.0;        // this robot's search time in the negotiation
  /// The last negotiation that finished: its step, robots (in turn order) and plans, the
  /// next step's warm start when the same robots negotiate (docs/model.md §6, "Coordinated").
  struct FinishedNegotiation {
    int k = -1;
    std::vector<std::string> robots;
    std::vector<std::vector<double>> turn_rates;
  };
  FinishedNegotiation last_negotiated_;
};

}  // namespace vantage::agent
