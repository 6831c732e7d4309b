// The semantic check of scenarios (docs/scenario.md): the value constraints, shared by
// parse_scenario (after the schema walk, scenario_reader.cpp) and validate_scenario.

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string_view>
#include <utility>

#include "scenario_problem.hpp"
#include "vantage/io/scenario.hpp"
#include "vantage/model/angles.hpp"
#include "vantage/model/objective.hpp"
#include "vantage/planning/coordination.hpp"

namespace vantage {

using scenario_detail::element_key;
using scenario_detail::is_control;
using scenario_detail::Problem;
using scenario_detail::shown;

namespace {

/// Shortest text that reads back as the same double ("0.05", "-1", "nan", "inf").
std::string fmt(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

/// A derived value for a message, to 3 significant digits ("2e+151", "1.08e+07").
std::string fmt_short(double value) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.3g", value);
  return buffer.data();
}

/// A derived bound for a message, to 3 significant digits, rounded so that the bound as
/// written still satisfies it: up for a lower bound (`at_least`), down for an upper bound.
std::string fmt_bound(double bound, bool at_least) {
  const std::string text = fmt_short(bound * (at_least ? 1.01 : 0.99));  // %.3g errs <= 0.5 %
  const double written = std::strtod(text.c_str(), nullptr);
  return (at_least ? written >= bound : written <= bound) ? text : fmt(bound);
}

// ------------------------------------------------------------------------------------------
// Semantic checks, shared by load_scenario and validate_scenario

class SemanticChecker {
 public:
  explicit SemanticChecker(std::vector<Problem>& out) : out_(out) {}

  void check(const Scenario& s) {
    using namespace scenario_bounds;
    printable("name", s.name);
    const bool steps_ok = count("steps", s.steps, 1, kMaxSteps, "one record line per step");
    const bool duration_ok = positive("step_duration", s.step_duration);
    count("substeps", s.substeps, 1, kMaxSubsteps, "Euler substeps per step");
    non_negative("no_go_radius", s.no_go_radius);

    const PlannerSettings& planner = s.planner;
    const bool lookahead_ok =
        count("planner.lookahead", planner.lookahead, 1, kMaxLookahead, "prediction steps");
    const bool options_ok = count("planner.turn_rate_options", planner.turn_rate_options, 1,
                                  kMaxTurnRateOptions, "turn rates per step");
    const bool multiplier_ok = count("planner.max_step_multiplier", planner.max_step_multiplier, 1,
                                     kMaxStepMultiplier, "step multipliers searched in turn");
    count("planner.coordination_rounds", planner.coordination_rounds, kMinCoordinationRounds,
          kMaxCoordinationRounds, "coordinated mode's descent rounds per step");
    if (lookahead_ok && options_ok) {
      const double sequences =
          std::pow(static_cast<double>(planner.turn_rate_options), planner.lookahead);
      if (sequences > kMaxSequencesPerRobot) {
        add("planner.lookahead",
            "turn_rate_options^lookahead = " + std::to_string(planner.turn_rate_options) + "^" +
                std::to_string(planner.lookahead) + " = " + fmt(sequences) +
                " control sequences per robot, more than the " + fmt(kMaxSequencesPerRobot) +
                " the planner enumerates; lower planner.lookahead or planner.turn_rate_options");
      }
    }

    const WeakestPrior weakest = weakest_prior(s);
    if (s.robots.empty()) add("robots", "must not be empty: a scenario needs at least one robot");
    const bool robots_ok = list_length("robots", s.robots.size());
    // Bearings one robot adds to one target's information: one per step, plus the planner's
    // prediction over its horizon (docs/scenario.md, bounds).
    const bool bearings_known = steps_ok && lookahead_ok && robots_ok;
    const double bearings_per_robot = static_cast<double>(s.steps) + planner.lookahead;
    // Steps a robot's motion covers: the mission and the longest horizon the planner predicts.
    const bool reach_known = steps_ok && duration_ok && lookahead_ok && multiplier_ok;
    const double steps_travelled =
        static_cast<double>(s.steps) +
        static_cast<double>(planner.lookahead) * planner.max_step_multiplier;
    std::map<std::string, std::size_t> robot_ids;
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const RobotSpec& r = s.robots[i];
      const std::string p = element_key("robots", i);
      unique_id(p, "robot", r.id, i, robot_ids, "robots");
      coordinate(element_key(p + ".pose", 0), r.pose.x);
      coordinate(element_key(p + ".pose", 1), r.pose.y);
      if (finite(element_key(p + ".pose", 2), r.pose.phi) &&
          !(r.pose.phi > -kPi && r.pose.phi <= kPi)) {
        add(element_key(p + ".pose", 2), "heading must be in (-pi, pi], got " + fmt(r.pose.phi));
      }
      if (positive(p + ".speed", r.speed) && reach_known) {
        const double seconds = s.step_duration * steps_travelled;
        const double max_speed = kMaxCoordinate / seconds;
        if (!(r.speed <= max_speed)) {
          add(p + ".speed", "must be <= " + fmt_bound(max_speed, false) +
                                " so that the farthest the robot can travel, speed * step_duration"
                                " * (steps + lookahead * max_step_multiplier) = speed * " +
                                fmt_short(seconds) + " s, stays within " + fmt(kMaxCoordinate) +
                                " m; got " + fmt(r.speed));
        }
      }
      non_negative(p + ".max_turn_rate", r.max_turn_rate);
      if (!r.ros_namespace.empty()) {
        if (const Status why = ros_namespace_problem(r.ros_namespace); !why.ok())
          add(p + ".ros_namespace", why.message() + ", got '" + r.ros_namespace + "'");
      }
      if (finite(p + ".sensor.fov", r.sensor.fov) &&
          !(r.sensor.fov > 0.0 && r.sensor.fov <= kTwoPi)) {
        add(p + ".sensor.fov",
            "must be in (0, 2*pi] (full angular width in radians), got " + fmt(r.sensor.fov));
      }
      positive(p + ".sensor.range", r.sensor.range);
      if (positive(p + ".sensor.bearing_sigma", r.sensor.bearing_sigma) && bearings_known) {
        const double robots = static_cast<double>(s.robots.size());
        const double min_sigma =
            std::sqrt(2.0 * robots * bearings_per_robot / kMaxInformation) / kMinBearingDistance;
        const double precise_sigma = precision_sigma(robots * bearings_per_robot, weakest);
        if (precise_sigma > min_sigma && precise_sigma <= kMaxMeaningfulBearingSigma) {
          if (!(r.sensor.bearing_sigma >= precise_sigma))
            add(p + ".sensor.bearing_sigma", "must be >= " + fmt_bound(precise_sigma, true) + ": " +
                                                 precision_reason(s, bearings_per_robot, weakest) +
                                                 "; got " + fmt(r.sensor.bearing_sigma));
        } else if (!(r.sensor.bearing_sigma >= min_sigma)) {
          add(p + ".sensor.bearing_sigma",
              "must be >= " + fmt_bound(min_sigma, true) + ": with " +
                  std::to_string(s.robots.size()) +
                  " robots, each adding steps + lookahead = " + fmt(bearings_per_robot) +
                  " bearings to a target, each bearing up to 1/(sigma^2 r^2) with r >= " +
                  fmt(kMinBearingDistance) + " m, the information could pass " +
                  fmt(kMaxInformation) + " and the objective overflow; got " +
                  fmt(r.sensor.bearing_sigma));
        }
      }
    }

