// Exhaustive Expansion Tree Search (SPEC §6, paper §V.A), exact, with:
//  - per-robot precomputation: the information a robot's sequence adds does not depend on
//    the other robots, so each robot's K^N sequences are simulated once, not K^(N n) times;
//  - prefix sharing in each robot's tree, a cache of heading runs and a cache of cos/sin by
//    heading bits shared by the robots of one plan (cos/sin are the cost of a tree); the
//    field-of-view test by a sign test with a rounding band around the boundary, inside which
//    the reference atan2 expression decides (detail::accumulate_information_fast); targets
//    that cannot come closer than the clearance so far are skipped in the clearance minimum;
//  - an exact branch and bound over robots (see JointSearch): directional bounds for min_eig,
//    exact bounds for targets that at most one remaining robot sees, and a bound on the
//    tie-break sum when J is provably capped. Ties are decided by explicit comparison (J,
//    then the tie-break sum, then lexicographic option indices), so neither the visiting
//    order nor the pruning ever changes the answer.
//
// Every value that reaches a result (poses, information, clearance, J, tie-break sum) is
// computed by the same operations in the same order as the reference (evaluate_plan and
// the sensor/motion definitions), so the plans are bit-identical to a naive search.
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

/// Resizes only upwards (no re-initialisation of storage that is overwritten anyway).
template <typename V>
void grow(V& v, std::size_t size) {
  if (v.size() < size) v.resize(size);
}

/// Workspace vectors are kept between plans (no allocation per plan) unless they grew large.
template <typename V>
void trim(V& v) {
  if (v.capacity() * sizeof(typename V::value_type) > (std::size_t{8} << 20)) V().swap(v);
}

/// cos/sin of headings, keyed by the heading's bits: runs from different start headings (and
/// the trees of robots with the same start heading and turn rates) often pass through
/// bit-identical headings. A pure function of the bits, so any hit is exact. Entries carry a
/// generation; a new generation (a new plan) starts empty without clearing.
class TrigMemo {
 public:
  void reserve(std::size_t max_entries) {
    std::size_t size = 64;
    while (size < 2 * max_entries && size < kMaxSlots) size *= 2;
    if (size > slots_.size()) {
      slots_.assign(size, Slot{});
      mask_ = size - 1;
    }
  }
  void new_generation() {
    if (++generation_ == 0) {  // wrapped: really clear
      std::fill(slots_.begin(), slots_.end(), Slot{});
      generation_ = 1;
    }
  }
  void get(double heading, double& c, double& s) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(heading);
    const std::uint64_t key = bits * 0x9E3779B97F4A7C15ull;
    std::size_t h = static_cast<std::size_t>(key >> 40) & mask_;
    for (int probe = 0; probe < kMaxProbes; ++probe) {
      Slot& slot = slots_[h];
      if (slot.generation != generation_) {
        slot.generation = generation_;
        slot.bits = bits;
        slot.c = std::cos(heading);
        slot.s = std::sin(heading);
        c = slot.c;
        s = slot.s;
        return;
      }
      if (slot.bits == bits) {
        c = slot.c;
        s = slot.s;
        return;
      }
      h = (h + 1) & mask_;
    }
    c = std::cos(heading);  // table crowded (a huge tree): compute without storing
    s = std::sin(heading);
  }

 private:
  static constexpr std::size_t kMaxSlots = std::size_t{1} << 15;
  static constexpr int kMaxProbes = 8;
  struct Slot {
    std::uint64_t bits = 0;
    std::uint32_t generation = 0;
    double c = 0.0, s = 0.0;
  };
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::uint32_t generation_ = 0;
};

/// The runs of substeps that leave one start heading, one per option: the cos/sin of every
/// substep's heading and of the end heading, and the end heading. A run depends only on the
/// start heading (bits) and the option, so nodes with equal headings share their runs (a
/// zero turn keeps the heading bit for bit, so e.g. "turn, straight" and "straight, turn"
/// reach the same heading).
class HeadingRuns {
 public:
  /// Prepares for a tree with these run parameters and at most `max_new_groups` new groups.
  /// With `keep` (the trees of one plan), the groups of earlier trees are kept when the
  /// parameters are bit-identical: a group depends on nothing else.
  void prepare(int options, int run_length, const double* omegas, double dt, std::size_t max_new_groups,
               bool keep) {
    const bool same = keep && options_ == static_cast<std::size_t>(options) && run_length_ == run_length &&
                      std::bit_cast<std::uint64_t>(dt_) == std::bit_cast<std::uint64_t>(dt) &&
                      std::equal(omegas, omegas + options, omegas_.begin(), omegas_.end(),
                                 [](double a, double b) {
                                   return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
                                 });
    if (!same) {
      options_ = static_cast<std::size_t>(options);
      run_length_ = run_length;
      dt_ = dt;
      omegas_.assign(omegas, omegas + options);
      stride_ = 2 * (static_cast<std::size_t>(run_length) + 1);
      groups_ = 0;
    }
    const std::size_t capacity = groups_ + max_new_groups;
    if (!same || 2 * capacity > keys_.size()) {
      std::size_t size = 16;
      while (size < 2 * capacity) size *= 2;
      keys_.assign(size, kEmpty);
      slots_.resize(size);
      mask_ = size - 1;
      for (std::size_t g = 0; g < groups_; ++g) insert(start_[g], g);  // rehash the kept groups
    }
    // Never reallocated while a tree is being built: pointers from trig() stay valid.
    grow(trig_, capacity * options_ * stride_);
    grow(end_heading_, capacity * options_);
    grow(start_, capacity);
  }
  void trim_storage() {
    if (trig_.capacity() * sizeof(double) > (std::size_t{8} << 20)) {
      std::vector<double>().swap(trig_);
      std::vector<double>().swap(end_heading_);
      std::vector<std::uint64_t>().swap(keys_);
      std::vector<std::size_t>().swap(slots_);
      std::vector<std::uint64_t>().swap(start_);
      groups_ = 0;
      options_ = 0;  // forces a full reset next time
    }
  }

