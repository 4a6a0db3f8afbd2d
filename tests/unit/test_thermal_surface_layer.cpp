// The early-time surface layer of a convectively heated sphere (thermal/surface_layer.hpp)
// against the eigenfunction series of the whole sphere (Carslaw & Jaeger 1959, sec. 9.4), an
// independent solution; and the shell model with the layer: energy books to round-off and
// the surface temperature of a coarse grid against the same series.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "thermal/shell_model.hpp"
#include "thermal/surface_layer.hpp"

using namespace meltdem::thermal;

namespace {
constexpr double kPi = std::numbers::pi;

// Sphere uniform at T0 in a fluid at Tf, Bi = h R / k: the surface's (Ts - T0)/(Tf - T0) and
// the heat taken in, E / (A rho c (Tf - T0)) (m), at Fo = alpha t / R^2, from the series
// theta = sum C_n exp(-z_n^2 Fo) sin(z_n r/R)/(z_n r/R), 1 - z cot z = Bi.
struct Series {
  std::vector<double> z, c;
  Series(double bi, int terms) {
    for (int i = 0; i < terms; ++i) {
      double lo = i * kPi + 1e-12, hi = (i + 1) * kPi - 1e-12;
      auto f = [bi](double x) { return (1.0 - bi) * std::sin(x) - x * std::cos(x); };
      const double flo = f(lo);
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        ((f(mid) < 0) == (flo < 0) ? lo : hi) = mid;
      }
      const double x = 0.5 * (lo + hi);
      z.push_back(x);
      c.push_back(4.0 * (std::sin(x) - x * std::cos(x)) / (2.0 * x - std::sin(2.0 * x)));
    }
  }
  double surface(double fo) const {  // (Ts - T0)/(Tf - T0)
    double th = 0;
    for (std::size_t i = 0; i < z.size(); ++i) th += c[i] * std::exp(-z[i] * z[i] * fo) * std::sin(z[i]) / z[i];
    return 1.0 - th;
  }
  double heat(double fo, double R) const {  // E / (A rho c dT), m: (R/3) (1 - mean theta)
    double m = 0;
    for (std::size_t i = 0; i < z.size(); ++i)
      m += c[i] * std::exp(-z[i] * z[i] * fo) * 3.0 * (std::sin(z[i]) - z[i] * std::cos(z[i])) / (z[i] * z[i] * z[i]);
    return R / 3.0 * (1.0 - m);
  }
};
}  // namespace

// The layer's surface temperature, given the heat the series says has entered, equals the
// series' surface temperature. Tolerance 2e-9 of the surface change: the layer solution is
// exact up to the centre's response erfc(R / (2 s)) <= erfc(5) ~ 1.5e-12 at its depth bound;
// what is left is the series, truncated at 4000 terms (its tail at Fo = 1e-4 is ~1e-10), and
// the Newton inversion (1e-15). Bi = 1 (nu = 0, the series branch) and Bi = 0.3 (nu < 0)
// included; beyond the depth bound the layer declines (NaN).
TEST(SurfaceLayer, MatchesSphereSeries) {
  const double R = 0.02, k = 30, rhoc = 7800 * 700;
  for (double bi : {0.3, 1.0, 3.0, 13.3, 200.0}) {
    const Series ser(bi, 4000);
    const SurfaceLayer p{bi * k / R, k, rhoc, R};
    double worst = 0;
    for (double fo : {1e-4, 3e-4, 1e-3, 3e-3, 1e-2 * 0.999}) {
      const double e = ser.heat(fo, R), want = ser.surface(fo);
      const double got = surfaceLayerTheta(p, e);
      ASSERT_TRUE(std::isfinite(got)) << "Bi " << bi << " Fo " << fo;
      EXPECT_NEAR(got, want, 2e-9) << "Bi " << bi << " Fo " << fo;
      worst = std::max(worst, std::abs(got - want));
      // The forward function at the same depth agrees with the series' heat as well.
      const SurfaceLayerState st = surfaceLayerAt(p, std::sqrt(fo) * R);
      EXPECT_NEAR(st.energy, e, 2e-9 * R) << "Bi " << bi << " Fo " << fo;
    }
    EXPECT_TRUE(std::isnan(surfaceLayerTheta(p, ser.heat(0.0101, R)))) << "beyond the depth bound";
    std::printf("Bi = %g: worst |theta_s - series| over Fo = 1e-4 .. 1e-2: %.2e\n", bi, worst);
  }
  EXPECT_EQ(surfaceLayerTheta({1000, 30, 1e6, 0.01}, 0.0), 0.0);
  EXPECT_TRUE(std::isnan(surfaceLayerTheta({1000, 30, 1e6, 0.01}, -1e-9)));
}

