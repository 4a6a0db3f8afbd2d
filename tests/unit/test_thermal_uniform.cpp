// Uniform (lumped) model: the energy books of the implicit convective update, unconditional
// stability of that update, its first-order accuracy, and the explicit conduction limit
// m c / sumH (sharp for two equal bodies: stable below, a growing flip-flop mode above).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/timer.hpp"
#include "thermal/uniform_model.hpp"

using namespace meltdem;
using namespace meltdem::thermal;

namespace {

// C (T' - T) = dt Q + convectiveHeat and heatRate dt = C (T' - T), to round-off of the
// particle energy: 1e-12 relative to C |T| (the subtraction C T' - C T loses that much),
// over 9 decades of dt hA / C. Where it is well conditioned (dt hA <= C) the booked heat must
// also equal the physical flux dt hA (Tf - T'), to 1e-12 relative to C |Tf - T|.
TEST(ThermalUniform, EnergyBooksClose) {
  const WallTimer timer;
  double worst = 0;
  const double Cs[3] = {1e-9, 2.04, 5e3}, Qs[3] = {-3e-3, 0, 40}, hAs[4] = {0, 1e-6, 0.3, 1e4},
               dts[3] = {1e-7, 1e-3, 10};
  for (double C : Cs)
    for (double Q : Qs)
      for (double hA : hAs)
        for (double dt : dts) {
          const double T = 300, Tf = 1700;
          const UniformStep s = uniformStep(C, T, Q, hA, Tf, dt);
          const double scale = C * std::max(std::abs(T), std::abs(s.T));
          const double e1 = std::abs(C * (s.T - T) - dt * Q - s.convectiveHeat) / scale;
          const double e2 = std::abs(C * (s.T - T) - dt * s.heatRate) / scale;
          EXPECT_LT(e1, 1e-12) << C << " " << Q << " " << hA << " " << dt;
          EXPECT_LT(e2, 1e-12) << C << " " << Q << " " << hA << " " << dt;
          worst = std::max({worst, e1, e2});
          if (hA > 0 && dt * hA <= C) {
            const double flux = dt * hA * (Tf - s.T);
            EXPECT_NEAR(s.convectiveHeat, flux, 1e-12 * C * (Tf - T)) << C << " " << hA << " " << dt;
          }
          if (hA == 0) {
            EXPECT_EQ(s.convectiveHeat, 0.0);
          }
        }
  std::printf("worst relative energy-book error %.2e, wall %.1e s\n", worst, timer.seconds());
}

// A body within a few ulps of its fluid temperature: the increment, 1e-3 of the distance, is
// below half an ulp of T, so T does not move, and the step must book no heat (C dT would be
// 1.5e-14 J). Then a relaxation over 100 time constants (dt hA / C = 0.01), T stalling a few ulps
// below Tf after about 3,000 of the 10,000 steps: the heat booked step by step (summed in long
// double) equals C (T_end - T0), the particle's energy change, to 1e-14 of it (about 70 ulps of
// 14.7 kJ); each stalled step booking its unrounded C dT (up to C ulp(Tf) / 2 = 1.9e-12 J)
// would leave some 1e-8 J.
TEST(ThermalUniform, StalledTemperatureBooksNoHeat) {
  const double C = 7800 * 4.0 / 3.0 * M_PI * 1e-6 * 500, Tf = 1200, hA = 1.0, dtStall = 1e-3 * C / hA;
  double T = Tf;
  for (int k = 0; k < 4; ++k) T = std::nextafter(T, 0.0);
  const UniformStep stalled = uniformStep(C, T, 0, hA, Tf, dtStall);
  std::printf("T = Tf - %.3g K: T' - T = %.3g K, booked %.3g J, heat rate %.3g W\n", Tf - T, stalled.T - T,
              stalled.convectiveHeat, stalled.heatRate);
  EXPECT_EQ(stalled.T, T);
  EXPECT_EQ(stalled.convectiveHeat, 0.0);
  EXPECT_EQ(stalled.heatRate, 0.0);

  const double T0 = 300, dt = 1e-2 * C / hA;
  T = T0;
  long double booked = 0;
  long stalledSteps = 0;
  for (int i = 0; i < 10000; ++i) {
    const UniformStep u = uniformStep(C, T, 0, hA, Tf, dt);
    stalledSteps += u.T == T;
    booked += u.convectiveHeat;
    T = u.T;
  }
  const double change = C * (T - T0), err = std::abs(static_cast<double>(booked - change));
  std::printf("relaxed: Tf - T = %.3g K after 10000 steps (%ld stalled), booked - C (T - T0) = %.3g J of %.6g J\n",
              Tf - T, stalledSteps, err, change);
  EXPECT_GT(stalledSteps, 5000);
  EXPECT_LT(err, 1e-14 * change);
}

// dt a million times the convective time constant C/hA: no overshoot; backward Euler leaves
// exactly (T - Tss) C / (C + dt hA) of the distance to the steady state Tss = Tf + Q/hA
// (checked to 1e-12 K, round-off of 1e3 K numbers), and repeated steps approach it monotonically.
TEST(ThermalUniform, ImplicitConvectionUnconditionallyStable) {
  const double C = 2.0, hA = 0.5, Tf = 1000, Q = 10, Tss = Tf + Q / hA;
  double T = 300;
  const double dt = 1e6 * C / hA;
  const UniformStep s = uniformStep(C, T, Q, hA, Tf, dt);
  EXPECT_NEAR(s.T - Tss, (T - Tss) * C / (C + dt * hA), 1e-12 * Tss);
  EXPECT_LE(s.T, Tss);
  // many moderate steps: monotone approach, never past the steady state
  for (int i = 0; i < 100; ++i) {
    const double Tn = uniformStep(C, T, Q, hA, Tf, 37 * C / hA).T;
    EXPECT_GT(Tn, T - 1e-12);
    EXPECT_LE(Tn, Tss + 1e-9);
    T = Tn;
  }
  EXPECT_NEAR(T, Tss, 1e-9);
}

// Q = 0 relaxation toward Tf: backward Euler (1 + dt/tau)^(-n) vs exp(-t/tau) at t = tau;
// error must halve with dt (order 0.95 - 1.05 at these small steps).
TEST(ThermalUniform, ImplicitConvectionFirstOrder) {
  const double C = 1.0, hA = 1.0, Tf = 0, tau = C / hA;
  double prev = 0;
  for (int n : {100, 200, 400, 800}) {
    double T = 1;
    for (int i = 0; i < n; ++i) T = uniformStep(C, T, 0, hA, Tf, tau / n).T;
    const double err = std::abs(T - std::exp(-1.0));
    if (prev > 0) {
      const double p = std::log2(prev / err);
      std::printf("n = %d  err %.3e  order %.3f\n", n, err, p);
      EXPECT_GT(p, 0.95);
      EXPECT_LT(p, 1.05);
    }
    prev = err;
  }
}

// Two equal bodies C, H, explicit exchange: the difference is multiplied by (1 - 2 H dt / C)
// per step, so dt < C/H = uniformStabilityLimit is stable and dt > C/H grows. 2000 steps:
// at 0.99 x the factor is 0.98 (difference falls below 1e-10 of the start), at 1.01 x it is
// -1.02 (grows by > 1e17 with alternating sign).
TEST(ThermalUniform, ExplicitLimitSharpForTwoBodies) {
  const double m = 4.084e-3, c = 500, C = m * c, H = 4.44e-3;
  const double lim = uniformStabilityLimit(m, c, H);
  EXPECT_DOUBLE_EQ(lim, C / H);
  auto run = [&](double dt, bool* alternates) {
    double T1 = 400, T2 = 300;
    *alternates = true;
    double prevDiff = T1 - T2;
    for (int i = 0; i < 2000; ++i) {
      const double Q1 = H * (T2 - T1);
      T1 = uniformStep(C, T1, Q1, 0, 0, dt).T;
      T2 = uniformStep(C, T2, -Q1, 0, 0, dt).T;
      if ((T1 - T2) * prevDiff > 0) *alternates = false;
      prevDiff = T1 - T2;
    }
    return std::abs(T1 - T2) / 100;
  };
  bool alt = false;
  const double below = run(0.99 * lim, &alt);
  EXPECT_LT(below, 1e-10);
  EXPECT_TRUE(alt);  // above C/(2H): stable but flip-flopping, as documented
  const double above = run(1.01 * lim, &alt);
  EXPECT_GT(above, 1e15);
  EXPECT_TRUE(alt);
  run(0.49 * lim, &alt);
  EXPECT_FALSE(alt);  // below C/(2H): monotone decay
  std::printf("|dT|/dT0 after 2000 steps: %.2e at 0.99 limit, %.2e at 1.01 limit\n", below, above);
  // Unequal bodies: the exact limit 2 C1 C2 / ((C1 + C2) H) is >= min C_i / H.
  const double C1 = 1, C2 = 7;
  EXPECT_LE(std::min(uniformStabilityLimit(1, C1, H), uniformStabilityLimit(1, C2, H)),
            2 * C1 * C2 / ((C1 + C2) * H));
  EXPECT_TRUE(std::isinf(uniformStabilityLimit(m, c, 0)));
}

}  // namespace