  /// Drops every group (a new plan starts from scratch).
  void forget() { options_ = 0; }

  /// Group of the runs leaving heading `phi` (whose cos/sin are c0, s0); computes it if new.
  std::size_t get(double phi, double c0, double s0, TrigMemo& memo) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(phi);
    std::size_t h = slot_of(bits);
    while (keys_[h] != kEmpty) {
      if (keys_[h] == bits) return slots_[h];
      h = (h + 1) & mask_;
    }
    const std::size_t g = groups_++;
    keys_[h] = bits;
    slots_[h] = g;
    start_[g] = bits;
    const double dt = dt_;
    const int run_length = run_length_;
    for (std::size_t o = 0; o < options_; ++o) {
      double* t = trig_.data() + (g * options_ + o) * stride_;
      const double omega = omegas_[o];
      double c = c0;
      double s = s0;
      double heading = phi;
      t[0] = c;
      t[1] = s;
      for (int q = 0; q < run_length; ++q) {
        const double next = wrap_angle(heading + omega * dt);
        if (next != heading) memo.get(next, c, s);  // a zero turn keeps the heading: reuse cos/sin
        heading = next;
        t[2 * q + 2] = c;
        t[2 * q + 3] = s;
      }
      end_heading_[g * options_ + o] = heading;
    }
    return g;
  }

  /// cos, sin interleaved for substeps 0..run_length (the last pair is the end heading's).
  [[nodiscard]] const double* trig(std::size_t group, std::size_t option) const {
    return trig_.data() + (group * options_ + option) * stride_;
  }
  [[nodiscard]] double end_heading(std::size_t group, std::size_t option) const {
    return end_heading_[group * options_ + option];
  }

 private:
  [[nodiscard]] std::size_t slot_of(std::uint64_t bits) const {
    return static_cast<std::size_t>((bits * 0x9E3779B97F4A7C15ull) >> 40) & mask_;
  }
  void insert(std::uint64_t bits, std::size_t g) {
    std::size_t h = slot_of(bits);
    while (keys_[h] != kEmpty) h = (h + 1) & mask_;
    keys_[h] = bits;
    slots_[h] = g;
  }

  // No heading has these bits (a NaN pattern); headings are finite.
  static constexpr std::uint64_t kEmpty = ~0ull;
  std::size_t options_ = 0, stride_ = 0, mask_ = 0, groups_ = 0;
  int run_length_ = 0;
  double dt_ = 0.0;
  std::vector<double> omegas_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::size_t> slots_;
  std::vector<std::uint64_t> start_;  // start heading bits of each group
  std::vector<double> trig_;
  std::vector<double> end_heading_;
};

/// Per-thread scratch of the tree builder, reused between trees.
struct TreeScratch {
  TrigMemo memo;
  int plan_scope = 0;  ///< > 0 inside solve_eets: the trees of one plan share the memo
  HeadingRuns runs;
  std::vector<Sym2> info_stack;
  std::vector<std::uint32_t> near_stack;  // per level: targets whose distance can still matter
  std::vector<double> omegas, tx, ty, px, py;
};

TreeScratch& tree_scratch() {
  thread_local TreeScratch scratch;
  return scratch;
}

/// While alive, the trees built on this thread share the cos/sin memo and the heading runs
/// (one plan's robots); a new plan starts with both empty.
class PlanTrigScope {
 public:
  PlanTrigScope() {
    TreeScratch& s = tree_scratch();
    if (s.plan_scope++ == 0) {
      s.memo.new_generation();
      s.runs.forget();
    }
  }
  ~PlanTrigScope() { --tree_scratch().plan_scope; }
  PlanTrigScope(const PlanTrigScope&) = delete;
  PlanTrigScope& operator=(const PlanTrigScope&) = delete;
};

struct TreeBuilder {
  CandidateSet& out;
  TreeScratch& scratch;
  int run_length;
  double step;  // v * dt
  FieldOfView fov;
  double range, sigma, no_go_radius;
  std::size_t m;
  std::size_t next_leaf = 0;

  /// Targets whose squared distance can fall below `min_d2` during a run from (x, y).
  /// Exact: a skipped target j has every substep value (x_q - x_j)^2 + (y_q - y_j)^2, as
  /// computed, >= min_d2, so min(min_d2, value) == min_d2 and the clearance is unchanged.
  /// Proof sketch: one substep moves the computed position by at most
  /// step (1 + 5e-16)(1 + 1.2e-16) + 1.2e-16 (|x'| + |y'|) (rounding of step*cos and of the
  /// sum; |cos|, |sin| <= 1 with cos^2 + sin^2 <= 1 + 1e-15), so a run of L substeps moves it
  /// by at most `travel` below (coordinates limited to 1e12 steps, so |x'| <= |x| + 2 L step).
  /// The true distance at any substep is then >= d0 - travel, d0 >= sqrt(computed d0^2)
  /// (1 - 5e-16), and the computed square is >= (true distance)^2 (1 - 5.6e-16). The factors
  /// 1e-12 cover all of this, and the rounding of the test itself, a thousand times over.
  std::size_t near_targets(double x, double y, double min_d2, std::uint32_t* near) const {
    std::size_t count = 0;
    const double span = std::fabs(x) + std::fabs(y);
    const double L = static_cast<double>(run_length);
    const bool bounded = span <= 1e12 * step && min_d2 < std::numeric_limits<double>::infinity();
    const double travel = L * (step * (1.0 + 1e-12) + 4.6e-16 * (span + 2.0 * L * step));
    for (std::size_t j = 0; j < m; ++j) {
      if (bounded) {
        const double ex = x - scratch.tx[j];
        const double ey = y - scratch.ty[j];
        const double lb = std::sqrt(ex * ex + ey * ey) * (1.0 - 1e-12) - travel * (1.0 + 1e-12);
        if (lb > 0.0 && lb * lb * (1.0 - 1e-12) >= min_d2) continue;
      }
      near[count++] = static_cast<std::uint32_t>(j);
    }
    return count;
  }