    if (s.targets.empty())
      add("targets", "must not be empty: a scenario needs at least one target");
    list_length("targets", s.targets.size());
    std::map<std::string, std::size_t> target_ids;
    for (std::size_t i = 0; i < s.targets.size(); ++i) {
      const TargetSpec& t = s.targets[i];
      const std::string p = element_key("targets", i);
      unique_id(p, "target", t.id, i, target_ids, "targets");
      for (int c = 0; c < 2; ++c) {
        coordinate(element_key(p + ".position", static_cast<std::size_t>(c)), t.position(c));
        coordinate(element_key(p + ".estimate", static_cast<std::size_t>(c)), t.estimate(c));
      }
      information(p + ".information", t.information);
      if (bearings_known && i == weakest.index && std::isfinite(weakest.lambda)) {
        // A prior so flat that no meaningful sensor keeps the filter precise: name the prior.
        const double robots = static_cast<double>(s.robots.size());
        const double sharpest = sharpest_sigma(s);
        if (precision_sigma(robots * bearings_per_robot, weakest) > kMaxMeaningfulBearingSigma &&
            sharpest > 0.0) {
          const double min_lambda = robots * bearings_per_robot /
                                    (kMaxInformationGrowth * sharpest * sharpest *
                                     kPrecisionBearingDistance * kPrecisionBearingDistance);
          add(p + ".information",
              "its smallest eigenvalue must be >= " + fmt_bound(min_lambda, true) + ": " +
                  precision_reason(s, bearings_per_robot, weakest) +
                  " (with the sharpest sensor's bearing_sigma " + fmt(sharpest) + "); got " +
                  fmt_short(weakest.lambda));
        }
      }
    }
  }

 private:
  void add(const std::string& key, std::string message) {
    out_.push_back(Problem{key, 0, std::move(message)});
  }

