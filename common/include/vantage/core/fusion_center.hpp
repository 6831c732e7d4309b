#pragma once
// Fusion of one step's observations from many robots, with validation: what the planner
// and every decentralised agent run. Wraps the functional EIF (filter.hpp).

#include <string>
#include <vector>

#include "vantage/core/filter.hpp"
#include "vantage/core/messages.hpp"
#include "vantage/core/node.hpp"
#include "vantage/core/types.hpp"

namespace vantage {

class FusionCenter {
 public:
  explicit FusionCenter(const Scenario& scenario);

  [[nodiscard]] const FusedState& state() const { return state_; }

  /// Fuses step k (k = state().k + 1, or k = 0 for the prior) from one sample per robot.
  /// Bad parts (unknown robot or target id, a sample of another step, a duplicate robot or
  /// target, non-finite values) are rejected into `tally` and not fused; the rest is.
  void fuse_step(int k, const std::vector<ObservationsMsg>& samples, RejectTally& tally);

  [[nodiscard]] TargetsMsg targets_msg(const std::string& source) const;

 private:
  const Scenario& scenario_;
  FusedState state_;
};

/// Returns true when every value of the sample is finite (pose and bearings).
[[nodiscard]] bool all_finite(const ObservationsMsg& msg);

}  // namespace vantage