  // (c0, s0) = cos/sin(phi) as libm computes them.
  void expand(int level, double x, double y, double phi, double c0, double s0, double min_d2,
              bool informative) {
    const std::size_t K = static_cast<std::size_t>(out.options);
    const double* tx = scratch.tx.data();
    const double* ty = scratch.ty.data();
    double* px = scratch.px.data();
    double* py = scratch.py.data();
    const std::size_t group = scratch.runs.get(phi, c0, s0, scratch.memo);
    const Sym2* parent_info = scratch.info_stack.data() + static_cast<std::size_t>(level) * m;
    Sym2* child_info = scratch.info_stack.data() + static_cast<std::size_t>(level + 1) * m;
    std::uint32_t* near = scratch.near_stack.data() + static_cast<std::size_t>(level) * m;
    const std::size_t near_count = near_targets(x, y, min_d2, near);
    for (std::size_t o = 0; o < K; ++o) {
      const double* trig = scratch.runs.trig(group, o);
      // SPEC §2 substeps, x += (v dt) cos(phi) with the old heading, as unicycle_substep.
      double cx = x;
      double cy = y;
      for (int q = 0; q < run_length; ++q) {
        cx = cx + step * trig[2 * q];
        cy = cy + step * trig[2 * q + 1];
        px[q] = cx;
        py[q] = cy;
      }
      // min is exact in any order: two accumulators for speed.
      double d2a = min_d2;
      double d2b = min_d2;
      for (std::size_t k = 0; k < near_count; ++k) {
        const double tjx = tx[near[k]];
        const double tjy = ty[near[k]];
        int q = 0;
        for (; q + 1 < run_length; q += 2) {
          const double ex0 = px[q] - tjx;
          const double ey0 = py[q] - tjy;
          const double ex1 = px[q + 1] - tjx;
          const double ey1 = py[q + 1] - tjy;
          d2a = std::min(d2a, ex0 * ex0 + ey0 * ey0);
          d2b = std::min(d2b, ex1 * ex1 + ey1 * ey1);
        }
        if (q < run_length) {
          const double ex = px[q] - tjx;
          const double ey = py[q] - tjy;
          d2a = std::min(d2a, ex * ex + ey * ey);
        }
      }
      const double d2 = std::min(d2a, d2b);
      const double cphi = scratch.runs.end_heading(group, o);
      const double ch = trig[2 * run_length];
      const double sh = trig[2 * run_length + 1];
      bool child_informative = informative;
      for (std::size_t j = 0; j < m; ++j) {
        child_info[j] = parent_info[j];
        if (accumulate_information_fast(cx, cy, cphi, ch, sh, tx[j], ty[j], fov, range, sigma,
                                        child_info[j])) {
          child_informative = true;
        }
      }
      if (level + 1 == out.depth) {
        const std::size_t leaf = next_leaf++;
        std::copy(child_info, child_info + m, out.information.begin() + static_cast<std::ptrdiff_t>(leaf * m));
        out.clearance[leaf] = std::sqrt(d2) - no_go_radius;
        out.informative[leaf] = child_informative ? 1 : 0;
      } else {
        expand(level + 1, cx, cy, cphi, ch, sh, d2, child_informative);
      }
    }
  }
};

/// build_candidates into `set`, reusing its storage.
void build_into(CandidateSet& set, const PlanningProblem& problem, std::size_t robot_index,
                int multiplier) {
  const PlanningRobot& robot = problem.robots.at(robot_index);
  set.options = problem.turn_rate_options;
  set.depth = problem.lookahead;
  set.multiplier = multiplier;
  set.targets = problem.targets.size();
  set.count = 1;
  std::size_t internal = 0;  // nodes with children: at most this many distinct start headings
  for (int l = 0; l < set.depth; ++l) {
    internal += set.count;
    set.count *= static_cast<std::size_t>(set.options);
  }
  set.information.resize(set.count * set.targets);
  set.clearance.resize(set.count);
  set.informative.resize(set.count);

  TreeScratch& scratch = tree_scratch();
  if (scratch.plan_scope == 0) scratch.memo.new_generation();
  const int run_length = problem.substeps * multiplier;
  const std::size_t m = set.targets;
  scratch.memo.reserve(internal * static_cast<std::size_t>(set.options) * static_cast<std::size_t>(run_length));
  scratch.info_stack.assign(static_cast<std::size_t>(set.depth + 1) * m, Sym2{});
  scratch.near_stack.resize(static_cast<std::size_t>(set.depth) * m);
  scratch.px.resize(static_cast<std::size_t>(run_length));
  scratch.py.resize(static_cast<std::size_t>(run_length));
  scratch.omegas.resize(static_cast<std::size_t>(set.options));
  for (int o = 0; o < set.options; ++o)
    scratch.omegas[static_cast<std::size_t>(o)] = turn_rate_option(o, set.options, robot.spec.max_turn_rate);
  scratch.tx.resize(m);
  scratch.ty.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    scratch.tx[j] = problem.targets[j].estimate.x();
    scratch.ty[j] = problem.targets[j].estimate.y();
  }
  const double dt = problem.step_duration / problem.substeps;
  scratch.runs.prepare(set.options, run_length, scratch.omegas.data(), dt, internal, scratch.plan_scope > 0);
  TreeBuilder b{set,
                scratch,
                run_length,
                robot.spec.speed * dt,
                FieldOfView(0.5 * robot.spec.sensor.fov),
                robot.spec.sensor.range,
                robot.spec.sensor.bearing_sigma,
                problem.no_go_radius,
                m};
  b.expand(0, robot.pose.x, robot.pose.y, robot.pose.phi, std::cos(robot.pose.phi),
           std::sin(robot.pose.phi), std::numeric_limits<double>::infinity(), false);
  scratch.runs.trim_storage();
}

