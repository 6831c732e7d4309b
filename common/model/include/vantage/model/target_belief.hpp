#pragma once
// A target belief (docs/model.md §4): the state the filter keeps (estimation), the messages
// carry (protocol) and the ellipses draw, so it lives in the model, below all of them.

#include <Eigen/Core>
#include <string>

namespace vantage {

/// What is known about one target: estimate x_j(k) and information I_j(k) (2x2, SPD).
struct TargetBelief {
  std::string id;
  Eigen::Vector2d estimate = Eigen::Vector2d::Zero();
  Eigen::Matrix2d information = Eigen::Matrix2d::Zero();
};

/// The 0.95 quantile of chi-square with 2 degrees of freedom (-2 ln 0.05): the 95 %
/// confidence ellipse of a belief is {x : (x - x_j)' I_j (x - x_j) <= kChiSquare95TwoDof},
/// with semi-axes sqrt(kChiSquare95TwoDof / eigenvalue of I_j).
inline constexpr double kChiSquare95TwoDof = 5.991464547107979;

}  // namespace vantage
