#include "vantage/protocol/validate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <variant>

namespace vantage {
namespace {

constexpr double kPi = std::numbers::pi;

std::string num(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (result.ec != std::errc{}) return "?";
  return std::string(buffer, result.ptr);
}

std::string quoted(std::string_view id) {
  // Built by appending: `"'" + std::string&&` trips GCC 12's false -Wrestrict (PR 105329).
  std::string out(1, '\'');
  out += printable_id(id);
  out += '\'';
  return out;
}

Rejection reject(RejectReason reason, std::string detail) {
  return Rejection{reason, std::move(detail)};
}

bool has_control_characters(std::string_view id) {
  return std::any_of(id.begin(), id.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return byte < 0x20 || byte == 0x7f;
  });
}

/// `what` is "robot id", "target id", "source".
std::optional<Rejection> check_id(std::string_view what, std::string_view id) {
  if (id.empty()) return reject(RejectReason::bad_id, "empty " + std::string(what));
  if (id.size() > kMaxIdLength) {
    return reject(RejectReason::bad_id, std::string(what) + " " + quoted(id) + " longer than " +
                                            std::to_string(kMaxIdLength) + " characters");
  }
  if (has_control_characters(id)) {
    return reject(RejectReason::bad_id,
                  std::string(what) + " " + quoted(id) + " contains control characters");
  }
  return std::nullopt;
}

std::optional<Rejection> check_robot(std::string_view id, const KnownIds& known) {
  if (auto bad = check_id("robot id", id)) return bad;
  if (!known.robot_known(id))
    return reject(RejectReason::unknown_id, "unknown robot id " + quoted(id));
  return std::nullopt;
}

std::optional<Rejection> check_target(std::string_view id, const KnownIds& known) {
  if (auto bad = check_id("target id", id)) return bad;
  if (!known.target_known(id)) {
    return reject(RejectReason::unknown_id, "unknown target id " + quoted(id));
  }
  return std::nullopt;
}

std::optional<Rejection> check_finite(std::string_view what, double value) {
  if (!std::isfinite(value)) {
    return reject(RejectReason::non_finite,
                  "non-finite " + std::string(what) + " (" + num(value) + ")");
  }
  return std::nullopt;
}

std::optional<Rejection> check_positive(std::string_view what, double value) {
  if (auto bad = check_finite(what, value)) return bad;
  if (!(value > 0.0)) {
    return reject(RejectReason::out_of_range,
                  "non-positive " + std::string(what) + " " + num(value));
  }
  return std::nullopt;
}

std::optional<Rejection> check_step(int k) {
  if (k < 0) return reject(RejectReason::negative_step, "negative step k = " + std::to_string(k));
  return std::nullopt;
}

std::optional<Rejection> check_size(std::string_view what, std::size_t size) {
  if (size > kMaxSequenceLength) {
    return reject(RejectReason::oversize, std::to_string(size) + " " + std::string(what) +
                                              " (at most " + std::to_string(kMaxSequenceLength) +
                                              ")");
  }
  return std::nullopt;
}

std::optional<Rejection> check_pose(const Pose& pose) {
  if (auto bad = check_finite("pose x", pose.x)) return bad;
  if (auto bad = check_finite("pose y", pose.y)) return bad;
  return check_finite("pose heading", pose.phi);
}

/// A turn-rate sequence (the controls of a plan or of a done): non-empty, bounded, finite.
/// `name` is the sequence ("controls"), `element` one of its values ("omega" of a plan,
/// "control" of a done, as the rejections have always named them).
std::optional<Rejection> check_turn_rates(std::string_view name, std::string_view element,
                                          const std::vector<double>& values) {
  if (values.empty()) return reject(RejectReason::out_of_range, "empty " + std::string(name));
  if (auto bad = check_size(name, values.size())) return bad;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (auto bad = check_finite(std::string(element) + "[" + std::to_string(i) + "]", values[i]))
      return bad;
  }
  return std::nullopt;
}

/// `source` is one of PlanSource's values; `plan_sample`: and one a plan sample may carry.
std::optional<Rejection> check_plan_source(PlanSource source, bool plan_sample) {
  const auto value = static_cast<std::uint32_t>(source);
  if (value > static_cast<std::uint32_t>(PlanSource::held)) {
    return reject(RejectReason::out_of_range, "unknown plan source " + std::to_string(value));
  }
  if (plan_sample && source == PlanSource::held) {
    return reject(RejectReason::out_of_range, "plan source 'held' (a held plan is never sent)");
  }
  return std::nullopt;
}

