// Contact conductance and convection formulas for two touching spheres (G. K. Batchelor and
// R. W. O'Brien, Thermal or electrical conduction through a granular material, 1977): steel R = 5 mm, E = 200 GPa, nu = 0.3, k = 40, pressed with F = 10 N:
// a = (3 F R* / (4 E*))^(1/3) = 55.5 um, H = 2 k a = 4.44e-3 W/K, LIGGGHTS lens form 2.51 x.
// The expected values are computed here from the formulas, never from the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/timer.hpp"
#include "thermal/conductance.hpp"
#include "thermal/convection.hpp"

using namespace meltdem;
using namespace meltdem::thermal;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kR = 5e-3, kE = 200e9, kNu = 0.3, kK = 40, kF = 10;

double hertzRadius() {
  const double Rstar = kR / 2, Estar = kE / (2 * (1 - kNu * kNu));
  return std::cbrt(3 * kF * Rstar / (4 * Estar));
}

// REFERENCE gives 3 digits: +-0.05 um on a, +-0.005e-3 W/K on H; the code must agree with
// 2 k a (computed here) to 1e-14 relative (same arithmetic, round-off only).
TEST(ThermalConductance, BatchelorMatchesReference) {
  const WallTimer t;
  const double a = hertzRadius();
  EXPECT_NEAR(a, 55.5e-6, 0.05e-6);
  const double H = conductanceBatchelor(kK, kK, a);
  EXPECT_NEAR(H, 4.44e-3, 0.005e-3);
  EXPECT_NEAR(H, 2 * kK * a, 1e-14 * H);
  std::printf("a = %.4e m (ref 55.5e-6), H = %.4e W/K (ref 4.44e-3), |H - 2ka|/H = %.1e, wall %.1e s\n",
              a, H, std::abs(H - 2 * kK * a) / H, t.seconds());
}

// Overlap from Hertz (delta = a^2 / R*), REFERENCE quotes 1.23 um (+-0.005 um) and the
// LIGGGHTS/Batchelor ratio 2.51 (+-0.005). Theory: lens radius^2 = 2 R* delta (+O(delta^2)),
// so the ratio tends to sqrt(2 pi) = 2.5066; at this overlap it must agree to 1e-3.
TEST(ThermalConductance, LiggghtsLensFormIs2_51TimesBatchelor) {
  const double a = hertzRadius(), Rstar = kR / 2, delta = a * a / Rstar;
  EXPECT_NEAR(delta, 1.23e-6, 0.005e-6);
  const double Hl = conductanceLiggghts(kK, kK, overlapLensArea(kR, kR, delta));
  const double ratio = Hl / (2 * kK * a);
  EXPECT_NEAR(ratio, 2.51, 0.005);
  EXPECT_NEAR(ratio, std::sqrt(2 * kPi), 1e-3);
  std::printf("overlap %.4e m, H_liggghts / 2ka = %.5f (ref 2.51, sqrt(2pi) = %.5f)\n", delta, ratio,
              std::sqrt(2 * kPi));
}

// Exact geometry on cases with hand answers (round-off only: 1e-14 relative):
// 3-4-5 triangle (ri = 3, rj = 4, d = 5 -> a = 12/5), equal unit spheres at d = 1
// (a^2 = 3/4), no contact -> 0, and the sphere-plane limit rj -> infinity.
TEST(ThermalConductance, OverlapLensGeometry) {
  EXPECT_NEAR(overlapLensArea(3, 4, 2), kPi * 2.4 * 2.4, 1e-14 * kPi * 5.76);
  EXPECT_NEAR(overlapLensArea(1, 1, 1), kPi * 0.75, 1e-14);
  EXPECT_EQ(overlapLensArea(1, 1, 0), 0.0);
  EXPECT_EQ(overlapLensArea(1, 1, -1e-3), 0.0);
  EXPECT_NEAR(overlapLensAreaWall(1, 1), kPi, 1e-15);
  EXPECT_NEAR(overlapLensAreaWall(2, 0.5), kPi * (4 - 2.25), 1e-14);
  // rj = 1e6 ri: the lens tends to the cap; relative difference O(ri/rj) = 1e-6
  const double w = overlapLensAreaWall(1e-3, 1e-6);
  EXPECT_NEAR(overlapLensArea(1e-3, 1e3, 1e-6), w, 2e-6 * w);
  // tiny overlap stays accurate (no cancellation): a^2 = 2 R* delta (1 + O(delta/R))
  const double d = 1e-12;
  EXPECT_NEAR(overlapLensArea(1e-3, 1e-3, d), kPi * 1e-3 * d, 1e-8 * kPi * 1e-3 * d);
}

