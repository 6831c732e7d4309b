// Exhaustive Expansion Tree Search (SPEC §6, paper §V.A), exact, with:
//  - per-robot precomputation: the information a robot's sequence adds does not depend on
//    the other robots, so each robot's K^N sequences are simulated once, not K^(N n) times;
//  - prefix sharing in each robot's tree and a cache of heading runs (cos/sin are the cost);
//  - an exact branch and bound over robots for min_eig: for any unit vector v,
//    lambda_min(X + sum_r A_r) <= v'Xv + sum_r max_a v'A_r(a)v, so a partial plan whose bound
//    is below the best J found (minus a rounding margin far above the rounding error) cannot
//    win and its subtree is skipped. Ties are decided by explicit comparison (J, then the
//    tie-break sum, then lexicographic option indices), so the visiting order never changes
//    the answer.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "vantage/core/detail/eets.hpp"
#include "vantage/core/angles.hpp"
#include "vantage/core/motion.hpp"

namespace vantage::detail {

int CandidateSet::option(std::size_t sequence, int step) const {
  std::size_t div = 1;
  for (int l = step + 1; l < depth; ++l) div *= static_cast<std::size_t>(options);
  return static_cast<int>((sequence / div) % static_cast<std::size_t>(options));
}

namespace {

/// cos/sin of the headings of one run of substeps, keyed by (start heading bits, option).
class HeadingRunCache {
 public:
  HeadingRunCache(int run_length, std::size_t max_runs) : run_length_(run_length) {
    std::size_t size = 16;
    while (size < 2 * max_runs) size *= 2;
    keys_.assign(size, kEmpty);
    slots_.assign(size, 0);
    mask_ = size - 1;
    trig_.reserve(max_runs * 2 * static_cast<std::size_t>(run_length));
    end_heading_.reserve(max_runs);
  }

  /// Returns the index of the run starting at `phi` with turn rate `omega` (option `o`).
  std::size_t get(double phi, int o, double omega, double dt) {
    const std::uint64_t key = std::bit_cast<std::uint64_t>(phi) * 0x9E3779B97F4A7C15ull ^
                              static_cast<std::uint64_t>(o);
    std::size_t h = static_cast<std::size_t>(key ^ (key >> 29)) & mask_;
    const std::uint64_t phi_bits = std::bit_cast<std::uint64_t>(phi);
    while (keys_[h] != kEmpty) {
      const std::size_t run = slots_[h];
      if (run_phi_[run] == phi_bits && run_option_[run] == o) return run;
      h = (h + 1) & mask_;
    }
    const std::size_t run = end_heading_.size();
    keys_[h] = key;
    slots_[h] = run;
    run_phi_.push_back(phi_bits);
    run_option_.push_back(o);
    double c = std::cos(phi);
    double s = std::sin(phi);
    double heading = phi;
    for (int q = 0; q < run_length_; ++q) {
      trig_.push_back(c);
      trig_.push_back(s);
      const double next = wrap_angle(heading + omega * dt);
      if (next != heading) {  // a zero turn keeps the heading: reuse cos/sin
        c = std::cos(next);
        s = std::sin(next);
      }
      heading = next;
    }
    end_heading_.push_back(heading);
    return run;
  }

  [[nodiscard]] const double* trig(std::size_t run) const {
    return trig_.data() + run * 2 * static_cast<std::size_t>(run_length_);
  }
  [[nodiscard]] double end_heading(std::size_t run) const { return end_heading_[run]; }

 private:
  static constexpr std::uint64_t kEmpty = ~0ull;
  int run_length_;
  std::size_t mask_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<std::size_t> slots_;
  std::vector<std::uint64_t> run_phi_;
  std::vector<int> run_option_;
  std::vector<double> trig_;
  std::vector<double> end_heading_;
};

struct TreeBuilder {
  const PlanningProblem& problem;
  const PlanningRobot& robot;
  CandidateSet& out;
  HeadingRunCache cache;
  std::vector<double> omegas;
  int run_length;
  double dt;
  double step;  // v * dt
  double fov_half;
  std::size_t m;
  std::vector<Sym2> info_stack;  // (depth + 1) * m: accumulated information per level
  std::size_t next_leaf = 0;

