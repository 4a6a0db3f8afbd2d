#include "thermal/convection.hpp"

#include <algorithm>
#include <cmath>

namespace meltdem::thermal {

double nusseltRanzMarshall(double Re, double Pr) {
  return 2.0 + 0.6 * std::sqrt(std::max(Re, 0.0)) * std::cbrt(Pr);
}

double htcRanzMarshall(double kf, double mu, double rhof, double cf, double slipSpeed,
                       double diameter) {
  const double Re = rhof * std::abs(slipSpeed) * diameter / mu;
  const double Pr = cf * mu / kf;
  return nusseltRanzMarshall(Re, Pr) * kf / diameter;
}

double implicitConvectionIncrement(double C, double T, double Q, double hA, double Tf, double dt) {
  return dt * (Q + hA * (Tf - T)) / (C + dt * hA);
}

}  // namespace meltdem::thermal
