#include "vantage/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vantage {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The continued fraction of I_x(a, b) (converges fast for x < (a + 1) / (a + b + 2)).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  constexpr double epsilon = 1e-15;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 1000; ++m) {
    const double m2 = 2.0 * m;
    // Even step.
    double numerator = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + numerator * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + numerator / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    // Odd step.
    numerator = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + numerator * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + numerator / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < epsilon) break;
  }
  return h;
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0))
    throw std::invalid_argument("regularized_incomplete_beta: needs a > 0, b > 0, 0 <= x <= 1");
  if (x == 0.0 || x == 1.0) return x;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("student_t_cdf: dof must be > 0");
  if (std::isnan(t)) return kNaN;
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double tail =
      0.5 * regularized_incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t));  // P(T > |t|)
  return t >= 0.0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0))
    throw std::invalid_argument("student_t_quantile: p must be in (0, 1), got " +
                                std::to_string(p));
  if (!(dof > 0.0))
    throw std::invalid_argument("student_t_quantile: dof must be > 0, got " + std::to_string(dof));
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -student_t_quantile(1.0 - p, dof);
  double lo = 0.0, hi = 1.0;
  while (student_t_cdf(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

MeanInterval mean_interval(const std::vector<double>& values, double level) {
  if (!(level > 0.0 && level < 1.0))
    throw std::invalid_argument("mean_interval: level must be in (0, 1)");
  MeanInterval m;
  m.n = values.size();
  if (m.n == 0) {
    m.mean = m.stddev = m.lo = m.hi = kNaN;
    return m;
  }
  double sum = 0.0;
  for (const double v : values) sum += v;
  m.mean = sum / static_cast<double>(m.n);
  if (m.n < 2) {
    m.stddev = m.lo = m.hi = kNaN;
    return m;
  }
  double squares = 0.0;
  for (const double v : values) squares += (v - m.mean) * (v - m.mean);
  m.stddev = std::sqrt(squares / static_cast<double>(m.n - 1));
  const double half = student_t_quantile(0.5 * (1.0 + level), static_cast<double>(m.n - 1)) *
                      m.stddev / std::sqrt(static_cast<double>(m.n));
  m.lo = m.mean - half;
  m.hi = m.mean + half;
  return m;
}

double median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

PairedSummary compare_paired(const std::vector<double>& values, const std::vector<double>& baseline,
                             const std::vector<double>& seconds,
                             const std::vector<double>& baseline_seconds, double tie_tolerance,
                             double level) {
  const std::size_t n = values.size();
  if (baseline.size() != n || seconds.size() != n || baseline_seconds.size() != n)
    throw std::invalid_argument(
        "compare_paired: values, baseline and timings must have one entry per trial");
  PairedSummary s;
  std::vector<double> relative, ratios;
  for (std::size_t i = 0; i < n; ++i) {
    relative.push_back(values[i] / baseline[i] - 1.0);
    const double scale = std::max(std::fabs(values[i]), std::fabs(baseline[i]));
    if (std::fabs(values[i] - baseline[i]) <= tie_tolerance * scale) {
      ++s.ties;
    } else if (values[i] > baseline[i]) {
      ++s.wins;
    } else {
      ++s.losses;
    }
    if (baseline_seconds[i] > 0.0) ratios.push_back(seconds[i] / baseline_seconds[i]);
  }
  s.relative = mean_interval(relative, level);
  s.median_time_ratio = median(ratios);
  return s;
}

}  // namespace vantage
