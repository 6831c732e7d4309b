#pragma once
// What the processes tell each other, as core types. The DDS layer (common/dds) converts
// the IDL types to and from these; node logic and `vantage sim` only ever see these, so the
// same logic runs over DDS and in-process.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "vantage/model/target_belief.hpp"
#include "vantage/model/turn_rate_plan.hpp"
#include "vantage/model/types.hpp"

namespace vantage {

/// One bearing of one robot to one target.
struct BearingSample {
  std::string target_id;
  double bearing = 0.0;  ///< relative bearing z [rad], in (-pi, pi]
};

/// Everything a robot observed at step k, taken at `pose` = x_r(k). One sample per robot
/// per step (k = 0 carries the pose and no bearings).
struct ObservationsMsg {
  std::string robot_id;
  int k = 0;
  Pose pose;
  std::vector<BearingSample> bearings;
};

/// The control sequence planned for one robot at step k. `objective` and `tiebreak` are
/// those of the whole plan (all robots), so any reader can record the plan from one robot's
/// sample. In decentralised mode, and in the steps the agents plan after the planner was
/// lost, each agent publishes its own (objective of its own plan, source `agent`).
struct PlanMsg {
  std::string robot_id;
  int k = 0;
  TurnRatePlan plan;  ///< omega(k) ... omega(k+N-1) and c; only the first is applied
  double objective = 0.0;
  double tiebreak = 0.0;
  double seconds = 0.0;  ///< solver wall time
  /// Who wrote it: the planner or the robot's agent (never `held`: a held plan is not sent,
  /// the robot reports it in its done).
  PlanSource source = PlanSource::planner;
  /// Proven upper bound on the optimal J of the sender's discrete problem
  /// (PlanResult::bound, docs/model.md §6): == objective when the search was complete,
  /// +infinity when none is known.
  double bound = std::numeric_limits<double>::infinity();
  /// The planner process that sent it (see ClockMsg::planner); 0 from an agent.
  std::uint64_t incarnation = 0;
  /// Coordinated, real time: the negotiation stopped at the plan deadline before it
  /// finished, and the agent applied the best plan so far (docs/protocol.md, "Coordinated").
  bool cut_short = false;
};

/// Coordinated mode (docs/protocol.md, "Coordinated"): the negotiation of step k among
/// `negotiators` robots (the size of the clock's live list it is of: a revised clock names
/// fewer, so a proposal of an earlier negotiation of the step is told apart), handed by
/// robot `from_robot_id` to robot `to_robot_id`, whose turn it is next, or, once finished,
/// who is told the result. The rest is the negotiation's whole state (NegotiationState of
/// coordination.hpp, per robot in the negotiation's order). It goes on the recipient's own
/// topic, so a turn costs one sample to one robot.
struct ProposalMsg {
  std::string to_robot_id;
  std::string from_robot_id;
  int k = 0;
  int negotiators = 0;
  int round = 1;
  int turn = 0;
  bool finished = false;
  bool warm = false;
  int improvements = 0;
  long moves = 0;
  std::vector<TurnRatePlan> alone;
  std::vector<TurnRatePlan> current;
  std::vector<long> searched_at;
  std::vector<long> changed_at;
};

/// One robot's observations sample (of step `k`) that went into a fusion.
struct FusedSample {
  std::string robot_id;
  int k = 0;
  friend bool operator==(const FusedSample&, const FusedSample&) = default;
};

/// Fused state of all targets after step k, from the planner or (decentralised) an agent.
/// `fused` lists the observation samples fused at this step: in lockstep exactly every live
/// robot's sample of step k; in real time those that arrived by the step's deadline plus
/// late ones of earlier steps (so the record says what the estimate is made of).
struct TargetsMsg {
  std::string source;  ///< "planner" or the agent's robot id
  int k = 0;
  std::vector<TargetBelief> targets;
  std::vector<FusedSample> fused;
  /// The planner process that sent it (its incarnation, see ClockMsg::planner); 0 from an agent.
  std::uint64_t incarnation = 0;
};

/// The world's step clock: step k begins. `live_robots` are the robots taking part in step
/// k (the world is the authority on liveness, so every node waits for the same set);
/// `finished` ends the run. `planner_plans` says who plans step k (the world is the
/// authority on that too, docs/protocol.md "Planner failover"): the planner (true) or every
/// live agent its own robot (false; always so in decentralised mode). A second clock of the
/// same step with `planner_plans` turned false revises it: the planner was lost during the
/// step, and a robot without its plan keeps to the rest of its previous one.
///
/// `planner` names the planner process that plans the step by its incarnation (a random
/// number each planner process draws at its start, docs/protocol.md "Planner failover"), so
/// that a planner started again, or one that was stalled and taken for lost, is told apart
/// from the one the world counts on: a planner plans only the steps whose clock names it,
/// and the world and the agents drop the samples of any other. 0: the world has not bound
/// one yet (step 0, until the planner's first sample; always in memory, where there is one).
struct ClockMsg {
  int k = 0;
  bool finished = false;
  std::vector<std::string> live_robots;
  bool planner_plans = true;
  std::uint64_t planner = 0;
};

/// Ground truth of one target (simulation only: real robots have no such topic).
struct TruthMsg {
  std::string target_id;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

/// A robot applied the first control of its step-k plan and is now at `pose` = x_r(k+1).
/// It also says which plan that was, so the world records what the robot did even when the
/// plan itself never reached the world (a planner that died while sending it) or was never
/// sent (a held plan).
struct DoneMsg {
  std::string robot_id;
  int k = 0;
  double omega = 0.0;  ///< the turn rate applied from k to k+1 (= controls.front())
  Pose pose;           ///< x_r(k+1)
  PlanSource plan_source = PlanSource::planner;  ///< who made the plan applied
  std::vector<double> controls;  ///< that plan's turn rates omega(k) ... omega(k+N-1)
};

/// A remote participant the run counts on left (clean shutdown or lease expired). Names are
/// "agent/<robot id>", "planner" and "world". Each process of a run is one participant with
/// an incarnation of its own (a random number drawn at its start, announced in discovery), so
/// a process started again under the same name is another incarnation. The run counts on the
/// first process of a name it saw: its leaving is reported even when another of the name is
/// already there (the same program started again at once); a later one leaving while the
/// first is there (a second process refusing to start) is not (docs/protocol.md,
/// "Liveness"). `incarnation`: which one left (0: unknown); `remaining`: how many others of
/// the name are still there.
struct PeerLost {
  std::string participant_name;
  std::uint64_t incarnation = 0;
  int remaining = 0;
};

/// Everything a node can send.
using Message = std::variant<RobotSpec, ObservationsMsg, PlanMsg, TargetsMsg, ClockMsg, TruthMsg,
                             DoneMsg, ProposalMsg>;

/// Everything a node can receive.
using Event = std::variant<RobotSpec, ObservationsMsg, PlanMsg, TargetsMsg, ClockMsg, TruthMsg,
                           DoneMsg, ProposalMsg, PeerLost>;

/// Converts a message into the event its receivers see.
[[nodiscard]] inline Event to_event(const Message& m) {
  return std::visit([](const auto& v) -> Event { return v; }, m);
}

/// How many steps of observations a node keeps, and how late a sample may still be fused:
/// the depth of the observation topic's history per robot (docs/protocol.md, "QoS"), so that
/// no node's memory grows with the mission. A sample of a step further back than this behind
/// the newest one fused (or recorded) is refused as stale.
inline constexpr int kObservationStepsKept = 256;

/// Participant names, shared by the processes and the launcher.
[[nodiscard]] inline std::string agent_participant_name(const std::string& robot_id) {
  return "agent/" + robot_id;
}
inline constexpr const char* kPlannerParticipantName = "planner";
/// The robot (index in `robots`) whose agent announced `participant_name`, or -1.
[[nodiscard]] inline int robot_of_participant(const std::vector<RobotSpec>& robots,
                                              const std::string& participant_name) {
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (agent_participant_name(robots[i].id) == participant_name) return static_cast<int>(i);
  return -1;
}
inline constexpr const char* kWorldParticipantName = "world";

/// The largest DDS domain id a run may use (every process's --domain, `vantage run
/// --domain`, the Bus). Fast DDS maps domain d to UDP ports 7400 + 250 d + offsets, which
/// must stay below 65536, so 232 is the last domain that fits (docs/protocol.md).
inline constexpr int kMaxDomainId = 232;

}  // namespace vantage
