#include "thermal/shell_model.hpp"

#include "thermal/surface_layer.hpp"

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

// The active cells of one particle: whole cells, the outer one possibly cut at Rs.
struct Cells {
  Geometry g;
  int a;
  double w;        // width of the outer cell (dr when whole)
  double Couter;   // its capacity
  double Gin;      // conductance of face a-2|a-1 (node distance (dr + w)/2)
  double Gh;       // half-cell conductance outer node -> surface, k A_s / (w/2) (may be +inf)
  double top;      // surface radius

  double capacity(int k) const {
    if (k == a - 1) return Couter;
    const double lo = k, hi = k + 1;
    return g.capFactor * (hi * hi * hi - lo * lo * lo);
  }
  double face(int k) const {  // face k|k+1, k < a-1
    if (k == a - 2) return Gin;
    return g.faceFactor * double(k + 1) * (k + 1);
  }
};

Cells cells(const ShellParams& p, int a) {
  Cells c{geometry(p), a, 0, 0, 0, 0, 0};
  const double dr = c.g.dr, lo = (a - 1) * dr;
  const double top = (p.Rs > 0 && p.Rs < a * dr) ? p.Rs : a * dr;
  c.w = top - lo;
  c.top = top;
  c.Couter = p.rho * p.c * 4.0 / 3.0 * kPi * (top * top * top - lo * lo * lo);
  c.Gin = a >= 2 ? p.k * 4 * kPi * lo * lo / (0.5 * (dr + c.w)) : 0.0;
  c.Gh = c.w > 0 ? p.k * 4 * kPi * top * top / (0.5 * c.w) : std::numeric_limits<double>::infinity();
  return c;
}

// The cells with the outer node's coupling to the surface set by the surface layer, when
// p.surfaceLayer and the layer is thin: the conductance G with
//   Ts_layer = (G T_out + hA Tf) / (G + hA),
// used only when the layer's surface lies between the node and the half-cell surface (the
// layer sits closer to the centre's temperature Tb); a surface no further from Tb than the
// node couples it directly to the fluid (G = +inf).
Cells cellsAt(const ShellParams& p, int a, const double* T, double hA, double Tf) {
  Cells c = cells(p, a);
  // One cell holds one temperature: no centre to measure the layer's heat against.
  if (!p.surfaceLayer || a < 2 || !(hA > 0) || !(c.top > 0)) return c;
  // A particle that has melted (its solid ends inside the grid) has had its surface held at
  // Tmelt: it is no longer the sphere uniform at Tb facing the fluid since t = 0 that the
  // early-time solution describes. Its interior relaxes towards Tmelt, so the heat above the
  // centre is small and would read as a thin layer for the rest of its life.
  if (p.Rs > 0 && p.Rs < p.R0) return c;
  const double Tb = T[0], dT = Tf - Tb;
  if (dT == 0) return c;
  const double A = 4 * kPi * c.top * c.top;
  double E = 0;
  for (int k = 0; k < a; ++k) E += c.capacity(k) * (T[k] - Tb);
  const double theta = surfaceLayerTheta({hA / A, p.k, p.rho * p.c, c.top}, E / (A * p.rho * p.c * dT));
  if (!std::isfinite(theta)) return c;
  const double Tout = T[a - 1];
  const double TsHalf = (c.Gh * Tout + hA * Tf) / (c.Gh + hA);
  const double dLayer = theta * dT, dHalf = TsHalf - Tb, dOut = Tout - Tb;
  if (!(std::abs(dLayer) < std::abs(dHalf))) return c;
  if ((dLayer - dOut) * dT <= 0) {
    c.Gh = std::numeric_limits<double>::infinity();
    return c;
  }
  c.Gh = std::max(c.Gh, hA * (dT - dLayer) / (dLayer - dOut));
  return c;
}

// How the outer active node couples to Q_ext and the fluid through the half cell.
struct Surface {
  double Gh, Gc, beta;  // half-cell conductance, series conductance to Tf, share of Q lost
};

Surface surface(const Cells& c, double hA) {
  Surface s{c.Gh, 0.0, 0.0};
  if (hA > 0 && std::isinf(s.Gh)) {
    s.Gc = hA;  // the surface is the node
  } else if (hA > 0) {
    s.Gc = hA * s.Gh / (hA + s.Gh);
    s.beta = hA / (hA + s.Gh);
  }
  return s;
}

// Net heat rate (W) into the outer active cell from the surface, given its temperature.
double surfaceInflow(const Surface& s, double Qext, double Tf, double Tout) {
  return (1 - s.beta) * Qext + s.Gc * (Tf - Tout);
}

