#include "thermal/uniform_model.hpp"

#include <limits>

#include "thermal/convection.hpp"

namespace meltdem::thermal {

UniformStep uniformStep(double C, double T, double Qexplicit, double hA, double Tf, double dt) {
  UniformStep s;
  const double increment = hA > 0 ? implicitConvectionIncrement(C, T, Qexplicit, hA, Tf, dt)
                                  : dt * Qexplicit / C;
  s.T = T + increment;
  // The increment T took after rounding (exact near a steady state, where T and s.T are within
  // a factor 2). Within half an ulp of it T no longer moves: the books must not see heat it did not take.
  const double dT = s.T - T;
  s.convectiveHeat = hA > 0 ? C * dT - dt * Qexplicit : 0.0;
  s.heatRate = C * dT / dt;
  return s;
}

double uniformStabilityLimit(double m, double c, double sumH) {
  if (sumH <= 0) return std::numeric_limits<double>::infinity();
  return m * c / sumH;
}

}  // namespace meltdem::thermal
