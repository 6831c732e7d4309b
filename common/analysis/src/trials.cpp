#include "vantage/analysis/trials.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <vector>

#include "vantage/io/scenario.hpp"
#include "vantage/model/angles.hpp"
#include "vantage/model/motion.hpp"
#include "vantage/model/name_lookup.hpp"
#include "vantage/model/noise.hpp"

namespace vantage {

const char* to_string(StartLayout layout) {
  switch (layout) {
    case StartLayout::spread:
      return "spread";
    case StartLayout::together:
      return "together";
    case StartLayout::paper:
      return "paper";
  }
  return "spread";
}

Expected<StartLayout> parse_layout(std::string_view text) {
  return lookup_name(text, std::array{NamedValue<StartLayout>{"spread", StartLayout::spread},
                                      NamedValue<StartLayout>{"together", StartLayout::together},
                                      NamedValue<StartLayout>{"paper", StartLayout::paper}});
}

namespace {

Status check_range(const char* name, const Range& r, bool positive) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || r.lo > r.hi)
    return Status::invalid_input(std::string(name) + " must be a finite range lo <= hi, got [" +
                                 std::to_string(r.lo) + ", " + std::to_string(r.hi) + "]");
  if (positive ? !(r.lo > 0.0) : !(r.lo >= 0.0))
    return Status::invalid_input(std::string(name) + " must be " + (positive ? "> 0" : ">= 0") +
                                 ", got lower end " + std::to_string(r.lo));
  return {};
}

/// A reproducible stream of draws (SplitMix64; not <random>, whose distributions differ
/// between standard libraries). One stream per part of a trial, so that what one part
/// consumes (rejection sampling of the robots' starts) cannot shift another (the targets).
class Draws {
 public:
  Draws(std::uint64_t seed, int index, std::uint64_t part)
      : state_(seed ^ (static_cast<std::uint64_t>(index) * 0xD1B54A32D192ED03ull) ^
               (part * 0x632BE59BD9B4E019ull)) {
    (void)splitmix64(state_);  // decorrelate neighbouring (seed, index, part)
  }
  /// Uniform in [0, 1): 53 random bits.
  double uniform() { return static_cast<double>(splitmix64(state_) >> 11) * 0x1.0p-53; }
  double in(double lo, double hi) { return lo == hi ? lo : lo + (hi - lo) * uniform(); }
  double in(const Range& r) { return in(r.lo, r.hi); }
  /// Standard normal (Box-Muller; 1 - u lies in (0, 1], so the log is finite).
  double normal() {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  std::uint64_t bits() { return splitmix64(state_); }

 private:
  std::uint64_t state_;
};

constexpr int kPlacementAttempts = 10000;
constexpr int kPlacementRounds = 100;  ///< of all robots, when one cannot be placed
constexpr std::uint64_t kNoisePart = 1, kTargetPart = 2, kRobotPart = 3, kSpecPart = 4;

/// A draw of x ~ N(estimate, information^-1) offset: L n with L L^T = information^-1.
Eigen::Vector2d prior_offset(const Eigen::Matrix2d& information, Draws& draws) {
  const double a = information(0, 0), b = information(0, 1), d = information(1, 1);
  const double det = a * d - b * b;
  const double cxx = d / det, cxy = -b / det, cyy = a / det;  // information^-1
  const double l00 = std::sqrt(cxx);
  const double l10 = cxy / l00;
  const double l11 = std::sqrt(cyy - l10 * l10);
  const double n0 = draws.normal(), n1 = draws.normal();
  return {l00 * n0, l10 * n0 + l11 * n1};
}

/// Whether circling at +omega_max or at -omega_max from `pose` keeps the robot out of every
/// no-go zone for the whole horizon, judged as the planner judges a sequence
/// (simulate_sequence: every substep, sqrt of the least squared distance minus the radius):
/// the constant sequence at the bound is one of every N_omega >= 2 option set.
bool can_circle_clear(const Pose& start, const RobotSpec& robot, const Scenario& s) {
  const double dt = s.step_duration / s.substeps;
  const int substeps = s.planner.lookahead * s.substeps;
  for (const double direction : {1.0, -1.0}) {
    Pose pose = start;
    double min_d2 = std::numeric_limits<double>::infinity();
    for (int q = 0; q < substeps; ++q) {
      pose = unicycle_substep(pose, robot.speed, direction * robot.max_turn_rate, dt);
      for (const auto& t : s.targets) {
        const double dx = pose.x - t.estimate.x(), dy = pose.y - t.estimate.y();
        min_d2 = std::min(min_d2, dx * dx + dy * dy);
      }
    }
    if (std::sqrt(min_d2) - s.no_go_radius >= 0.0) return true;
  }
  return false;
}

}  // namespace