  void expand(int level, double x, double y, double phi, double min_d2, bool informative) {
    const int K = out.options;
    const Sym2* parent_info = info_stack.data() + static_cast<std::size_t>(level) * m;
    Sym2* child_info = info_stack.data() + static_cast<std::size_t>(level + 1) * m;
    for (int o = 0; o < K; ++o) {
      const std::size_t run = cache.get(phi, o, omegas[static_cast<std::size_t>(o)], dt);
      const double* trig = cache.trig(run);
      double cx = x;
      double cy = y;
      double d2 = min_d2;
      for (int q = 0; q < run_length; ++q) {
        cx = cx + step * trig[2 * q];
        cy = cy + step * trig[2 * q + 1];
        for (std::size_t j = 0; j < m; ++j) {
          const double ex = cx - problem.targets[j].estimate.x();
          const double ey = cy - problem.targets[j].estimate.y();
          d2 = std::min(d2, ex * ex + ey * ey);
        }
      }
      const double cphi = cache.end_heading(run);
      bool child_informative = informative;
      for (std::size_t j = 0; j < m; ++j) {
        child_info[j] = parent_info[j];
        if (accumulate_information(cx, cy, cphi, problem.targets[j].estimate.x(),
                                   problem.targets[j].estimate.y(), fov_half,
                                   robot.spec.sensor.range, robot.spec.sensor.bearing_sigma,
                                   child_info[j])) {
          child_informative = true;
        }
      }
      if (level + 1 == out.depth) {
        const std::size_t leaf = next_leaf++;
        std::copy(child_info, child_info + m, out.information.begin() + static_cast<std::ptrdiff_t>(leaf * m));
        out.clearance[leaf] = std::sqrt(d2) - problem.no_go_radius;
        out.informative[leaf] = child_informative ? 1 : 0;
      } else {
        expand(level + 1, cx, cy, cphi, d2, child_informative);
      }
    }
  }
};

}  // namespace

CandidateSet build_candidates(const PlanningProblem& problem, std::size_t robot_index,
                              int multiplier) {
  const PlanningRobot& robot = problem.robots.at(robot_index);
  CandidateSet set;
  set.options = problem.turn_rate_options;
  set.depth = problem.lookahead;
  set.multiplier = multiplier;
  set.targets = problem.targets.size();
  set.count = 1;
  std::size_t nodes = 0;
  for (int l = 0; l < set.depth; ++l) {
    set.count *= static_cast<std::size_t>(set.options);
    nodes += set.count;
  }
  set.information.resize(set.count * set.targets);
  set.clearance.resize(set.count);
  set.informative.resize(set.count);

  const int run_length = problem.substeps * multiplier;
  TreeBuilder b{problem,
                robot,
                set,
                HeadingRunCache(run_length, nodes),
                {},
                run_length,
                problem.step_duration / problem.substeps,
                0.0,
                0.5 * robot.spec.sensor.fov,
                set.targets,
                std::vector<Sym2>(static_cast<std::size_t>(set.depth + 1) * set.targets),
                0};
  b.step = robot.spec.speed * b.dt;
  for (int o = 0; o < set.options; ++o)
    b.omegas.push_back(turn_rate_option(o, set.options, robot.spec.max_turn_rate));
  b.expand(0, robot.pose.x, robot.pose.y, robot.pose.phi, std::numeric_limits<double>::infinity(),
           false);
  return set;
}

std::vector<std::uint32_t> allowed_sequences(const CandidateSet& set,
                                             const std::vector<std::uint32_t>* among) {
  std::vector<std::uint32_t> pool;
  if (among) {
    pool = *among;
  } else {
    pool.resize(set.count);
    std::iota(pool.begin(), pool.end(), 0u);
  }
  std::vector<std::uint32_t> feasible;
  for (std::uint32_t s : pool)
    if (set.clearance[s] >= 0.0) feasible.push_back(s);
  if (!feasible.empty() || pool.empty()) return feasible;
  double best = -std::numeric_limits<double>::infinity();
  for (std::uint32_t s : pool) best = std::max(best, set.clearance[s]);
  std::vector<std::uint32_t> least_violation;
  for (std::uint32_t s : pool)
    if (set.clearance[s] == best) least_violation.push_back(s);
  return least_violation;
}

namespace {

constexpr int kDirections = 16;

struct Directions {
  std::array<double, kDirections> cc{}, cs2{}, ss{};  // cos^2, 2 cos sin, sin^2
  Directions() {
    for (int d = 0; d < kDirections; ++d) {
      const double t = kPi * d / kDirections;
      cc[d] = std::cos(t) * std::cos(t);
      cs2[d] = 2.0 * std::cos(t) * std::sin(t);
      ss[d] = std::sin(t) * std::sin(t);
    }
  }
  [[nodiscard]] double quad(int d, const Sym2& m) const {
    return cc[d] * m.xx + cs2[d] * m.xy + ss[d] * m.yy;
  }
};

const Directions& directions() {
  static const Directions dirs;
  return dirs;
}

/// The joint search over robots, each restricted to its allowed sequences.
class JointSearch {
 public:
  struct RobotCandidates {
    std::vector<std::uint32_t> sequences;  // ascending (lexicographic)
    std::vector<Sym2> information;         // sequences.size() * m, packed
  };

