// Shell model: energy books (implicit, explicit, activeCells < n), the exact explicit
// stability limit (bounded at 0.99 x, a growing alternating mode at 1.01 x), a stiff copper
// powder grain with the implicit solver, and the surface temperature / gradient formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/timer.hpp"
#include "thermal/shell_model.hpp"

using namespace meltdem;
using namespace meltdem::thermal;

namespace {
constexpr double kPi = std::numbers::pi;
using StepFn = void (*)(const ShellParams&, double*, int, double, double, double, double, double*,
                        double*);

// Steel-like grain R0 = 1 mm, 12 shells, a hot fluid and a contact heat input (and a heat
// loss, Q < 0), over 500 steps. Books: E' - E = dt Q + convective heat reported, every step,
// to 1e-12 relative to the energy content E (round-off of the sum of rho c V T at ~1e3 K);
// the booked heat equals the physical flux dt hA (Tf - Ts) (Ts at the new temperatures for
// the implicit solver, the old ones for the explicit) to 1e-9 relative to the step's heat
// dt (|Q| + hA |Tf - Ts|) (rounding of the increments, amplified by E / heat ~ 1e3);
// inactive cells are never written.
void checkBooks(StepFn step, bool implicitSolver, double dt, int active, const char* name) {
  const ShellParams p{12, 1e-3, 40, 7800, 500};
  std::vector<double> T(p.n), work(3 * p.n);
  for (int k = 0; k < p.n; ++k) T[k] = 300 + 20 * k;  // non-uniform start
  const double Tmelt = 1700;
  for (int k = active; k < p.n; ++k) T[k] = Tmelt;
  const double hA = 200.0 * 4 * kPi * 1e-6;  // h = 200 W/m^2K on the initial surface
  double worst = 0, worstFlux = 0;
  for (int i = 0; i < 500; ++i) {
    const double Q = (i % 2 ? 0.05 : -0.02), Tf = 1200;
    const double E0 = shellThermalEnergy(p, T.data(), active);
    double conv = std::nan("");
    const double TsOld = shellSurfaceTemperature(p, T.data(), active, Q, hA, Tf);
    step(p, T.data(), active, Q, hA, Tf, dt, work.data(), &conv);
    const double E1 = shellThermalEnergy(p, T.data(), active);
    const double err = std::abs(E1 - E0 - dt * Q - conv) / E1;
    worst = std::max(worst, err);
    ASSERT_LT(err, 1e-12) << name << " step " << i;
    const double Ts = implicitSolver ? shellSurfaceTemperature(p, T.data(), active, Q, hA, Tf) : TsOld;
    const double flux = dt * hA * (Tf - Ts), scale = dt * (std::abs(Q) + hA * std::abs(Tf - Ts));
    worstFlux = std::max(worstFlux, std::abs(conv - flux) / scale);
    ASSERT_LT(std::abs(conv - flux), 1e-9 * scale) << name << " step " << i;
  }
  for (int k = active; k < p.n; ++k) EXPECT_EQ(T[k], Tmelt);
  std::printf("%s, active %d/%d: worst relative energy-book error %.2e, booked vs flux %.2e\n",
              name, active, p.n, worst, worstFlux);
}

TEST(ThermalShell, EnergyConservedImplicit) {
  checkBooks(shellStepImplicit, true, 1e-2, 12, "implicit");
  checkBooks(shellStepImplicit, true, 1e-2, 7, "implicit");
  checkBooks(shellStepImplicit, true, 1e-2, 1, "implicit");
}

TEST(ThermalShell, EnergyConservedExplicit) {
  for (int active : {12, 7, 1}) {
    const ShellParams p{12, 1e-3, 40, 7800, 500};
    const double dt = 0.9 * shellExplicitStabilityLimit(p, 200.0 * 4 * kPi * 1e-6, active);
    checkBooks(shellStepExplicit, false, std::min(dt, 1e-2), active, "explicit");
  }
}

// Exact limit 2/lambda_max (Sturm bisection). Perturb a uniform field with an alternating
// pattern (excites the highest mode) and run 3000 steps with convection and Q_ext, tracking
// the deviation from the unperturbed run in the energy norm sqrt(sum C_k d_k^2), in which the
// FE operator is symmetric: at 0.99 x that norm never grows from one step to the next while
// it is resolved (> 1e-8 of the start; 1e-12 slack for round-off; the
// max norm may grow transiently by up to sqrt(C_max/C_min), so it is not the right measure);
// at 1.01 x the highest mode grows by ~1.02 per step (> 1e10 after 3000 steps).
// Checked for several grids, active counts and Biot numbers.
TEST(ThermalShell, ExplicitStabilityLimitIsExact) {
  const WallTimer timer;
  for (int n : {3, 10, 40}) {
    for (double hA : {0.0, 1e-3, 10.0}) {
      for (int active : {n, (n + 1) / 2}) {
        const ShellParams p{n, 1e-3, 40, 7800, 500};
        const double lim = shellExplicitStabilityLimit(p, hA, active);
        auto growth = [&](double f) {
          std::vector<double> T(n, 500.0), Tref(n, 500.0);
          for (int k = 0; k < active; ++k) T[k] += (k % 2 ? 1.0 : -1.0);
          auto norm = [&] {
            double e = 0;
            for (int k = 0; k < active; ++k) e += shellCellVolume(p, k) * std::pow(T[k] - Tref[k], 2);
            return std::sqrt(e);
          };
          const double n0 = norm();
          double maxGrowth = 0, prevNorm = n0;
          for (int i = 0; i < 3000; ++i) {
            shellStepExplicit(p, T.data(), active, 0.01, hA, 300, f * lim, nullptr, nullptr);
            shellStepExplicit(p, Tref.data(), active, 0.01, hA, 300, f * lim, nullptr, nullptr);
            const double nn = norm();
            // once decayed to round-off the ratio is noise: judge only resolved deviations
            if (prevNorm > 1e-8 * n0) maxGrowth = std::max(maxGrowth, nn / prevNorm);
            prevNorm = nn;
          }
          return std::pair{maxGrowth, prevNorm / n0};
        };
        const auto [stepGrowthBelow, totalBelow] = growth(0.99);
        const auto [stepGrowthAbove, totalAbove] = growth(1.01);
        EXPECT_LE(stepGrowthBelow, 1.0 + 1e-12) << n << " " << hA << " " << active;
        EXPECT_GT(totalAbove, 1e10) << n << " " << hA << " " << active;
        if (n == 40 && hA == 10.0 && active == n) {
          std::printf("n=40 hA=10: limit %.4e s; energy-norm growth over 3000 steps %.2e at 0.99x "
                      "(worst step x%.6f), %.2e at 1.01x (worst step x%.4f)\n",
                      lim, totalBelow, stepGrowthBelow, totalAbove, stepGrowthAbove);
        }
      }
    }
  }
  // one inert cell (no fluid): nothing to be unstable
  EXPECT_TRUE(std::isinf(shellExplicitStabilityLimit(ShellParams{4, 1e-3, 40, 7800, 500}, 0.0, 1)));
  std::printf("wall %.2e s\n", timer.seconds());
}

// The exact limit lies between the Gershgorin bound min C_k / (sum of G on row k) and twice it
// (C^-1 L has eigenvalues in [0, 2 max row sum]; the highest mode reaches >= the max diagonal).
TEST(ThermalShell, ExplicitLimitBracketedByGershgorin) {
  const ShellParams p{20, 2e-3, 20, 8000, 450};
  const double dr = p.R0 / p.n, hA = 0.0;
  double gersh = 1e300, diagMax = 0;
  for (int k = 0; k < p.n; ++k) {
    const double C = p.rho * p.c * 4.0 / 3.0 * kPi * dr * dr * dr * (std::pow(k + 1, 3) - std::pow(k, 3));
    const double Gm = k > 0 ? p.k * 4 * kPi * k * k * dr : 0, Gp = k < p.n - 1 ? p.k * 4 * kPi * (k + 1) * (k + 1) * dr : 0;
    gersh = std::min(gersh, C / (Gm + Gp));
    diagMax = std::max(diagMax, (Gm + Gp) / C);
  }
  const double lim = shellExplicitStabilityLimit(p, hA, p.n);
  EXPECT_GE(lim, gersh * (1 - 1e-12));
  EXPECT_LE(lim, 2 / diagMax * (1 + 1e-12));
  std::printf("exact limit %.4e s, Gershgorin %.4e s (ratio %.3f)\n", lim, gersh, lim / gersh);
}

// Copper powder grain r = 20 um, k = 400, rho = 8960, c = 385, 100 shells, implicit at
// dt = 1e-5 s (~3e4 x the cell diffusion time dr^2/alpha = 3.4e-10 s). Heated by a fluid at
// 1000 K (h = 1e5 W/m^2K, Bi = 5e-3) from 300 K: every cell stays in [300, 1000] K, rises
// monotonically in time, and the profile is monotone (non-decreasing outward) at every step:
// backward Euler on this M-matrix preserves these exactly (1e-9 K slack for round-off).
// Accuracy: at Bi = 5e-3 the grain is lumped, so the centre must follow the discrete BE
// lumped answer Tf - (Tf - T0) (1 + dt/tau)^-n within 0.5 % of the rise (internal gradient
// ~ Bi/2), and the exact exponential within 2 % (BE lag n (dt/tau)^2 / 2 ~ 5 %, of a factor 0.11).
TEST(ThermalShell, StiffCopperGrainImplicitBoundedAndMonotone) {
  const ShellParams p{100, 20e-6, 400, 8960, 385};
  const double hA = 1e5 * 4 * kPi * p.R0 * p.R0, Tf = 1000, T0 = 300, dt = 1e-5;
  std::vector<double> T(p.n, T0), prev(p.n), work(3 * p.n);
  const WallTimer timer;
  const double tol = 1e-9;
  const int steps = 50;
  for (int i = 0; i < steps; ++i) {
    prev = T;
    shellStepImplicit(p, T.data(), p.n, 0.0, hA, Tf, dt, work.data(), nullptr);
    for (int k = 0; k < p.n; ++k) {
      ASSERT_GE(T[k], prev[k] - tol) << "step " << i << " cell " << k;
      ASSERT_LE(T[k], Tf + tol) << "step " << i << " cell " << k;
      if (k > 0) {
        ASSERT_GE(T[k], T[k - 1] - tol) << "step " << i << " cell " << k;
      }
    }
  }
  const double tau = p.rho * p.c * 4.0 / 3.0 * kPi * std::pow(p.R0, 3) / hA;
  const double discrete = Tf - (Tf - T0) * std::pow(1 + dt / tau, -steps);
  const double exact = Tf - (Tf - T0) * std::exp(-steps * dt / tau);
  std::printf("copper: tau %.3e s, after %d steps T centre %.3f K, surface %.3f K; lumped BE %.3f K, "
              "exact %.3f K; wall %.2e s\n",
              tau, steps, T[0], T[p.n - 1], discrete, exact, timer.seconds());
  EXPECT_NEAR(T[0], discrete, 0.005 * (discrete - T0));
  EXPECT_NEAR(T[0], exact, 0.02 * (exact - T0));
  // a large contact heat input on top: still finite and monotone in time
  for (int i = 0; i < 100; ++i) {
    prev = T;
    shellStepImplicit(p, T.data(), p.n, 1.0, hA, Tf, dt, work.data(), nullptr);
    for (int k = 0; k < p.n; ++k) ASSERT_GE(T[k], prev[k] - tol);
    ASSERT_TRUE(std::isfinite(T[0]));
  }
}

// Surface temperature: total surface flux Q + hA (Tf - Ts) crosses the half cell
// G_h = k 4 pi r_s^2 / (dr/2): check that balance by hand (1e-12 relative), that Ts = T_out
// with no flux, and the gradient (T_{a-1} - T_{a-2}) / dr, 0 for one active cell.
TEST(ThermalShell, SurfaceTemperatureAndGradient) {
  const ShellParams p{8, 1e-3, 30, 7000, 600};
  std::vector<double> T{500, 510, 520, 530, 540, 550, 560, 570};
  const double dr = p.R0 / p.n;
  for (int a : {8, 5, 1}) {
    const double Gh = p.k * 4 * kPi * std::pow(a * dr, 2) / (dr / 2);
    const double Q = 0.3, hA = 0.02, Tf = 900;
    const double Ts = shellSurfaceTemperature(p, T.data(), a, Q, hA, Tf);
    EXPECT_NEAR(Q + hA * (Tf - Ts), Gh * (Ts - T[a - 1]), 1e-12 * Gh * Ts);
    EXPECT_DOUBLE_EQ(shellSurfaceTemperature(p, T.data(), a, 0, 0, Tf), T[a - 1]);
    EXPECT_DOUBLE_EQ(shellSurfaceGradient(p, T.data(), a), a >= 2 ? 10 / dr : 0.0);
  }
  // volumes sum to the sphere
  double V = 0;
  for (int k = 0; k < p.n; ++k) V += shellCellVolume(p, k);
  EXPECT_NEAR(V, 4.0 / 3.0 * kPi * 1e-9, 1e-14 * V);
}

}  // namespace