  bool finite(const std::string& key, double value) {
    if (std::isfinite(value)) return true;
    add(key, "must be finite, got " + fmt(value));
    return false;
  }

  bool positive(const std::string& key, double value) {
    if (!finite(key, value)) return false;
    if (value > 0.0) return true;
    add(key, "must be > 0, got " + fmt(value));
    return false;
  }

  void non_negative(const std::string& key, double value) {
    if (finite(key, value) && !(value >= 0.0)) add(key, "must be >= 0, got " + fmt(value));
  }

  /// A coordinate [m]: finite and within +-kMaxCoordinate.
  void coordinate(const std::string& key, double value) {
    constexpr double bound = scenario_bounds::kMaxCoordinate;
    if (finite(key, value) && !(std::abs(value) <= bound)) {
      add(key, "must be within [-" + fmt(bound) + ", " + fmt(bound) + "] m, got " + fmt(value));
    }
  }

  /// A count in [minimum, maximum]; `what` says what it counts, for the upper bound.
  bool count(const std::string& key, int value, int minimum, int maximum, std::string_view what) {
    if (value < minimum) {
      add(key, "must be >= " + std::to_string(minimum) + ", got " + std::to_string(value));
      return false;
    }
    if (value > maximum) {
      add(key, "must be <= " + std::to_string(maximum) + " (" + std::string(what) +
                   "; docs/scenario.md), got " + std::to_string(value));
      return false;
    }
    return true;
  }

  bool list_length(const std::string& key, std::size_t length) {
    if (length <= scenario_bounds::kMaxListLength) return true;
    add(key, "must have at most " + std::to_string(scenario_bounds::kMaxListLength) +
                 " entries (the longest sequence a DDS sample carries), got " +
                 std::to_string(length));
    return false;
  }

  /// Refuses control characters (bytes < 0x20 and 0x7f): ids and names end up in logs,
  /// records and on the wire. Returns false if there are any.
  bool printable(const std::string& key, const std::string& text) {
    const auto bad = std::find_if(text.begin(), text.end(), is_control);
    if (bad == text.end()) return true;
    std::array<char, 8> hex{};
    std::snprintf(hex.data(), hex.size(), "0x%02x",
                  static_cast<unsigned>(static_cast<unsigned char>(*bad)));
    add(key, "must not contain control characters, got byte " + std::string(hex.data()) +
                 " at offset " + std::to_string(bad - text.begin()) + " in '" + shown(text) + "'");
    return false;
  }

  void unique_id(const std::string& path, std::string_view what, const std::string& id,
                 std::size_t index, std::map<std::string, std::size_t>& seen,
                 std::string_view list) {
    const std::string key = path + ".id";
    if (id.empty()) {
      add(key, "must not be empty");
      return;
    }
    if (id.size() > scenario_bounds::kMaxIdLength) {
      add(key, "must be at most " + std::to_string(scenario_bounds::kMaxIdLength) +
                   " bytes (the longest id the DDS bus accepts), got " + std::to_string(id.size()) +
                   " bytes: '" + shown(id) + "'");
      return;
    }
    if (!printable(key, id)) return;
    const auto [it, inserted] = seen.emplace(id, index);
    if (!inserted) {
      add(key, "duplicate " + std::string(what) + " id '" + id + "' (already used by " +
                   element_key(std::string(list), it->second) + ")");
    }
  }

  /// The target whose prior knows least across some direction: its smallest eigenvalue
  /// (infinite when no prior is valid; invalid ones are reported by information()).
  struct WeakestPrior {
    double lambda = std::numeric_limits<double>::infinity();
    std::size_t index = 0;
  };
  static WeakestPrior weakest_prior(const Scenario& s) {
    WeakestPrior weakest;
    for (std::size_t i = 0; i < s.targets.size(); ++i) {
      const Eigen::Matrix2d& m = s.targets[i].information;
      const double a = m(0, 0), b = m(0, 1), d = m(1, 1);
      // det / lambda_max: no cancellation between the two eigenvalues.
      const double lambda_max = 0.5 * (a + d) + std::hypot(0.5 * (a - d), b);
      const double det = a * d - b * b;
      const double lambda = det / lambda_max;
      // Only the priors information() accepts (entries and covariance trace within bounds).
      const bool bounded = std::max({std::abs(a), std::abs(b), std::abs(d)}) <=
                               0.5 * scenario_bounds::kMaxInformation &&
                           (a + d) / det <= scenario_bounds::kMaxInformation;
      if (bounded && std::isfinite(lambda) && lambda > 0.0 && lambda < weakest.lambda)
        weakest = {lambda, i};
    }
    return weakest;
  }