// The shell model with the layer on 5 shells (the scrap sphere of the bath, Bi = 13.3, where
// the half-cell extrapolation starts the surface at the mean of T0 and Tf): the surface
// temperature against the series while the layer lasts, and the energy books of every step
// to round-off (1e-12 of the energy content: the solve books sum C dT).
TEST(SurfaceLayer, ShellModelSurfaceAndBooks) {
  const double R = 0.02, k = 30, rho = 7800, c = 700, h = 20000, T0 = 300, Tf = 1900;
  ShellParams p{5, R, k, rho, c};
  p.surfaceLayer = true;
  const Series ser(h * R / k, 4000);
  const double alpha = k / (rho * c), hA = h * 4 * kPi * R * R;
  const double tEnd = 0.01 * R * R / alpha, dt = tEnd / 4000;
  std::vector<double> T(p.n, T0), work(3 * p.n);
  double worstBook = 0, worstTs = 0, t = 0;
  ShellParams half = p;
  half.surfaceLayer = false;
  const double halfStart = (shellSurfaceTemperature(half, T.data(), p.n, 0, hA, Tf) - T0) / (Tf - T0);
  for (int i = 0; i < 4000; ++i) {
    const double E0 = shellThermalEnergy(p, T.data(), p.n);
    double conv = 0;
    shellStepImplicit(p, T.data(), p.n, 0.0, hA, Tf, dt, work.data(), &conv);
    t += dt;
    const double E1 = shellThermalEnergy(p, T.data(), p.n);
    worstBook = std::max(worstBook, std::abs(E1 - E0 - conv) / E1);
    if (i % 400 == 399) {
      const double th = (shellSurfaceTemperature(p, T.data(), p.n, 0, hA, Tf) - T0) / (Tf - T0);
      worstTs = std::max(worstTs, std::abs(th - ser.surface(alpha * t / (R * R))));
    }
  }
  // 2e-3 of Tf - T0: backward Euler with the layer's coefficient lagged one step, 4000 steps
  // over the layer's life (first order in dt: ~1e-4 at the start where the surface moves
  // fastest); the half-cell extrapolation errs by ~0.5 there (halfStart).
  EXPECT_LT(worstTs, 2e-3);
  EXPECT_LT(worstBook, 1e-12);
  std::printf("5 shells, Bi = 13.3: worst |theta_s - series| %.2e up to Fo = 0.01 (half-cell start %.3f), "
              "worst book error %.2e\n", worstTs, halfStart, worstBook);
}

// A particle that has melted (Rs below R0) couples its outer node through the half cell, not
// the layer: its interior, relaxing towards Tmelt under a surface held there, holds almost no
// heat above its centre, which the layer would read as a layer thinner than any cell. Ice,
// 1 mm, 5 shells, h = 10 kW/(m^2 K) in water at 350 K, centre 0.05 K below Tmelt. Against the
// closed form of the half cell, Ts = (G_h T_out + hA Tf) / (G_h + hA), G_h = k A / (w/2), to
// 1e-12 relative (a few operations in doubles). The same profile in a whole particle does
// read as a thin layer: its surface comes out closer to the centre than the half cell's.
TEST(SurfaceLayer, MeltedParticleUsesHalfCell) {
  const double R0 = 1e-3, k = 2.2, rho = 917, c = 2100, h = 1e4, Tf = 350, Tm = 273.15;
  ShellParams p{5, R0, k, rho, c};
  p.surfaceLayer = true;
  const std::vector<double> T{Tm - 0.05, Tm - 0.04, Tm - 0.03, Tm - 0.02, Tm - 0.01};
  const double dr = R0 / p.n;
  p.Rs = 4.5 * dr;  // the outer active cell (a = 5) cut halfway
  const double w = p.Rs - 4 * dr, A = 4 * kPi * p.Rs * p.Rs, hA = h * A;
  const double Gh = k * A / (0.5 * w);
  const double want = (Gh * T[4] + hA * Tf) / (Gh + hA);
  const double got = shellSurfaceTemperature(p, T.data(), 5, 0.0, hA, Tf);
  EXPECT_NEAR(got, want, 1e-12 * want);
  ShellParams whole = p;
  whole.Rs = R0;
  const double hAw = h * 4 * kPi * R0 * R0, Ghw = k * 4 * kPi * R0 * R0 / (0.5 * dr);
  const double halfWhole = (Ghw * T[4] + hAw * Tf) / (Ghw + hAw);
  EXPECT_LT(shellSurfaceTemperature(whole, T.data(), 5, 0.0, hAw, Tf), halfWhole - 1.0);
}
