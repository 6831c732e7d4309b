// The joint branch and bound of EETS (docs/model.md §6): see joint_search.hpp for
// why it is exact. Every value that reaches a result (J, the tie-break sum) is computed by
// the same operations in the same order as evaluate_plan, so neither the visiting order nor
// the pruning ever changes the answer.
#include "joint_search.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <thread>

#include "search_directions.hpp"
#include "stopped_search_bound.hpp"
#include "vantage/model/angles.hpp"
#include "workspace.hpp"

namespace vantage::detail {

namespace {

/// What the threads of a parallel search share: the best (J, tie-break sum) found by any of
/// them (a real plan, so a valid reference for every thread's pruning), the next child of
/// the first robot to claim, the stop and the work done (for the node budget).
struct SharedSearch {
  std::mutex mutex;
  bool found = false;  // guarded by mutex, with j and tiebreak
  double j = 0.0, tiebreak = 0.0;
  std::atomic<std::uint64_t> version{0};  // bumped on every change of (j, tiebreak)
  std::atomic<std::size_t> next_child{0};
  std::atomic<bool> stop{false};
  std::atomic<SearchStop> stopped_by{SearchStop::none};
  std::atomic<std::uint64_t> work{0};
};

/// The search proper (see joint_search.hpp for why it is exact).
class JointSearch {
 public:
  /// Prepares a search of `robots` (`shared`: one part of a parallel search, else null).
  void start(ObjectiveKind objective, const std::vector<Sym2>& prior,
             const std::vector<RobotCandidates>& robots, const JointSearchControl& control,
             SharedSearch* shared) {
    objective_ = objective;
    prior_ = &prior;
    robots_ = robots.data();
    control_ = &control;
    shared_ = shared;
    m_ = prior.size();
    n_ = robots.size();
    prepare();
    std::copy(prior.begin(), prior.end(), partial_sums_.begin());
    current_.assign(n_, 0);
    current_index_.assign(n_, 0);
    own_.assign(n_, 0);
    complete_ = true;
    found_ = own_found_ = false;
    best_j_ = best_tiebreak_ = own_j_ = own_tiebreak_ = 0.0;
    evaluations_ = work_ = reported_work_ = seen_version_ = 0;
    next_check_ = first_check();
    stopped_by_ = SearchStop::none;
    stop_level_ = stop_index_ = 0;
    stop_order_ = nullptr;
    last_rejecting_target_ = std::numeric_limits<std::size_t>::max();
    if (!control.warm_start.empty()) adopt_warm_start(control.warm_start);
  }

  /// The whole search on this thread; false if it stopped early (best so far is kept).
  bool run() {
    descend(0);
    return complete_;
  }

  /// The levels a parallel search splits into tasks: a task is one choice of the first
  /// robot, and (three robots or more) of the second: the first robot's first candidates
  /// hold most of the work, which one level alone would leave to one thread.
  [[nodiscard]] std::size_t split_levels() const { return n_ >= 3 ? 2 : 1; }
  [[nodiscard]] std::size_t task_count() const {
    return split_levels() == 1 ? robots_[0].count : robots_[0].count * robots_[1].count;
  }

  /// One part of a parallel search: claims tasks (in the visiting order) until none is left
  /// or the search stops.
  void run_part() {
    const std::size_t tasks = task_count();
    while (!shared_->stop.load(std::memory_order_relaxed)) {
      const std::size_t t = shared_->next_child.fetch_add(1);
      if (t >= tasks) break;
      sync_reference();
      if (!(split_levels() == 1 ? visit_child(0, t) : visit_task(t))) break;
    }
  }

  /// Task t = (i0, i1) of a two-level split: child i1 of the second robot below child i0 of
  /// the first, as visit_child would visit it. False once the search has stopped.
  bool visit_task(std::size_t t) {
    const std::size_t count1 = robots_[1].count;
    const std::size_t i0 = t / count1;
    const std::uint32_t a = order_[order_begin_[0] + i0];
    Sym2* y = partial_sums_.data() + m_;
    const Sym2* info = robots_[0].information + a * m_;
    for (std::size_t j = 0; j < m_; ++j) y[j] = prior()[j] + info[j];
    if (found_) {
      if (++work_ >= next_check_ && should_stop()) {
        record_stop(0, i0, order_.data() + order_begin_[0]);
        return false;
      }
      if (prunable(1, y)) {
        // Every plan below i0 loses: the other threads may skip its remaining tasks too.
        std::size_t next = shared_->next_child.load();
        const std::size_t after = (i0 + 1) * count1;
        while (next < after && !shared_->next_child.compare_exchange_weak(next, after)) {
        }
        return true;
      }
    }
    current_[0] = a;
    current_index_[0] = i0;
    return visit_child(1, t % count1);
  }

  [[nodiscard]] bool complete() const { return complete_; }
  [[nodiscard]] SearchStop stopped_by() const { return stopped_by_; }
  [[nodiscard]] bool found() const { return own_found_; }
  [[nodiscard]] double best_objective() const { return own_j_; }
  [[nodiscard]] double best_tiebreak() const { return own_tiebreak_; }
  /// Chosen positions in the robots' allowed sequences.
  [[nodiscard]] const std::vector<std::size_t>& best_positions() const { return own_; }
  [[nodiscard]] std::uint64_t evaluations() const { return evaluations_; }

  /// Upper bound of J over the plans in the subtrees this search had not finished when it
  /// stopped (see joint_search.hpp). `parallel`: this is a part of a parallel search,
  /// whose later siblings at the split levels are tasks of their own (unclaimed_bound); only
  /// the task it stopped in is this part's there (at a split level it stopped at, the whole
  /// child: a bound of more plans is still a bound).
  [[nodiscard]] double open_bound(bool parallel) {
    stopped_bound_.prepare(objective_, robots_, n_, m_, margin_);
    double ub = -std::numeric_limits<double>::infinity();
    for (std::size_t level = 0; level <= stop_level_; ++level) {
      const std::uint32_t* order =
          level == stop_level_ ? stop_order_ : order_.data() + order_begin_[level];
      const std::size_t from = level == stop_level_ ? stop_index_ : current_index_[level] + 1;
      std::size_t to = robots_[level].count;
      if (parallel && level < split_levels()) {
        if (level != stop_level_) continue;  // its task is open below, at the levels after
        to = from + 1;
      }
      ub = std::max(
          ub, stopped_bound_.children(partial_sums_.data() + level * m_, level, order, from, to));
    }
    return ub;
  }