/// allowed_sequences into `out` (which must not be `among`).
void allowed_into(const CandidateSet& set, const std::vector<std::uint32_t>* among,
                  std::vector<std::uint32_t>& out) {
  out.clear();
  const std::size_t pool_size = among ? among->size() : set.count;
  const auto pool = [&](std::size_t i) { return among ? (*among)[i] : static_cast<std::uint32_t>(i); };
  for (std::size_t i = 0; i < pool_size; ++i)
    if (set.clearance[pool(i)] >= 0.0) out.push_back(pool(i));
  if (!out.empty() || pool_size == 0) return;
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pool_size; ++i) best = std::max(best, set.clearance[pool(i)]);
  for (std::size_t i = 0; i < pool_size; ++i)
    if (set.clearance[pool(i)] == best) out.push_back(pool(i));
}

}  // namespace

CandidateSet build_candidates(const PlanningProblem& problem, std::size_t robot_index,
                              int multiplier) {
  CandidateSet set;
  build_into(set, problem, robot_index, multiplier);
  return set;
}

std::vector<std::uint32_t> allowed_sequences(const CandidateSet& set,
                                             const std::vector<std::uint32_t>* among) {
  std::vector<std::uint32_t> out;
  allowed_into(set, among, out);
  return out;
}

namespace {

constexpr int kDirections = 16;  // a power of two (directions are indexed modulo it)
static_assert((kDirections & (kDirections - 1)) == 0);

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
///
/// Exactness. A leaf (one allowed sequence per robot) has J = min_j s_j and tie-break sum
/// tb = s_1 + ... + s_m (target order), s_j = score(I_j), I_j = ((X_j + A_0j) + A_1j) + ...
/// exactly as evaluate_plan sums it. The ranking is decided by `better` alone; everything
/// else only skips leaves that provably lose against the best plan found so far (best J,
/// best tb), even on exact ties:
///  - a target no remaining robot sees ("none") gets only exact zeros added, so its s_j is
///    score(X_j) whatever the remaining robots do (x + 0.0 == x; score only reads values);
///  - a target exactly one remaining robot q sees ("single") has s_j = score(X_j + A_qj(a))
///    for q's choice a, also exact; these are computed once per X_j ("memo", keyed by the
///    bits of X_j) over all of q's candidates. If a target's best possible s_j is below the
///    best J, every leaf below loses (J <= s_j < best J); a candidate of q that puts one of
///    its single targets below the best J can never be part of a winner ("not viable");
///  - a target several remaining robots see ("multi") is bounded, for min_eig, by the
///    directional bound lambda_min(X + sum_r A_r) <= v'Xv + sum_r max_a v'A_r(a)v minus a
///    rounding margin, as before;
///  - when some none/single target's best possible score equals the best J, no leaf below
///    can have a larger J, so only the tie-break sum can make one win: if an upper bound of
///    tb (exact scores, best viable sums per robot, directional bounds) is below the best tb
///    by more than a rounding margin, every leaf below loses (min_eig only: the margin is
///    scaled for sums of lambda_min's, each at most the largest trace).
class JointSearch {
 public:
  struct RobotView {
    std::size_t count = 0;              ///< allowed sequences (ascending, lexicographic)
    const Sym2* information = nullptr;  ///< count * m: position a, target j at a * m + j
  };

  /// Runs the search; returns false if the deadline stopped it (best so far is kept).
  bool run(ObjectiveKind objective, const std::vector<Sym2>& prior, const std::vector<RobotView>& robots,
           const Deadline& deadline) {
    objective_ = objective;
    prior_ = &prior;
    robots_ = robots.data();
    deadline_ = &deadline;
    m_ = prior.size();
    n_ = robots.size();
    prepare();
    std::copy(prior.begin(), prior.end(), xs_.begin());
    current_.assign(n_, 0);
    best_.assign(n_, 0);
    complete_ = true;
    found_ = false;
    best_j_ = best_tb_ = 0.0;
    evaluations_ = nodes_ = 0;
    live_first_ = std::numeric_limits<std::size_t>::max();
    descend(0);
    return complete_;
  }

  [[nodiscard]] bool found() const { return found_; }
  [[nodiscard]] double best_objective() const { return best_j_; }
  [[nodiscard]] double best_tiebreak() const { return best_tb_; }
  /// Chosen position in robot r's allowed sequences.
  [[nodiscard]] std::size_t best_position(std::size_t r) const { return best_[r]; }
  [[nodiscard]] std::uint64_t evaluations() const { return evaluations_; }