TEST(ThermalConductance, MeansAndAreaCorrection) {
  EXPECT_DOUBLE_EQ(harmonicMean2(40, 40), 40);
  EXPECT_DOUBLE_EQ(harmonicMean2(1, 3), 1.5);
  EXPECT_EQ(harmonicMean2(0, 0), 0.0);
  // particle-wall: the wall is a half space of the particle's own k, so k_h = k
  EXPECT_DOUBLE_EQ(conductanceBatchelor(40, 40, 1e-4), 2 * 40 * 1e-4);
  // softened E by 1000 -> real contact radius 10 x smaller at equal force
  EXPECT_NEAR(areaCorrectedContactRadius(1e-4, 1e8, 1e11), 1e-5, 1e-19);
  // consistency with the Hertz formula itself: a ~ E*^(-1/3)
  const double Rs = kR / 2, Es = 1e8, Er = kE / (2 * (1 - kNu * kNu));
  const double aSim = std::cbrt(3 * kF * Rs / (4 * Es)), aReal = std::cbrt(3 * kF * Rs / (4 * Er));
  EXPECT_NEAR(areaCorrectedContactRadius(aSim, Es, Er), aReal, 1e-14 * aReal);
}

// Ranz-Marshall: Nu(Re = 0) = 2 exactly (pure conduction to a still fluid); Re = 100,
// Pr = 0.7: 2 + 0.6 * 10 * 0.7^(1/3) by hand; h = Nu kf / d with Re and Pr from the
// dimensional inputs (water-like numbers). Round-off only: 1e-14.
TEST(ThermalConvection, RanzMarshall) {
  EXPECT_DOUBLE_EQ(nusseltRanzMarshall(0, 7), 2.0);
  EXPECT_NEAR(nusseltRanzMarshall(100, 0.7), 2 + 6 * std::cbrt(0.7), 1e-14);
  const double kf = 0.6, mu = 1e-3, rhof = 1000, cf = 4180, u = 0.01, d = 1e-3;
  const double Re = rhof * u * d / mu, Pr = cf * mu / kf;
  const double h = (2 + 0.6 * std::sqrt(Re) * std::cbrt(Pr)) * kf / d;
  EXPECT_NEAR(htcRanzMarshall(kf, mu, rhof, cf, u, d), h, 1e-14 * h);
  EXPECT_NEAR(htcRanzMarshall(kf, mu, rhof, cf, -u, d), h, 1e-14 * h);  // speed, not velocity
  EXPECT_DOUBLE_EQ(htcRanzMarshall(kf, mu, rhof, cf, 0, d), 2 * kf / d);
  std::printf("Re = %g, Pr = %g, h = %.4f W/m^2K\n", Re, Pr, h);
}

// A surface split between the liquid and the gas: one exchange towards the hA-weighted
// temperature, and the gas's part of its heat from the temperature the step held.
TEST(ThermalConvection, LiquidAndGasShares) {
  const ConvectionShares both{3.0, 1200, 1.0, 900};
  EXPECT_EQ(combinedHA(both), 4.0);
  EXPECT_EQ(combinedTemperature(both), 1125.0);
  // Held at T* = 1000 K over dt = 0.5 s: the liquid gives 0.5 * 3 * 200, the gas 0.5 * 1 * (-100).
  const double joules = 0.5 * 4.0 * (1125.0 - 1000.0);
  EXPECT_NEAR(gasShare(both, joules, 0.5), -50.0, 1e-12);
  // Without gas or without liquid the other's values pass through exactly.
  const ConvectionShares liquid{3.0, 1200.1, 0.0, 900};
  const ConvectionShares gas{0.0, 1200, 0.7, 900.3};
  EXPECT_EQ(combinedTemperature(liquid), 1200.1);
  EXPECT_EQ(combinedTemperature(gas), 900.3);
  EXPECT_EQ(gasShare(liquid, 12.3, 0.1), 0.0);
  EXPECT_EQ(gasShare(gas, 12.3, 0.1), 12.3);
}

}  // namespace