  /// Upper bound of J below the tasks from `first` on (visiting order) that no part of a
  /// parallel search claimed.
  [[nodiscard]] double unclaimed_bound(std::size_t first) {
    stopped_bound_.prepare(objective_, robots_, n_, m_, margin_);
    const std::uint32_t* order0 = order_.data() + order_begin_[0];
    const std::size_t count0 = robots_[0].count;
    if (split_levels() == 1)
      return stopped_bound_.children(prior().data(), 0, order0, std::min(first, count0), count0);
    const std::size_t count1 = robots_[1].count;
    const std::size_t i0 = first / count1;
    if (i0 >= count0) return -std::numeric_limits<double>::infinity();
    // The rest of i0's second-robot children, then the first robot's later children.
    unclaimed_sums_.resize(m_);
    const Sym2* info = robots_[0].information + order0[i0] * m_;
    for (std::size_t j = 0; j < m_; ++j) unclaimed_sums_[j] = prior()[j] + info[j];
    const double rest_of_i0 = stopped_bound_.children(
        unclaimed_sums_.data(), 1, order_.data() + order_begin_[1], first % count1, count1);
    return std::max(rest_of_i0, stopped_bound_.children(prior().data(), 0, order0, i0 + 1, count0));
  }

  void trim_storage() {
    for (auto& o : direction_orders_) {
      release_if_large(o.order);
      release_if_large(o.key);
    }
    release_if_large(suffix_);
    release_if_large(order_);
    release_if_large(key_);
    release_if_large(memo_);
    stopped_bound_.trim_storage();
  }

 private:
  enum Role : std::uint8_t { kConst, kMemo, kLive };
  struct Range {
    std::uint32_t begin = 0, end = 0;
  };
  struct Group {  // targets that robot q alone (of the remaining robots) sees
    std::uint32_t q = 0;
    Range targets;  // into group_targets_
  };
  /// The targets at one level, by how many of the remaining robots see them: none, one
  /// (grouped by that robot) or several.
  struct TargetClasses {
    Range none, multi, groups;  // into none_, multi_, groups_
  };

  [[nodiscard]] bool sees(std::size_t r, std::size_t j) const { return sees_[r * m_ + j] != 0; }
  [[nodiscard]] const std::vector<Sym2>& prior() const { return *prior_; }
  [[nodiscard]] double* memo(std::size_t j) { return memo_.data() + memo_offset_[j]; }

  /// Everything the search of these robots needs before it starts, step by step.
  void prepare() {
    sees_.assign(n_ * m_, 0);
    last_.assign(m_, -1);
    const ObjectiveTraits& traits = objective_traits(objective_);
    use_bound_ = traits.rayleigh_bound && n_ > 1;
    stopped_bound_.reset();
    tiebreak_bound_ = traits.trace_bounded;
    // suffix_[(L*m + j)*D + d] = sum over robots r >= L of max_a v_d' A_rj(a) v_d (L >= 1).
    suffix_.assign((n_ + 1) * m_ * kDirections, 0.0);
    lay_out_visiting_orders();
    double scale = 1.0;
    for (std::size_t r = n_; r-- > 0;) {
      scale += scan_candidates(r);
      for (std::size_t j = 0; j < m_; ++j)
        if (sees(r, j) && last_[j] < 0) last_[j] = static_cast<int>(r);
      sort_visiting_order(r);
    }
    for (const auto& p : prior()) scale += p.xx + p.yy;
    set_rounding_margins(scale);
    classify_targets();
    size_search_storage();
  }

  /// Where each robot's visiting order starts in order_.
  void lay_out_visiting_orders() {
    std::size_t total = 0;
    order_begin_.resize(n_ + 1);
    for (std::size_t r = 0; r < n_; ++r) {
      order_begin_[r] = total;
      total += robots_[r].count;
    }
    order_begin_[n_] = total;
    order_.resize(total);
  }

  /// One pass over robot r's candidates (robots after r already scanned): which targets it
  /// sees and (directional bound, r >= 1) max_a v_d' A_rj(a) v_d per direction, added to the
  /// sums of the robots after it. Returns its largest trace.
  double scan_candidates(std::size_t r) {
    const Directions& dirs = directions();
    const RobotCandidates& candidates = robots_[r];
    const bool directional = use_bound_ && r >= 1;
    double* here = suffix_.data() + r * m_ * kDirections;  // maxima first, suffix sums below
    double max_trace = 0.0;
    for (std::size_t a = 0; a < candidates.count; ++a) {
      for (std::size_t j = 0; j < m_; ++j) {
        const Sym2& s = candidates.information[a * m_ + j];
        if (s.is_zero()) continue;  // sees nothing: adds 0 to every quadratic form
        sees_[r * m_ + j] = 1;
        max_trace = std::max(max_trace, s.xx + s.yy);
        if (directional) {
          double* best = here + j * kDirections;
          for (int d = 0; d < kDirections; ++d) best[d] = std::max(best[d], dirs.quad(d, s));
        }
      }
    }
    if (directional) {
      const double* next = suffix_.data() + (r + 1) * m_ * kDirections;
      for (std::size_t k = 0; k < m_ * kDirections; ++k) here[k] += next[k];
    }
    return max_trace;
  }

