#pragma once
// Plain value types shared by every part of Vantage. No behaviour beyond small helpers, no
// DDS, no I/O: these are what the DDS adapters convert to and from.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/model/objective.hpp"
#include "vantage/model/status.hpp"

namespace vantage {

/// Robot pose: position [m] and heading [rad] in (-pi, pi].
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double phi = 0.0;
  friend bool operator==(const Pose&, const Pose&) = default;
};

/// Bearing sensor of one robot (docs/model.md §3).
struct SensorSpec {
  double fov = 0.0;            ///< full angular width [rad]; visible when |bearing| <= fov/2
  double range = 0.0;          ///< maximum range [m]; visible when 0 < r <= range
  double bearing_sigma = 0.0;  ///< standard deviation of the bearing noise [rad]
  friend bool operator==(const SensorSpec&, const SensorSpec&) = default;
};

/// How an agent reaches its robot (docs/ros2.md): the body it simulates itself, or a ROS 2
/// robot over DDS, whose pose is measured (odometry), not modelled.
enum class RobotIoKind : std::uint8_t { simulated, ros2 };

/// Static description of one robot (heterogeneous robots differ in every field).
struct RobotSpec {
  std::string id;
  Pose pose;                   ///< initial pose x_r(0)
  double speed = 0.0;          ///< constant forward speed v [m/s]
  double max_turn_rate = 0.0;  ///< omega_max [rad/s]; planned omega in [-omega_max, omega_max]
  SensorSpec sensor;
  RobotIoKind io = RobotIoKind::simulated;
  /// ROS 2 namespace of a ros2 robot's topics ("/r1": rt/r1/odom ...); empty: "/<id>"
  /// (ros_namespace_of()).
  std::string ros_namespace{};
  friend bool operator==(const RobotSpec&, const RobotSpec&) = default;
};

/// "simulated" / "ros2".
const char* to_string(RobotIoKind io);
/// The ROS 2 namespace of a robot's topics: RobotSpec::ros_namespace, else "/<id>".
std::string ros_namespace_of(const RobotSpec& robot);
/// Success when `ns` is a valid ROS 2 namespace for a robot's topics ("/r1", "/fleet/r1"),
/// else an invalid_input Status saying what is wrong with it.
[[nodiscard]] Status ros_namespace_problem(const std::string& ns);

/// One target of a scenario: truth (simulated world only) and prior.
struct TargetSpec {
  std::string id;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();     ///< ground truth
  Eigen::Vector2d estimate = Eigen::Vector2d::Zero();     ///< prior mean x_j(0)
  Eigen::Matrix2d information = Eigen::Matrix2d::Zero();  ///< prior information I_j(0)
  friend bool operator==(const TargetSpec&, const TargetSpec&) = default;
};

enum class PlanningMode { centralised, decentralised, coordinated };
enum class PlanningMethod { eets, eets_sqp };

/// Who made the controls a robot applied at a step (docs/protocol.md, "Planner failover").
/// The values are those of the wire enum vantage_msgs::PlanSource; a received value outside
/// them is refused by validation.
enum class PlanSource : std::uint32_t {
  planner = 0,  ///< the central planner, for all live robots jointly
  agent = 1,    ///< the robot's own agent, planning its robot alone (decentralised mode, or
                ///< after the planner was lost)
  held = 2,     ///< nobody: the robot kept to the rest of its previous plan
};

/// The `planner:` block of a scenario (docs/scenario.md).
struct PlannerSettings {
  PlanningMode mode = PlanningMode::centralised;
  PlanningMethod method = PlanningMethod::eets;
  int lookahead = 3;            ///< N
  int turn_rate_options = 3;    ///< N_omega
  int max_step_multiplier = 4;  ///< largest c of the zero-information rule (eq. 17)
  int coordination_rounds = 4;  ///< coordinated mode: cap on the descent rounds (docs/model.md §6)
  ObjectiveKind objective = ObjectiveKind::min_eig;
  /// Every setting, so that a round trip (tests/unit/test_scenario.cpp) compares each one.
  friend bool operator==(const PlannerSettings&, const PlannerSettings&) = default;
};

/// A whole scenario file (docs/scenario.md), validated.
struct Scenario {
  std::string name;
  std::uint64_t seed = 0;
  int steps = 0;               ///< T
  double step_duration = 1.0;  ///< tau [s]
  int substeps = 10;           ///< Delta
  double no_go_radius = 0.0;
  PlannerSettings planner;
  std::vector<RobotSpec> robots;
  std::vector<TargetSpec> targets;
  std::string source;  ///< the file it was loaded from, for messages ("" when built in code)
};

/// Success when every robot of the scenario may run in lockstep, else an invalid_input
/// Status saying why not: the first ROS 2 robot (io: ros2) runs in real time only
/// (docs/ros2.md).
[[nodiscard]] Status ros2_lockstep_refusal(const Scenario& scenario);

// Names as they appear in scenario files, JSON and the command line (the objectives' are in
// objective.hpp).
const char* to_string(PlanningMode mode);
const char* to_string(PlanningMethod method);
/// "planner", "agent", "held" (as in the run record's plan.by); "unknown" for another value.
const char* to_string(PlanSource source);
/// The value a name stands for; an unknown name: invalid_input "expected <the names>, got
/// '<text>'" (name_lookup.hpp), for the caller to put its key or flag before.
[[nodiscard]] Expected<PlanningMode> parse_mode(std::string_view text);
/// "simulated" / "ros2".
[[nodiscard]] Expected<RobotIoKind> parse_robot_io(std::string_view text);
[[nodiscard]] Expected<PlanningMethod> parse_method(std::string_view text);
[[nodiscard]] Expected<PlanSource> parse_plan_source(std::string_view text);

/// Index of a robot / target by id, or -1.
[[nodiscard]] int robot_index(const Scenario& scenario, const std::string& id);
[[nodiscard]] int target_index(const Scenario& scenario, const std::string& id);

}  // namespace vantage
