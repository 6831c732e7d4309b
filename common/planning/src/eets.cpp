// Exhaustive Expansion Tree Search (docs/model.md §6, paper §V.A), exact: each robot's
// candidate tree (candidate_tree.hpp), the joint branch and bound over the robots'
// allowed sequences (joint_search.hpp), then the zero-information rule per robot
// (zero_information.hpp). Ties are decided by explicit comparison (J, then the
// tie-break sum, then lexicographic option indices), and every value that reaches the
// result is computed by the same operations in the same order as the reference
// (evaluate_plan), so the plans are bit-identical to a naive search.
#include "eets.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "candidate_tree.hpp"
#include "joint_search.hpp"
#include "vantage/model/motion.hpp"
#include "workspace.hpp"
#include "zero_information.hpp"

namespace vantage::detail {

namespace {

/// Per-thread workspace of solve_eets, reused between plans.
struct EetsWorkspace {
  std::vector<CandidateSet> sets;                   // per robot, normal horizon
  std::vector<std::vector<std::uint32_t>> allowed;  // per robot, ascending
  std::vector<std::vector<Sym2>> packed;            // per robot: the allowed sequences' information
  std::vector<RobotCandidates> candidates;          // per robot, what the search reads
  std::vector<Sym2> prior;
  void trim_storage() {
    for (auto& s : sets) {
      release_if_large(s.information);
      release_if_large(s.clearance);
      release_if_large(s.informative);
    }
    for (auto& a : allowed) release_if_large(a);
    for (auto& p : packed) release_if_large(p);
  }
};

/// The nearest of the robot's turn-rate options to `omega` (the lower one on a tie).
int nearest_option(double omega, int turn_rate_options, double max_turn_rate) {
  int best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int o = 0; o < turn_rate_options; ++o) {
    const double distance =
        std::fabs(turn_rate_option(o, turn_rate_options, max_turn_rate) - omega);
    if (distance < best_distance) {
      best = o;
      best_distance = distance;
    }
  }
  return best;
}

/// Each robot's position of the warm start in its allowed sequences (turn rates rounded to
/// the nearest options: a refined plan is continuous), or empty when the problem has none or
/// some robot's warm sequence is not allowed (no-go rule): then the search starts cold.
std::vector<std::size_t> warm_start_positions(
    const PlanningProblem& problem, const std::vector<std::vector<std::uint32_t>>& allowed) {
  if (problem.warm_start.empty()) return {};
  std::vector<std::size_t> positions;
  for (std::size_t r = 0; r < problem.robots.size(); ++r) {
    std::uint32_t sequence = 0;  // lexicographic index (candidate_tree.hpp)
    for (const double omega : problem.warm_start[r].controls)
      sequence = sequence * static_cast<std::uint32_t>(problem.turn_rate_options) +
                 static_cast<std::uint32_t>(nearest_option(omega, problem.turn_rate_options,
                                                           problem.robots[r].spec.max_turn_rate));
    const auto it = std::lower_bound(allowed[r].begin(), allowed[r].end(), sequence);
    if (it == allowed[r].end() || *it != sequence) return {};
    positions.push_back(static_cast<std::size_t>(it - allowed[r].begin()));
  }
  return positions;
}

std::string stopped_message(SearchStop why, const PlanResult& result) {
  return std::string(why == SearchStop::node_budget ? "node budget" : "deadline") +
         " reached: best plan found so far; the optimum is at most " +
         std::to_string(result.bound) + " (gap " + std::to_string(result.gap()) + ")";
}

}  // namespace

PlanResult solve_eets(const PlanningProblem& problem, const Deadline& deadline,
                      const PlanningOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  if (const Status why = problem.validate(); !why.ok())
    return invalid_problem_result(why.message());
  PlanResult result;
  const std::size_t n = problem.robots.size();
  const std::size_t m = problem.targets.size();
  const PlanCacheScope cache_scope;  // the robots of this plan share cos/sin by heading
  thread_local EetsWorkspace workspace;
  workspace.sets.resize(n);
  workspace.allowed.resize(n);
  workspace.packed.resize(n);
  workspace.candidates.resize(n);
  auto& sets = workspace.sets;
  auto& allowed = workspace.allowed;
  for (std::size_t r = 0; r < n; ++r) {
    build_candidates_into(sets[r], problem, r, 1);
    allowed_sequences_into(sets[r], nullptr, allowed[r]);
    RobotCandidates& view = workspace.candidates[r];
    view.count = allowed[r].size();
    if (view.count == sets[r].count) {  // every sequence allowed: positions are sequences
      view.information = sets[r].information.data();
    } else {
      std::vector<Sym2>& packed = workspace.packed[r];
      packed.resize(view.count * m);
      for (std::size_t a = 0; a < view.count; ++a)
        std::copy_n(sets[r].information.begin() + static_cast<std::ptrdiff_t>(allowed[r][a] * m), m,
                    packed.begin() + static_cast<std::ptrdiff_t>(a * m));
      view.information = packed.data();
    }
  }
  workspace.prior.resize(m);
  for (std::size_t j = 0; j < m; ++j)
    workspace.prior[j] = Sym2::from(problem.targets[j].information);
  const std::vector<Sym2>& prior = workspace.prior;

  JointSearchControl control;
  control.deadline = &deadline;
  control.node_budget = options.node_budget;
  control.threads = options.threads;
  control.work_before_threads = options.work_before_threads;
  control.warm_start = warm_start_positions(problem, allowed);
  const JointSearchResult search =
      joint_search(problem.objective, prior, workspace.candidates, control);
  const bool complete = search.complete;
  result.evaluations = search.evaluations;
  result.objective = search.objective;
  result.tiebreak = search.tiebreak;
  std::vector<std::uint32_t> chosen(n);
  result.robots.reserve(n);
  for (std::size_t r = 0; r < n; ++r) {
    chosen[r] = allowed[r][search.positions[r]];
    result.robots.push_back(plan_of(sets[r], chosen[r], problem.robots[r].spec.max_turn_rate));
  }
  if (complete) apply_zero_information_rule(problem, sets, allowed, chosen, prior, result);
  workspace.trim_storage();

  // The zero-information rule keeps the normal-horizon J bit for bit (docs/model.md §6).
  result.bound = complete ? result.objective : search.bound;
  result.status = complete ? PlanStatus::optimal : PlanStatus::stopped;
  result.message = complete
                       ? "exact optimum over " + std::to_string(problem.turn_rate_options) + "^" +
                             std::to_string(problem.lookahead * static_cast<int>(n)) + " plans"
                       : stopped_message(search.stopped_by, result);
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace vantage::detail
