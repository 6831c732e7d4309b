// Candidate trees (docs/model.md §6): each robot's turn-rate sequences simulated once, with
// prefix sharing, shared heading runs, a cache of cos/sin by heading bits, the exact fast
// field-of-view test (fast_visibility.hpp) and the skipping of targets that cannot
// come closer than the clearance so far. See candidate_tree.hpp.
//
// Every value that reaches a candidate (positions, information, clearance) is computed by
// the same operations in the same order as the reference (simulate_sequence with the
// motion and sensor definitions), so the candidates are bit-identical to it.
#include "candidate_tree.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "fast_visibility.hpp"
#include "vantage/model/angles.hpp"
#include "vantage/model/motion.hpp"
#include "workspace.hpp"

namespace vantage::detail {

int CandidateSet::option(std::size_t sequence, int step) const {
  std::size_t div = 1;
  for (int l = step + 1; l < depth; ++l) div *= static_cast<std::size_t>(turn_rate_options);
  return static_cast<int>((sequence / div) % static_cast<std::size_t>(turn_rate_options));
}

namespace {

/// cos/sin of headings, keyed by the heading's bits: runs from different start headings (and
/// the trees of robots with the same start heading and turn rates) often pass through
/// bit-identical headings. A pure function of the bits, so any hit is exact. Entries carry a
/// generation; a new generation (a new plan) starts empty without clearing.
class HeadingTrigCache {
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
  /// (c, s) = cos/sin(heading), from the cache or computed (and stored).
  void lookup(double heading, double& c, double& s) {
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

/// The runs of substeps that leave one start heading, one per turn rate: the cos/sin of every
/// substep's heading and of the end heading, and the end heading. A run depends only on the
/// start heading (bits) and the turn rate, so nodes with equal headings share their runs (a
/// zero turn keeps the heading bit for bit, so e.g. "turn, straight" and "straight, turn"
/// reach the same heading).
class HeadingRuns {
 public:
  /// Prepares for a tree with these run parameters and at most `max_new_groups` new groups.
  /// With `keep` (the trees of one plan), the groups of earlier trees are kept when the
  /// parameters are bit-identical: a group depends on nothing else.
  void prepare(int turn_rate_options, int run_length, const double* controls, double dt,
               std::size_t max_new_groups, bool keep) {
    const bool same =
        keep && turn_rate_options_ == static_cast<std::size_t>(turn_rate_options) &&
        run_length_ == run_length &&
        std::bit_cast<std::uint64_t>(dt_) == std::bit_cast<std::uint64_t>(dt) &&
        std::equal(controls, controls + turn_rate_options, turn_rates_.begin(), turn_rates_.end(),
                   [](double a, double b) {
                     return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
                   });
    if (!same) {
      turn_rate_options_ = static_cast<std::size_t>(turn_rate_options);
      run_length_ = run_length;
      dt_ = dt;
      turn_rates_.assign(controls, controls + turn_rate_options);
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
    grow_to(trig_, capacity * turn_rate_options_ * stride_);
    grow_to(end_heading_, capacity * turn_rate_options_);
    grow_to(start_, capacity);
  }
  void trim_storage() {
    if (trig_.capacity() * sizeof(double) > (std::size_t{8} << 20)) {
      std::vector<double>().swap(trig_);
      std::vector<double>().swap(end_heading_);
      std::vector<std::uint64_t>().swap(keys_);
      std::vector<std::size_t>().swap(slots_);
      std::vector<std::uint64_t>().swap(start_);
      groups_ = 0;
      turn_rate_options_ = 0;  // forces a full reset next time
    }
  }

  /// Drops every group (a new plan starts from scratch).
  void forget() { turn_rate_options_ = 0; }

  /// Group of the runs leaving heading `phi` (whose cos/sin are c0, s0); computes it if new.
  std::size_t group_of(double phi, double c0, double s0, HeadingTrigCache& trig_cache) {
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
    for (std::size_t o = 0; o < turn_rate_options_; ++o) {
      double* t = trig_.data() + (g * turn_rate_options_ + o) * stride_;
      const double omega = turn_rates_[o];
      double c = c0;
      double s = s0;
      double heading = phi;
      t[0] = c;
      t[1] = s;
      for (int q = 0; q < run_length; ++q) {
        const double next = unicycle_heading(heading, omega, dt);
        if (next != heading)
          trig_cache.lookup(next, c, s);  // a zero turn keeps the heading: reuse cos/sin
        heading = next;
        t[2 * q + 2] = c;
        t[2 * q + 3] = s;
      }
      end_heading_[g * turn_rate_options_ + o] = heading;
    }
    return g;
  }

  /// cos, sin interleaved for substeps 0..run_length (the last pair is the end heading's).
  [[nodiscard]] const double* trig(std::size_t group, std::size_t turn_rate) const {
    return trig_.data() + (group * turn_rate_options_ + turn_rate) * stride_;
  }
  [[nodiscard]] double end_heading(std::size_t group, std::size_t turn_rate) const {
    return end_heading_[group * turn_rate_options_ + turn_rate];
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
  std::size_t turn_rate_options_ = 0, stride_ = 0, mask_ = 0, groups_ = 0;
  int run_length_ = 0;
  double dt_ = 0.0;
  std::vector<double> turn_rates_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::size_t> slots_;
  std::vector<std::uint64_t> start_;  // start heading bits of each group
  std::vector<double> trig_;
  std::vector<double> end_heading_;
};

/// Per-thread scratch of the tree builder, reused between trees.
struct TreeScratch {
  HeadingTrigCache trig_cache;
  int plan_depth = 0;  ///< > 0 inside a PlanCacheScope: the trees of one plan share the caches
  HeadingRuns runs;
  std::vector<Sym2> info_stack;  // per level: the information of the node's path, per target
  std::vector<std::uint32_t> near_stack;   // per level: targets whose distance can still matter
  std::vector<double> controls;            // the turn rates, per option
  std::vector<double> target_x, target_y;  // the target estimates
  std::vector<double> path_x, path_y;      // the positions of one run, per substep
};

TreeScratch& tree_scratch() {
  thread_local TreeScratch scratch;
  return scratch;
}

/// Builds one robot's tree depth first into `set`: a node is a prefix of sequences, its
/// children are the turn-rate options of the next prediction step.
struct CandidateTreeBuilder {
  CandidateSet& set;
  TreeScratch& scratch;
  int run_length;      // substeps per prediction step: Delta * c
  double step_length;  // v dt
  FieldOfView fov;
  double range, sigma, no_go_radius;
  std::size_t m;  // targets
  std::size_t next_leaf = 0;

  /// Targets whose squared distance can fall below `min_d2` during a run from (x, y).
  /// Exact: a skipped target j has every substep value (x_q - x_j)^2 + (y_q - y_j)^2, as
  /// computed, >= min_d2, so min(min_d2, value) == min_d2 and the clearance is unchanged.
  /// Proof sketch (step = step_length): one substep moves the computed position by at most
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
    const bool bounded =
        span <= 1e12 * step_length && min_d2 < std::numeric_limits<double>::infinity();
    const double travel =
        L * (step_length * (1.0 + 1e-12) + 4.6e-16 * (span + 2.0 * L * step_length));
    for (std::size_t j = 0; j < m; ++j) {
      if (bounded) {
        const double ex = x - scratch.target_x[j];
        const double ey = y - scratch.target_y[j];
        const double lb = std::sqrt(ex * ex + ey * ey) * (1.0 - 1e-12) - travel * (1.0 + 1e-12);
        if (lb > 0.0 && lb * lb * (1.0 - 1e-12) >= min_d2) continue;
      }
      near[count++] = static_cast<std::uint32_t>(j);
    }
    return count;
  }

  /// Expands the node at depth `level` at (x, y, phi): (c0, s0) = cos/sin(phi) as libm
  /// computes them, `min_d2` the smallest squared target distance on the path so far.
  void expand(int level, double x, double y, double phi, double c0, double s0, double min_d2,
              bool informative) {
    const auto turn_rate_options = static_cast<std::size_t>(set.turn_rate_options);
    const double* tx = scratch.target_x.data();
    const double* ty = scratch.target_y.data();
    double* px = scratch.path_x.data();
    double* py = scratch.path_y.data();
    const std::size_t group = scratch.runs.group_of(phi, c0, s0, scratch.trig_cache);
    const Sym2* parent_info = scratch.info_stack.data() + static_cast<std::size_t>(level) * m;
    Sym2* child_info = scratch.info_stack.data() + static_cast<std::size_t>(level + 1) * m;
    std::uint32_t* near = scratch.near_stack.data() + static_cast<std::size_t>(level) * m;
    const std::size_t near_count = near_targets(x, y, min_d2, near);
    for (std::size_t o = 0; o < turn_rate_options; ++o) {
      const double* trig = scratch.runs.trig(group, o);
      // The unicycle's substeps with the old heading's cos/sin from the heading run.
      double cx = x;
      double cy = y;
      for (int q = 0; q < run_length; ++q) {
        unicycle_advance(cx, cy, step_length, trig[2 * q], trig[2 * q + 1]);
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
      if (level + 1 == set.depth) {
        const std::size_t leaf = next_leaf++;
        std::copy(child_info, child_info + m,
                  set.information.begin() + static_cast<std::ptrdiff_t>(leaf * m));
        set.clearance[leaf] = std::sqrt(d2) - no_go_radius;
        set.informative[leaf] = child_informative ? 1 : 0;
      } else {
        expand(level + 1, cx, cy, cphi, ch, sh, d2, child_informative);
      }
    }
  }
};

}  // namespace

PlanCacheScope::PlanCacheScope() {
  TreeScratch& s = tree_scratch();
  if (s.plan_depth++ == 0) {
    s.trig_cache.new_generation();
    s.runs.forget();
  }
}

PlanCacheScope::~PlanCacheScope() { --tree_scratch().plan_depth; }

void build_candidates_into(CandidateSet& set, const PlanningProblem& problem,
                           std::size_t robot_index, int multiplier) {
  const PlanningRobot& robot = problem.robots.at(robot_index);
  set.turn_rate_options = problem.turn_rate_options;
  set.depth = problem.lookahead;
  set.multiplier = multiplier;
  set.targets = problem.targets.size();
  set.count = 1;
  std::size_t internal = 0;  // nodes with children: at most this many distinct start headings
  for (int l = 0; l < set.depth; ++l) {
    internal += set.count;
    set.count *= static_cast<std::size_t>(set.turn_rate_options);
  }
  set.information.resize(set.count * set.targets);
  set.clearance.resize(set.count);
  set.informative.resize(set.count);

  TreeScratch& scratch = tree_scratch();
  if (scratch.plan_depth == 0) scratch.trig_cache.new_generation();
  const int run_length = problem.substeps * multiplier;
  const std::size_t m = set.targets;
  const auto turn_rate_options = static_cast<std::size_t>(set.turn_rate_options);
  scratch.trig_cache.reserve(internal * turn_rate_options * static_cast<std::size_t>(run_length));
  scratch.info_stack.assign(static_cast<std::size_t>(set.depth + 1) * m, Sym2{});
  scratch.near_stack.resize(static_cast<std::size_t>(set.depth) * m);
  scratch.path_x.resize(static_cast<std::size_t>(run_length));
  scratch.path_y.resize(static_cast<std::size_t>(run_length));
  scratch.controls.resize(turn_rate_options);
  for (int o = 0; o < set.turn_rate_options; ++o)
    scratch.controls[static_cast<std::size_t>(o)] =
        turn_rate_option(o, set.turn_rate_options, robot.spec.max_turn_rate);
  scratch.target_x.resize(m);
  scratch.target_y.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    scratch.target_x[j] = problem.targets[j].estimate.x();
    scratch.target_y[j] = problem.targets[j].estimate.y();
  }
  const double dt = problem.step_duration / problem.substeps;
  scratch.runs.prepare(set.turn_rate_options, run_length, scratch.controls.data(), dt, internal,
                       scratch.plan_depth > 0);
  CandidateTreeBuilder builder{set,
                               scratch,
                               run_length,
                               robot.spec.speed * dt,
                               FieldOfView(0.5 * robot.spec.sensor.fov),
                               robot.spec.sensor.range,
                               robot.spec.sensor.bearing_sigma,
                               problem.no_go_radius,
                               m};
  builder.expand(0, robot.pose.x, robot.pose.y, robot.pose.phi, std::cos(robot.pose.phi),
                 std::sin(robot.pose.phi), std::numeric_limits<double>::infinity(), false);
  scratch.runs.trim_storage();
}

void allowed_sequences_into(const CandidateSet& set, const std::vector<std::uint32_t>* among,
                            std::vector<std::uint32_t>& out) {
  out.clear();
  const std::size_t pool_size = among ? among->size() : set.count;
  const auto pool = [&](std::size_t i) {
    return among ? (*among)[i] : static_cast<std::uint32_t>(i);
  };
  for (std::size_t i = 0; i < pool_size; ++i)
    if (set.clearance[pool(i)] >= 0.0) out.push_back(pool(i));
  if (!out.empty() || pool_size == 0) return;
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pool_size; ++i) best = std::max(best, set.clearance[pool(i)]);
  for (std::size_t i = 0; i < pool_size; ++i)
    if (set.clearance[pool(i)] == best) out.push_back(pool(i));
}

CandidateSet build_candidates(const PlanningProblem& problem, std::size_t robot_index,
                              int multiplier) {
  CandidateSet set;
  build_candidates_into(set, problem, robot_index, multiplier);
  return set;
}

std::vector<std::uint32_t> allowed_sequences(const CandidateSet& set,
                                             const std::vector<std::uint32_t>* among) {
  std::vector<std::uint32_t> out;
  allowed_sequences_into(set, among, out);
  return out;
}

RobotPlan plan_of(const CandidateSet& set, std::uint32_t sequence, double max_turn_rate) {
  RobotPlan p;
  p.step_multiplier = set.multiplier;
  for (int l = 0; l < set.depth; ++l) {
    const int o = set.option(sequence, l);
    p.option_indices.push_back(o);
    p.controls.push_back(turn_rate_option(o, set.turn_rate_options, max_turn_rate));
  }
  return p;
}

}  // namespace vantage::detail