/// First id that occurs twice, if any.
std::optional<std::string_view> first_duplicate(std::vector<std::string_view> ids) {
  std::sort(ids.begin(), ids.end());
  const auto it = std::adjacent_find(ids.begin(), ids.end());
  if (it == ids.end()) return std::nullopt;
  return *it;
}

}  // namespace

KnownIds::KnownIds(std::vector<std::string> robots, std::vector<std::string> targets)
    : robots_(std::move(robots)), targets_(std::move(targets)) {
  std::sort(robots_.begin(), robots_.end());
  std::sort(targets_.begin(), targets_.end());
}

KnownIds::KnownIds(const Scenario& scenario) {
  for (const RobotSpec& r : scenario.robots) robots_.push_back(r.id);
  for (const TargetSpec& t : scenario.targets) targets_.push_back(t.id);
  std::sort(robots_.begin(), robots_.end());
  std::sort(targets_.begin(), targets_.end());
}

bool KnownIds::robot_known(std::string_view id) const {
  return robots_.empty() || std::binary_search(robots_.begin(), robots_.end(), id, std::less<>{});
}

bool KnownIds::target_known(std::string_view id) const {
  return targets_.empty() ||
         std::binary_search(targets_.begin(), targets_.end(), id, std::less<>{});
}

std::string printable_id(std::string_view id) {
  if (id.empty()) return "<empty>";
  std::string out;
  const std::size_t n = std::min(id.size(), kMaxIdLength);
  out.reserve(n + 3);
  for (std::size_t i = 0; i < n; ++i) {
    const auto byte = static_cast<unsigned char>(id[i]);
    out.push_back(byte < 0x20 || byte == 0x7f ? '?' : id[i]);
  }
  if (id.size() > kMaxIdLength) out += "...";
  return out;
}

std::optional<Rejection> validate(const RobotSpec& description, const KnownIds& known) {
  if (auto bad = check_robot(description.id, known)) return bad;
  if (auto bad = check_pose(description.pose)) return bad;
  if (auto bad = check_positive("speed", description.speed)) return bad;
  if (auto bad = check_finite("max_turn_rate", description.max_turn_rate)) return bad;
  if (description.max_turn_rate < 0.0) {
    return reject(RejectReason::out_of_range,
                  "negative max_turn_rate " + num(description.max_turn_rate));
  }
  if (auto bad = check_positive("sensor fov", description.sensor.fov)) return bad;
  if (description.sensor.fov > 2.0 * kPi) {
    return reject(RejectReason::out_of_range,
                  "sensor fov " + num(description.sensor.fov) + " wider than 2*pi");
  }
  if (auto bad = check_positive("sensor range", description.sensor.range)) return bad;
  return check_positive("bearing_sigma", description.sensor.bearing_sigma);
}

std::optional<Rejection> validate(const ObservationsMsg& msg, const KnownIds& known) {
  if (auto bad = check_robot(msg.robot_id, known)) return bad;
  if (auto bad = check_step(msg.k)) return bad;
  if (auto bad = check_pose(msg.pose)) return bad;
  if (auto bad = check_size("bearings", msg.bearings.size())) return bad;
  std::vector<std::string_view> ids;
  ids.reserve(msg.bearings.size());
  for (const BearingSample& b : msg.bearings) {
    if (auto bad = check_target(b.target_id, known)) return bad;
    if (auto bad = check_finite("bearing to target " + quoted(b.target_id), b.bearing)) return bad;
    if (std::abs(b.bearing) > kPi) {
      return reject(RejectReason::out_of_range, "bearing " + num(b.bearing) + " to target " +
                                                    quoted(b.target_id) + " outside [-pi, pi]");
    }
    ids.push_back(b.target_id);
  }
  if (auto dup = first_duplicate(std::move(ids))) {
    return reject(RejectReason::duplicate_id, "two bearings to target " + quoted(*dup));
  }
  return std::nullopt;
}