  void trim_storage() {
    for (auto& o : direction_orders_) {
      trim(o.order);
      trim(o.key);
    }
    trim(suffix_);
    trim(order_);
    trim(key_);
    trim(memo_);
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
  struct Level {
    Range none, multi, groups;  // into none_, multi_, groups_
  };

  [[nodiscard]] bool sees(std::size_t r, std::size_t j) const { return sees_[r * m_ + j] != 0; }
  [[nodiscard]] const std::vector<Sym2>& prior() const { return *prior_; }
  [[nodiscard]] double* memo(std::size_t j) { return memo_.data() + memo_offset_[j]; }

  void prepare() {
    const Directions& dirs = directions();
    sees_.assign(n_ * m_, 0);
    last_.assign(m_, -1);
    use_bound_ = objective_ == ObjectiveKind::min_eig && n_ > 1;
    tb_rule_ = objective_ == ObjectiveKind::min_eig;
    // One pass per robot over its candidates: which targets it sees, its largest trace, the
    // visiting-order keys, and (min_eig, robots >= 1) max_a v_d' A_rj(a) v_d per direction.
    // suffix_[(L*m + j)*D + d] = sum over robots r >= L of those maxima (L >= 1).
    suffix_.assign((n_ + 1) * m_ * kDirections, 0.0);
    std::size_t total = 0;
    order_begin_.resize(n_ + 1);
    for (std::size_t r = 0; r < n_; ++r) {
      order_begin_[r] = total;
      total += robots_[r].count;
    }
    order_begin_[n_] = total;
    order_.resize(total);
    double scale = 1.0;
    for (std::size_t r = n_; r-- > 0;) {
      const RobotView& rc = robots_[r];
      const bool directional = use_bound_ && r >= 1;
      double* here = suffix_.data() + r * m_ * kDirections;  // maxima first, suffix sums below
      double max_trace = 0.0;
      for (std::size_t a = 0; a < rc.count; ++a) {
        for (std::size_t j = 0; j < m_; ++j) {
          const Sym2& s = rc.information[a * m_ + j];
          if (s.is_zero()) continue;  // sees nothing: adds 0 to every quadratic form
          sees_[r * m_ + j] = 1;
          max_trace = std::max(max_trace, s.xx + s.yy);
          if (directional) {
            double* best = here + j * kDirections;
            for (int d = 0; d < kDirections; ++d) best[d] = std::max(best[d], dirs.quad(d, s));
          }
        }
      }
      scale += max_trace;
      if (directional) {
        const double* next = suffix_.data() + (r + 1) * m_ * kDirections;
        for (std::size_t k = 0; k < m_ * kDirections; ++k) here[k] += next[k];
      }
      for (std::size_t j = 0; j < m_; ++j)
        if (sees(r, j) && last_[j] < 0) last_[j] = static_cast<int>(r);
      // Visit promising sequences first so that good plans are found early and bound well
      // (J with this robot alone). Not the last robot: its loop rejects against the best J
      // found anywhere, and alone (n = 1) the key would be the whole evaluation again.
      std::uint32_t* ord = order_.data() + order_begin_[r];
      std::iota(ord, ord + rc.count, 0u);
      if (r + 1 < n_) {
        key_.resize(rc.count);
        for (std::size_t a = 0; a < rc.count; ++a) {
          double h = std::numeric_limits<double>::infinity();
          for (std::size_t j = 0; j < m_; ++j)
            h = std::min(h, target_score(objective_, prior()[j] + rc.information[a * m_ + j]));
          key_[a] = h;
        }
        std::sort(ord, ord + rc.count, [&](std::uint32_t a, std::uint32_t b) {
          return key_[a] > key_[b] || (key_[a] == key_[b] && a < b);
        });
      }
    }
    for (const auto& p : prior()) scale += p.xx + p.yy;
    // Rounding in J and in the bound is a few ulps of the matrices' size; 1e-9 of it is a
    // margin millions of times larger, and still far below any difference that matters.
    margin_ = 1e-9 * scale;
    // The tie-break sum adds m such terms (each of size <= scale).
    tb_margin_ = static_cast<double>(m_) * margin_;

    // Target classes per level L >= 1 (robots L.. remaining).
    levels_.assign(n_ + 1, Level{});
    none_.clear();
    multi_.clear();
    groups_.clear();
    group_targets_.clear();
    seers_.resize(m_);
    for (std::size_t level = 1; level < n_; ++level) {
      Level& lv = levels_[level];
      for (std::size_t j = 0; j < m_; ++j) {
        seers_[j] = 0;
        for (std::size_t r = level; r < n_; ++r) seers_[j] += sees(r, j) ? 1u : 0u;
      }
      lv.none.begin = static_cast<std::uint32_t>(none_.size());
      lv.multi.begin = static_cast<std::uint32_t>(multi_.size());
      for (std::size_t j = 0; j < m_; ++j) {
        if (seers_[j] == 0) none_.push_back(static_cast<std::uint32_t>(j));
        if (seers_[j] > 1) multi_.push_back(static_cast<std::uint32_t>(j));
      }
      lv.none.end = static_cast<std::uint32_t>(none_.size());
      lv.multi.end = static_cast<std::uint32_t>(multi_.size());
      lv.groups.begin = static_cast<std::uint32_t>(groups_.size());
      for (std::size_t q = level; q < n_; ++q) {
        Group g;
        g.q = static_cast<std::uint32_t>(q);
        g.targets.begin = static_cast<std::uint32_t>(group_targets_.size());
        for (std::size_t j = 0; j < m_; ++j)
          if (seers_[j] == 1 && last_[j] == static_cast<int>(q)) group_targets_.push_back(static_cast<std::uint32_t>(j));
        g.targets.end = static_cast<std::uint32_t>(group_targets_.size());
        if (g.targets.end > g.targets.begin) groups_.push_back(g);
      }
      lv.groups.end = static_cast<std::uint32_t>(groups_.size());
    }

    xs_.assign(n_ * m_, Sym2{});
    memo_offset_.resize(m_);
    std::size_t memo_size = 0;
    for (std::size_t j = 0; j < m_; ++j) {
      memo_offset_[j] = memo_size;
      if (last_[j] >= 0) memo_size += robots_[static_cast<std::size_t>(last_[j])].count;
    }
    memo_.resize(memo_size);
    hint_.assign(m_, 0);
    direction_orders_.resize(m_ * kDirections);
    for (auto& o : direction_orders_) o.ready = false;
    memo_key_.assign(m_, Sym2{});
    memo_valid_.assign(m_, 0);
    memo_max_.assign(m_, 0.0);
    role_.assign(m_, kConst);
    s_const_.assign(m_, 0.0);
    s_live_.assign(m_, 0.0);
    maxv_.assign(m_, 0.0);
    memo_list_.reserve(m_);
    live_list_.reserve(m_);
    memo_ptrs_.reserve(m_);
  }

  /// The directional bound of target j at `level`: true as soon as one direction is below
  /// `threshold` (then min_d < threshold: the node can be pruned), else false with the
  /// minimum over the directions in `bound`. Starts at the direction that pruned last.
  [[nodiscard]] bool dir_bound_below(std::size_t level, std::size_t j, const Sym2& x, double threshold,
                                     double& bound) {
    const Directions& dirs = directions();
    const double* rest = suffix_.data() + (level * m_ + j) * kDirections;
    double ub = std::numeric_limits<double>::infinity();
    const int start = hint_[j];
    for (int k = 0; k < kDirections; ++k) {
      const int d = (start + k) & (kDirections - 1);
      const double v = dirs.quad(d, x) + rest[d];
      if (v < threshold) {
        hint_[j] = static_cast<std::uint8_t>(d);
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
    const RobotView& rc = robots_[static_cast<std::size_t>(last_[j])];
    double* out = memo(j);
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < rc.count; ++a) {
      out[a] = target_score(objective_, x + rc.information[a * m_ + j]);
      best = std::max(best, out[a]);
    }
    memo_key_[j] = x;
    memo_valid_[j] = 1;
    memo_max_[j] = best;
  }

  /// True when no leaf below the node (robots < level fixed, partial sums x) can beat the
  /// best plan found so far (see the class comment). Called only once a plan is found.
  [[nodiscard]] bool prunable(std::size_t level, const Sym2* x) {
    const Level& lv = levels_[level];
    const bool last_level = level + 1 == n_;
    double tb = 0.0;      // upper bound of the tie-break sum
    bool capped = false;  // no leaf below can have J > best J
    bool tb_ok = tb_rule_;
    for (std::uint32_t i = lv.none.begin; i < lv.none.end; ++i) {
      const std::uint32_t j = none_[i];
      const double s = target_score(objective_, x[j]);
      if (s < best_j_) return true;
      if (s <= best_j_) capped = true;
      tb += s;
    }
    for (std::uint32_t i = lv.multi.begin; i < lv.multi.end; ++i) {
      const std::uint32_t j = multi_[i];
      if (!use_bound_) {
        tb_ok = false;
        continue;
      }
      double d = 0.0;
      if (dir_bound_below(level, j, x[j], best_j_ - margin_, d)) return true;
      tb += d;
    }
    for (std::uint32_t gi = lv.groups.begin; gi < lv.groups.end; ++gi) {
      const Group& g = groups_[gi];
      if (last_level) {
        // The leaf loop does the exact work; here only what is known cheaply.
        for (std::uint32_t t = g.targets.begin; t < g.targets.end; ++t) {
          const std::uint32_t j = group_targets_[t];
          if (!memo_matches(j, x[j]) && !sees(level - 1, j)) compute_memo(j, x[j]);
          if (memo_matches(j, x[j])) {
            const double s = memo_max_[j];
            if (s < best_j_) return true;
            if (s <= best_j_) capped = true;
            tb += s;
          } else if (use_bound_) {
            double d = 0.0;
            if (dir_bound_below(level, j, x[j], best_j_ - margin_, d)) return true;
            tb += d;
          } else {
            tb_ok = false;
          }
        }
        continue;
      }
      for (std::uint32_t t = g.targets.begin; t < g.targets.end; ++t) {
        const std::uint32_t j = group_targets_[t];
        if (!memo_matches(j, x[j])) compute_memo(j, x[j]);
      }
      if (g.targets.end - g.targets.begin == 1) {
        const std::uint32_t j = group_targets_[g.targets.begin];
        const double s = memo_max_[j];
        if (s < best_j_) return true;
        if (s <= best_j_) capped = true;
        tb += s;
        continue;
      }
      // Several targets decided by robot q alone: its viable candidates and their best sum.
      const std::size_t count = robots_[g.q].count;
      double group_best = -std::numeric_limits<double>::infinity();
      for (std::uint32_t t = g.targets.begin; t < g.targets.end; ++t)
        maxv_[group_targets_[t]] = -std::numeric_limits<double>::infinity();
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
          maxv_[j] = std::max(maxv_[j], memo(j)[a]);
        }
      }
      if (!(group_best > -std::numeric_limits<double>::infinity())) return true;  // none viable
      for (std::uint32_t t = g.targets.begin; t < g.targets.end; ++t)
        if (maxv_[group_targets_[t]] <= best_j_) capped = true;
      tb += group_best;
    }
    return tb_ok && capped && tb < best_tb_ - tb_margin_;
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

  void descend(std::size_t level) {
    if (level + 1 == n_) {
      switch (objective_) {
        case ObjectiveKind::min_eig: leaf_level<ObjectiveKind::min_eig>(level); return;
        case ObjectiveKind::logdet: leaf_level<ObjectiveKind::logdet>(level); return;
        case ObjectiveKind::trace_cov: leaf_level<ObjectiveKind::trace_cov>(level); return;
      }
      return;
    }
    const RobotView& rc = robots_[level];
    const Sym2* x = xs_.data() + level * m_;
    Sym2* y = xs_.data() + (level + 1) * m_;
    const std::uint32_t* ord = order_.data() + order_begin_[level];
    for (std::size_t i = 0; i < rc.count; ++i) {
      const std::uint32_t a = ord[i];
      const Sym2* info = rc.information + a * m_;
      for (std::size_t j = 0; j < m_; ++j) y[j] = x[j] + info[j];
      if (found_) {
        if ((++nodes_ & 1023u) == 0 && deadline_->expired()) {
          complete_ = false;
          return;
        }
        if (prunable(level + 1, y)) continue;
      }
      current_[level] = a;
      descend(level + 1);
      if (!complete_) return;
    }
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
    const RobotView& rc = robots_[level];
    const Directions& dirs = directions();
    key_.resize(rc.count);
    for (std::size_t a = 0; a < rc.count; ++a) key_[a] = dirs.quad(static_cast<int>(d), rc.information[a * m_ + j]);
    o.order.resize(rc.count);
    std::iota(o.order.begin(), o.order.end(), 0u);
    std::sort(o.order.begin(), o.order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return key_[a] > key_[b] || (key_[a] == key_[b] && a < b);
    });
    o.key.resize(rc.count);
    for (std::size_t i = 0; i < rc.count; ++i) o.key[i] = key_[o.order[i]];
    o.ready = true;
    return o;
  }

