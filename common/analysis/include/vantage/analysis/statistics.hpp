#pragma once
// The statistics of `vantage compare` (docs/results.md, "Statistics"): paired comparisons of
// a method against a baseline over the same trials, with a Student-t confidence interval.

#include <cstddef>
#include <vector>

namespace vantage {

/// The regularized incomplete beta function I_x(a, b) for a, b > 0, x in [0, 1]
/// (continued fraction, modified Lentz; relative accuracy about 1e-14).
[[nodiscard]] double regularized_incomplete_beta(double a, double b, double x);

/// P(T <= t) for Student's t with `dof` > 0 degrees of freedom.
[[nodiscard]] double student_t_cdf(double t, double dof);

/// The p-quantile of Student's t with `dof` > 0 degrees of freedom, p in (0, 1): the t with
/// student_t_cdf(t, dof) = p, by bisection on the incomplete beta (accurate to about 1e-9 up
/// to dof = 1e7; beyond, lgamma's cancellation costs digits). E.g. p = 0.975, dof = 9 gives
/// 2.2622. Throws std::invalid_argument outside the domain.
[[nodiscard]] double student_t_quantile(double p, double dof);

/// Sample mean with a two-sided Student-t confidence interval for the mean.
struct MeanInterval {
  std::size_t n = 0;
  double mean = 0.0;
  double stddev = 0.0;  ///< sample standard deviation (n - 1 in the denominator)
  double lo = 0.0;      ///< mean - t_{(1+level)/2, n-1} stddev / sqrt(n); NaN when n < 2
  double hi = 0.0;
};
[[nodiscard]] MeanInterval mean_interval(const std::vector<double>& values, double level = 0.95);

/// Median (mean of the two middle values for an even count); NaN for no values.
[[nodiscard]] double median(std::vector<double> values);

/// A method against a baseline, trial by trial (paired).
struct PairedSummary {
  /// Of value_i / baseline_i - 1, the relative information of the method.
  MeanInterval relative;
  /// value > baseline, equal within the tie tolerance, value < baseline.
  int wins = 0, ties = 0, losses = 0;
  /// Median of seconds_i / baseline_seconds_i over the trials with baseline time > 0; NaN
  /// when there are none.
  double median_time_ratio = 0.0;
};

/// Two values tie when |value - baseline| <= tie_tolerance * max(|value|, |baseline|).
/// The vectors are indexed by trial and must have the same size (std::invalid_argument).
[[nodiscard]] PairedSummary compare_paired(const std::vector<double>& values,
                                           const std::vector<double>& baseline,
                                           const std::vector<double>& seconds,
                                           const std::vector<double>& baseline_seconds,
                                           double tie_tolerance = 1e-9, double level = 0.95);

}  // namespace vantage