  JointSearch(ObjectiveKind objective, std::vector<Sym2> prior, std::vector<RobotCandidates> robots,
              const Deadline& deadline)
      : objective_(objective),
        prior_(std::move(prior)),
        robots_(std::move(robots)),
        deadline_(deadline),
        m_(prior_.size()),
        n_(robots_.size()) {}

  /// Runs the search; returns false if the deadline stopped it (best so far is kept).
  bool run() {
    prepare();
    std::vector<Sym2> x = prior_;
    current_.assign(n_, 0);
    complete_ = true;
    descend(0, x);
    return complete_;
  }

  [[nodiscard]] bool found() const { return found_; }
  [[nodiscard]] double best_objective() const { return best_j_; }
  [[nodiscard]] double best_tiebreak() const { return best_tb_; }
  /// Chosen position in robot r's `sequences`.
  [[nodiscard]] std::size_t best_position(std::size_t r) const { return best_[r]; }
  [[nodiscard]] std::uint64_t evaluations() const { return evaluations_; }

 private:
  void prepare() {
    const Directions& dirs = directions();
    // suffix_[i][j*D + d] = sum over robots r >= i of max_a v_d' A_r(a) v_d
    suffix_.assign(n_ + 1, std::vector<double>(m_ * kDirections, 0.0));
    double scale = 1.0;
    for (std::size_t r = n_; r-- > 0;) {
      const auto& rc = robots_[r];
      const std::size_t count = rc.sequences.size();
      double max_trace = 0.0;
      for (std::size_t j = 0; j < m_; ++j) {
        for (int d = 0; d < kDirections; ++d) {
          double best = 0.0;
          for (std::size_t a = 0; a < count; ++a)
            best = std::max(best, dirs.quad(d, rc.information[a * m_ + j]));
          suffix_[r][j * kDirections + static_cast<std::size_t>(d)] =
              suffix_[r + 1][j * kDirections + static_cast<std::size_t>(d)] + best;
        }
        for (std::size_t a = 0; a < count; ++a)
          max_trace = std::max(max_trace, rc.information[a * m_ + j].xx + rc.information[a * m_ + j].yy);
      }
      scale += max_trace;
    }
    for (const auto& p : prior_) scale += p.xx + p.yy;
    // Rounding in J and in the bound is a few ulps of the matrices' size; 1e-9 of it is a
    // margin millions of times larger, and still far below any difference that matters.
    margin_ = 1e-9 * scale;
    use_bound_ = objective_ == ObjectiveKind::min_eig && n_ > 1;

    // Visit promising sequences first so that good plans are found early and bound well.
    order_.assign(n_, {});
    for (std::size_t r = 0; r < n_; ++r) {
      const std::size_t count = robots_[r].sequences.size();
      std::vector<double> key(count);
      for (std::size_t a = 0; a < count; ++a) {
        double h = std::numeric_limits<double>::infinity();
        for (std::size_t j = 0; j < m_; ++j) {
          const Sym2 y = prior_[j] + robots_[r].information[a * m_ + j];
          h = std::min(h, target_score(objective_, y));
        }
        key[a] = h;
      }
      order_[r].resize(count);
      std::iota(order_[r].begin(), order_[r].end(), std::size_t{0});
      std::stable_sort(order_[r].begin(), order_[r].end(),
                       [&](std::size_t a, std::size_t b) { return key[a] > key[b]; });
    }
  }