std::optional<Rejection> validate(const PlanMsg& msg, const KnownIds& known) {
  if (auto bad = check_robot(msg.robot_id, known)) return bad;
  if (auto bad = check_step(msg.k)) return bad;
  if (auto bad = check_turn_rates("controls", "omega", msg.plan.controls)) return bad;
  if (msg.plan.step_multiplier < 1) {
    return reject(RejectReason::out_of_range,
                  "step_multiplier " + std::to_string(msg.plan.step_multiplier) + " < 1");
  }
  if (auto bad = check_finite("objective", msg.objective)) return bad;
  if (auto bad = check_finite("tiebreak", msg.tiebreak)) return bad;
  if (auto bad = check_finite("seconds", msg.seconds)) return bad;
  if (msg.seconds < 0.0) {
    return reject(RejectReason::out_of_range, "negative solver time " + num(msg.seconds));
  }
  // +infinity is allowed: no bound known (docs/protocol.md).
  if (!(msg.bound >= msg.objective)) {
    return reject(RejectReason::out_of_range, "bound " + num(msg.bound) + " below the objective " +
                                                  num(msg.objective) + " (or NaN)");
  }
  return check_plan_source(msg.source, true);
}

std::optional<Rejection> validate(const ProposalMsg& msg, const KnownIds& known) {
  if (auto bad = check_robot(msg.to_robot_id, known)) return bad;
  if (auto bad = check_robot(msg.from_robot_id, known)) return bad;
  if (msg.to_robot_id == msg.from_robot_id)
    return reject(RejectReason::out_of_range,
                  "robot '" + msg.from_robot_id + "' hands the negotiation to itself");
  if (auto bad = check_step(msg.k)) return bad;
  if (msg.negotiators < 1) {
    return reject(RejectReason::out_of_range,
                  "negotiators " + std::to_string(msg.negotiators) + " < 1");
  }
  if (msg.round < 1)
    return reject(RejectReason::out_of_range, "round " + std::to_string(msg.round) + " < 1");
  if (msg.turn < 0 || msg.improvements < 0 || msg.moves < 0)
    return reject(RejectReason::out_of_range, "turn, improvements or moves below 0");
  const auto n = static_cast<std::size_t>(msg.negotiators);
  if (auto bad = check_size("negotiators", n)) return bad;
  if (msg.alone.size() != n || msg.current.size() != n || msg.searched_at.size() != n ||
      msg.changed_at.size() != n)
    return reject(RejectReason::out_of_range, "per-robot lists of " +
                                                  std::to_string(msg.current.size()) + ", not " +
                                                  std::to_string(n) + " (the negotiators)");
  for (const auto* plans : {&msg.alone, &msg.current}) {
    const char* what = plans == &msg.alone ? "alone" : "current";
    for (std::size_t i = 0; i < n; ++i) {
      const TurnRatePlan& p = (*plans)[i];
      if (p.controls.empty()) continue;  // none yet
      // Names only for a refusal: a run validates every proposal it receives.
      const bool finite = std::all_of(p.controls.begin(), p.controls.end(),
                                      [](double w) { return std::isfinite(w); });
      if (finite && p.step_multiplier >= 1 && p.controls.size() <= kMaxSequenceLength) continue;
      const std::string name = std::string(what) + "[" + std::to_string(i) + "]";
      if (auto bad = check_turn_rates(name + ".controls", name + ".omega", p.controls)) return bad;
      return reject(RejectReason::out_of_range,
                    name + ".step_multiplier " + std::to_string(p.step_multiplier) + " < 1");
    }
  }
  return std::nullopt;
}

std::optional<Rejection> validate(const TargetsMsg& msg, const KnownIds& known) {
  if (auto bad = check_id("source", msg.source)) return bad;
  if (msg.source != "planner" && !known.robot_known(msg.source)) {
    return reject(RejectReason::unknown_id, "unknown robot id " + quoted(msg.source));
  }
  if (auto bad = check_step(msg.k)) return bad;
  if (auto bad = check_size("targets", msg.targets.size())) return bad;
  if (auto bad = check_size("fused", msg.fused.size())) return bad;
  for (const FusedSample& f : msg.fused) {
    if (auto bad = check_id("fused robot id", f.robot_id)) return bad;
    if (!known.robot_known(f.robot_id))
      return reject(RejectReason::unknown_id, "unknown robot id " + quoted(f.robot_id));
    if (auto bad = check_step(f.k)) return bad;
  }
  std::vector<std::string_view> ids;
  ids.reserve(msg.targets.size());
  for (const TargetBelief& t : msg.targets) {
    if (auto bad = check_target(t.id, known)) return bad;
    const std::string of = " of target " + quoted(t.id);
    if (auto bad = check_finite("estimate x" + of, t.estimate.x())) return bad;
    if (auto bad = check_finite("estimate y" + of, t.estimate.y())) return bad;
    if (!t.information.allFinite()) {
      return reject(RejectReason::non_finite, "non-finite information" + of);
    }
    const double xx = t.information(0, 0);
    const double xy = t.information(0, 1);
    const double yy = t.information(1, 1);
    if (xy != t.information(1, 0)) {
      return reject(RejectReason::out_of_range, "information" + of + " not symmetric");
    }
    if (!(xx > 0.0 && yy > 0.0 && xx * yy - xy * xy > 0.0)) {
      return reject(RejectReason::out_of_range, "information" + of + " not positive definite");
    }
    ids.push_back(t.id);
  }
  if (auto dup = first_duplicate(std::move(ids))) {
    return reject(RejectReason::duplicate_id, "two beliefs of target " + quoted(*dup));
  }
  return std::nullopt;
}

