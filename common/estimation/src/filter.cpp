#include "vantage/estimation/filter.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "vantage/model/angles.hpp"
#include "vantage/model/sensor.hpp"

namespace vantage {

FusedState initial_state(const Scenario& scenario) {
  FusedState state;
  state.k = 0;
  for (const auto& t : scenario.targets) state.targets.push_back({t.id, t.estimate, t.information});
  return state;
}

Expected<FusedState> fuse(const FusedState& state, std::vector<FusionInput> inputs, int new_k) {
  const std::size_t m = state.targets.size();
  for (const auto& in : inputs) {
    if (in.target >= m) {
      return Status::invalid_input("fuse: target index " + std::to_string(in.target) +
                                   " out of range (" + std::to_string(m) + " targets)");
    }
    if (!std::isfinite(in.pose.x) || !std::isfinite(in.pose.y) || !std::isfinite(in.pose.phi) ||
        !std::isfinite(in.bearing) || !std::isfinite(in.sigma) || !(in.sigma > 0.0)) {
      return Status::invalid_input("fuse: non-finite pose/bearing or non-positive sigma");
    }
  }
  // Canonical order: see the header. Ties on (target, robot) only occur for duplicate
  // observations, which the adapters reject; the bearing makes the order total anyway.
  std::sort(inputs.begin(), inputs.end(), [](const FusionInput& a, const FusionInput& b) {
    return std::tie(a.target, a.robot, a.bearing) < std::tie(b.target, b.robot, b.bearing);
  });

  FusedState next;
  next.k = new_k;
  next.targets = state.targets;
  auto it = inputs.begin();
  for (std::size_t j = 0; j < m; ++j) {
    const TargetBelief& prior = state.targets[j];
    Sym2 info = Sym2::from(prior.information);
    Eigen::Vector2d weighted_innovation = Eigen::Vector2d::Zero();
    bool any = false;
    for (; it != inputs.end() && it->target == j; ++it) {
      const double dx = prior.estimate.x() - it->pose.x;
      const double dy = prior.estimate.y() - it->pose.y;
      const double r2 = dx * dx + dy * dy;
      if (!(r2 > 0.0)) {
        return Status::invalid_input("fuse: robot " + std::to_string(it->robot) +
                                     " stands on the estimate of target " + prior.id);
      }
      // The expression the planners use, so planned and fused information agree exactly.
      add_bearing_information(dx, dy, r2, it->sigma, info);
      const BearingJacobian h = bearing_jacobian(dx, dy, r2);
      const double s2 = it->sigma * it->sigma;
      const double predicted = bearing(it->pose, prior.estimate);
      const double mu = wrap_angle(it->bearing - predicted);
      weighted_innovation.x() += h.x * mu / s2;
      weighted_innovation.y() += h.y * mu / s2;
      any = true;
    }
    if (!any) continue;  // nothing about target j this step: belief unchanged, bit for bit
    // I^-1 g for a symmetric 2x2, written out (Eigen's inverse() is the same cofactor form).
    const double det = info.xx * info.yy - info.xy * info.xy;
    Eigen::Vector2d delta;
    delta.x() = (info.yy * weighted_innovation.x() - info.xy * weighted_innovation.y()) / det;
    delta.y() = (info.xx * weighted_innovation.y() - info.xy * weighted_innovation.x()) / det;
    // The prior is positive definite and bearings only add to it: a determinant that is not
    // positive is rounding noise (docs/scenario.md, "Bounds"), and the estimate it gives is
    // meaningless or not finite. Fail naming the target rather than send it on.
    if (!(det > 0.0) || !std::isfinite(det) || !std::isfinite(delta.x()) ||
        !std::isfinite(delta.y())) {
      return Status::failure(
          "fuse: target '" + prior.id + "' at step " + std::to_string(new_k) +
          ": its information lost its precision (determinant " + std::to_string(det) + " of [[" +
          std::to_string(info.xx) + ", " + std::to_string(info.xy) + "], [" +
          std::to_string(info.xy) + ", " + std::to_string(info.yy) +
          "]]), so its estimate would not be finite: the bearings are too precise for "
          "its prior at this distance (docs/scenario.md, bounds)");
    }
    next.targets[j].information = info.matrix();
    next.targets[j].estimate = prior.estimate + delta;
  }
  return next;
}

}  // namespace vantage