  /// Robot r's visiting order: promising sequences first so that good plans are found early
  /// and bound well (J with this robot alone). Not the last robot: its loop rejects against
  /// the best J found anywhere, and alone (n = 1) the key would be the whole evaluation again.
  void sort_visiting_order(std::size_t r) {
    const RobotCandidates& candidates = robots_[r];
    std::uint32_t* order = order_.data() + order_begin_[r];
    std::iota(order, order + candidates.count, 0u);
    if (r + 1 == n_) return;
    key_.resize(candidates.count);
    for (std::size_t a = 0; a < candidates.count; ++a) {
      double h = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < m_; ++j)
        h = std::min(h, target_score(objective_, prior()[j] + candidates.information[a * m_ + j]));
      key_[a] = h;
    }
    std::sort(order, order + candidates.count, [&](std::uint32_t a, std::uint32_t b) {
      return key_[a] > key_[b] || (key_[a] == key_[b] && a < b);
    });
  }

  /// `scale`: 1 + the largest traces of the robots + the traces of the prior.
  void set_rounding_margins(double scale) {
    // Rounding in J and in the bound is a few ulps of the matrices' size; 1e-9 of it is a
    // margin millions of times larger, and still far below any difference that matters.
    margin_ = 1e-9 * scale;
    // The tie-break sum adds m such terms (each of size <= scale).
    tiebreak_margin_ = static_cast<double>(m_) * margin_;
  }

  /// The target classes per level L >= 1 (robots L.. remaining): none, single (grouped by
  /// the robot that sees them) and multi.
  void classify_targets() {
    target_classes_.assign(n_ + 1, TargetClasses{});
    none_.clear();
    multi_.clear();
    groups_.clear();
    group_targets_.clear();
    seers_.resize(m_);
    for (std::size_t level = 1; level < n_; ++level) {
      TargetClasses& classes = target_classes_[level];
      for (std::size_t j = 0; j < m_; ++j) {
        seers_[j] = 0;
        for (std::size_t r = level; r < n_; ++r) seers_[j] += sees(r, j) ? 1u : 0u;
      }
      classes.none.begin = static_cast<std::uint32_t>(none_.size());
      classes.multi.begin = static_cast<std::uint32_t>(multi_.size());
      for (std::size_t j = 0; j < m_; ++j) {
        if (seers_[j] == 0) none_.push_back(static_cast<std::uint32_t>(j));
        if (seers_[j] > 1) multi_.push_back(static_cast<std::uint32_t>(j));
      }
      classes.none.end = static_cast<std::uint32_t>(none_.size());
      classes.multi.end = static_cast<std::uint32_t>(multi_.size());
      classes.groups.begin = static_cast<std::uint32_t>(groups_.size());
      for (std::size_t q = level; q < n_; ++q) add_group(q);
      classes.groups.end = static_cast<std::uint32_t>(groups_.size());
    }
  }

  /// The group of robot q at the level classify_targets is at (seers_): the targets only q
  /// sees, if any.
  void add_group(std::size_t q) {
    Group g;
    g.q = static_cast<std::uint32_t>(q);
    g.targets.begin = static_cast<std::uint32_t>(group_targets_.size());
    for (std::size_t j = 0; j < m_; ++j)
      if (seers_[j] == 1 && last_[j] == static_cast<int>(q))
        group_targets_.push_back(static_cast<std::uint32_t>(j));
    g.targets.end = static_cast<std::uint32_t>(group_targets_.size());
    if (g.targets.end > g.targets.begin) groups_.push_back(g);
  }

  /// The partial sums, the memo (one score per candidate of the last robot seeing each
  /// target) and the per-target scratch of the pruning and the leaf level.
  void size_search_storage() {
    partial_sums_.assign(n_ * m_, Sym2{});
    memo_offset_.resize(m_);
    std::size_t memo_size = 0;
    for (std::size_t j = 0; j < m_; ++j) {
      memo_offset_[j] = memo_size;
      if (last_[j] >= 0) memo_size += robots_[static_cast<std::size_t>(last_[j])].count;
    }
    memo_.resize(memo_size);
    pruning_direction_.assign(m_, 0);
    direction_orders_.resize(m_ * kDirections);
    for (auto& o : direction_orders_) o.ready = false;
    memo_key_.assign(m_, Sym2{});
    memo_valid_.assign(m_, 0);
    memo_max_.assign(m_, 0.0);
    role_.assign(m_, kConst);
    constant_score_.assign(m_, 0.0);
    live_score_.assign(m_, 0.0);
    best_viable_score_.assign(m_, 0.0);
    memo_list_.reserve(m_);
    live_list_.reserve(m_);
    memo_ptrs_.reserve(m_);
  }

  /// The directional bound of target j at `level`: true as soon as one direction is below
  /// `threshold` (then min_d < threshold: the node can be pruned), else false with the
  /// minimum over the directions in `bound`. Starts at the direction that pruned last.
  [[nodiscard]] bool directional_bound_below(std::size_t level, std::size_t j, const Sym2& x,
                                             double threshold, double& bound) {
    const Directions& dirs = directions();
    const double* rest = suffix_.data() + (level * m_ + j) * kDirections;
    double ub = std::numeric_limits<double>::infinity();
    const int start = pruning_direction_[j];
    for (int k = 0; k < kDirections; ++k) {
      const int d = (start + k) & (kDirections - 1);
      const double v = dirs.quad(d, x) + rest[d];
      if (v < threshold) {
        pruning_direction_[j] = static_cast<std::uint8_t>(d);
        return true;
      }
      ub = std::min(ub, v);
    }
    bound = ub;
    return false;
  }

  [[nodiscard]] static bool same_bits(const Sym2& a, const Sym2& b) {
    return std::bit_cast<std::uint64_t>(a.xx) == std::bit_cast<std::uint64_t>(b.xx) &&
           std::bit_cast<std::uint64_t>(a.xy) == std::bit_cast<std::uint64_t>(b.xy) &&
           std::bit_cast<std::uint64_t>(a.yy) == std::bit_cast<std::uint64_t>(b.yy);
  }
  [[nodiscard]] bool memo_matches(std::size_t j, const Sym2& x) const {
    return memo_valid_[j] != 0 && same_bits(memo_key_[j], x);
  }
  /// memo(j)[a] = score(x + A_qj(a)) over every candidate a of q = last robot seeing j.
  void compute_memo(std::size_t j, const Sym2& x) {
    const RobotCandidates& candidates = robots_[static_cast<std::size_t>(last_[j])];
    double* out = memo(j);
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < candidates.count; ++a) {
      out[a] = target_score(objective_, x + candidates.information[a * m_ + j]);
      best = std::max(best, out[a]);
    }
    memo_key_[j] = x;
    memo_valid_[j] = 1;
    memo_max_[j] = best;
  }

