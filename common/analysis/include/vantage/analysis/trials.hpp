#pragma once
// The trial generator of `vantage compare` (docs/results.md, "The trials"): random missions
// in the paper's setting, deterministic for a seed, every one a valid scenario that can be
// written to a file and rerun with `vantage plan`, `sim` or `run`.
//
// Defaults are the paper's simulation setting (Section VI): 2 robots, 2 targets, N = 3,
// Delta = 10, a -90..+90 degree sensor (fov = pi) of range 20, no-go radius 2; the prior
// information matrices have the paper's eigenvalues. What the paper does not give (speeds,
// turn-rate bound, bearing noise, where things are) is drawn from the ranges below, whose
// defaults are those of scenarios/default.yaml.

#include <cstdint>
#include <string>
#include <string_view>

#include "vantage/model/status.hpp"
#include "vantage/model/types.hpp"

namespace vantage {

/// Where the robots start.
///   spread:   every robot drawn on its own in the start strip, at least
///             TrialOptions::robot_separation apart, each heading towards the targets.
///   together: robot 1 as above, the others within 1 m of it with the same heading: the
///             worst case for decentralised planning (paper, Section VII C), since robots
///             that plan alone from the same place choose the same trajectory.
///   paper:    spread, in the setting that reproduces the paper's Table I (with_layout:
///             targets close to the robots, so that bearings matter against the prior;
///             docs/results.md, "The paper's layout"), and every robot placed where circling
///             at +-omega_max keeps it out of the no-go zones for the whole horizon, so that
///             every robot has a feasible plan at k = 0.
enum class StartLayout { spread, together, paper };
[[nodiscard]] const char* to_string(StartLayout layout);
/// The layout a name stands for; an unknown name: invalid_input "expected spread, together or
/// paper, got '<text>'" (name_lookup.hpp).
[[nodiscard]] Expected<StartLayout> parse_layout(std::string_view text);

/// A closed interval a quantity is drawn from uniformly; lo == hi gives the constant lo.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

struct TrialOptions {
  int robots = 2;
  int targets = 2;
  int steps = 80;     ///< T
  int lookahead = 3;  ///< N
  int turn_rate_options =
      3;              ///< N_omega written into the file (what `vantage sim` runs by default)
  int substeps = 10;  ///< Delta
  double step_duration = 1.0;  ///< tau [s]
  double no_go_radius = 2.0;   ///< [m]
  StartLayout layout = StartLayout::spread;

  Range speed{1.0, 1.0};                            ///< [m/s], per robot
  Range max_turn_rate{0.6, 0.6};                    ///< [rad/s], per robot
  Range fov{3.141592653589793, 3.141592653589793};  ///< [rad], per robot
  Range sensor_range{20.0, 20.0};                   ///< [m], per robot
  Range bearing_sigma{0.05, 0.05};                  ///< [rad], per robot

  /// The targets' true positions are drawn in [area/4, area] x [0, area], the robots'
  /// starts in [-area/4, 0] x [0, area] [m].
  double area = 20.0;
  double target_separation = 5.0;  ///< [m], least distance between two true targets
  double robot_separation = 5.0;   ///< [m], least distance between two spread robots
  /// Every prior information matrix is the paper's times this (its prior mean drawn from the
  /// scaled prior, so the prior stays consistent).
  double prior_scale = 1.0;

  /// Success when the options are usable, else an invalid_input Status naming the broken
  /// constraint (e.g. "robots must be >= 1, got 0").
  [[nodiscard]] Status validate() const;
};

/// The paper's layout (issue 21, docs/results.md): targets in [2.5, 10] x [0, 10] m, robots in
/// [-2.5, 0] x [0, 10] m (area 10), bearing sigma 0.0846 rad, priors x 0.175.
inline constexpr double kPaperLayoutArea = 10.0;
inline constexpr double kPaperLayoutBearingSigma = 0.0846;
inline constexpr double kPaperLayoutPriorScale = 0.175;

/// `options` with `layout` and that layout's defaults: for paper the area, bearing sigma and
/// prior scale above; spread and together keep the others as they are.
[[nodiscard]] TrialOptions with_layout(TrialOptions options, StartLayout layout);

/// The heterogeneous variant (`vantage compare --heterogeneous`): speed 0.8..1.2 m/s, turn
/// rate bound 0.4..0.8 rad/s, range 15..25 m, bearing sigma 0.03..0.08 rad, each per robot.
[[nodiscard]] TrialOptions heterogeneous(TrialOptions options);

/// The eigenvalues of the paper's prior information matrices (Section VI C):
/// eig(I_1(0)) = (5 -+ sqrt 17) / 2 = 0.4384, 4.5616 (det 2),
/// eig(I_2(0)) = (5 -+ sqrt 13) / 2 = 0.6972, 4.3028 (det 3).
/// Target j (from 0) of a trial gets pair j mod 2.
struct EigenPair {
  double small = 0.0;
  double large = 0.0;
};
[[nodiscard]] EigenPair paper_prior_eigenvalues(int target_index);

/// R(theta) diag(small, large) R(theta)^T: the information matrix with these eigenvalues
/// whose weak direction (eigenvector of `small`) points at `theta` from +x. Exactly symmetric.
[[nodiscard]] Eigen::Matrix2d information_with_eigenvalues(const EigenPair& eigenvalues,
                                                           double theta);

/// R(theta) I R(theta)^T, exactly symmetric; theta == 0 returns `information` bit for bit.
[[nodiscard]] Eigen::Matrix2d rotated_information(const Eigen::Matrix2d& information, double theta);

/// The index as written in trial names and files: at least three digits ("007", "1234").
[[nodiscard]] std::string trial_number(int index);

/// Trial `index` (0, 1, ...) of the series `seed`: a valid scenario named "trial-NNN", its
/// planner set to centralised EETS with options.turn_rate_options. A pure function of
/// (options, seed, index): trial 5 is the same in a run of 10 trials and in one of 200, and
/// the two layouts of a (seed, index) share the targets, priors and bearing-noise seed.
/// An invalid_input Status when options.validate() fails or the targets / robots cannot be
/// placed with the required separations (too many for the area).
[[nodiscard]] Expected<Scenario> generate_trial(const TrialOptions& options, std::uint64_t seed,
                                                int index);

/// The mission of scenarios/default.yaml (the paper's priors; two robots on the left) with
/// T = `steps`: the geometry of the Fig. 1 experiment of `vantage compare`.
[[nodiscard]] Scenario paper_default_scenario(int steps);

}  // namespace vantage
