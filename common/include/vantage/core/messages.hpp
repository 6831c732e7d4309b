#pragma once
// What the processes tell each other, as core types. The DDS layer (common/dds) converts
// the IDL types to and from these; node logic and `vantage sim` only ever see these, so the
// same logic runs over DDS and in-process.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/filter.hpp"
#include "vantage/core/types.hpp"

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
/// sample. In decentralised mode each agent publishes its own (objective of its own plan).
struct PlanMsg {
  std::string robot_id;
  int k = 0;
  std::vector<double> omegas;  ///< omega(k) ... omega(k+N-1); only the first is applied
  int step_multiplier = 1;     ///< c of the zero-information rule (1 = normal)
  double objective = 0.0;
  double tiebreak = 0.0;
  double seconds = 0.0;  ///< solver wall time
};

/// Fused state of all targets after step k, from the planner or (decentralised) an agent.
struct TargetsMsg {
  std::string source;  ///< "planner" or the agent's robot id
  int k = 0;
  std::vector<TargetBelief> targets;
};

/// The world's step clock. `finished` ends the run.
struct ClockMsg {
  int k = 0;
  bool finished = false;
};

/// Ground truth of one target (simulation only: real robots have no such topic).
struct TruthMsg {
  std::string target_id;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

/// A robot applied the first control of its step-k plan and is now at `pose` = x_r(k+1).
struct DoneMsg {
  std::string robot_id;
  int k = 0;
  double omega = 0.0;  ///< the turn rate applied from k to k+1
  Pose pose;           ///< x_r(k+1)
};

}  // namespace vantage