  /// What prunable knows of the tie-break sum of the leaves below a node so far.
  struct TiebreakUpper {
    double sum = 0.0;     ///< upper bound of the tie-break sum
    bool capped = false;  ///< no leaf below can have J > best J
    bool holds = false;   ///< the bound on the tie-break sum applies
  };

  /// True when no leaf below the node (robots < level fixed, partial sums x) can beat the
  /// best plan found so far (see joint_search.hpp). Called only once a plan is found.
  [[nodiscard]] bool prunable(std::size_t level, const Sym2* x) {
    const TargetClasses& classes = target_classes_[level];
    TiebreakUpper upper{.holds = tiebreak_bound_};
    for (std::uint32_t i = classes.none.begin; i < classes.none.end; ++i) {
      const std::uint32_t j = none_[i];
      if (exact_score_loses(target_score(objective_, x[j]), upper)) return true;
    }
    for (std::uint32_t i = classes.multi.begin; i < classes.multi.end; ++i) {
      const std::uint32_t j = multi_[i];
      if (!use_bound_) {
        upper.holds = false;
        continue;
      }
      if (directional_bound_loses(level, j, x[j], upper)) return true;
    }
    const bool last_level = level + 1 == n_;
    for (std::uint32_t gi = classes.groups.begin; gi < classes.groups.end; ++gi) {
      const Group& g = groups_[gi];
      if (last_level ? last_robot_group_loses(level, g, x, upper) : group_loses(g, x, upper))
        return true;
    }
    return upper.holds && upper.capped && upper.sum < best_tiebreak_ - tiebreak_margin_;
  }

  /// A target whose score s is exact whatever the remaining robots do (or the best they can
  /// give it): true if it loses against the best J, else its share of the tie-break bound.
  [[nodiscard]] bool exact_score_loses(double s, TiebreakUpper& upper) const {
    if (s < best_j_) return true;
    if (s <= best_j_) upper.capped = true;
    upper.sum += s;
    return false;
  }

  /// A target bounded by the directional bound: true if the bound is below the best J.
  [[nodiscard]] bool directional_bound_loses(std::size_t level, std::size_t j, const Sym2& x,
                                             TiebreakUpper& upper) {
    double bound = 0.0;
    if (directional_bound_below(level, j, x, best_j_ - margin_, bound)) return true;
    upper.sum += bound;
    return false;
  }

  /// The group of the last robot (level == n - 1): the leaf loop does the exact work; here
  /// only what is known cheaply.
  [[nodiscard]] bool last_robot_group_loses(std::size_t level, const Group& g, const Sym2* x,
                                            TiebreakUpper& upper) {
    for (std::uint32_t t = g.targets.begin; t < g.targets.end; ++t) {
      const std::uint32_t j = group_targets_[t];
      if (!memo_matches(j, x[j]) && !sees(level - 1, j)) compute_memo(j, x[j]);
      if (memo_matches(j, x[j])) {
        if (exact_score_loses(memo_max_[j], upper)) return true;
      } else if (use_bound_) {
        if (directional_bound_loses(level, j, x[j], upper)) return true;
      } else {
        upper.holds = false;
      }
    }
    return false;
  }

  /// The targets robot g.q alone (of the remaining robots, not the last) sees: exact scores
  /// from the memo; several of them: q's viable candidates and their best sum.
  [[nodiscard]] bool group_loses(const Group& g, const Sym2* x, TiebreakUpper& upper) {
    for (std::uint32_t t = g.targets.begin; t < g.targets.end; ++t) {
      const std::uint32_t j = group_targets_[t];
      if (!memo_matches(j, x[j])) compute_memo(j, x[j]);
    }
    if (g.targets.end - g.targets.begin == 1)
      return exact_score_loses(memo_max_[group_targets_[g.targets.begin]], upper);
    const double group_best = best_viable_sum(g);
    if (!(group_best > -std::numeric_limits<double>::infinity())) return true;  // none viable
    for (std::uint32_t t = g.targets.begin; t < g.targets.end; ++t)
      if (best_viable_score_[group_targets_[t]] <= best_j_) upper.capped = true;
    upper.sum += group_best;
    return false;
  }

