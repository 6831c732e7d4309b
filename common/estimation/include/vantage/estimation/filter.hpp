#pragma once
// The Extended Information Filter of the paper (docs/model.md §4, eq. 5-9), in functional style:
// `fuse` takes a state and returns a new one; nothing is mutated in place.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vantage/model/status.hpp"
#include "vantage/model/target_belief.hpp"
#include "vantage/model/types.hpp"

namespace vantage {

/// The fused state of every target after step k.
struct FusedState {
  int k = 0;
  std::vector<TargetBelief> targets;  ///< scenario order
};

/// One bearing to be fused, with everything the filter needs about the robot that took it.
struct FusionInput {
  std::size_t robot = 0;   ///< robot index in scenario order (orders the sum, see `fuse`)
  std::size_t target = 0;  ///< target index in scenario order
  Pose pose;               ///< robot pose x_r(k+1) where the bearing was taken
  double sigma = 0.0;      ///< bearing standard deviation of that robot's sensor [rad]
  double bearing = 0.0;    ///< measured relative bearing z_ij(k+1) [rad]
};

/// The prior state at k = 0 from a scenario's targets.
[[nodiscard]] FusedState initial_state(const Scenario& scenario);

/// One EIF step: the state after step `k` fused with step `k`'s bearings.
///
///   I_j(k+1) = I_j(k) + sum_i H^T H / sigma_i^2          (H at x_ri(k+1), x_j(k))
///   mu_ij    = wrap(z_ij - h(x_ri(k+1), x_j(k)))
///   x_j(k+1) = x_j(k) + I_j(k+1)^-1 sum_i H^T mu_ij / sigma_i^2
///
/// Why the inputs are sorted first: the sums are floating-point sums, so their value
/// depends on the order of the terms. DDS delivers one step's observations in any order;
/// sorting by (target, robot, bearing) makes the result bit-identical whatever the delivery
/// order, so a distributed run and an in-process run write the same record.
/// Observations of targets the robot cannot "see" at the estimate are fused all the same:
/// visibility is decided by the sensor on the truth, the filter just uses what arrived.
/// Preconditions (checked, an invalid_input Status): indices in range, finite values,
/// sigma > 0, observer not at the estimate (r > 0). A `failed` Status naming the target
/// when its fused information has lost its precision (determinant not positive, or an
/// estimate that is not finite: bearings far more precise than the prior, from close by,
/// docs/scenario.md), instead of a non-finite state.
[[nodiscard]] Expected<FusedState> fuse(const FusedState& state, std::vector<FusionInput> inputs,
                                        int new_k);

}  // namespace vantage
