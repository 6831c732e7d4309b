#pragma once
// The continuous model behind EETS + SQP, exposed so that its analytic Jacobian can be
// checked against finite differences in a test.
//
// Decision vector: x = (omega_{r,s} for robot r, step s, at index r*N + s; then u), where
// t = u * s and s, the information scale, is the seed's model objective. SLSQP maximises u
// subject to c(x) <= 0 for (I'_j = I_j / s, so a', b', c' are its entries):
//   per target j:  2u - tr(I'_j)                      <= 0   } together: lambda_min(I_j) >= t
//                  b'_j^2 - (a'_j - u)(c'_j - u)      <= 0   } (trace and determinant of I'_j - uI)
//   no-go:         (R^2 - d^2) / R^2                   <= 0   every substep, robot, target
//   visibility:    (r^2 - range^2) / range^2, |h| - fov/2 <= 0 for the seed's visible bearings
//
// The field-of-view discontinuity: the information of a bearing jumps to zero when the
// target leaves the field of view or range, which no gradient method can see. We fix the
// set of bearings at the EETS seed: only bearings visible at the seed count, and constraints
// keep them visible. On that feasible set the model's information is a lower bound of the
// true information (a target that becomes visible only adds), so whatever SLSQP returns is
// at least as good in truth as the model says; the result is then re-evaluated exactly with
// `evaluate_plan` and kept only if feasible and strictly better than EETS.
//
// Units: every row and every stopping tolerance is relative to the problem's own scale (the
// information rows to s, the turn rates to each robot's omega_max, the others are already
// ratios), so sigma -> c sigma, I_0 -> I_0 / c^2 (which scales all information by 1/c^2 and
// leaves EETS's plan unchanged) leaves the refined plan unchanged up to rounding, and exactly
// when c is a power of two (docs/model.md §6, "EETS + SQP").

#include <vector>

#include "vantage/planning/plan_result.hpp"
#include "vantage/planning/problem.hpp"

namespace vantage::detail {

struct VisibleBearing {
  std::size_t robot = 0;
  int step = 0;  ///< prediction step s: the bearing is taken after step s (pose (s+1)*Delta)
  std::size_t target = 0;
};

class SqpModel {
 public:
  /// `seed` gives each robot's normal-horizon turn rates (the EETS plan).
  SqpModel(const PlanningProblem& problem, const std::vector<std::vector<double>>& seed);

  [[nodiscard]] std::size_t dimension() const { return dim_; }
  [[nodiscard]] std::size_t constraint_count() const { return constraints_; }
  [[nodiscard]] const std::vector<VisibleBearing>& bearings() const { return bearings_; }

  /// Constraint values c(x) (size constraint_count()) and, if `jacobian` is non-null, the
  /// row-major Jacobian dc/dx (constraint_count() x dimension()).
  void constraints(const double* x, double* values, double* jacobian) const;

  /// Model objective min_j lambda_min(I_j) at the turn rates x[0 .. dimension()-2] (for tests
  /// and for the seed's t); x[dimension()-1] (u) is not read and need not exist.
  [[nodiscard]] double model_objective(const double* x) const;

  /// s: t = u * s. The seed's model objective (> 0, since every prior is positive
  /// definite), or 1 should that not be a positive finite number.
  [[nodiscard]] double information_scale() const { return scale_; }

 private:
  struct Trajectory;
  void trajectories(const double* x, std::vector<Trajectory>& out, bool derivatives) const;

  const PlanningProblem& problem_;
  std::vector<VisibleBearing> bearings_;
  std::size_t n_ = 0, m_ = 0, steps_ = 0, dim_ = 0, constraints_ = 0;
  bool angle_limited_ = true;
  double scale_ = 1.0;
};

}  // namespace vantage::detail

namespace vantage::detail {
/// Refines an EETS result with SLSQP; returns it unchanged (status seed_kept, with the reason
/// in `message`) unless the refined plan is feasible and strictly better in truth.
[[nodiscard]] PlanResult refine_with_sqp(const PlanningProblem& problem, PlanResult seed,
                                         const Deadline& deadline);
}  // namespace vantage::detail