  /// The best sum of g's target scores over the viable candidates of g.q (none of its
  /// targets below the best J; -inf if none), with each target's best score over them in
  /// best_viable_score_.
  [[nodiscard]] double best_viable_sum(const Group& g) {
    const std::size_t count = robots_[g.q].count;
    double group_best = -std::numeric_limits<double>::infinity();
    for (std::uint32_t t = g.targets.begin; t < g.targets.end; ++t)
      best_viable_score_[group_targets_[t]] = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < count; ++a) {
      double sum = 0.0;
      bool viable = true;
      for (std::uint32_t t = g.targets.begin; t < g.targets.end; ++t) {
        const double s = memo(group_targets_[t])[a];
        if (s < best_j_) {
          viable = false;
          break;
        }
        sum += s;
      }
      if (!viable) continue;
      group_best = std::max(group_best, sum);
      for (std::uint32_t t = g.targets.begin; t < g.targets.end; ++t) {
        const std::uint32_t j = group_targets_[t];
        best_viable_score_[j] = std::max(best_viable_score_[j], memo(j)[a]);
      }
    }
    return group_best;
  }

  /// Candidate (j, tiebreak, current_) better than this search's best so far?
  [[nodiscard]] bool better(double j, double tiebreak) const {
    if (!own_found_) return true;
    if (j != own_j_) return j > own_j_;
    if (tiebreak != own_tiebreak_) return tiebreak > own_tiebreak_;
    for (std::size_t r = 0; r < n_; ++r) {
      if (current_[r] != own_[r]) return current_[r] < own_[r];  // positions are lexicographic
    }
    return false;
  }

  /// current_ (with J `j`, tie-break sum `tiebreak`) is this search's new best plan.
  void adopt(double j, double tiebreak) {
    own_found_ = true;
    own_j_ = j;
    own_tiebreak_ = tiebreak;
    std::copy(current_.begin(), current_.end(), own_.begin());  // both n_ long (start)
    raise_reference(j, tiebreak);
    if (shared_) publish(j, tiebreak);
  }

  /// The pruning's reference becomes the plan (j, tiebreak) if that one is better by (J,
  /// tie-break sum). With one thread the reference is always this search's best.
  void raise_reference(double j, double tiebreak) {
    if (!found_ || j > best_j_ || (j == best_j_ && tiebreak > best_tiebreak_)) {
      best_j_ = j;
      best_tiebreak_ = tiebreak;
    }
    found_ = true;
  }

  void publish(double j, double tiebreak) {
    const std::lock_guard<std::mutex> lock(shared_->mutex);
    if (!shared_->found || j > shared_->j || (j == shared_->j && tiebreak > shared_->tiebreak)) {
      shared_->found = true;
      shared_->j = j;
      shared_->tiebreak = tiebreak;
      shared_->version.fetch_add(1, std::memory_order_release);
    }
  }

  /// Takes the best plan of the other threads as the reference if it is better.
  void sync_reference() {
    if (!shared_ || shared_->version.load(std::memory_order_acquire) == seen_version_) return;
    const std::lock_guard<std::mutex> lock(shared_->mutex);
    seen_version_ = shared_->version.load(std::memory_order_relaxed);
    if (shared_->found) raise_reference(shared_->j, shared_->tiebreak);
  }

  /// The warm start: the given positions become the first best plan, with J and the
  /// tie-break sum computed exactly as the leaf loop and evaluate_plan compute them.
  void adopt_warm_start(const std::vector<std::size_t>& positions) {
    warm_start_sums_.assign(prior().begin(), prior().end());
    for (std::size_t r = 0; r < n_; ++r) {
      const Sym2* info = robots_[r].information + positions[r] * m_;
      for (std::size_t j = 0; j < m_; ++j) warm_start_sums_[j] = warm_start_sums_[j] + info[j];
    }
    double j_min = std::numeric_limits<double>::infinity();
    double tiebreak = 0.0;
    for (std::size_t j = 0; j < m_; ++j) {
      const double s = target_score(objective_, warm_start_sums_[j]);
      j_min = std::min(j_min, s);
      tiebreak += s;
    }
    current_ = positions;
    adopt(j_min, tiebreak);
  }

  static constexpr std::uint64_t kCheckInterval = 1024;  // work between two looks at the clock
  [[nodiscard]] std::uint64_t first_check() const {
    const std::uint64_t budget = control_->node_budget;
    return budget != 0 && budget < kCheckInterval ? budget : kCheckInterval;
  }

  /// Called when work_ reaches next_check_: whether the search must stop now (deadline,
  /// node budget, or another thread stopped). Never before a first plan is known.
  [[nodiscard]] bool should_stop() {
    if (!found_) {
      next_check_ = work_ + 1;
      return false;
    }
    next_check_ = work_ + kCheckInterval;
    const std::uint64_t budget = control_->node_budget;
    std::uint64_t total = work_;
    if (shared_) {
      total = shared_->work.fetch_add(work_ - reported_work_) + (work_ - reported_work_);
      reported_work_ = work_;
      if (shared_->stop.load(std::memory_order_relaxed)) {
        stopped_by_ = shared_->stopped_by.load();
        return true;
      }
      sync_reference();
    } else if (budget != 0) {
      next_check_ = std::min(next_check_, budget);  // one thread: stops exactly at the budget
    }
    SearchStop why = SearchStop::none;
    if (budget != 0 && total >= budget) {
      why = SearchStop::node_budget;
    } else if (control_->deadline && control_->deadline->expired()) {
      why = SearchStop::deadline;
    }
    if (why == SearchStop::none) return false;
    stopped_by_ = why;
    if (shared_) {
      SearchStop none = SearchStop::none;
      shared_->stopped_by.compare_exchange_strong(none, why);
      shared_->stop.store(true);
    }
    return true;
  }

  /// The search stops before child `index` (of `order`) at `level`.
  void record_stop(std::size_t level, std::size_t index, const std::uint32_t* order) {
    complete_ = false;
    stop_level_ = level;
    stop_index_ = index;
    stop_order_ = order;
  }

  void descend(std::size_t level) {
    if (level + 1 == n_) {
      with_objective(objective_, [&](auto kind) { leaf_level<decltype(kind)::value>(level); });
      return;
    }
    const std::size_t count = robots_[level].count;
    for (std::size_t i = 0; i < count; ++i)
      if (!visit_child(level, i)) return;
  }

  /// Child i (visiting order) of the node at `level`: skipped if prunable, else searched.
  /// False once the search has stopped.
  bool visit_child(std::size_t level, std::size_t i) {
    const RobotCandidates& candidates = robots_[level];
    const Sym2* x = partial_sums_.data() + level * m_;
    Sym2* y = partial_sums_.data() + (level + 1) * m_;
    const std::uint32_t* order = order_.data() + order_begin_[level];
    const std::uint32_t a = order[i];
    const Sym2* info = candidates.information + a * m_;
    for (std::size_t j = 0; j < m_; ++j) y[j] = x[j] + info[j];
    if (found_) {
      if (++work_ >= next_check_ && should_stop()) {
        record_stop(level, i, order);
        return false;
      }
      if (prunable(level + 1, y)) return true;
    }
    current_[level] = a;
    current_index_[level] = i;
    descend(level + 1);
    return complete_;
  }

  /// The last robot's candidates sorted by v_d'A_j(a)v_d, descending (ties by position).
  struct DirectionOrder {
    bool ready = false;
    std::vector<std::uint32_t> order;
    std::vector<double> key;  // v_d'A_j(order[i])v_d
  };
  static constexpr std::size_t kSortedLeafMin = 128;

  /// The direction of the smallest directional bound of target j at `level`.
  [[nodiscard]] std::size_t best_direction(std::size_t level, std::size_t j, const Sym2& x) const {
    const Directions& dirs = directions();
    const double* rest = suffix_.data() + (level * m_ + j) * kDirections;
    std::size_t best = 0;
    double ub = std::numeric_limits<double>::infinity();
    for (int d = 0; d < kDirections; ++d) {
      const double v = dirs.quad(d, x) + rest[d];
      if (v < ub) {
        ub = v;
        best = static_cast<std::size_t>(d);
      }
    }
    return best;
  }

  const DirectionOrder& direction_order(std::size_t level, std::size_t j, std::size_t d) {
    DirectionOrder& o = direction_orders_[j * kDirections + d];
    if (o.ready) return o;
    const RobotCandidates& candidates = robots_[level];
    const Directions& dirs = directions();
    key_.resize(candidates.count);
    for (std::size_t a = 0; a < candidates.count; ++a)
      key_[a] = dirs.quad(static_cast<int>(d), candidates.information[a * m_ + j]);
    o.order.resize(candidates.count);
    std::iota(o.order.begin(), o.order.end(), 0u);
    std::sort(o.order.begin(), o.order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return key_[a] > key_[b] || (key_[a] == key_[b] && a < b);
    });
    o.key.resize(candidates.count);
    for (std::size_t i = 0; i < candidates.count; ++i) o.key[i] = key_[o.order[i]];
    o.ready = true;
    return o;
  }

  /// The last robot: every allowed sequence against the partial sums of the others.
  template <ObjectiveKind kKind>
  void leaf_level(std::size_t level) {
    const Sym2* x = partial_sums_.data() + level * m_;
    if (!assign_leaf_roles<kKind>(level, x)) return;
    put_last_rejecting_target_first();
    leaf_candidates<kKind>(level, x);
  }

  /// Each target's role at the leaf level (constant, memo or live, role_) and the memo and
  /// live lists. False when a constant or memo target already loses against the best J.
  template <ObjectiveKind kKind>
  [[gnu::always_inline]] [[nodiscard]] bool assign_leaf_roles(std::size_t level, const Sym2* x) {
    memo_list_.clear();
    live_list_.clear();
    memo_ptrs_.clear();
    for (std::size_t j = 0; j < m_; ++j) {
      const auto jj = static_cast<std::uint32_t>(j);
      if (last_[j] < static_cast<int>(level)) {
        // Only zeros are added: score(x + 0) == score(x).
        role_[j] = kConst;
        constant_score_[j] = target_score(kKind, x[j]);
        if (found_ && constant_score_[j] < best_j_) return false;
        continue;
      }
      if (!memo_matches(j, x[j]) && (level == 0 || !sees(level - 1, j))) compute_memo(j, x[j]);
      if (memo_matches(j, x[j])) {
        role_[j] = kMemo;
        memo_list_.push_back(jj);
        memo_ptrs_.push_back(memo(j));
        if (found_ && memo_max_[j] < best_j_) return false;
      } else {
        role_[j] = kLive;
        live_list_.push_back(jj);
      }
    }
    return true;
  }

  /// The target that rejected last is likely to reject again: it is scored first.
  void put_last_rejecting_target_first() {
    if (last_rejecting_target_ >= m_) return;
    auto it = std::find(live_list_.begin(), live_list_.end(),
                        static_cast<std::uint32_t>(last_rejecting_target_));
    if (it != live_list_.end()) std::iter_swap(live_list_.begin(), it);
  }

  /// The leaf loop's visiting order and, when sorted by a direction, where it may stop.
  struct LeafOrder {
    const std::uint32_t* order = nullptr;
    const double* cut_key = nullptr;  ///< null: no early stop
    double cut_base = 0.0;
  };

  /// With a plan found, visit the candidates by decreasing v'A(a)v for the direction v that
  /// bounds the first live target best: once v'Xv + v'A(a)v < best J - margin, that target's
  /// lambda_min(X + A(a)) <= v'(X + A(a))v is below the best J for this and every later
  /// candidate (rounding far inside the margin), so all of them lose.
  [[gnu::always_inline]] [[nodiscard]] LeafOrder leaf_order(std::size_t level, std::size_t n_live,
                                                            std::uint32_t first_live,
                                                            const Sym2& first_live_sum) {
    LeafOrder leaf{.order = order_.data() + order_begin_[level]};
    if (found_ && use_bound_ && n_live > 0 && robots_[level].count >= kSortedLeafMin) {
      const std::size_t d = best_direction(level, first_live, first_live_sum);
      const DirectionOrder& o = direction_order(level, first_live, d);
      leaf.order = o.order.data();
      leaf.cut_key = o.key.data();
      leaf.cut_base = directions().quad(static_cast<int>(d), first_live_sum);
    }
    return leaf;
  }

  /// Every candidate of the last robot (after assign_leaf_roles): the ones that cannot lose
  /// are evaluated and compared with the best plan.
  template <ObjectiveKind kKind>
  [[gnu::always_inline]] void leaf_candidates(std::size_t level, const Sym2* x) {
    const RobotCandidates& candidates = robots_[level];
    const std::size_t n_memo = memo_ptrs_.size();
    const std::size_t n_live = live_list_.size();
    const double* const* memo_ptrs = memo_ptrs_.data();
    std::uint32_t* live = live_list_.data();
    std::uint32_t first_live = n_live > 0 ? live[0] : 0;  // first live target, held in registers
    Sym2 first_live_sum = n_live > 0 ? x[first_live] : Sym2{};
    const LeafOrder leaf = leaf_order(level, n_live, first_live, first_live_sum);
    const std::uint32_t* order = leaf.order;
    for (std::size_t i = 0; i < candidates.count; ++i) {
      if (leaf.cut_key && leaf.cut_base + leaf.cut_key[i] < best_j_ - margin_) break;
      const std::uint32_t a = order[i];
      ++evaluations_;
      if (++work_ >= next_check_ && should_stop()) {
        record_stop(level, i, order);
        return;
      }
      const Sym2* info = candidates.information + a * m_;
      if (found_) {
        const double best_j = best_j_;
        if (any_memo_below(memo_ptrs, n_memo, a, best_j)) continue;
        if (n_live > 0 &&
            live_target_loses<kKind>(x, info, live, n_live, best_j, first_live, first_live_sum))
          continue;
      } else {
        for (std::size_t k = 0; k < n_live; ++k)
          live_score_[live[k]] = target_score(kKind, x[live[k]] + info[live[k]]);
      }
      current_[level] = a;
      offer_leaf(a);
    }
  }

  /// Some memo target's score of candidate a below best_j?
  [[nodiscard]] static bool any_memo_below(const double* const* memo_ptrs, std::size_t n_memo,
                                           std::uint32_t a, double best_j) {
    for (std::size_t k = 0; k < n_memo; ++k)
      if (memo_ptrs[k][a] < best_j) return true;
    return false;
  }

  /// Scores the live targets of the candidate with information `info` into live_score_,
  /// first one first; true at the first below best_j, which becomes the first live target
  /// (`first_live`, its partial sum `first_live_sum`) for the next candidates.
  template <ObjectiveKind kKind>
  [[gnu::always_inline]] [[nodiscard]] bool live_target_loses(const Sym2* x, const Sym2* info,
                                                              std::uint32_t* live,
                                                              std::size_t n_live, double best_j,
                                                              std::uint32_t& first_live,
                                                              Sym2& first_live_sum) {
    const double first_score = target_score(kKind, first_live_sum + info[first_live]);
    if (first_score < best_j) return true;
    live_score_[first_live] = first_score;
    for (std::size_t k = 1; k < n_live; ++k) {
      const std::uint32_t j = live[k];
      const double s = target_score(kKind, x[j] + info[j]);
      live_score_[j] = s;
      if (s < best_j) {
        std::swap(live[0], live[k]);
        first_live = live[0];
        first_live_sum = x[first_live];
        last_rejecting_target_ = first_live;
        return true;
      }
    }
    return false;
  }

  /// Leaf a of the last robot (current_ holds the plan), its scores in role_'s places: J and
  /// the tie-break sum exactly as evaluate_plan (target order), adopted if better.
  [[gnu::always_inline]] void offer_leaf(std::uint32_t a) {
    double j_min = std::numeric_limits<double>::infinity();
    double tiebreak = 0.0;
    for (std::size_t j = 0; j < m_; ++j) {
      const double s = role_[j] == kConst  ? constant_score_[j]
                       : role_[j] == kMemo ? memo(j)[a]
                                           : live_score_[j];
      j_min = std::min(j_min, s);
      tiebreak += s;
    }
    if (better(j_min, tiebreak)) adopt(j_min, tiebreak);
  }

  ObjectiveKind objective_ = ObjectiveKind::min_eig;
  const std::vector<Sym2>* prior_ = nullptr;
  const RobotCandidates* robots_ = nullptr;
  const JointSearchControl* control_ = nullptr;
  SharedSearch* shared_ = nullptr;  // a part of a parallel search, else null
  std::size_t m_ = 0, n_ = 0;
  std::vector<std::uint8_t> sees_;
  std::vector<int> last_;  // last robot that sees target j, -1 if none
  std::vector<std::uint32_t> seers_;
  std::vector<TargetClasses> target_classes_;
  std::vector<std::uint32_t> none_, multi_, group_targets_;
  std::vector<Group> groups_;
  std::vector<double> suffix_;
  std::vector<std::uint32_t> order_;  // per robot, from order_begin_[r]
  std::vector<std::size_t> order_begin_;
  std::vector<double> key_;
  std::vector<Sym2> partial_sums_;  // partial sums per level
  std::vector<double> memo_;        // per target, from memo_offset_[j]
  std::vector<std::size_t> memo_offset_;
  std::vector<Sym2> memo_key_;
  std::vector<std::uint8_t> memo_valid_;
  std::vector<double> memo_max_;
  std::vector<std::uint8_t> pruning_direction_;   // per target: the direction that pruned last
  std::vector<DirectionOrder> direction_orders_;  // per (target, direction), last robot
  std::vector<Role> role_;
  std::vector<double> constant_score_, live_score_;  // leaf level: per target
  std::vector<double> best_viable_score_;  // prunable: per group target, over viable candidates
  std::vector<std::uint32_t> memo_list_, live_list_;
  std::vector<const double*> memo_ptrs_;
  std::size_t last_rejecting_target_ = std::numeric_limits<std::size_t>::max();  // leaf level
  double margin_ = 0.0, tiebreak_margin_ = 0.0;
  bool use_bound_ = false;       // the directional bound of the multi targets applies
  bool tiebreak_bound_ = false;  // the bound on the tie-break sum applies
  bool complete_ = true;
  // The pruning's reference (the best (J, tie-break sum) known to this thread: its own or,
  // in a parallel search, another thread's), and this search's own best plan.
  bool found_ = false;
  double best_j_ = 0.0, best_tiebreak_ = 0.0;
  bool own_found_ = false;
  double own_j_ = 0.0, own_tiebreak_ = 0.0;
  std::vector<std::size_t> own_, current_;
  std::vector<std::size_t> current_index_;  // per level: index in the visiting order of current_
  std::uint64_t evaluations_ = 0;
  std::uint64_t work_ = 0, next_check_ = 0, reported_work_ = 0, seen_version_ = 0;
  SearchStop stopped_by_ = SearchStop::none;
  std::size_t stop_level_ = 0, stop_index_ = 0;  // the first child not visited when stopped
  const std::uint32_t* stop_order_ = nullptr;    // the visiting order it is in
  StoppedSearchBound stopped_bound_;             // of the subtrees a stopped search did not finish
  std::vector<Sym2> warm_start_sums_;            // scratch of the warm start
  std::vector<Sym2> unclaimed_sums_;             // scratch of unclaimed_bound
};

