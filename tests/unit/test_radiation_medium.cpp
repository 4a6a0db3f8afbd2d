// The far particles as an absorbing medium (thermal/radiation_medium.hpp) against closed
// forms: the optical depth of a uniform grid is beta times the path length, of a half-filled
// one beta times the path's length in the filled half; a lattice's extinction is its
// projected area per void volume, less a sphere taken out of its cell, and a cell below the
// packed fraction is clear. And the pair factor of grey spheres (thermal/view_factor.hpp) in
// its two limits. Tolerances: 1e-12 relative where the answer is a sum of a few exact terms;
// 1e-8 where the fixed-point sums (2^-32 of a cell's face per particle) enter.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/rng.hpp"
#include "thermal/radiation_medium.hpp"
#include "thermal/view_factor.hpp"

using namespace meltdem;
using namespace meltdem::thermal;

namespace {
constexpr double kPi = std::numbers::pi;

Vec3 randomDirection(Rng& rng) {
  const double z = 2 * rng.uniform() - 1, phi = 2 * kPi * rng.uniform(), s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}
}  // namespace

TEST(RadiationMedium, TheOpticalDepthOfAUniformGridIsBetaTimesThePath) {
  MediumGrid g = mediumShape({0, 0, 0}, {1, 1, 1}, 0.0125);  // h = 0.05: 20 cells an axis
  ASSERT_DOUBLE_EQ(g.h, 0.05);
  ASSERT_EQ(g.n[0], 20);
  const double beta = 3.7;
  g.beta.assign(g.cells(), beta);
  Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    const Vec3 o(0.2 + 0.6 * rng.uniform(), 0.2 + 0.6 * rng.uniform(), 0.2 + 0.6 * rng.uniform());
    const Vec3 d = randomDirection(rng);
    const double t0 = 0.05 * rng.uniform(), t1 = t0 + 0.15 * rng.uniform();  // stays inside
    EXPECT_NEAR(opticalDepth(g, o, d, t0, t1), beta * (t1 - t0), 1e-12 * beta);
  }
  // Along an axis, from a cell boundary.
  EXPECT_NEAR(opticalDepth(g, {0.5, 0.5, 0.0}, {0, 0, 1}, 0, 1), beta, 1e-12 * beta);
}

TEST(RadiationMedium, AHalfFilledGridAbsorbsOnlyWhereItIsFilled) {
  MediumGrid g = mediumShape({0, 0, 0}, {1, 1, 1}, 0.0125);
  const double beta = 2.5;
  g.beta.assign(g.cells(), 0.0);
  for (int z = 0; z < 10; ++z)  // z < 0.5
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 20; ++x) g.beta[static_cast<std::size_t>(x + 20 * (y + 20 * z))] = beta;
  Rng rng(11);
  for (int k = 0; k < 200; ++k) {
    // From z = 0.1 to z = 0.9 at a slant that stays in the box: the filled length is
    // (0.5 - 0.1) / cos(theta).
    const double cz = 0.5 + 0.5 * rng.uniform(), phi = 2 * kPi * rng.uniform(), s = std::sqrt(1 - cz * cz);
    const Vec3 d(s * std::cos(phi), s * std::sin(phi), cz), o(0.5, 0.5, 0.1);
    const double t1 = 0.8 / cz;
    if ((o + t1 * d - Vec3(0.5, 0.5, 0.5)).cwiseAbs().maxCoeff() >= 0.5) continue;
    EXPECT_NEAR(opticalDepth(g, o, d, 0, t1), beta * 0.4 / cz, 1e-12 * beta / cz);
  }
}

TEST(RadiationMedium, ALatticeAbsorbsWithItsProjectedAreaPerVoidVolume) {
  // A simple cubic lattice, spacing s, 8 spheres to a cell of side 2 s: beta = (pi a^2 / s^3)
  // / (1 - phi), phi = (4/3) pi a^3 / s^3.
  const double s = 0.01;
  for (const double a : {0.4 * s, 0.3 * s, 0.2 * s}) {
    MediumGrid g = mediumShape({0, 0, 0}, {0.2, 0.2, 0.2}, 0.5 * s);  // h = 2 s
    ASSERT_NEAR(g.h, 2 * s, 1e-15);
    std::vector<Vec3> x;
    std::vector<double> r;
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j)
        for (int k = 0; k < 20; ++k) {
          x.emplace_back((i + 0.5) * s, (j + 0.5) * s, (k + 0.5) * s);
          r.push_back(a);
        }
    std::vector<std::int64_t> sums(2 * g.cells(), 0);
    binParticles(g, x, r, sums);
    setExtinction(g, sums);
    const double phi = 4.0 / 3.0 * kPi * a * a * a / (s * s * s);
    if (phi < kPackedFraction) {  // a = 0.2 s: phi = 0.034
      EXPECT_TRUE(g.clear()) << "phi " << phi;
      continue;
    }
    ASSERT_FALSE(g.clear());
    const double want = kPi * a * a / (s * s * s) / (1 - phi);
    for (double b : g.beta) EXPECT_NEAR(b, want, 1e-8 * want);
    // Without one of its eight spheres a cell has seven eighths of that extinction.
    const MediumHole hole = mediumHole(g, x[0], a);
    EXPECT_EQ(hole.cell, 0u);
    EXPECT_NEAR(g.beta[0] - hole.beta, 7.0 / 8.0 * want, 1e-8 * want);
  }
}

TEST(RadiationMedium, ThePairFactorSpansTheBareProductAndTheFacingWalls) {
  // Alone (nothing of what either reflects comes back): eps_a eps_b. Filling each other's view:
  // two infinite facing grey plates, 1 / (1/eps_a + 1/eps_b - 1). A pair seeing each other with
  // F: the geometric series of the reflections between them.
  for (const double ea : {0.3, 0.8, 1.0})
    for (const double eb : {0.5, 0.9}) {
      EXPECT_DOUBLE_EQ(pairGreyFactor(ea, eb, 0, 0), ea * eb);
      EXPECT_NEAR(pairGreyFactor(ea, eb, 1, 1), 1 / (1 / ea + 1 / eb - 1), 1e-15);
      const double F = 0.1;
      double series = 0, term = ea * eb;
      for (int k = 0; k < 60; ++k, term *= (1 - ea) * (1 - eb) * F * F) series += term;
      EXPECT_NEAR(pairGreyFactor(ea, eb, F, F), series, 1e-15);
      EXPECT_DOUBLE_EQ(pairGreyFactor(ea, eb, 0.3, 0.7), pairGreyFactor(eb, ea, 0.7, 0.3));
    }
}
