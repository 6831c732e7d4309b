#pragma once
// What every planner takes and returns: the deadline it must respect and its result (Ceres
// style: a documented status plus a human-readable message). Split from planner.hpp so that
// the planners' internals (detail/) need not include the interface they implement.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/core/problem.hpp"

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

enum class PlanStatus {
  optimal,           ///< exact optimum of the discrete problem (EETS)
  refined,           ///< EETS + SQP: the continuous refinement improved on the EETS plan
  seed_kept,         ///< EETS + SQP: refinement was not better or not feasible; EETS plan kept
  deadline_reached,  ///< stopped at the deadline: best plan found so far, not proven optimal
  invalid_problem,   ///< the problem failed validate(); `robots` is empty
};
[[nodiscard]] const char* to_string(PlanStatus status);

struct RobotPlan {
  std::vector<double> omegas;      ///< N turn rates; only the first is applied (MPC)
  std::vector<int> option_indices; ///< EETS option per step (-1 after continuous refinement)
  int step_multiplier = 1;         ///< c of the zero-information rule
  bool turned_to_nearest = false;  ///< no c gave information: turn towards nearest target
};

struct PlanResult {
  PlanStatus status = PlanStatus::invalid_problem;
  std::string message;
  std::vector<RobotPlan> robots;  ///< problem order
  double objective = 0.0;         ///< J of the returned plan (normal horizon, all robots)
  double tiebreak = 0.0;          ///< sum_j score
  std::uint64_t evaluations = 0;  ///< leaf plans whose objective was computed
  double seconds = 0.0;           ///< wall time of plan()
  [[nodiscard]] bool ok() const { return status != PlanStatus::invalid_problem; }
  [[nodiscard]] std::vector<RobotSequence> sequences() const;
};

/// What a planner returns for a problem that failed validate() with reason `why`: status
/// invalid_problem, no robots, a message naming the broken constraint.
[[nodiscard]] PlanResult invalid_problem_result(const std::string& why);

}  // namespace vantage
