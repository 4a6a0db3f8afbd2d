#include "melting/phase_change.hpp"

#include <algorithm>
#include <cmath>

namespace meltdem::melting {

UniformMelt uniformMelt(double m, double c, double L, double Tmelt, double T) {
  UniformMelt out;
  out.T = T;
  if (!(T > Tmelt) || m <= 0) return out;
  const double superheat = m * c * (T - Tmelt);
  out.melted = std::min(m, superheat / L);
  out.T = Tmelt;
  // Mass leaving at Tmelt keeps c Tmelt + L per kg; what cannot melt (all melted) stays
  // with the liquid as superheat, so the books close exactly.
  out.liquidHeat = out.melted * (c * Tmelt + L) + (superheat - out.melted * L) * (out.melted == m ? 1.0 : 0.0);
  return out;
}

double radiusFromMass(double m, double rho) { return m > 0 ? std::cbrt(3.0 * m / (4.0 * M_PI * rho)) : 0.0; }

int activeCells(double r, double R0, int n) {
  if (r <= 0) return 0;
  const int a = static_cast<int>(std::ceil(r / R0 * n - 1e-12));
  return std::clamp(a, 1, n);
}

double meltingPower(double r, double k, double surfaceGradient, double externalHeat) {
  return 4.0 * M_PI * r * r * (-k * surfaceGradient) + externalHeat;
}

}  // namespace meltdem::melting