std::optional<Rejection> validate(const ClockMsg& msg, const KnownIds& known) {
  if (auto bad = check_step(msg.k)) return bad;
  if (auto bad = check_size("live robots", msg.live_robots.size())) return bad;
  for (const std::string& robot : msg.live_robots) {
    if (auto bad = check_robot(robot, known)) return bad;
  }
  if (auto dup = first_duplicate({msg.live_robots.begin(), msg.live_robots.end()})) {
    return reject(RejectReason::duplicate_id, "live robot " + quoted(*dup) + " listed twice");
  }
  return std::nullopt;
}

std::optional<Rejection> validate(const TruthMsg& msg, const KnownIds& known) {
  if (auto bad = check_target(msg.target_id, known)) return bad;
  if (auto bad = check_finite("truth x", msg.position.x())) return bad;
  return check_finite("truth y", msg.position.y());
}

std::optional<Rejection> validate(const DoneMsg& msg, const KnownIds& known) {
  if (auto bad = check_robot(msg.robot_id, known)) return bad;
  if (auto bad = check_step(msg.k)) return bad;
  if (auto bad = check_finite("omega", msg.omega)) return bad;
  if (auto bad = check_pose(msg.pose)) return bad;
  if (auto bad = check_plan_source(msg.plan_source, false)) return bad;
  if (auto bad = check_turn_rates("controls", "control", msg.controls)) return bad;
  if (msg.omega != msg.controls.front()) {
    return reject(RejectReason::out_of_range, "omega " + num(msg.omega) +
                                                  " is not the first of its controls (" +
                                                  num(msg.controls.front()) + ")");
  }
  return std::nullopt;
}

std::optional<Rejection> validate_event(const Event& event, const KnownIds& known) {
  return std::visit(
      [&](const auto& msg) -> std::optional<Rejection> {
        if constexpr (std::is_same_v<std::decay_t<decltype(msg)>, PeerLost>) {
          return std::nullopt;
        } else {
          return validate(msg, known);
        }
      },
      event);
}

std::string sample_name(const Event& event) {
  // Built by appending (see quoted()).
  const auto name = [](std::string_view kind, std::string_view id) {
    std::string out(kind);
    out += quoted(id);
    return out;
  };
  const auto at = [](int k) { return " at k=" + std::to_string(k); };
  return std::visit(
      [&](const auto& m) -> std::string {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, RobotSpec>) {
          return name("description of ", m.id);
        } else if constexpr (std::is_same_v<T, ObservationsMsg>) {
          return name("observations of ", m.robot_id) + at(m.k);
        } else if constexpr (std::is_same_v<T, PlanMsg>) {
          return name("plan for ", m.robot_id) + at(m.k);
        } else if constexpr (std::is_same_v<T, TargetsMsg>) {
          return name("targets from ", m.source) + at(m.k);
        } else if constexpr (std::is_same_v<T, ClockMsg>) {
          return "clock k=" + std::to_string(m.k);
        } else if constexpr (std::is_same_v<T, TruthMsg>) {
          return name("truth of ", m.target_id);
        } else if constexpr (std::is_same_v<T, DoneMsg>) {
          return name("done of ", m.robot_id) + at(m.k);
        } else if constexpr (std::is_same_v<T, ProposalMsg>) {
          return name("proposal to ", m.to_robot_id) + name(" from ", m.from_robot_id) + at(m.k) +
                 " round " + std::to_string(m.round);
        } else {
          static_assert(std::is_same_v<T, PeerLost>);
          return name("loss of participant ", m.participant_name);
        }
      },
      event);
}

}  // namespace vantage