  [[nodiscard]] double bound(std::size_t next_robot, const std::vector<Sym2>& x) const {
    const Directions& dirs = directions();
    const std::vector<double>& rest = suffix_[next_robot];
    double ub = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < m_; ++j) {
      for (int d = 0; d < kDirections; ++d) {
        ub = std::min(ub, dirs.quad(d, x[j]) + rest[j * kDirections + static_cast<std::size_t>(d)]);
      }
    }
    return ub;
  }

  /// Candidate (j, tb, current_) better than the best so far?
  [[nodiscard]] bool better(double j, double tb) const {
    if (!found_) return true;
    if (j != best_j_) return j > best_j_;
    if (tb != best_tb_) return tb > best_tb_;
    for (std::size_t r = 0; r < n_; ++r) {
      if (current_[r] != best_[r]) return current_[r] < best_[r];  // positions are lexicographic
    }
    return false;
  }

  void descend(std::size_t level, const std::vector<Sym2>& x) {
    const auto& rc = robots_[level];
    if (level + 1 == n_) {
      for (std::size_t a : order_[level]) {
        if ((++evaluations_ & 1023u) == 0 && deadline_.expired()) {
          complete_ = false;
          return;
        }
        const Sym2* info = rc.information.data() + a * m_;
        double j_min = std::numeric_limits<double>::infinity();
        double tb = 0.0;
        bool loses = false;
        for (std::size_t j = 0; j < m_; ++j) {
          const double s = target_score(objective_, x[j] + info[j]);
          j_min = std::min(j_min, s);
          tb += s;
          if (found_ && j_min < best_j_) {
            loses = true;
            break;
          }
        }
        if (loses) continue;
        current_[level] = a;
        if (better(j_min, tb)) {
          found_ = true;
          best_j_ = j_min;
          best_tb_ = tb;
          best_ = current_;
        }
      }
      return;
    }
    std::vector<Sym2> y(m_);
    for (std::size_t a : order_[level]) {
      const Sym2* info = rc.information.data() + a * m_;
      for (std::size_t j = 0; j < m_; ++j) y[j] = x[j] + info[j];
      if (use_bound_ && found_ && bound(level + 1, y) < best_j_ - margin_) continue;
      current_[level] = a;
      descend(level + 1, y);
      if (!complete_) return;
    }
  }