/// a before b in the total order of plans: larger J, then larger tie-break sum, then the
/// lexicographically smaller positions.
bool precedes(const JointSearch& a, const JointSearch& b) {
  if (a.best_objective() != b.best_objective()) return a.best_objective() > b.best_objective();
  if (a.best_tiebreak() != b.best_tiebreak()) return a.best_tiebreak() > b.best_tiebreak();
  return a.best_positions() < b.best_positions();
}

JointSearchResult result_of(const JointSearch& search) {
  JointSearchResult result;
  result.complete = search.complete();
  result.stopped_by = search.stopped_by();
  result.objective = search.best_objective();
  result.tiebreak = search.best_tiebreak();
  result.positions = search.best_positions();
  return result;
}

/// The whole search on this thread, with the proven bound of a stopped one. `hands_over`: a
/// stop by the node budget hands the search over to several threads (no bound needed).
JointSearchResult search_alone(JointSearch& search, ObjectiveKind objective,
                               const std::vector<Sym2>& prior,
                               const std::vector<RobotCandidates>& robots,
                               const JointSearchControl& control, bool hands_over) {
  search.start(objective, prior, robots, control, nullptr);
  search.run();
  JointSearchResult result = result_of(search);
  result.evaluations = search.evaluations();
  const bool handed_over = hands_over && result.stopped_by == SearchStop::node_budget;
  result.bound = result.complete || handed_over
                     ? result.objective
                     : std::max(result.objective, search.open_bound(false));
  search.trim_storage();
  return result;
}