  /// The smallest bearing_sigma for which `bearings` bearings of one target (over every
  /// robot) keep the filter precise on the weakest prior (scenario_bounds::kMaxInformationGrowth);
  /// 0 without a valid prior.
  static double precision_sigma(double bearings, const WeakestPrior& weakest) {
    using namespace scenario_bounds;
    if (!std::isfinite(weakest.lambda)) return 0.0;
    return std::sqrt(bearings / (kMaxInformationGrowth * weakest.lambda)) /
           kPrecisionBearingDistance;
  }

  static std::string precision_reason(const Scenario& s, double bearings_per_robot,
                                      const WeakestPrior& weakest) {
    using namespace scenario_bounds;
    return "with " + std::to_string(s.robots.size()) +
           " robots, each adding steps + lookahead = " + fmt(bearings_per_robot) +
           " bearings to a target, each bearing 1/(sigma^2 r^2) at r >= " +
           fmt(kPrecisionBearingDistance) + " m, the information of target '" +
           shown(s.targets[weakest.index].id) + "' could grow to " + fmt(kMaxInformationGrowth) +
           " times the smallest eigenvalue of its prior (" + fmt_short(weakest.lambda) +
           "), and the filter's 2x2 inversion then loses its precision (its estimate goes wrong or "
           "non-finite)";
  }

  /// The smallest valid bearing_sigma of the robots, 0 if none is.
  static double sharpest_sigma(const Scenario& s) {
    double sharpest = 0.0;
    for (const RobotSpec& r : s.robots)
      if (std::isfinite(r.sensor.bearing_sigma) && r.sensor.bearing_sigma > 0.0 &&
          (sharpest == 0.0 || r.sensor.bearing_sigma < sharpest))
        sharpest = r.sensor.bearing_sigma;
    return sharpest;
  }

  void information(const std::string& key, const Eigen::Matrix2d& m) {
    // Half of the information budget of a mission is the prior's (scenario_bounds).
    constexpr double max_entry = 0.5 * scenario_bounds::kMaxInformation;
    bool all_bounded = true;
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        const std::string entry =
            element_key(element_key(key, static_cast<std::size_t>(r)), static_cast<std::size_t>(c));
        const double value = m(r, c);
        if (!finite(entry, value)) {
          all_bounded = false;
        } else if (!(std::abs(value) <= max_entry)) {
          add(entry, "must be within [-" + fmt(max_entry) + ", " + fmt(max_entry) + "] (half the " +
                         fmt(scenario_bounds::kMaxInformation) +
                         " bound on the information a mission can reach, so that the objective "
                         "stays finite), got " +
                         fmt(value));
          all_bounded = false;
        }
      }
    }
    if (!all_bounded) return;
    const double a = m(0, 0);
    const double b = m(0, 1);
    const double c = m(1, 0);
    const double d = m(1, 1);
    const std::string written =
        "[[" + fmt(a) + ", " + fmt(b) + "], [" + fmt(c) + ", " + fmt(d) + "]]";
    const double tolerance = 1e-9 * std::max({1.0, std::abs(b), std::abs(c)});
    if (!(std::abs(b - c) <= tolerance)) {
      add(key, "must be symmetric (|[0][1] - [1][0]| <= 1e-9 * max(1, |[0][1]|, |[1][0]|)), got " +
                   written);
      return;
    }
    const double det = a * d - b * b;
    if (!(a > 0.0 && det > 0.0)) {
      add(key, "must be positive definite ([0][0] > 0 and determinant > 0), got " + written +
                   " with determinant " + fmt(det));
      return;
    }
    // trace(I^-1), the prior covariance trace, exactly as the trace_cov objective computes it.
    const double covariance_trace = (a + d) / det;
    if (!(covariance_trace <= scenario_bounds::kMaxInformation)) {
      add(key, "prior covariance trace (a + d) / (a d - b^2) = " + fmt_short(covariance_trace) +
                   " must be <= " + fmt(scenario_bounds::kMaxInformation) +
                   " (a prior standard deviation below 1e75 m), or the trace_cov objective is "
                   "infinite; got " +
                   written);
    }
  }

  std::vector<Problem>& out_;
};

}  // namespace

void scenario_detail::check_semantics(const Scenario& s, std::vector<Problem>& out) {
  SemanticChecker(out).check(s);
}

Status validate_scenario(const Scenario& scenario) {
  std::vector<Problem> problems;
  scenario_detail::check_semantics(scenario, problems);
  if (problems.empty()) return {};
  std::string message;
  for (const Problem& p : problems)
    message += (message.empty() ? "" : "\n") + p.key + ": " + p.message;
  return Status::invalid_input(std::move(message));
}

}  // namespace vantage