  ObjectiveKind objective_;
  std::vector<Sym2> prior_;
  std::vector<RobotCandidates> robots_;
  const Deadline& deadline_;
  std::size_t m_, n_;
  std::vector<std::vector<double>> suffix_;
  std::vector<std::vector<std::size_t>> order_;
  double margin_ = 0.0;
  bool use_bound_ = false;
  bool complete_ = true;
  bool found_ = false;
  double best_j_ = 0.0, best_tb_ = 0.0;
  std::vector<std::size_t> best_, current_;
  std::uint64_t evaluations_ = 0;
};

JointSearch::RobotCandidates pack(const CandidateSet& set, std::vector<std::uint32_t> sequences) {
  JointSearch::RobotCandidates rc;
  rc.sequences = std::move(sequences);
  rc.information.reserve(rc.sequences.size() * set.targets);
  for (std::uint32_t s : rc.sequences)
    for (std::size_t j = 0; j < set.targets; ++j) rc.information.push_back(set.information[s * set.targets + j]);
  return rc;
}

RobotPlan plan_from(const CandidateSet& set, std::uint32_t sequence, double max_rate) {
  RobotPlan p;
  p.step_multiplier = set.multiplier;
  for (int l = 0; l < set.depth; ++l) {
    const int o = set.option(sequence, l);
    p.option_indices.push_back(o);
    p.omegas.push_back(turn_rate_option(o, set.options, max_rate));
  }
  return p;
}

/// Turn towards the nearest target estimate: the option minimising |bearing| after one
/// step, held over the horizon (SPEC §6, last resort of the zero-information rule).
std::optional<RobotPlan> turn_to_nearest(const PlanningProblem& problem, std::size_t r,
                                         const CandidateSet& normal,
                                         const std::vector<std::uint32_t>& allowed) {
  const PlanningRobot& robot = problem.robots[r];
  std::size_t nearest = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < problem.targets.size(); ++j) {
    const double dx = problem.targets[j].estimate.x() - robot.pose.x;
    const double dy = problem.targets[j].estimate.y() - robot.pose.y;
    if (dx * dx + dy * dy < best_d2) {
      best_d2 = dx * dx + dy * dy;
      nearest = j;
    }
  }
  const int K = problem.turn_rate_options;
  int best_o = -1;
  double best_abs = std::numeric_limits<double>::infinity();
  for (int o = 0; o < K; ++o) {
    // The held sequence (o, o, ..., o) must itself be allowed (no-go zones).
    std::uint32_t seq = 0;
    for (int l = 0; l < problem.lookahead; ++l) seq = seq * static_cast<std::uint32_t>(K) + static_cast<std::uint32_t>(o);
    if (!std::binary_search(allowed.begin(), allowed.end(), seq)) continue;
    const double omega = turn_rate_option(o, K, robot.spec.max_turn_rate);
    const Pose next = propagate_unicycle(robot.spec, robot.pose, omega, problem.step_duration, problem.substeps);
    const double b = std::fabs(bearing(next, problem.targets[nearest].estimate));
    if (b < best_abs) {
      best_abs = b;
      best_o = o;
    }
  }
  if (best_o < 0) return std::nullopt;
  std::uint32_t seq = 0;
  for (int l = 0; l < problem.lookahead; ++l) seq = seq * static_cast<std::uint32_t>(K) + static_cast<std::uint32_t>(best_o);
  RobotPlan p = plan_from(normal, seq, robot.spec.max_turn_rate);
  p.turned_to_nearest = true;
  return p;
}

}  // namespace