std::string trial_number(int index) {
  std::string digits = std::to_string(index);
  return std::string(digits.size() < 3 ? 3 - digits.size() : 0, '0') + digits;
}

Status TrialOptions::validate() const {
  if (robots < 1)
    return Status::invalid_input("robots must be >= 1, got " + std::to_string(robots));
  if (targets < 1)
    return Status::invalid_input("targets must be >= 1, got " + std::to_string(targets));
  if (steps < 1) return Status::invalid_input("steps must be >= 1, got " + std::to_string(steps));
  if (lookahead < 1)
    return Status::invalid_input("lookahead must be >= 1, got " + std::to_string(lookahead));
  if (turn_rate_options < 1)
    return Status::invalid_input("turn_rate_options must be >= 1, got " +
                                 std::to_string(turn_rate_options));
  if (substeps < 1)
    return Status::invalid_input("substeps must be >= 1, got " + std::to_string(substeps));
  if (!(step_duration > 0.0) || !std::isfinite(step_duration))
    return Status::invalid_input("step_duration must be finite and > 0, got " +
                                 std::to_string(step_duration));
  if (!(no_go_radius >= 0.0) || !std::isfinite(no_go_radius))
    return Status::invalid_input("no_go_radius must be finite and >= 0, got " +
                                 std::to_string(no_go_radius));
  if (!(area > 0.0) || !std::isfinite(area))
    return Status::invalid_input("area must be finite and > 0, got " + std::to_string(area));
  if (!(target_separation >= 0.0))
    return Status::invalid_input("target_separation must be >= 0, got " +
                                 std::to_string(target_separation));
  if (!(robot_separation >= 0.0))
    return Status::invalid_input("robot_separation must be >= 0, got " +
                                 std::to_string(robot_separation));
  if (!(prior_scale > 0.0) || !std::isfinite(prior_scale))
    return Status::invalid_input("prior_scale must be finite and > 0, got " +
                                 std::to_string(prior_scale));
  for (const auto& [name, range, positive] :
       {std::tuple{"speed", speed, true}, std::tuple{"max_turn_rate", max_turn_rate, false},
        std::tuple{"fov", fov, true}, std::tuple{"sensor_range", sensor_range, true},
        std::tuple{"bearing_sigma", bearing_sigma, true}}) {
    if (Status why = check_range(name, range, positive); !why.ok()) return why;
  }
  if (fov.hi > kTwoPi)
    return Status::invalid_input("fov must be <= 2 pi, got upper end " + std::to_string(fov.hi));
  return {};
}

TrialOptions with_layout(TrialOptions options, StartLayout layout) {
  options.layout = layout;
  if (layout == StartLayout::paper) {
    options.area = kPaperLayoutArea;
    options.bearing_sigma = {kPaperLayoutBearingSigma, kPaperLayoutBearingSigma};
    options.prior_scale = kPaperLayoutPriorScale;
  }
  return options;
}

