// The builtin liquid in a bed and at its surface (fluid/fluid_forces.hpp,
// fluid/fluid_module.hpp) against answers computed here, outside the code:
//   Di Felice formula: beta w equals the published form F = C_D rho_f (pi d^2/8) (eps w)^2
//     eps^-chi with C_D = (0.63 + 4.8/sqrt(Re))^2, Re = rho_f eps w d / mu, written from
//     C_D (not from C_D Re as the code does), to 1e-12 relative (round-off of pow/exp).
//   Di Felice settling: spheres alone in liquid cells of edge L, so the solid fraction is
//     V / L^3 (eps = 0.7 and 0.85); their terminal velocity against the
//     balance (rho_s - rho_f) V g = F(w) solved by bisection here, relative error < 1e-4
//     after 40 relaxation times (the implicit drag balances the force exactly at a steady
//     state); and it falls slower than the lone Schiller-Naumann sphere would.
//   Wetted surface: a fixed sphere with its centre at the level (uniform model, h constant)
//     relaxes as T - Tf = (T0 - Tf) exp(-k t), k = h (2 pi r^2) / (m c), half the rate of a
//     submerged sphere; backward Euler's error is at most dt k / (2e) of the amplitude, so
//     with dt k = 1e-4 (2e-4 for the submerged one) the error stays below 5e-5 (1e-4) of
//     Tf - T0; a sphere above the level keeps T0 exactly; the energy books close to 1e-12.
//   Melting level: fixed ice spheres melting below the level leave it at H + (rho_s (V0 - V)
//     / rho_f + V) / A (the melt plus the ice still submerged), V from the radii the test
//     reads, to 1e-9 of the final fall (the radius is the cube root of the mass: round-off
//     of a few ulps of the volume).
//   Displaced level: a fixed sphere wholly below the level lifts it by V / A after one step;
//     one cut by the level lifts it to the root of A (L - H) = V_cap(L), bisected here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "fluid/fluid_forces.hpp"
#include "support/deck_runner.hpp"

using namespace meltdem;