  /// The last robot: every allowed sequence against the partial sums of the others.
  template <ObjectiveKind kKind>
  void leaf_level(std::size_t level) {
    const RobotView& rc = robots_[level];
    const Sym2* x = xs_.data() + level * m_;
    memo_list_.clear();
    live_list_.clear();
    memo_ptrs_.clear();
    for (std::size_t j = 0; j < m_; ++j) {
      const auto jj = static_cast<std::uint32_t>(j);
      if (last_[j] < static_cast<int>(level)) {
        // Only zeros are added: score(x + 0) == score(x).
        role_[j] = kConst;
        s_const_[j] = target_score(kKind, x[j]);
        if (found_ && s_const_[j] < best_j_) return;
        continue;
      }
      if (!memo_matches(j, x[j]) && (level == 0 || !sees(level - 1, j))) compute_memo(j, x[j]);
      if (memo_matches(j, x[j])) {
        role_[j] = kMemo;
        memo_list_.push_back(jj);
        memo_ptrs_.push_back(memo(j));
        if (found_ && memo_max_[j] < best_j_) return;
      } else {
        role_[j] = kLive;
        live_list_.push_back(jj);
      }
    }
    if (live_first_ < m_) {  // the target that rejected last is likely to reject again
      auto it = std::find(live_list_.begin(), live_list_.end(), static_cast<std::uint32_t>(live_first_));
      if (it != live_list_.end()) std::iter_swap(live_list_.begin(), it);
    }
    const std::size_t n_memo = memo_ptrs_.size();
    const std::size_t n_live = live_list_.size();
    const double* const* memo_ptrs = memo_ptrs_.data();
    std::uint32_t* live = live_list_.data();
    std::uint32_t jb = n_live > 0 ? live[0] : 0;  // first live target, held in registers
    Sym2 xb = n_live > 0 ? x[jb] : Sym2{};
    const std::uint32_t* ord = order_.data() + order_begin_[level];
    // With a plan found, visit the candidates by decreasing v'A(a)v for the direction v that
    // bounds the first live target best: once v'Xv + v'A(a)v < best J - margin, that target's
    // lambda_min(X + A(a)) <= v'(X + A(a))v is below the best J for this and every later
    // candidate (rounding far inside the margin), so all of them lose.
    const double* cut_key = nullptr;
    double cut_base = 0.0;
    if (found_ && use_bound_ && n_live > 0 && rc.count >= kSortedLeafMin) {
      const std::size_t d = best_direction(level, jb, xb);
      const DirectionOrder& o = direction_order(level, jb, d);
      ord = o.order.data();
      cut_key = o.key.data();
      cut_base = directions().quad(static_cast<int>(d), xb);
    }
    for (std::size_t i = 0; i < rc.count; ++i) {
      if (cut_key && cut_base + cut_key[i] < best_j_ - margin_) break;
      const std::uint32_t a = ord[i];
      if ((++evaluations_ & 1023u) == 0 && deadline_->expired()) {
        complete_ = false;
        return;
      }
      const Sym2* info = rc.information + a * m_;
      if (found_) {
        const double bj = best_j_;
        bool loses = false;
        for (std::size_t k = 0; k < n_memo; ++k) {
          if (memo_ptrs[k][a] < bj) {
            loses = true;
            break;
          }
        }
        if (loses) continue;
        if (n_live > 0) {
          const double s0 = target_score(kKind, xb + info[jb]);
          if (s0 < bj) continue;
          s_live_[jb] = s0;
          for (std::size_t k = 1; k < n_live; ++k) {
            const std::uint32_t j = live[k];
            const double s = target_score(kKind, x[j] + info[j]);
            s_live_[j] = s;
            if (s < bj) {
              loses = true;
              std::swap(live[0], live[k]);
              jb = live[0];
              xb = x[jb];
              live_first_ = jb;
              break;
            }
          }
          if (loses) continue;
        }
      } else {
        for (std::size_t k = 0; k < n_live; ++k) s_live_[live[k]] = target_score(kKind, x[live[k]] + info[live[k]]);
      }
      // J and the tie-break sum exactly as evaluate_plan: target order.
      double j_min = std::numeric_limits<double>::infinity();
      double tb = 0.0;
      for (std::size_t j = 0; j < m_; ++j) {
        const double s = role_[j] == kConst ? s_const_[j] : role_[j] == kMemo ? memo(j)[a] : s_live_[j];
        j_min = std::min(j_min, s);
        tb += s;
      }
      current_[level] = a;
      if (better(j_min, tb)) {
        found_ = true;
        best_j_ = j_min;
        best_tb_ = tb;
        best_ = current_;
      }
    }
  }

