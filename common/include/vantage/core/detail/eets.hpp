#pragma once
// Internals of the EETS planner shared with the SQP and decentralised planners. Not part of
// the public API.

#include <cmath>
#include <cstdint>
#include <vector>

#include "vantage/core/angles.hpp"
#include "vantage/core/planner.hpp"
#include "vantage/core/sensor.hpp"

namespace vantage::detail {

/// Every turn-rate sequence of one robot at one step multiplier, in lexicographic order of
/// option indices (sequence s has option (s / K^(N-1-l)) % K at step l).
struct CandidateSet {
  int options = 0;     ///< K = N_omega
  int depth = 0;       ///< N
  int multiplier = 1;  ///< c
  std::size_t targets = 0;
  std::size_t count = 0;           ///< K^N
  std::vector<Sym2> information;   ///< count * targets: sum over steps of I_ij
  std::vector<double> clearance;   ///< count
  std::vector<std::uint8_t> informative;  ///< count

  [[nodiscard]] int option(std::size_t sequence, int step) const;
};

/// Builds the candidate set of robot `robot`, sharing every prefix of the tree (a node's
/// substeps are simulated once for all its descendants) and the heading runs (the cos/sin of
/// a run of substeps depends only on the start heading and the turn rate).
[[nodiscard]] CandidateSet build_candidates(const PlanningProblem& problem, std::size_t robot,
                                            int multiplier);

/// SPEC §5 feasibility: the feasible sequences among `among` (all when null) if any,
/// else those with the largest clearance. Ascending order.
[[nodiscard]] std::vector<std::uint32_t> allowed_sequences(
    const CandidateSet& set, const std::vector<std::uint32_t>* among = nullptr);

/// The EETS search proper: exact centralised search over all robots of `problem`, then the
/// zero-information rule per robot. `status` is optimal or deadline_reached.
[[nodiscard]] PlanResult solve_eets(const PlanningProblem& problem, const Deadline& deadline);

// --- Exact fast field-of-view test ------------------------------------------------------

/// The field-of-view half angle of one sensor, prepared for `accumulate_information_fast`.
struct FieldOfView {
  double half = 0.0;      ///< fov / 2
  double cos_half = 1.0;  ///< cos(fov / 2)
  double sin_half = 0.0;  ///< sin(fov / 2)
  bool everything = false;  ///< fov / 2 >= pi: |wrap(.)| <= pi <= fov / 2 always holds

  FieldOfView() = default;
  explicit FieldOfView(double fov_half)
      : half(fov_half),
        cos_half(std::cos(fov_half)),
        sin_half(std::sin(fov_half)),
        everything(fov_half >= kPi) {}
};

/// Relative half-width of the band around the field-of-view boundary in which the fast test
/// defers to the reference expression. See `accumulate_information_fast`.
inline constexpr double kFovBand = 1e-9;

/// Bit-for-bit the same as `accumulate_information(rx, ry, rphi, tx, ty, fov.half, range,
/// sigma, acc)` (same visibility decision, same information expression), provided (ch, sh)
/// are cos(rphi), sin(rphi) to within 1e-14 (the planners pass the libm values).
///
/// Why it is exact: with d = (dx, dy), r = |d| and theta the true angle between the heading
/// and d, g = cos(a)|cross| - sin(a) dot = r sin(|theta| - a) for a = fov/2 in (0, pi), and
/// the computed g is within about 1.2e-14 r of it (errors of cos/sin, three products and two
/// sums, all relative to r). The reference computes |wrap(atan2(dy, dx) - rphi)| within about
/// 1.2e-15 of |theta| (atan2, one subtraction, kTwoPi vs 2 pi). So g < -kFovBand r implies
/// |theta| < a - 9.9e-10, where the reference says visible, and g > kFovBand r implies
/// |theta| > a + 9.9e-10, where it says not visible. In the band between, and for tiny r where
/// the relative error bounds do not hold (subnormal products), the reference expression
/// itself decides.
inline bool accumulate_information_fast(double rx, double ry, double rphi, double ch, double sh,
                                        double tx, double ty, const FieldOfView& fov,
                                        double range, double sigma, Sym2& acc) {
  const double dx = tx - rx;
  const double dy = ty - ry;
  const double r2 = dx * dx + dy * dy;
  const double r = std::sqrt(r2);
  if (!(r > 0.0) || r > range) return false;
  if (!fov.everything) {
    bool reference = !(r > 1e-100);
    if (!reference) {
      const double cross = ch * dy - sh * dx;  // r sin(theta)
      const double dot = ch * dx + sh * dy;    // r cos(theta)
      const double g = fov.cos_half * std::fabs(cross) - fov.sin_half * dot;
      const double band = kFovBand * r;
      if (g > band) return false;
      reference = !(g < -band);  // also when g is NaN
    }
    if (reference && std::fabs(wrap_angle(std::atan2(dy, dx) - rphi)) > fov.half) return false;
  }
  add_bearing_information(dx, dy, r2, sigma, acc);  // the reference expression
  return true;
}

}  // namespace vantage::detail
