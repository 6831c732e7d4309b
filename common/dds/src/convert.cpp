#include "vantage/dds/convert.hpp"

#include <cstdint>
#include <utility>

namespace vantage::dds {
namespace {

vantage_msgs::Pose2D pose_to_idl(const Pose& pose) {
  vantage_msgs::Pose2D out;
  out.x(pose.x);
  out.y(pose.y);
  out.phi(pose.phi);
  return out;
}

Pose pose_from_idl(const vantage_msgs::Pose2D& pose) {
  return Pose{pose.x(), pose.y(), pose.phi()};
}

// Same numeric values on both sides (types.hpp); a value outside the enumerators passes
// through unchanged and is refused by validation.
vantage_msgs::PlanSource source_to_idl(PlanSource source) {
  return static_cast<vantage_msgs::PlanSource>(static_cast<std::uint32_t>(source));
}

PlanSource source_from_idl(vantage_msgs::PlanSource source) {
  return static_cast<PlanSource>(static_cast<std::uint32_t>(source));
}

}  // namespace

vantage_msgs::RobotDescription to_idl(const RobotSpec& description) {
  vantage_msgs::RobotDescription out;
  out.robot_id(description.id);
  out.pose(pose_to_idl(description.pose));
  out.speed(description.speed);
  out.max_turn_rate(description.max_turn_rate);
  vantage_msgs::SensorSpec sensor;
  sensor.fov(description.sensor.fov);
  sensor.range(description.sensor.range);
  sensor.bearing_sigma(description.sensor.bearing_sigma);
  out.sensor(std::move(sensor));
  out.pose_measured(description.io == RobotIoKind::ros2);
  return out;
}

RobotSpec from_idl(const vantage_msgs::RobotDescription& sample) {
  RobotSpec out;
  out.id = sample.robot_id();
  out.pose = pose_from_idl(sample.pose());
  out.speed = sample.speed();
  out.max_turn_rate = sample.max_turn_rate();
  out.sensor.fov = sample.sensor().fov();
  out.sensor.range = sample.sensor().range();
  out.sensor.bearing_sigma = sample.sensor().bearing_sigma();
  out.io = sample.pose_measured() ? RobotIoKind::ros2 : RobotIoKind::simulated;
  return out;
}

vantage_msgs::Observations to_idl(const ObservationsMsg& msg) {
  vantage_msgs::Observations out;
  out.robot_id(msg.robot_id);
  out.k(msg.k);
  out.pose(pose_to_idl(msg.pose));
  out.bearings().reserve(msg.bearings.size());
  for (const BearingSample& b : msg.bearings) {
    vantage_msgs::BearingSample bearing;
    bearing.target_id(b.target_id);
    bearing.bearing(b.bearing);
    out.bearings().push_back(std::move(bearing));
  }
  return out;
}

ObservationsMsg from_idl(const vantage_msgs::Observations& sample) {
  ObservationsMsg out;
  out.robot_id = sample.robot_id();
  out.k = sample.k();
  out.pose = pose_from_idl(sample.pose());
  out.bearings.reserve(sample.bearings().size());
  for (const vantage_msgs::BearingSample& b : sample.bearings()) {
    out.bearings.push_back(BearingSample{b.target_id(), b.bearing()});
  }
  return out;
}

vantage_msgs::Plan to_idl(const PlanMsg& msg) {
  vantage_msgs::Plan out;
  out.robot_id(msg.robot_id);
  out.k(msg.k);
  out.controls(msg.plan.controls);
  out.step_multiplier(msg.plan.step_multiplier);
  out.objective(msg.objective);
  out.tiebreak(msg.tiebreak);
  out.seconds(msg.seconds);
  out.source(source_to_idl(msg.source));
  out.bound(msg.bound);
  out.cut_short(msg.cut_short);
  out.incarnation(msg.incarnation);
  return out;
}

PlanMsg from_idl(const vantage_msgs::Plan& sample) {
  PlanMsg out;
  out.robot_id = sample.robot_id();
  out.k = sample.k();
  out.plan.controls = sample.controls();
  out.plan.step_multiplier = sample.step_multiplier();
  out.objective = sample.objective();
  out.tiebreak = sample.tiebreak();
  out.seconds = sample.seconds();
  out.source = source_from_idl(sample.source());
  out.bound = sample.bound();
  out.cut_short = sample.cut_short();
  out.incarnation = sample.incarnation();
  return out;
}

vantage_msgs::Targets to_idl(const TargetsMsg& msg) {
  vantage_msgs::Targets out;
  out.source(msg.source);
  out.k(msg.k);
  out.beliefs().reserve(msg.targets.size());
  for (const TargetBelief& t : msg.targets) {
    vantage_msgs::TargetBelief belief;
    belief.id(t.id);
    belief.x(t.estimate.x());
    belief.y(t.estimate.y());
    belief.info_xx(t.information(0, 0));
    belief.info_xy(t.information(0, 1));
    belief.info_yy(t.information(1, 1));
    out.beliefs().push_back(std::move(belief));
  }
  out.fused().reserve(msg.fused.size());
  for (const FusedSample& f : msg.fused) {
    vantage_msgs::FusedSample sample;
    sample.robot_id(f.robot_id);
    sample.k(f.k);
    out.fused().push_back(std::move(sample));
  }
  out.incarnation(msg.incarnation);
  return out;
}

TargetsMsg from_idl(const vantage_msgs::Targets& sample) {
  TargetsMsg out;
  out.source = sample.source();
  out.k = sample.k();
  out.targets.reserve(sample.beliefs().size());
  for (const vantage_msgs::TargetBelief& t : sample.beliefs()) {
    TargetBelief belief;
    belief.id = t.id();
    belief.estimate = Eigen::Vector2d(t.x(), t.y());
    belief.information << t.info_xx(), t.info_xy(), t.info_xy(), t.info_yy();
    out.targets.push_back(std::move(belief));
  }
  out.fused.reserve(sample.fused().size());
  for (const vantage_msgs::FusedSample& f : sample.fused())
    out.fused.push_back({f.robot_id(), f.k()});
  out.incarnation = sample.incarnation();
  return out;
}

vantage_msgs::Clock to_idl(const ClockMsg& msg) {
  vantage_msgs::Clock out;
  out.k(msg.k);
  out.finished(msg.finished);
  out.live_robots(msg.live_robots);
  out.planner_plans(msg.planner_plans);
  out.planner(msg.planner);
  return out;
}

ClockMsg from_idl(const vantage_msgs::Clock& sample) {
  ClockMsg out;
  out.k = sample.k();
  out.finished = sample.finished();
  out.live_robots = sample.live_robots();
  out.planner_plans = sample.planner_plans();
  out.planner = sample.planner();
  return out;
}

vantage_msgs::Truth to_idl(const TruthMsg& msg) {
  vantage_msgs::Truth out;
  out.target_id(msg.target_id);
  out.x(msg.position.x());
  out.y(msg.position.y());
  return out;
}

TruthMsg from_idl(const vantage_msgs::Truth& sample) {
  TruthMsg out;
  out.target_id = sample.target_id();
  out.position = Eigen::Vector2d(sample.x(), sample.y());
  return out;
}

namespace {

std::vector<vantage_msgs::NegotiatedPlan> to_idl(const std::vector<TurnRatePlan>& plans) {
  std::vector<vantage_msgs::NegotiatedPlan> out;
  out.reserve(plans.size());
  for (const TurnRatePlan& p : plans) {
    vantage_msgs::NegotiatedPlan e;
    e.controls(p.controls);
    e.step_multiplier(p.step_multiplier);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<TurnRatePlan> from_idl(const std::vector<vantage_msgs::NegotiatedPlan>& plans) {
  std::vector<TurnRatePlan> out;
  out.reserve(plans.size());
  for (const auto& e : plans) out.push_back({e.controls(), e.step_multiplier()});
  return out;
}

std::vector<int64_t> to_idl(const std::vector<long>& values) {
  return {values.begin(), values.end()};
}
std::vector<long> from_idl(const std::vector<int64_t>& values) {
  return {values.begin(), values.end()};
}

}  // namespace

vantage_msgs::Proposal to_idl(const ProposalMsg& msg) {
  vantage_msgs::Proposal out;
  out.robot_id(msg.to_robot_id);
  out.from_robot_id(msg.from_robot_id);
  out.k(msg.k);
  out.negotiators(msg.negotiators);
  out.round(msg.round);
  out.turn(msg.turn);
  out.finished(msg.finished);
  out.warm(msg.warm);
  out.improvements(msg.improvements);
  out.moves(msg.moves);
  out.alone(to_idl(msg.alone));
  out.current(to_idl(msg.current));
  out.searched_at(to_idl(msg.searched_at));
  out.changed_at(to_idl(msg.changed_at));
  return out;
}

ProposalMsg from_idl(const vantage_msgs::Proposal& sample) {
  ProposalMsg out;
  out.to_robot_id = sample.robot_id();
  out.from_robot_id = sample.from_robot_id();
  out.k = sample.k();
  out.negotiators = sample.negotiators();
  out.round = sample.round();
  out.turn = sample.turn();
  out.finished = sample.finished();
  out.warm = sample.warm();
  out.improvements = sample.improvements();
  out.moves = static_cast<long>(sample.moves());
  out.alone = from_idl(sample.alone());
  out.current = from_idl(sample.current());
  out.searched_at = from_idl(sample.searched_at());
  out.changed_at = from_idl(sample.changed_at());
  return out;
}

vantage_msgs::Done to_idl(const DoneMsg& msg) {
  vantage_msgs::Done out;
  out.robot_id(msg.robot_id);
  out.k(msg.k);
  out.omega(msg.omega);
  out.pose(pose_to_idl(msg.pose));
  out.plan_source(source_to_idl(msg.plan_source));
  out.controls(msg.controls);
  return out;
}

DoneMsg from_idl(const vantage_msgs::Done& sample) {
  DoneMsg out;
  out.robot_id = sample.robot_id();
  out.k = sample.k();
  out.omega = sample.omega();
  out.pose = pose_from_idl(sample.pose());
  out.plan_source = source_from_idl(sample.plan_source());
  out.controls = sample.controls();
  return out;
}

}  // namespace vantage::dds
