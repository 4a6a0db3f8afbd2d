#include "thermal/shell_model.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace meltdem::thermal {
namespace {

constexpr double kPi = std::numbers::pi;

struct Geometry {
  double dr, faceFactor, capFactor;  // G_k = faceFactor (k+1)^2, C_k = capFactor ((k+1)^3 - k^3)
};

Geometry geometry(const ShellParams& p) {
  const double dr = p.R0 / p.n;
  return {dr, p.k * 4 * kPi * dr, p.rho * p.c * 4.0 / 3.0 * kPi * dr * dr * dr};
}

double faceConductance(const Geometry& g, int k) { return g.faceFactor * double(k + 1) * (k + 1); }

double capacity(const Geometry& g, int k) {
  const double a = k, b = k + 1;
  return g.capFactor * (b * b * b - a * a * a);
}

// How the outer active node couples to Q_ext and the fluid through the half cell.
struct Surface {
  double Gh, Gc, beta;  // half-cell conductance, series conductance to Tf, share of Q lost
};

Surface surface(const Geometry& g, int a, double hA) {
  Surface s{2 * g.faceFactor * double(a) * a, 0.0, 0.0};  // k 4 pi (a dr)^2 / (dr/2)
  if (hA > 0) {
    s.Gc = hA * s.Gh / (hA + s.Gh);
    s.beta = hA / (hA + s.Gh);
  }
  return s;
}

// Net heat rate (W) into the outer active cell from the surface, given its temperature.
double surfaceInflow(const Surface& s, double Qext, double Tf, double Tout) {
  return (1 - s.beta) * Qext + s.Gc * (Tf - Tout);
}

}  // namespace

double shellCellVolume(const ShellParams& p, int k) {
  const double dr = p.R0 / p.n, a = k, b = k + 1;
  return 4.0 / 3.0 * kPi * dr * dr * dr * (b * b * b - a * a * a);
}

void shellStepImplicit(const ShellParams& p, double* T, int activeCells, double Qext, double hA,
                       double Tf, double dt, double* workspace, double* convectiveHeatAdded) {
  assert(activeCells >= 1 && activeCells <= p.n);
  const Geometry g = geometry(p);
  const int a = activeCells;
  const Surface s = surface(g, a, hA);
  double* cp = workspace;        // Thomas: modified super-diagonal
  double* dp = workspace + p.n;  // Thomas: modified right-hand side, then the increment
  // Solve for the increment delta = T' - T (rows scaled by dt): the right-hand side is then
  // the explicit heat of the step, so sum C delta = heat in, with no big-number cancellation.
  //   (C_k + dt(G_{k-1} + G_k [+ G_c])) d_k - dt G_{k-1} d_{k-1} - dt G_k d_{k+1}
  //     = dt (G_{k-1}(T_{k-1} - T_k) + G_k (T_{k+1} - T_k) [+ surface inflow at T_k])
  double Gprev = 0;
  for (int k = 0; k < a; ++k) {
    const bool outer = k == a - 1;
    const double Gk = outer ? 0.0 : faceConductance(g, k);
    double diag = capacity(g, k) + dt * (Gprev + Gk);
    double rhs = dt * ((k > 0 ? Gprev * (T[k - 1] - T[k]) : 0.0) +
                       (outer ? 0.0 : Gk * (T[k + 1] - T[k])));
    if (outer) {
      diag += dt * s.Gc;
      rhs += dt * surfaceInflow(s, Qext, Tf, T[k]);
    }
    const double sub = -dt * Gprev, sup = -dt * Gk;
    const double m = k > 0 ? diag - sub * cp[k - 1] : diag;
    cp[k] = sup / m;
    dp[k] = (rhs - (k > 0 ? sub * dp[k - 1] : 0.0)) / m;
    Gprev = Gk;
  }
  for (int k = a - 2; k >= 0; --k) dp[k] -= cp[k] * dp[k + 1];
  double heat = 0;
  for (int k = 0; k < a; ++k) {
    T[k] += dp[k];
    heat += capacity(g, k) * dp[k];
  }
  if (convectiveHeatAdded) *convectiveHeatAdded = heat - dt * Qext;
}

