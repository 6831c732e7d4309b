#pragma once
// The run record (docs/record.md): one JSON object per step k = 0..T, JSON Lines.

#include <Eigen/Core>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/estimation/filter.hpp"
#include "vantage/model/status.hpp"
#include "vantage/model/types.hpp"

namespace vantage {

struct RecordRobot {
  std::string id;
  Pose pose;                    ///< x_r(k)
  std::optional<double> omega;  ///< applied from k to k+1; nullopt at k = T (JSON null)
  /// The pose was measured (a ROS 2 robot's odometry, docs/ros2.md), not modelled: `vantage
  /// check` takes it as recorded instead of replaying the motion model. JSON key "measured",
  /// written (true) only then.
  bool measured = false;
};

struct RecordObservation {
  std::string robot;
  std::string target;
  double bearing = 0.0;
  /// Step the bearing was taken at, when it is not the line's own step: in real-time runs a
  /// late bearing is fused (and recorded) at a later step. JSON key "k", written only then.
  std::optional<int> taken_at;
  /// With `taken_at`: the robot's pose x_r(taken_at) the bearing was taken from (JSON key
  /// "pose", [x, y, phi]). The line of that step may not have it: a robot whose observations
  /// missed the line's deadline is absent from it, though its bearings are fused later.
  std::optional<Pose> pose;
};

struct RecordTarget {
  std::string id;
  Eigen::Vector2d estimate = Eigen::Vector2d::Zero();
  double information[3] = {0.0, 0.0, 0.0};  ///< Ixx, Ixy, Iyy after fusing step k
  Eigen::Vector2d truth = Eigen::Vector2d::Zero();
};

struct RecordPlan {
  double objective = 0.0;
  /// The central planner's proven upper bound on the optimal J (JSON key "bound"), only
  /// when its search was stopped before proving `objective` optimal (bound > objective).
  /// Absent: the plan is the discrete optimum, or (agents, held) no joint bound is known.
  std::optional<double> bound;
  std::vector<std::pair<std::string, std::vector<double>>> controls;  ///< robot order
  double seconds = 0.0;
  /// Who made each robot's controls (JSON key "by", robot id -> "planner" | "agent" |
  /// "held"), in the order of `controls`. Empty (no key) when the mode's own planner made
  /// them all: the planner in centralised mode, each agent in decentralised mode.
  std::vector<std::pair<std::string, PlanSource>> by;
  /// Robots (scenario order) that planned alone on their own fused state, which differs
  /// from the recorded one (JSON key "own_state"; absent when empty). Only real time: a
  /// sample reached one agent before its fusion deadline and another after it. Their plans
  /// cannot be re-proven optimal from the record (docs/record.md).
  std::vector<std::string> own_state;
  /// Real time, coordinated: the robots whose agent applied the best plan so far when the
  /// negotiation stopped at its deadline (JSON key "cut_short"; absent when empty).
  std::vector<std::string> cut_short;
  /// The step multiplier c of the zero-information rule of each robot whose plan has c > 1
  /// (JSON key "step_multiplier", robot id -> c, in the order of `controls`; absent when every
  /// plan has c = 1, as almost always, so those records are unchanged). Held controls and
  /// controls the world took from a robot's done (it missed the plan sample) count as 1.
  std::vector<std::pair<std::string, int>> step_multiplier;
  /// Real time, centralised: the robots whose controls are their part of a joint plan the
  /// planner made for more robots than the line holds (one it planned is missing from the
  /// line, or held because the plan reached it after its deadline), or on a fused state or
  /// poses other than the line's (JSON key "partial"; absent when empty). `objective` is then
  /// J of the line's controls; their optimality cannot be re-proven (docs/record.md).
  std::vector<std::string> partial;
};

struct RecordLine {
  int k = 0;
  std::vector<RecordRobot> robots;  ///< live robots only, scenario order
  std::vector<RecordObservation> observations;
  std::vector<RecordTarget> targets;
  std::optional<RecordPlan> plan;  ///< absent at k = T
  /// Real time only (JSON key "rebased"): the agent whose chain of fused states the record
  /// follows from this line on, when it is another than the lines before followed (that
  /// agent was dropped) and its state of the step before differs from the recorded one. The
  /// line's targets then start that chain anew (docs/record.md).
  std::optional<std::string> rebased;
};

/// How a line's plan was made, as one word: "planner", "agents" (every robot by its own
/// agent), "held" (every robot kept to its previous plan), or "mixed"; `mode` gives the
/// meaning of a plan without "by".
[[nodiscard]] std::string planned_by(const RecordPlan& plan, PlanningMode mode);

/// Who planned which steps of a run, as runs of consecutive steps with the same
/// planned_by(), e.g. "planner 0-11, held 12, agents 13-40, planner 41-79". Lines without a
/// plan (k = T) are left out.
class PlanningRuns {
 public:
  explicit PlanningRuns(PlanningMode mode) : mode_(mode) {}
  void add(const RecordLine& line);
  /// Whether every planned step was planned the mode's own way (no line with "by").
  [[nodiscard]] bool as_the_mode_plans() const { return deviations_ == 0; }
  [[nodiscard]] std::string describe() const;

 private:
  struct Run {
    std::string by;
    int first = 0, last = 0;
  };
  PlanningMode mode_;
  std::vector<Run> runs_;
  int deviations_ = 0;
};

/// The fused state a line records (its targets' estimates and information), as the filter
/// holds it: what its plan was made on.
[[nodiscard]] FusedState recorded_state(const RecordLine& line);

/// Smallest eigenvalue of a recorded information matrix [Ixx, Ixy, Iyy].
[[nodiscard]] double min_eigenvalue(const RecordTarget& target);

/// One line of JSON (no trailing newline). Doubles are written with the shortest text that
/// reads back to the same double, so a record replays bit for bit.
[[nodiscard]] std::string to_json_line(const RecordLine& line);

/// Parses one line; on malformed input an invalid_input Status naming the key
/// ("observations[0].bearing: expected a number, got string").
[[nodiscard]] Expected<RecordLine> parse_record_line(const std::string& text);

/// Reads a whole run.jsonl (file I/O: throws std::runtime_error naming the file and the line
/// number, "run.jsonl:3: observations[0].bearing: ...").
[[nodiscard]] std::vector<RecordLine> read_record(const std::string& path);

/// Writes lines to a stream, one per line.
void write_record(std::ostream& out, const std::vector<RecordLine>& lines);

}  // namespace vantage