JointSearchResult search_in_parallel(JointSearch& search, std::size_t threads,
                                     ObjectiveKind objective, const std::vector<Sym2>& prior,
                                     const std::vector<RobotCandidates>& robots,
                                     const JointSearchControl& control);

}  // namespace

JointSearchResult joint_search(ObjectiveKind objective, const std::vector<Sym2>& prior,
                               const std::vector<RobotCandidates>& robots,
                               const JointSearchControl& control) {
  thread_local JointSearch search;
  // Parallel over tasks (JointSearch::split_levels), as many threads as tasks at most; one
  // robot alone is a single loop, searched on one thread.
  const std::size_t tasks = robots.size() < 2   ? 1
                            : robots.size() < 3 ? robots[0].count
                                                : robots[0].count * robots[1].count;
  const std::size_t threads =
      std::min(static_cast<std::size_t>(std::max(control.threads, 1)), tasks);
  if (threads <= 1) return search_alone(search, objective, prior, robots, control, false);
  if (control.work_before_threads == 0)
    return search_in_parallel(search, threads, objective, prior, robots, control);
  // First alone, up to work_before_threads: small searches end there, before starting threads
  // would cost more than they save. One that needs more goes on in parallel from the best
  // plan so far (a warm start: the same result, docs/model.md §6).
  const std::uint64_t solo = control.work_before_threads;
  JointSearchControl first = control;
  const bool budget_within = control.node_budget != 0 && control.node_budget <= solo;
  first.node_budget = budget_within ? control.node_budget : solo;
  const JointSearchResult alone =
      search_alone(search, objective, prior, robots, first, !budget_within);
  if (alone.complete || budget_within || alone.stopped_by == SearchStop::deadline) return alone;
  JointSearchControl rest = control;
  rest.warm_start = alone.positions;
  if (rest.node_budget != 0) rest.node_budget -= solo;  // what the first part used
  JointSearchResult result = search_in_parallel(search, threads, objective, prior, robots, rest);
  result.evaluations += alone.evaluations;
  return result;
}

