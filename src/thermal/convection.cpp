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

double combinedHA(const ConvectionShares& c) { return c.hALiquid + c.hAGas; }

double combinedTemperature(const ConvectionShares& c) {
  if (!(c.hAGas > 0)) return c.tLiquid;
  if (!(c.hALiquid > 0)) return c.tGas;
  return (c.hALiquid * c.tLiquid + c.hAGas * c.tGas) / (c.hALiquid + c.hAGas);
}

double gasShare(const ConvectionShares& c, double joules, double dt) {
  if (!(c.hAGas > 0)) return 0.0;
  if (!(c.hALiquid > 0)) return joules;
  const double hA = combinedHA(c);
  const double held = combinedTemperature(c) - joules / (dt * hA);
  return dt * c.hAGas * (c.tGas - held);
}

}  // namespace meltdem::thermal
