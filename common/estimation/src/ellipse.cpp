#include "vantage/estimation/ellipse.hpp"

#include <algorithm>
#include <cmath>

#include "vantage/model/target_belief.hpp"  // kChiSquare95TwoDof

namespace vantage {

ConfidenceEllipse confidence_ellipse_95(double ixx, double ixy, double iyy) {
  ConfidenceEllipse e;
  const double det = ixx * iyy - ixy * ixy;
  if (!std::isfinite(det) || !(det > 0.0) || !(ixx > 0.0) || !(iyy > 0.0)) return e;
  const double sxx = iyy / det;
  const double sxy = -ixy / det;
  const double syy = ixx / det;
  if (!std::isfinite(sxx) || !std::isfinite(sxy) || !std::isfinite(syy)) return e;
  const double mean = 0.5 * (sxx + syy);
  const double radius = std::hypot(0.5 * (sxx - syy), sxy);
  e.ok = true;
  e.major = std::sqrt(kChiSquare95TwoDof * (mean + radius));
  e.minor = std::sqrt(kChiSquare95TwoDof * std::max(mean - radius, 0.0));
  e.angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  e.half_w = std::sqrt(kChiSquare95TwoDof * sxx);
  e.half_h = std::sqrt(kChiSquare95TwoDof * syy);
  return e;
}

}  // namespace vantage