namespace {

JointSearchResult search_in_parallel(JointSearch& search, std::size_t threads,
                                     ObjectiveKind objective, const std::vector<Sym2>& prior,
                                     const std::vector<RobotCandidates>& robots,
                                     const JointSearchControl& control) {
  // The helper threads' searches keep their storage between calls, like `search`.
  thread_local std::vector<std::unique_ptr<JointSearch>> helpers;
  while (helpers.size() < threads - 1) helpers.push_back(std::make_unique<JointSearch>());
  SharedSearch shared;
  std::vector<JointSearch*> parts{&search};
  for (std::size_t t = 0; t + 1 < threads; ++t) parts.push_back(helpers[t].get());
  std::vector<std::exception_ptr> errors(threads);
  const auto work = [&](std::size_t t) {
    try {
      parts[t]->start(objective, prior, robots, control, &shared);
      parts[t]->run_part();
    } catch (...) {
      errors[t] = std::current_exception();
      shared.stop.store(true);
    }
  };
  {
    std::vector<std::jthread> pool;
    for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
  }  // joins
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  // The winner by the total order, whichever thread found it.
  const JointSearch* winner = nullptr;
  for (const JointSearch* p : parts)
    if (p->found() && (!winner || precedes(*p, *winner))) winner = p;
  JointSearchResult result = result_of(*winner);
  result.complete = true;
  for (const JointSearch* p : parts) {
    result.evaluations += p->evaluations();
    result.complete = result.complete && p->complete();
  }
  result.complete = result.complete && !shared.stop.load();
  result.stopped_by = result.complete ? SearchStop::none : shared.stopped_by.load();
  result.bound = result.objective;
  if (!result.complete) {
    for (JointSearch* p : parts)
      if (!p->complete()) result.bound = std::max(result.bound, p->open_bound(true));
    result.bound = std::max(result.bound, search.unclaimed_bound(shared.next_child.load()));
  }
  for (JointSearch* p : parts) p->trim_storage();
  return result;
}

}  // namespace

}  // namespace vantage::detail
