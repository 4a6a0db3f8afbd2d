#include "thermal/conductance.hpp"

#include <cmath>
#include <numbers>

namespace meltdem::thermal {

double harmonicMean2(double ki, double kj) {
  const double s = ki + kj;
  return s > 0 ? 2 * ki * kj / s : 0.0;
}

double conductanceBatchelor(double ki, double kj, double contactRadius) {
  return 2 * harmonicMean2(ki, kj) * contactRadius;
}

double overlapLensArea(double ri, double rj, double overlap) {
  if (overlap <= 0) return 0.0;
  const double s = ri + rj, d = s - overlap;
  // Intersection radius of two circles: 4 d^2 a^2 = (s^2 - d^2)(d^2 - (ri - rj)^2); both
  // factors are expanded in the overlap so that nothing cancels when overlap << r.
  const double a2 = overlap * (2 * s - overlap) * (2 * ri - overlap) * (2 * rj - overlap) / (4 * d * d);
  return a2 > 0 ? std::numbers::pi * a2 : 0.0;
}

double overlapLensAreaWall(double r, double overlap) {
  if (overlap <= 0) return 0.0;
  return std::numbers::pi * overlap * (2 * r - overlap);
}

double conductanceLiggghts(double ki, double kj, double lensArea) {
  return 2 * harmonicMean2(ki, kj) * std::sqrt(lensArea);
}

double areaCorrectedContactRadius(double aSim, double EstarSim, double EstarReal) {
  return aSim * std::cbrt(EstarSim / EstarReal);
}

}  // namespace meltdem::thermal
