#pragma once
// Symmetric 2x2 matrices: the information matrices of the filter and the planners
// (docs/model.md §3-5), and the one definition of their smallest eigenvalue.

#include <Eigen/Core>
#include <cmath>

namespace vantage {

/// Symmetric 2x2 matrix stored as its three distinct entries. Used for information
/// matrices in the planners' hot loops, where Eigen's general 2x2 would carry a redundant
/// fourth entry.
struct Sym2 {
  double xx = 0.0;
  double xy = 0.0;
  double yy = 0.0;
  Sym2& operator+=(const Sym2& o) {
    xx += o.xx;
    xy += o.xy;
    yy += o.yy;
    return *this;
  }
  friend Sym2 operator+(Sym2 a, const Sym2& b) { return a += b; }
  friend bool operator==(const Sym2&, const Sym2&) = default;
  [[nodiscard]] bool is_zero() const { return xx == 0.0 && xy == 0.0 && yy == 0.0; }
  [[nodiscard]] Eigen::Matrix2d matrix() const {
    Eigen::Matrix2d m;
    m << xx, xy, xy, yy;
    return m;
  }
  /// Reads the upper triangle (callers validate symmetry first).
  static Sym2 from(const Eigen::Matrix2d& m) { return {m(0, 0), m(0, 1), m(1, 1)}; }
};

/// Smallest eigenvalue of a symmetric 2x2: (a+c)/2 - sqrt(((a-c)/2)^2 + b^2).
///
/// The one definition used by the min_eig objective (so in the planners' inner loops: hence
/// inline), the run record's summaries and the plot, so that every printed lambda_min is the
/// value the planner maximised.
[[nodiscard]] inline double lambda_min(const Sym2& m) {
  const double mean = 0.5 * (m.xx + m.yy);
  const double half_diff = 0.5 * (m.xx - m.yy);
  return mean - std::sqrt(half_diff * half_diff + m.xy * m.xy);
}

}  // namespace vantage
