#pragma once
// What every planner takes and returns: the deadline it must respect and its result (Ceres
// style: a documented status plus a human-readable message). Split from planner.hpp so that
// the planners' internals (detail/) need not include the interface they implement.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/planning/problem.hpp"

namespace vantage {

/// A point in time after which a planner must return its best plan so far. Passed in, not
/// configured, so the caller (a real-time agent, a benchmark, a test) decides.
class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  static Deadline none() { return Deadline(Clock::time_point::max()); }
  static Deadline in(std::chrono::nanoseconds budget) { return Deadline(Clock::now() + budget); }
  explicit Deadline(Clock::time_point at) : at_(at) {}
  [[nodiscard]] bool unlimited() const { return at_ == Clock::time_point::max(); }
  [[nodiscard]] bool expired() const { return !unlimited() && Clock::now() >= at_; }
  [[nodiscard]] double seconds_left() const {
    if (unlimited()) return 1e300;
    return std::chrono::duration<double>(at_ - Clock::now()).count();
  }

 private:
  Clock::time_point at_;
};

/// How a planner may use the machine and how much it may search, beyond the deadline given
/// to each plan() (docs/model.md §6).
struct PlanningOptions {
  static constexpr int kMaxThreads = 256;
  /// Threads of the centralised exact search: the same plan bit for bit whatever the count
  /// (only `evaluations` and the time differ).
  int threads = 1;
  /// Nodes and leaves the exact search visits at most per plan (0: no budget). A search it
  /// stops returns its best plan so far (status stopped) with a proven bound; with one
  /// thread the stop is deterministic (the same plan on every machine).
  std::uint64_t node_budget = 0;
  /// With threads > 1: nodes and leaves searched on one thread before the others start.
  /// Small searches end within it, where starting threads would cost more than they save;
  /// the result is the same either way (tests set 0 to run every search in parallel).
  std::uint64_t work_before_threads = std::uint64_t{1} << 14;
  /// Success when usable, else an invalid_input Status naming the broken constraint (e.g.
  /// "threads must be 1..256, got 0").
  [[nodiscard]] Status validate() const;
};

enum class PlanStatus {
  optimal,          ///< exact optimum of the discrete problem (EETS)
  refined,          ///< EETS + SQP: the continuous refinement improved on the EETS plan
  seed_kept,        ///< EETS + SQP: refinement was not better or not feasible; EETS plan kept
  stopped,          ///< a deadline or the node budget stopped the search: best plan so far,
                    ///< not proven optimal; `bound` says how far from it it may be
  invalid_problem,  ///< the problem failed validate(); `robots` is empty
};
[[nodiscard]] const char* to_string(PlanStatus status);

/// A robot's plan (controls, step multiplier) with how the planner found it.
struct RobotPlan : TurnRatePlan {
  std::vector<int> option_indices;  ///< EETS option per step (-1 after continuous refinement)
  bool turned_to_nearest = false;   ///< no c gave information: turn towards nearest target
};

struct PlanResult {
  PlanStatus status = PlanStatus::invalid_problem;
  std::string message;
  std::vector<RobotPlan> robots;  ///< problem order
  double objective = 0.0;         ///< J of the returned plan (normal horizon, all robots)
  double tiebreak = 0.0;          ///< sum_j score
  /// A proven upper bound on the optimal J of the discrete problem (every robot's allowed
  /// option sequences, docs/model.md §6): equal to `objective` when the status is optimal,
  /// never below it. +infinity when no bound is known (decentralised plans of several robots:
  /// no joint search was made).
  double bound = 0.0;
  std::uint64_t evaluations = 0;  ///< leaf plans whose objective was computed
  double seconds = 0.0;           ///< wall time of plan()
  [[nodiscard]] bool ok() const { return status != PlanStatus::invalid_problem; }
  /// How much better than this plan the best discrete plan may be: bound - objective.
  [[nodiscard]] double gap() const { return bound - objective; }
  [[nodiscard]] std::vector<TurnRatePlan> sequences() const;
};

/// What a planner returns for a problem that failed validate() with reason `why`: status
/// invalid_problem, no robots, a message naming the broken constraint.
[[nodiscard]] PlanResult invalid_problem_result(const std::string& why);

}  // namespace vantage