TrialOptions heterogeneous(TrialOptions options) {
  options.speed = {0.8, 1.2};
  options.max_turn_rate = {0.4, 0.8};
  options.sensor_range = {15.0, 25.0};
  options.bearing_sigma = {0.03, 0.08};
  return options;
}

EigenPair paper_prior_eigenvalues(int target_index) {
  // I_1(0): trace 5, det 2; I_2(0): trace 5, det 3 (the default scenario's priors).
  const double root = target_index % 2 == 0 ? std::sqrt(17.0) : std::sqrt(13.0);
  return {0.5 * (5.0 - root), 0.5 * (5.0 + root)};
}

Eigen::Matrix2d information_with_eigenvalues(const EigenPair& e, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double a = e.small * c * c + e.large * s * s;
  const double b = (e.small - e.large) * c * s;
  const double d = e.small * s * s + e.large * c * c;
  Eigen::Matrix2d m;
  m << a, b, b, d;
  return m;
}

Eigen::Matrix2d rotated_information(const Eigen::Matrix2d& information, double theta) {
  if (theta == 0.0) return information;
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d rotation;
  rotation << c, -s, s, c;
  Eigen::Matrix2d m = rotation * information * rotation.transpose();
  const double b = 0.5 * (m(0, 1) + m(1, 0));
  m(0, 1) = b;
  m(1, 0) = b;
  return m;
}