// Backward Euler for the increment with the surface coupled through Gc to Tf plus a fixed
// inflow Qin (W); returns sum C dT.
double implicitSolve(const Cells& c, double* T, double Gc, double Qin, double Tf, double dt, double* workspace) {
  const int a = c.a;
  double* cp = workspace;        // Thomas: modified super-diagonal
  double* dp = workspace + a;    // Thomas: modified right-hand side, then the increment
  // Solve for the increment delta = T' - T (rows scaled by dt): the right-hand side is then
  // the explicit heat of the step, so sum C delta = heat in, with no big-number cancellation.
  //   (C_k + dt(G_{k-1} + G_k [+ G_c])) d_k - dt G_{k-1} d_{k-1} - dt G_k d_{k+1}
  //     = dt (G_{k-1}(T_{k-1} - T_k) + G_k (T_{k+1} - T_k) [+ surface inflow at T_k])
  double Gprev = 0;
  for (int k = 0; k < a; ++k) {
    const bool outer = k == a - 1;
    const double Gk = outer ? 0.0 : c.face(k);
    double diag = c.capacity(k) + dt * (Gprev + Gk);
    double rhs = dt * ((k > 0 ? Gprev * (T[k - 1] - T[k]) : 0.0) + (outer ? 0.0 : Gk * (T[k + 1] - T[k])));
    if (outer) {
      diag += dt * Gc;
      rhs += dt * (Qin + Gc * (Tf - T[k]));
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
    heat += c.capacity(k) * dp[k];
  }
  return heat;
}

}  // namespace

double shellCellVolume(const ShellParams& p, int k) {
  const double dr = p.R0 / p.n, a = k, b = k + 1;
  return 4.0 / 3.0 * kPi * dr * dr * dr * (b * b * b - a * a * a);
}

void shellStepImplicit(const ShellParams& p, double* T, int activeCells, double Qext, double hA,
                       double Tf, double dt, double* workspace, double* convectiveHeatAdded) {
  assert(activeCells >= 1 && activeCells <= p.n);
  const Cells c = cellsAt(p, activeCells, T, hA, Tf);
  const Surface s = surface(c, hA);
  const double heat = implicitSolve(c, T, s.Gc, (1 - s.beta) * Qext, Tf, dt, workspace);
  if (convectiveHeatAdded) *convectiveHeatAdded = heat - dt * Qext;
}

double shellStepMelting(const ShellParams& p, double* T, int activeCells, double Tm, double dt, double* workspace) {
  assert(activeCells >= 1 && activeCells <= p.n);
  const Cells c = cells(p, activeCells);
  return implicitSolve(c, T, c.Gh, 0.0, Tm, dt, workspace);
}

void shellStepExplicit(const ShellParams& p, double* T, int activeCells, double Qext, double hA,
                       double Tf, double dt, double* /*workspace*/, double* convectiveHeatAdded) {
  assert(activeCells >= 1 && activeCells <= p.n);
  const Cells c = cells(p, activeCells);
  const int a = activeCells;
  const Surface s = surface(c, hA);
  // In place: the flux through face k uses T_k and T_{k+1} before either is updated, and the
  // flux through the inner face is carried from the previous cell.
  double Fin = 0, heat = 0;
  for (int k = 0; k < a; ++k) {
    const bool outer = k == a - 1;
    const double Fout = outer ? surfaceInflow(s, Qext, Tf, T[k])
                              : c.face(k) * (T[k + 1] - T[k]);
    const double C = c.capacity(k), dT = dt * (Fin + Fout) / C;
    T[k] += dT;
    heat += C * dT;
    Fin = -Fout;  // what leaves k through face k|k+1 enters k+1
  }
  if (convectiveHeatAdded) *convectiveHeatAdded = heat - dt * Qext;
}

double shellExplicitStabilityLimit(const ShellParams& p, double hA, int activeCells) {
  assert(activeCells >= 1 && activeCells <= p.n);
  const Cells c = cells(p, activeCells);
  const int a = activeCells;
  const Surface s = surface(c, hA);
  // S = C^-1/2 L C^-1/2: diagonal d_k = (G_{k-1} + G_k [+ G_c]) / C_k,
  // off-diagonal e_k = -G_k / sqrt(C_k C_{k+1}).
  auto diag = [&](int k) {
    const double Gm = k > 0 ? c.face(k - 1) : 0.0;
    const double Gk = k < a - 1 ? c.face(k) : s.Gc;
    return (Gm + Gk) / c.capacity(k);
  };
  auto off2 = [&](int k) {  // e_k^2
    const double G = c.face(k);
    return G * G / (c.capacity(k) * c.capacity(k + 1));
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
  const Surface s = surface(cellsAt(p, activeCells, T, hA, Tf), hA);
  const double den = s.Gh + std::max(hA, 0.0);
  const double Tout = T[activeCells - 1];
  if (!(den > 0) || std::isinf(s.Gh)) return Tout;
  return (s.Gh * Tout + Qext + (hA > 0 ? hA * Tf : 0.0)) / den;
}

double shellThermalEnergy(const ShellParams& p, const double* T, int activeCells) {
  const Cells c = cells(p, activeCells);
  double e = 0;
  for (int k = 0; k < activeCells; ++k) e += c.capacity(k) * T[k];
  return e;
}

double shellSolidVolume(const ShellParams& p, int k, int activeCells) {
  return cells(p, activeCells).capacity(k) / (p.rho * p.c);
}

double shellSurfaceConductance(const ShellParams& p, int activeCells) { return cells(p, activeCells).Gh; }

double shellSurfaceGradient(const ShellParams& p, const double* T, int activeCells) {
  if (activeCells < 2) return 0.0;
  return (T[activeCells - 1] - T[activeCells - 2]) / (p.R0 / p.n);
}

}  // namespace meltdem::thermal