  ObjectiveKind objective_ = ObjectiveKind::min_eig;
  const std::vector<Sym2>* prior_ = nullptr;
  const RobotView* robots_ = nullptr;
  const Deadline* deadline_ = nullptr;
  std::size_t m_ = 0, n_ = 0;
  std::vector<std::uint8_t> sees_;
  std::vector<int> last_;  // last robot that sees target j, -1 if none
  std::vector<std::uint32_t> seers_;
  std::vector<Level> levels_;
  std::vector<std::uint32_t> none_, multi_, group_targets_;
  std::vector<Group> groups_;
  std::vector<double> suffix_;
  std::vector<std::uint32_t> order_;  // per robot, from order_begin_[r]
  std::vector<std::size_t> order_begin_;
  std::vector<double> key_;
  std::vector<Sym2> xs_;  // partial sums per level
  std::vector<double> memo_;  // per target, from memo_offset_[j]
  std::vector<std::size_t> memo_offset_;
  std::vector<Sym2> memo_key_;
  std::vector<std::uint8_t> memo_valid_;
  std::vector<double> memo_max_;
  std::vector<std::uint8_t> hint_;  // per target: the direction that pruned last
  std::vector<DirectionOrder> direction_orders_;  // per (target, direction), last robot
  std::vector<Role> role_;
  std::vector<double> s_const_, s_live_, maxv_;
  std::vector<std::uint32_t> memo_list_, live_list_;
  std::vector<const double*> memo_ptrs_;
  std::size_t live_first_ = std::numeric_limits<std::size_t>::max();
  double margin_ = 0.0, tb_margin_ = 0.0;
  bool use_bound_ = false, tb_rule_ = false;
  bool complete_ = true;
  bool found_ = false;
  double best_j_ = 0.0, best_tb_ = 0.0;
  std::vector<std::size_t> best_, current_;
  std::uint64_t evaluations_ = 0, nodes_ = 0;
};

/// Per-thread workspace of solve_eets, reused between plans.
struct EetsWorkspace {
  std::vector<CandidateSet> sets;
  std::vector<std::vector<std::uint32_t>> allowed;
  std::vector<std::vector<Sym2>> packed;
  std::vector<JointSearch::RobotView> views;
  std::vector<Sym2> prior;
  JointSearch search;
  void trim_storage() {
    for (auto& s : sets) {
      trim(s.information);
      trim(s.clearance);
      trim(s.informative);
    }
    for (auto& a : allowed) trim(a);
    for (auto& p : packed) trim(p);
    search.trim_storage();
  }
};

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
  const PlanTrigScope trig_scope;  // the robots of this plan share cos/sin by heading
  thread_local EetsWorkspace ws;
  ws.sets.resize(n);
  ws.allowed.resize(n);
  ws.packed.resize(n);
  ws.views.resize(n);
  auto& sets = ws.sets;
  auto& allowed = ws.allowed;
  for (std::size_t r = 0; r < n; ++r) {
    build_into(sets[r], problem, r, 1);
    allowed_into(sets[r], nullptr, allowed[r]);
    JointSearch::RobotView& v = ws.views[r];
    v.count = allowed[r].size();
    if (v.count == sets[r].count) {  // every sequence allowed: positions are sequences
      v.information = sets[r].information.data();
    } else {
      std::vector<Sym2>& p = ws.packed[r];
      p.resize(v.count * m);
      for (std::size_t a = 0; a < v.count; ++a)
        std::copy_n(sets[r].information.begin() + static_cast<std::ptrdiff_t>(allowed[r][a] * m), m,
                    p.begin() + static_cast<std::ptrdiff_t>(a * m));
      v.information = p.data();
    }
  }
  ws.prior.resize(m);
  for (std::size_t j = 0; j < m; ++j) ws.prior[j] = Sym2::from(problem.targets[j].information);
  const std::vector<Sym2>& prior = ws.prior;

  JointSearch& search = ws.search;
  const bool complete = search.run(problem.objective, prior, ws.views, deadline);
  result.evaluations = search.evaluations();
  result.objective = search.best_objective();
  result.tiebreak = search.best_tiebreak();
  std::vector<std::uint32_t> chosen(n);
  result.robots.reserve(n);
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
  ws.trim_storage();

  result.status = complete ? PlanStatus::optimal : PlanStatus::deadline_reached;
  result.message = complete ? "exact optimum over " + std::to_string(problem.turn_rate_options) +
                                  "^" + std::to_string(problem.lookahead * static_cast<int>(n)) +
                                  " plans"
                            : "deadline reached: best plan found so far";
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace vantage::detail
