// The zero-information rule of EETS (docs/model.md §6, paper eq. 17): see
// zero_information.hpp.
#include "zero_information.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "vantage/model/motion.hpp"
#include "vantage/model/objective.hpp"
#include "vantage/model/sensor.hpp"

namespace vantage::detail {

namespace {

/// The sequence that holds option `option` for all `lookahead` steps.
std::uint32_t held_sequence(int option, int lookahead, int turn_rate_options) {
  std::uint32_t sequence = 0;
  for (int l = 0; l < lookahead; ++l)
    sequence = sequence * static_cast<std::uint32_t>(turn_rate_options) +
               static_cast<std::uint32_t>(option);
  return sequence;
}

/// Turn towards the nearest target estimate: the option minimising |bearing| after one
/// step, held over the horizon (the last resort of the rule).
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
  const int turn_rate_options = problem.turn_rate_options;
  int best_option = -1;
  double best_abs = std::numeric_limits<double>::infinity();
  for (int o = 0; o < turn_rate_options; ++o) {
    // The held sequence (o, o, ..., o) must itself be allowed (no-go zones).
    const std::uint32_t held = held_sequence(o, problem.lookahead, turn_rate_options);
    if (!std::binary_search(allowed.begin(), allowed.end(), held)) continue;
    const double omega = turn_rate_option(o, turn_rate_options, robot.spec.max_turn_rate);
    const Pose next =
        propagate_unicycle(robot.spec, robot.pose, omega, problem.step_duration, problem.substeps);
    const double b = std::fabs(bearing(next, problem.targets[nearest].estimate));
    if (b < best_abs) {
      best_abs = b;
      best_option = o;
    }
  }
  if (best_option < 0) return std::nullopt;
  RobotPlan p = plan_of(normal, held_sequence(best_option, problem.lookahead, turn_rate_options),
                        robot.spec.max_turn_rate);
  p.turned_to_nearest = true;
  return p;
}

}  // namespace

void apply_zero_information_rule(const PlanningProblem& problem,
                                 const std::vector<CandidateSet>& sets,
                                 const std::vector<std::vector<std::uint32_t>>& allowed,
                                 const std::vector<std::uint32_t>& chosen,
                                 const std::vector<Sym2>& prior, PlanResult& result) {
  const std::size_t n = problem.robots.size();
  const std::size_t m = problem.targets.size();
  for (std::size_t r = 0; r < n; ++r) {
    const bool silent = std::none_of(allowed[r].begin(), allowed[r].end(),
                                     [&](std::uint32_t s) { return sets[r].informative[s] != 0; });
    if (!silent) continue;
    bool resolved = false;
    for (int c = 2; c <= problem.max_step_multiplier && !resolved; ++c) {
      CandidateSet longer = build_candidates(problem, r, c);
      std::vector<std::uint32_t> pool = allowed_sequences(longer, &allowed[r]);
      if (std::none_of(pool.begin(), pool.end(),
                       [&](std::uint32_t s) { return longer.informative[s] != 0; }))
        continue;
      // Others fixed: X_j = I_j + sum over the other robots in robot order, r's slot varies.
      std::vector<Sym2> before = prior;  // robots < r
      for (std::size_t q = 0; q < r; ++q)
        for (std::size_t j = 0; j < m; ++j) before[j] += sets[q].information[chosen[q] * m + j];
      // Ranking: J, then the tie-break sum, then (an addition to docs/model.md §6, which is
      // silent here) the trace of the information this robot gains, then lexicographic
      // order. A single bearing often leaves lambda_min unchanged (an isotropic prior, say),
      // and without the trace the rule would pick the lexicographically first sequence and
      // steer away from the information it just found.
      double best_j = 0.0, best_tiebreak = 0.0, best_gain = 0.0;
      std::uint32_t best_sequence = 0;
      bool found = false;
      for (std::uint32_t s : pool) {
        ++result.evaluations;
        double j_min = std::numeric_limits<double>::infinity();
        double tiebreak = 0.0;
        double gain = 0.0;
        for (std::size_t j = 0; j < m; ++j) {
          const Sym2& own = longer.information[s * m + j];
          gain += own.xx + own.yy;
          Sym2 y = before[j] + own;
          for (std::size_t q = r + 1; q < n; ++q) y += sets[q].information[chosen[q] * m + j];
          const double score = target_score(problem.objective, y);
          j_min = std::min(j_min, score);
          tiebreak += score;
        }
        const bool better = !found || j_min > best_j ||
                            (j_min == best_j && tiebreak > best_tiebreak) ||
                            (j_min == best_j && tiebreak == best_tiebreak && gain > best_gain);
        if (better) {  // pool is ascending, so equal candidates keep the lexicographic first
          found = true;
          best_j = j_min;
          best_tiebreak = tiebreak;
          best_gain = gain;
          best_sequence = s;
        }
      }
      result.robots[r] = plan_of(longer, best_sequence, problem.robots[r].spec.max_turn_rate);
      resolved = true;
    }
    if (!resolved) {
      if (auto turned = turn_to_nearest(problem, r, sets[r], allowed[r]))
        result.robots[r] = *turned;
    }
  }
}

}  // namespace vantage::detail