PlanResult solve_eets(const PlanningProblem& problem, const Deadline& deadline) {
  const auto started = std::chrono::steady_clock::now();
  PlanResult result;
  if (std::string why = problem.validate(); !why.empty()) {
    result.status = PlanStatus::invalid_problem;
    result.message = "invalid planning problem: " + why;
    return result;
  }
  const std::size_t n = problem.robots.size();
  const std::size_t m = problem.targets.size();
  std::vector<CandidateSet> sets;
  std::vector<std::vector<std::uint32_t>> allowed;
  std::vector<JointSearch::RobotCandidates> packed;
  for (std::size_t r = 0; r < n; ++r) {
    sets.push_back(build_candidates(problem, r, 1));
    allowed.push_back(allowed_sequences(sets.back()));
    packed.push_back(pack(sets.back(), allowed.back()));
  }
  std::vector<Sym2> prior(m);
  for (std::size_t j = 0; j < m; ++j) prior[j] = Sym2::from(problem.targets[j].information);

  JointSearch search(problem.objective, prior, std::move(packed), deadline);
  const bool complete = search.run();
  result.evaluations = search.evaluations();
  result.objective = search.best_objective();
  result.tiebreak = search.best_tiebreak();
  std::vector<std::uint32_t> chosen(n);
  for (std::size_t r = 0; r < n; ++r) {
    chosen[r] = allowed[r][search.best_position(r)];
    result.robots.push_back(plan_from(sets[r], chosen[r], problem.robots[r].spec.max_turn_rate));
  }

  // Zero-information rule (eq. 17). A robot whose every allowed sequence adds nothing tries
  // longer prediction steps, the others held at their chosen sequences. Its candidates are
  // kept to its allowed normal-horizon sequences, all of which add exactly zero there, so
  // the plan's objective (normal horizon) is unchanged bit for bit by this rule.
  for (std::size_t r = 0; r < n && complete; ++r) {
    const bool silent = std::none_of(allowed[r].begin(), allowed[r].end(),
                                     [&](std::uint32_t s) { return sets[r].informative[s] != 0; });
    if (!silent) continue;
    bool resolved = false;
    for (int c = 2; c <= problem.max_step_multiplier && !resolved; ++c) {
      CandidateSet longer = build_candidates(problem, r, c);
      std::vector<std::uint32_t> pool = allowed_sequences(longer, &allowed[r]);
      if (std::none_of(pool.begin(), pool.end(), [&](std::uint32_t s) { return longer.informative[s] != 0; }))
        continue;
      // Others fixed: X_j = I_j + sum over the other robots in robot order, r's slot varies.
      std::vector<Sym2> before = prior;  // robots < r
      for (std::size_t q = 0; q < r; ++q)
        for (std::size_t j = 0; j < m; ++j) before[j] += sets[q].information[chosen[q] * m + j];
      // Ranking: J, then the tie-break sum, then (an addition to SPEC §6, which is silent
      // here) the trace of the information this robot gains, then lexicographic order. A
      // single bearing often leaves lambda_min unchanged (an isotropic prior, say), and
      // without the trace the rule would pick the lexicographically first sequence and
      // steer away from the information it just found.
      double best_j = 0.0, best_tb = 0.0, best_gain = 0.0;
      std::uint32_t best_seq = 0;
      bool found = false;
      for (std::uint32_t s : pool) {
        ++result.evaluations;
        double jm = std::numeric_limits<double>::infinity();
        double tb = 0.0;
        double gain = 0.0;
        for (std::size_t j = 0; j < m; ++j) {
          const Sym2& own = longer.information[s * m + j];
          gain += own.xx + own.yy;
          Sym2 y = before[j] + own;
          for (std::size_t q = r + 1; q < n; ++q) y += sets[q].information[chosen[q] * m + j];
          const double sc = target_score(problem.objective, y);
          jm = std::min(jm, sc);
          tb += sc;
        }
        const bool better = !found || jm > best_j || (jm == best_j && tb > best_tb) ||
                            (jm == best_j && tb == best_tb && gain > best_gain);
        if (better) {  // pool is ascending, so equal candidates keep the lexicographic first
          found = true;
          best_j = jm;
          best_tb = tb;
          best_gain = gain;
          best_seq = s;
        }
      }
      result.robots[r] = plan_from(longer, best_seq, problem.robots[r].spec.max_turn_rate);
      resolved = true;
    }
    if (!resolved) {
      if (auto turned = turn_to_nearest(problem, r, sets[r], allowed[r])) result.robots[r] = *turned;
    }
  }

  result.status = complete ? PlanStatus::optimal : PlanStatus::deadline_reached;
  result.message = complete ? "exact optimum over " + std::to_string(problem.turn_rate_options) +
                                  "^" + std::to_string(problem.lookahead * static_cast<int>(n)) +
                                  " plans"
                            : "deadline reached: best plan found so far";
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace vantage::detail