Expected<Scenario> generate_trial(const TrialOptions& o, std::uint64_t seed, int index) {
  if (const Status why = o.validate(); !why.ok())
    return Status::invalid_input("trial options: " + why.message());
  if (index < 0)
    return Status::invalid_input("trial index must be >= 0, got " + std::to_string(index));
  Scenario s;
  s.name = "trial-" + trial_number(index);
  s.steps = o.steps;
  s.step_duration = o.step_duration;
  s.substeps = o.substeps;
  s.no_go_radius = o.no_go_radius;
  s.planner.mode = PlanningMode::centralised;
  s.planner.method = PlanningMethod::eets;
  s.planner.lookahead = o.lookahead;
  s.planner.turn_rate_options = o.turn_rate_options;

  Draws noise(seed, index, kNoisePart);
  s.seed = noise.bits();

  // Targets: truth with separation, a prior with the paper's eigenvalues at a random
  // orientation, and a prior mean drawn from that prior (so the prior is consistent: the
  // truth is a plausible draw, which NEES then checks).
  Draws targets(seed, index, kTargetPart);
  for (int j = 0; j < o.targets; ++j) {
    TargetSpec t;
    t.id = "t" + std::to_string(j + 1);
    bool placed = false;
    for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt) {
      t.position = {targets.in(0.25 * o.area, o.area), targets.in(0.0, o.area)};
      placed = true;
      for (const auto& other : s.targets)
        if ((other.position - t.position).norm() < o.target_separation) placed = false;
    }
    if (!placed)
      return Status::invalid_input("cannot place " + std::to_string(o.targets) + " targets " +
                                   std::to_string(o.target_separation) + " m apart in the area");
    t.information = o.prior_scale *
                    information_with_eigenvalues(paper_prior_eigenvalues(j), targets.in(0.0, kPi));
    t.estimate = t.position + prior_offset(t.information, targets);
    s.targets.push_back(t);
  }

  // Robots: start strip left of the targets, clear of every no-go zone by 1 m.
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& t : s.targets) centroid += t.estimate / static_cast<double>(s.targets.size());
  auto clear_of_targets = [&](const Eigen::Vector2d& p) {
    for (const auto& t : s.targets)
      if ((t.estimate - p).norm() < o.no_go_radius + 1.0) return false;
    return true;
  };
  // The robots' properties come from their own stream, so drawing them before the starts
  // leaves every value as it was; the paper layout's start check needs them.
  Draws specs(seed, index, kSpecPart);
  for (int i = 0; i < o.robots; ++i) {
    RobotSpec r;
    r.id = "r" + std::to_string(i + 1);
    r.speed = specs.in(o.speed);
    r.max_turn_rate = specs.in(o.max_turn_rate);
    r.sensor.fov = specs.in(o.fov);
    r.sensor.range = specs.in(o.sensor_range);
    r.sensor.bearing_sigma = specs.in(o.bearing_sigma);
    s.robots.push_back(r);
  }
  Draws robots(seed, index, kRobotPart);
  std::vector<Eigen::Vector2d> starts;
  double first_heading = 0.0;
  auto heading_at_targets = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d to_targets = centroid - p;
    return wrap_angle(std::atan2(to_targets.y(), to_targets.x()) +
                      robots.in(-0.25 * kPi, 0.25 * kPi));
  };
  // Robot by robot; when one cannot be placed beside those before it (a prior mean in the
  // start strip can leave room for one robot only where the first did not fall), all again.
  bool all_placed = false;
  for (int round = 0; round < kPlacementRounds && !all_placed; ++round) {
    starts.clear();
    all_placed = true;
    for (int i = 0; i < o.robots && all_placed; ++i) {
      const bool near_first = i > 0 && o.layout == StartLayout::together;
      auto& robot = s.robots[static_cast<std::size_t>(i)];
      Eigen::Vector2d p;
      double heading = 0.0;
      bool placed = false;
      for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt) {
        if (near_first) {
          const double r = std::sqrt(robots.uniform()), a = robots.in(0.0, kTwoPi);
          p = starts.front() + Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
          placed = clear_of_targets(p);
        } else {
          p = {robots.in(-0.25 * o.area, 0.0), robots.in(0.0, o.area)};
          placed = clear_of_targets(p);
          for (const auto& other : starts)
            if ((other - p).norm() < o.robot_separation) placed = false;
        }
        if (placed && o.layout == StartLayout::paper) {
          heading = heading_at_targets(p);
          placed = can_circle_clear(Pose{p.x(), p.y(), heading}, robot, s);
        }
      }
      if (!placed) {
        all_placed = false;
        break;
      }
      if (o.layout != StartLayout::paper)
        heading = near_first ? first_heading : heading_at_targets(p);
      if (i == 0) first_heading = heading;
      starts.push_back(p);
      robot.pose = Pose{p.x(), p.y(), heading};
    }
  }
  if (!all_placed)
    return Status::invalid_input("cannot place " + std::to_string(o.robots) + " robots (" +
                                 to_string(o.layout) + ", " + std::to_string(o.robot_separation) +
                                 " m apart) clear of the targets");

  if (const Status problems = validate_scenario(s); !problems.ok())
    return Status::failure("generated trial " + std::to_string(index) +
                           " is invalid: " + problems.message());
  return s;
}

Scenario paper_default_scenario(int steps) {
  Scenario s;
  s.name = "two-robots-two-targets";
  s.seed = 7;
  s.steps = steps;
  s.step_duration = 1.0;
  s.substeps = 10;
  s.no_go_radius = 2.0;
  s.planner = PlannerSettings{};
  const SensorSpec sensor{kPi, 20.0, 0.05};
  s.robots.push_back(RobotSpec{"r1", Pose{0.0, 0.0, 0.0}, 1.0, 0.6, sensor});
  s.robots.push_back(RobotSpec{"r2", Pose{0.0, 15.0, 0.0}, 1.0, 0.6, sensor});
  TargetSpec t1{"t1", {10.0, 5.0}, {9.0, 6.0}, Eigen::Matrix2d::Zero()};
  t1.information << 1.0, std::sqrt(2.0), std::sqrt(2.0), 4.0;
  TargetSpec t2{"t2", {18.0, 12.0}, {19.0, 11.0}, Eigen::Matrix2d::Zero()};
  t2.information << 1.0, 1.0, 1.0, 4.0;
  s.targets = {t1, t2};
  return s;
}

}  // namespace vantage