void shellStepExplicit(const ShellParams& p, double* T, int activeCells, double Qext, double hA,
                       double Tf, double dt, double* /*workspace*/, double* convectiveHeatAdded) {
  assert(activeCells >= 1 && activeCells <= p.n);
  const Geometry g = geometry(p);
  const int a = activeCells;
  const Surface s = surface(g, a, hA);
  // In place: the flux through face k uses T_k and T_{k+1} before either is updated, and the
  // flux through the inner face is carried from the previous cell.
  double Fin = 0, heat = 0;
  for (int k = 0; k < a; ++k) {
    const bool outer = k == a - 1;
    const double Fout = outer ? surfaceInflow(s, Qext, Tf, T[k])
                              : faceConductance(g, k) * (T[k + 1] - T[k]);
    const double C = capacity(g, k), dT = dt * (Fin + Fout) / C;
    T[k] += dT;
    heat += C * dT;
    Fin = -Fout;  // what leaves k through face k|k+1 enters k+1
  }
  if (convectiveHeatAdded) *convectiveHeatAdded = heat - dt * Qext;
}

double shellExplicitStabilityLimit(const ShellParams& p, double hA, int activeCells) {
  assert(activeCells >= 1 && activeCells <= p.n);
  const Geometry g = geometry(p);
  const int a = activeCells;
  const Surface s = surface(g, a, hA);
  // S = C^-1/2 L C^-1/2: diagonal d_k = (G_{k-1} + G_k [+ G_c]) / C_k,
  // off-diagonal e_k = -G_k / sqrt(C_k C_{k+1}).
  auto diag = [&](int k) {
    const double Gm = k > 0 ? faceConductance(g, k - 1) : 0.0;
    const double Gk = k < a - 1 ? faceConductance(g, k) : s.Gc;
    return (Gm + Gk) / capacity(g, k);
  };
  auto off2 = [&](int k) {  // e_k^2
    const double G = faceConductance(g, k);
    return G * G / (capacity(g, k) * capacity(g, k + 1));
  };
  double hi = 0;  // Gershgorin upper bound on lambda_max
  for (int k = 0; k < a; ++k) {
    const double r = (k > 0 ? std::sqrt(off2(k - 1)) : 0.0) + (k < a - 1 ? std::sqrt(off2(k)) : 0.0);
    hi = std::max(hi, diag(k) + r);
  }
  if (!(hi > 0)) return std::numeric_limits<double>::infinity();
  // Sturm count: number of eigenvalues below x = number of negative pivots of S - x I.
  auto below = [&](double x) {
    int count = 0;
    double q = 1;
    for (int k = 0; k < a; ++k) {
      q = diag(k) - x - (k > 0 ? off2(k - 1) / q : 0.0);
      if (q == 0) q = -1e-300 * (std::abs(x) + 1);
      if (q < 0) ++count;
    }
    return count;
  };
  double lo = 0;
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (below(mid) == a ? hi : lo) = mid;
  }
  return 2.0 / hi;
}

double shellSurfaceTemperature(const ShellParams& p, const double* T, int activeCells,
                               double Qext, double hA, double Tf) {
  assert(activeCells >= 1 && activeCells <= p.n);
  const Surface s = surface(geometry(p), activeCells, hA);
  const double den = s.Gh + std::max(hA, 0.0);
  const double Tout = T[activeCells - 1];
  if (!(den > 0)) return Tout;
  return (s.Gh * Tout + Qext + (hA > 0 ? hA * Tf : 0.0)) / den;
}

double shellThermalEnergy(const ShellParams& p, const double* T, int activeCells) {
  const Geometry g = geometry(p);
  double e = 0;
  for (int k = 0; k < activeCells; ++k) e += capacity(g, k) * T[k];
  return e;
}

double shellSurfaceGradient(const ShellParams& p, const double* T, int activeCells) {
  if (activeCells < 2) return 0.0;
  return (T[activeCells - 1] - T[activeCells - 2]) / (p.R0 / p.n);
}

}  // namespace meltdem::thermal
