#include "thermal/uniform_model.hpp"

#include <limits>

#include "thermal/convection.hpp"

namespace meltdem::thermal {

UniformStep uniformStep(double C, double T, double Qexplicit, double hA, double Tf, double dt) {
  UniformStep s;
  const double dT = hA > 0 ? implicitConvectionIncrement(C, T, Qexplicit, hA, Tf, dt)
                           : dt * Qexplicit / C;
  s.T = T + dT;
  s.convectiveHeat = hA > 0 ? C * dT - dt * Qexplicit : 0.0;
  s.heatRate = C * dT / dt;
  return s;
}

double uniformStabilityLimit(double m, double c, double sumH) {
  if (sumH <= 0) return std::numeric_limits<double>::infinity();
  return m * c / sumH;
}

}  // namespace meltdem::thermal
