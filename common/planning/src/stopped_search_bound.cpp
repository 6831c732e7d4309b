#include "stopped_search_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "search_directions.hpp"
#include "workspace.hpp"

namespace vantage::detail {

void StoppedSearchBound::prepare(ObjectiveKind objective, const RobotCandidates* robots,
                                 std::size_t n, std::size_t m, double margin) {
  if (ready_) return;
  objective_ = objective;
  robots_ = robots;
  n_ = n;
  m_ = m;
  margin_ = margin;
  const Directions& dirs = directions();
  rayleigh_ = objective_traits(objective_).rayleigh_bound;
  trace_.assign((n_ + 1) * m_, 0.0);
  quad_.assign(rayleigh_ ? (n_ + 1) * m_ * kDirections : 0, 0.0);
  for (std::size_t r = n_; r-- > 0;) {
    const RobotCandidates& candidates = robots_[r];
    double* trace = trace_.data() + r * m_;
    double* quad = rayleigh_ ? quad_.data() + r * m_ * kDirections : nullptr;
    for (std::size_t a = 0; a < candidates.count; ++a) {
      for (std::size_t j = 0; j < m_; ++j) {
        const Sym2& s = candidates.information[a * m_ + j];
        trace[j] = std::max(trace[j], s.xx + s.yy);
        if (quad)
          for (int d = 0; d < kDirections; ++d)
            quad[j * kDirections + d] = std::max(quad[j * kDirections + d], dirs.quad(d, s));
      }
    }
    for (std::size_t j = 0; j < m_; ++j) trace[j] += trace[m_ + j];
    if (quad)
      for (std::size_t k = 0; k < m_ * kDirections; ++k) quad[k] += quad[m_ * kDirections + k];
  }
  ready_ = true;
}

double StoppedSearchBound::trace_score_bound(double t) const {
  const double inflated = t + margin_;
  switch (objective_) {
    case ObjectiveKind::min_eig:
      return 0.5 * inflated;
    case ObjectiveKind::logdet: {
      const double ub = 2.0 * std::log(0.5 * inflated);
      return ub + 1e-12 * (std::fabs(ub) + 1.0);
    }
    case ObjectiveKind::trace_cov: {
      const double ub = -4.0 / inflated;
      return ub + 1e-12 * std::fabs(ub);
    }
  }
  return std::numeric_limits<double>::infinity();
}

double StoppedSearchBound::node_bound(std::size_t level, const Sym2* x) const {
  double ub = std::numeric_limits<double>::infinity();
  if (level == n_) {
    for (std::size_t j = 0; j < m_; ++j) ub = std::min(ub, target_score(objective_, x[j]));
    return ub;
  }
  const Directions& dirs = directions();
  for (std::size_t j = 0; j < m_; ++j) {
    double target_ub = trace_score_bound(x[j].xx + x[j].yy + trace_[level * m_ + j]);
    if (rayleigh_) {
      const double* rest = quad_.data() + (level * m_ + j) * kDirections;
      for (int d = 0; d < kDirections; ++d)
        target_ub = std::min(target_ub, dirs.quad(d, x[j]) + rest[d] + margin_);
    }
    ub = std::min(ub, target_ub);
  }
  return ub;
}

double StoppedSearchBound::children(const Sym2* x, std::size_t level, const std::uint32_t* order,
                                    std::size_t from, std::size_t to) {
  if (from >= to) return -std::numeric_limits<double>::infinity();
  if (to - from > kOpenChildrenMax) return node_bound(level, x);
  const RobotCandidates& candidates = robots_[level];
  sums_.resize(m_);
  double ub = -std::numeric_limits<double>::infinity();
  for (std::size_t k = from; k < to; ++k) {
    const Sym2* info = candidates.information + order[k] * m_;
    for (std::size_t j = 0; j < m_; ++j) sums_[j] = x[j] + info[j];
    ub = std::max(ub, node_bound(level + 1, sums_.data()));
  }
  return ub;
}

void StoppedSearchBound::trim_storage() { release_if_large(quad_); }

}  // namespace vantage::detail
