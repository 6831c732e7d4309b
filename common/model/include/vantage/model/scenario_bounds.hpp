#pragma once
// The bounds of a scenario and of a sample (docs/scenario.md, "Bounds"; docs/protocol.md):
// part of the model because the planner, the scenario checker and the wire validation all
// hold the mission to them (docs/architecture.md).

#include <cstddef>

namespace vantage {

/// Longest id (robot, target, source) a sample may carry, in bytes.
inline constexpr std::size_t kMaxIdLength = 64;
/// Longest sequence (bearings, controls, target beliefs) a sample may carry.
inline constexpr std::size_t kMaxSequenceLength = 4096;

/// Bounds every scenario is checked against (load_scenario and validate_scenario), before
/// any process starts. Each keeps something downstream finite, bounded in memory or bounded
/// in time; docs/scenario.md lists them for users. A refusal names the key, the value and
/// the bound.
namespace scenario_bounds {

/// steps (T): at most 10^6, 11.6 days of 1 s steps. One record line per step, and k plus
/// the planning horizon stays far inside the 32-bit step counter of the wire types.
inline constexpr int kMaxSteps = 1'000'000;
/// substeps (Delta): at most 1000 Euler substeps per step. Every candidate sequence of every
/// plan is simulated substep by substep, and a finer grid than this adds nothing the
/// 1/Delta-accurate Euler model could use.
inline constexpr int kMaxSubsteps = 1000;
/// planner.lookahead (N): at most 64 prediction steps (the paper uses 3).
inline constexpr int kMaxLookahead = 64;
/// planner.turn_rate_options (N_omega): at most 129 turn rates per step, the paper's finest
/// (its Table II; a grid step of 1.6 % of omega_max; its Table I uses 3 and 9).
inline constexpr int kMaxTurnRateOptions = 129;
/// planner.turn_rate_options ^ planner.lookahead: the planner enumerates and stores every
/// control sequence of a robot, so at most 4e6 of them (the bound PlanningProblem::validate
/// applies to every plan).
inline constexpr double kMaxSequencesPerRobot = 4.0e6;
/// planner.max_step_multiplier (largest c of the zero-information rule): at most 100; the
/// rule searches every c = 2 .. max in turn.
inline constexpr int kMaxStepMultiplier = 100;
/// Robot and target ids: 1 .. 64 bytes without control characters (bytes < 0x20 and 0x7f),
/// what a sample may carry (vantage::kMaxIdLength above).
inline constexpr std::size_t kMaxIdLength = vantage::kMaxIdLength;
/// Robots, targets: at most 4096 each, the longest sequence a sample may carry (bearings
/// per observation, beliefs per targets sample, live robots per clock;
/// vantage::kMaxSequenceLength).
inline constexpr std::size_t kMaxListLength = vantage::kMaxSequenceLength;
/// A scenario file: at most 16 MiB (4096 robots and 4096 targets take about 2 MB).
inline constexpr std::size_t kMaxFileBytes = std::size_t{16} << 20;
/// Coordinates (robot poses, target positions and estimates): within +-10^9 m, and so is
/// the farthest a robot can travel in a mission and its planning horizon,
/// speed * step_duration * (steps + lookahead * max_step_multiplier). Positions then stay
/// within 2e9 m, where squared distances are exact enough and nothing overflows.
inline constexpr double kMaxCoordinate = 1.0e9;
/// Any entry of any information matrix the mission can reach stays below 1e150: then
/// products of two entries stay below 1e300 < DBL_MAX, so every objective (lambda_min,
/// log det, -trace(I^-1)) is finite. Half of it goes to the prior: every prior entry
/// |I_ab(0)| <= 5e149, and the prior covariance trace (a + d) / (a d - b^2) <= 1e150 (a prior
/// standard deviation below 1e75 m). The other half to the bearings: one bearing taken at
/// distance r from the estimate adds at most 1/(sigma^2 r^2) to any entry, a robot takes
/// at most one per target and step, the planner predicts at most `lookahead` more, so with
/// n robots the bound holds when every
///   bearing_sigma >= sqrt(2 n (steps + lookahead) / 1e150) / kMinBearingDistance
/// (1.8e-71 rad for the default scenario's counts; the precision bound below is the larger
/// one unless every prior's smallest eigenvalue is above about 5e129).
inline constexpr double kMaxInformation = 1.0e150;
/// The distance from a target estimate below which a bearing is not covered by the
/// information bound above: 1 mm. (The bound needs some distance: the information of a
/// bearing grows as 1/r^2 as a robot nears the estimate.)
inline constexpr double kMinBearingDistance = 1.0e-3;
/// The filter's precision (docs/scenario.md, bounds). The EIF inverts each target's 2x2
/// information, I^-1 = adj(I) / (a d - b^2); a bearing adds information along one
/// direction only, so when the bearings have added L along one direction and the prior
/// holds only its smallest eigenvalue lambda across it, the determinant is the difference
/// of two products of size L^2 whose exact value is about L lambda: double rounding (2^-52)
/// leaves it a relative error of about 2.2e-16 L / lambda, and past L / lambda = 4.5e15 it
/// is noise (zero or negative: a non-finite or wild estimate). With n robots of which each
/// adds at most steps + lookahead bearings of 1/(sigma^2 r^2) to a target, L / lambda stays
/// below kMaxInformationGrowth (the determinant keeps about 2 digits, a relative error below
/// 2.2e-2, 45 times from noise) for bearings taken at r >= kPrecisionBearingDistance when
/// every
///   bearing_sigma >= sqrt(n (steps + lookahead) / (1e14 lambda_min)) / 1 m
/// with lambda_min the smallest eigenvalue of any target's prior (1.95e-6 rad for the
/// default scenario). Closer bearings can still lose the precision: the processes then fail
/// the run naming the target (never a crash).
inline constexpr double kMaxInformationGrowth = 1.0e14;
inline constexpr double kPrecisionBearingDistance = 1.0;
/// Above this the precision bound is the prior's, not the sensor's: a bearing of sigma >= 1
/// rad says next to nothing, so the prior is named instead (its smallest eigenvalue).
inline constexpr double kMaxMeaningfulBearingSigma = 1.0;

}  // namespace scenario_bounds

}  // namespace vantage