namespace {

constexpr double kG = 9.81;

// The published form, F(w) for slip speed w.
double diFeliceForce(double mu, double rho, double d, double w, double eps) {
  const double re = rho * eps * w * d / mu;
  const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
  const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
  return cd * rho * M_PI * d * d / 8 * (eps * w) * (eps * w) * std::pow(eps, -chi);
}

double solveSpeed(double weight, const std::function<double(double)>& force) {
  double lo = 0, hi = 1;
  while (force(hi) < weight) hi *= 2;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (force(mid) < weight ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST(FluidBed, DiFeliceMatchesPublishedForm) {
  const double mu = 1e-3, rho = 1000, d = 2e-3;
  double worst = 0;
  for (double eps : {0.35, 0.5, 0.8, 1.0})
    for (double w : {1e-5, 1e-3, 0.03, 0.3, 3.0}) {
      const double f = fluid::diFeliceBeta(mu, rho, d, w, eps) * w;
      worst = std::max(worst, std::abs(f / diFeliceForce(mu, rho, d, w, eps) - 1));
    }
  std::printf("Di Felice: worst relative |beta w - F_published| %.2e over eps 0.35-1, Re 0.007-2100\n", worst);
  EXPECT_LT(worst, 1e-12);
  // chi -> 3.7 as Re -> 0 and its dip to 3.05 at Re = 10^1.5.
  EXPECT_DOUBLE_EQ(fluid::diFeliceExponent(0), 3.7);
  EXPECT_NEAR(fluid::diFeliceExponent(std::pow(10.0, 1.5)), 3.05, 1e-14);
}

TEST(FluidBed, DiFeliceTerminalVelocityAtKnownSolidFraction) {
  const double rhoS = 2500, rhoF = 1000, r = 0.5e-3, d = 2 * r;
  const double V = 4.0 / 3.0 * M_PI * r * r * r, m = rhoS * V, weight = (rhoS - rhoF) * V * kG;
  struct Target { double eps, mu; };
  for (const Target t : {Target{0.7, 0.05}, Target{0.85, 2e-3}}) {
    const double L = std::cbrt(V / (1 - t.eps));
    const double vt = solveSpeed(weight, [&](double w) { return diFeliceForce(t.mu, rhoF, d, w, t.eps); });
    const double vLone = solveSpeed(weight, [&](double w) {
      const double re = rhoF * w * d / t.mu;
      return 3 * M_PI * t.mu * d * (1 + 0.15 * std::pow(re, 0.687)) * w;
    });
    const double tau = m * vt / weight;  // m / beta at the balance
    const double dt = tau / 200;
    // A 2 x 2 layer of spheres, one per cell of edge L, in x and y periodic: they fall in
    // step (the same z bits), cross cell faces together and never touch (L > 2r).
    const double depth = 40 * tau * vt + 0.01;
    std::string create;
    for (int ix = 0; ix < 2; ++ix)
      for (int iy = 0; iy < 2; ++iy) {
        char line[256];
        std::snprintf(line, sizeof line, "create_particle template s position (%.17g,%.17g,%.17g)\n", (ix + 0.5) * L,
                      (iy + 0.5) * L, -0.5 * L);
        create += line;
      }
    char deck[4096];
    std::snprintf(deck, sizeof deck,
                  "simulation_domain low (0,0,%.17g) high (%.17g,%.17g,0)\n"
                  "boundary_conditions x periodic y periodic z fixed\n"
                  "materials {glass}\n"
                  "material_properties glass density %g youngsModulus 1e-2 poissonsRatio 0.3 coefficientRestitution 0.5 "
                  "coefficientFriction 0.5 thermalConductivity 1 thermalCapacity 800\n"
                  "enable_heat_transfer initial_particle_temperature 300\n"
                  "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 0 cell_size %.17g "
                  "fluid_density %g fluid_viscosity %g drag_model di_felice\n"
                  "enable_gravity direction (0,0,-1) magnitude %g\n"
                  "particle_template id s material glass radius %g\n"
                  "%s"
                  "neighbor_skin %.17g\n"
                  "simulation_timestep %.17g\n"
                  "simulate time_steps 8000\n",
                  -std::ceil(depth / L) * L, 2 * L, 2 * L, rhoS, L, rhoF, t.mu, kG, r, create.c_str(), 0.2 * r, dt);
    double v = 0, spread = 0;
    testsupport::runDeck(deck, [&](const Simulation& s) {
      const ParticleStore& p = s.particles();
      v = -p.v()[0].z();
      for (int i = 1; i < p.nOwned(); ++i) spread = std::max(spread, std::abs(p.x()[i].z() - p.x()[0].z()));
    });
    EXPECT_EQ(spread, 0.0) << "the layer should fall in step";
    const double err = std::abs(v - vt) / vt;
    std::printf("Di Felice settling eps %.2f, Re %.3g: v %.10g m/s, balance %.10g m/s (lone sphere %.6g), error %.2e\n",
                t.eps, rhoF * t.eps * vt * d / t.mu, v, vt, vLone, err);
    EXPECT_LT(err, 1e-4);
    EXPECT_LT(v, 0.9 * vLone) << "the bed should hinder the settling";
  }
}

namespace {

// Fixed spheres (no motion) of radius r in a liquid at level 0 (1 g per cell below it); z0 their centres.
std::string heatDeck(double r, const std::string& spheres, const std::string& melting, const std::string& level,
                     double dt, long steps) {
  char buf[4096];
  std::snprintf(buf, sizeof buf,
                "simulation_domain low (-0.05,-0.05,-0.05) high (0.05,0.05,0.05)\n"
                "materials {ice}\n"
                "material_properties ice density 917 youngsModulus 5e6 poissonsRatio 0.3 coefficientRestitution 0.5 "
                "coefficientFriction 0.5 thermalConductivity 2.2 thermalCapacity 2100 latentHeat 334000 Tmelt 273.15\n"
                "enable_heat_transfer initial_particle_temperature 263 id heat\n"
                "%s"
                "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 500 fluid_density 1000 initial_liquid_mass 1e-3 %s\n"
                "enable_gravity direction (0,0,-1) magnitude 9.81\n"
                "particle_template id s material ice radius %.17g\n"
                "%s"
                "simulation_timestep %.17g\n"
                "simulate time_steps %ld\n",
                melting.c_str(), level.c_str(), r, spheres.c_str(), dt, steps);
  return buf;
}

}  // namespace

TEST(FluidLevel, HeatOnlyThroughTheWettedSurface) {
  const double r = 2e-3, rho = 917, c = 2100, h = 500, T0 = 263, Tf = 300;
  const double mc = rho * 4.0 / 3.0 * M_PI * r * r * r * c;
  const double kFull = h * 4 * M_PI * r * r / mc, kHalf = kFull / 2;
  const double dt = 1e-4 / kHalf;
  const long steps = 30000;  // 3 / k
  // Sphere 0 centre at the level (half wet), 1 far above it, 2 far below.
  const std::string spheres =
      "create_particle template s position (0,0,0) fixed yes\n"
      "create_particle template s position (0.02,0,0.03) fixed yes\n"
      "create_particle template s position (-0.02,0,-0.03) fixed yes\n";
  double worstHalf = 0, worstFull = 0, worstDry = 0;
  auto sim = testsupport::runDeck(heatDeck(r, spheres, "", "liquid_level 0", dt, steps), [&](const Simulation& s) {
    const ParticleStore& p = s.particles();
    const double* T = p.col<double>(p.registry().find("temperature"));
    const double t = s.time();
    for (int i = 0; i < p.nOwned(); ++i) {
      const double x = p.x()[i].x();
      if (x > 0) worstDry = std::max(worstDry, std::abs(T[i] - T0));
      else if (x == 0) worstHalf = std::max(worstHalf, std::abs(T[i] - Tf - (T0 - Tf) * std::exp(-kHalf * t)) / (Tf - T0));
      else worstFull = std::max(worstFull, std::abs(T[i] - Tf - (T0 - Tf) * std::exp(-kFull * t)) / (Tf - T0));
    }
  });
  const HeatBooks b = sim->heatBooks();
  std::printf("wetted surface: half-submerged worst |T - closed form(k/2)| %.2e (Tf - T0), submerged (k) %.2e, "
              "dry |T - T0| %.2e K, energy error %.2e\n", worstHalf, worstFull, worstDry, b.energyError());
  EXPECT_LT(worstHalf, 5e-5);
  EXPECT_LT(worstFull, 1e-4);
  EXPECT_EQ(worstDry, 0.0);
  EXPECT_LT(std::abs(b.energyError()), 1e-12);
}

TEST(FluidLevel, LevelRisesByTheMoltenVolume) {
  const double r0 = 2e-3, rhoS = 917, rhoF = 1000, A = 1e-5, H0 = 0.01;
  const double V0 = 4.0 / 3.0 * M_PI * r0 * r0 * r0;
  const std::string spheres =
      "create_particle template s position (0,0,-0.01) fixed yes\n"
      "create_particle template s position (0.01,0,-0.02) fixed yes\n";
  char level[256];
  std::snprintf(level, sizeof level, "liquid_level %.17g liquid_cross_section %.17g", H0, A);
  const std::string deck = heatDeck(r0, spheres, "enable_particle_melting minimum_radius 1e-5\n", level, 1e-3, 3000);
  double lastLevel = H0 + 2 * V0 / A, worst = 0;
  bool monotone = true;
  auto sim = testsupport::runDeck(deck, [&](const Simulation& s) {
    const ParticleStore& p = s.particles();
    double V = 0;
    for (int i = 0; i < p.nOwned(); ++i) V += 4.0 / 3.0 * M_PI * std::pow(p.radius()[i], 3);
    // The melt's volume plus the ice still submerged (both spheres stay below the level).
    const double expected = H0 + (rhoS * (2 * V0 - V) / rhoF + V) / A;
    const double now = *s.fluid()->level();
    worst = std::max(worst, std::abs(now - expected));
    monotone = monotone && now <= lastLevel;
    lastLevel = now;
  });
  const HeatBooks b = sim->heatBooks();
  std::printf("melting level: %.10g m after %.4g kg molten (fall %.4g m from H + 2 V0 / A), worst error %.2e m, "
              "mass error %.2e\n", lastLevel, b.moltenMass, H0 + 2 * V0 / A - lastLevel, worst, b.massError());
  // Held under, ice displaces more than its melt fills (917 < 1000 kg/m^3): the level falls.
  const double fall = H0 + 2 * V0 / A - lastLevel;
  EXPECT_GT(fall, 1e-6) << "the spheres should have melted noticeably";
  worst /= fall;
  EXPECT_LT(worst, 1e-9);
  EXPECT_TRUE(monotone);
  EXPECT_LT(std::abs(b.massError()), 1e-12);
}

// A fixed sphere under the level lifts it by its volume over the section (exact after the
// first step: no particle cuts the surface, so the Newton step is exact). One whose centre
// starts at H is cut by the surface: the level converges on the root of
// A (L - H) = pi h^2 (3r - h) / 3, h = L - z + r, bisected here to round-off. Tolerance
// 1e-12 of the rise: a few ulps of the level (1e-2 m) against a rise of 3e-4 m.
TEST(FluidLevel, SubmergedSphereLiftsTheLevelByItsVolume) {
  const double r = 2e-3, A = 1e-4, H = 0.01;
  const double V = 4.0 / 3.0 * M_PI * r * r * r;
  char level[256];
  std::snprintf(level, sizeof level, "liquid_level %.17g liquid_cross_section %.17g", H, A);
  for (const double z : {-0.01, H}) {
    char sphere[128];
    std::snprintf(sphere, sizeof sphere, "create_particle template s position (0,0,%.17g) fixed yes\n", z);
    double lo = H, hi = H + V / A;
    for (int k = 0; k < 200; ++k) {
      const double L = 0.5 * (lo + hi), h = std::clamp(L - z + r, 0.0, 2 * r);
      (A * (L - H) < M_PI * h * h * (3 * r - h) / 3 ? lo : hi) = L;
    }
    const double expected = 0.5 * (lo + hi);
    std::vector<double> levels;
    auto sim = testsupport::runDeck(heatDeck(r, sphere, "", level, 1e-3, 20),
                                    [&](const Simulation& s) { levels.push_back(*s.fluid()->level()); });
    const double rise = expected - H;
    const double errFirst = std::abs(levels.front() - expected) / rise, errLast = std::abs(levels.back() - expected) / rise;
    std::printf("sphere at z = %g m: level %.15g m after step 1, %.15g m after 20, closed form %.15g m (rise %.4g m; "
                "V / A = %.4g m), error %.1e / %.1e of the rise\n",
                z, levels.front(), levels.back(), expected, rise, V / A, errFirst, errLast);
    EXPECT_LT(errLast, 1e-12);
    if (z < H - r) {
      EXPECT_NEAR(rise, V / A, 1e-15);  // the closed form itself: the whole sphere
      EXPECT_LT(errFirst, 1e-12);
    } else {
      EXPECT_LT(rise, 0.75 * V / A);  // partly out of the liquid
      EXPECT_GT(rise, 0.5 * V / A);
    }
  }
}
