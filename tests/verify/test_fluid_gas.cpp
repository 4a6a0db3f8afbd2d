// Gas above, melt below (enable_cfd_coupling ... gas_temperature TG gas_heat_transfer_coefficient HG),
// against answers computed here, outside the code:
//   Lumped sphere in one medium: a fixed sphere (uniform model, h constant) relaxes as
//     T = Tm + (T0 - Tm) exp(-k t), k = h A / (m c), Tm and h of the medium it is in: the gas
//     above the level, the melt below it. Backward Euler's decay factor per step, 1 / (1 + dt k),
//     differs from exp(-dt k) by dt k^2 / 2 per unit time, so its error relative to the change
//     so far, T - T0, is at most dt k / 2 at any time (x e^-x / (1 - e^-x) <= 1): 5e-4 at
//     dt k = 1e-3. Tolerance 0.5 % of T - T0, ten times that bound.
//   Cut by the level: the centre at the level, half the surface in each medium: the same
//     closed form with h A = (h_l + h_g) A / 2 towards (h_l T_l + h_g T_g) / (h_l + h_g); the
//     gas's book is the integral of (h_g A / 2)(T_g - T) over the closed form.
//   Books: the gas's heat is heat in (the gas is held, an infinite reservoir): heat_in =
//     convected (liquid) + gas_heat, and the energy error stays below 1e-12.
//   Empty pool: with no liquid in the cells (initial_liquid_mass 0) a sphere below the level
//     meets no liquid: the liquid's book is 0 J exactly; with a gas it relaxes towards the gas.
//   Forces over an empty pool: a free sphere released at rest below the level falls as in
//     vacuum, z = z0 - g t^2 / 2, with a gas above and without (the gas exerts no force), and
//     with drag given; over a filled pool it sinks at g (1 - rho_f / rho). Velocity Verlet is
//     exact for a constant force, so the tolerance is 1e-12 m, round-off of 500 steps.
//   Default cell size: 4 largest diameters of the particles present or to come; a deck that
//     starts empty and charges pieces of radius r by a rate insertion gets cells of 8 r.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "support/deck_runner.hpp"

using namespace meltdem;

namespace {

constexpr double kR = 0.01, kRho = 7800, kC = 500, kT0 = 300;
constexpr double kTl = 1200, kHl = 2000;  // the melt
constexpr double kTg = 900, kHg = 400;    // the gas
const double kMass = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;
const double kArea = 4 * M_PI * kR * kR;

// Fixed steel spheres of 10 mm in a pool with its level at z = 0; `fluid` ends the
// enable_cfd_coupling line, `melting` (a line or empty) comes before it.
std::string deck(const std::string& spheres, const std::string& fluid, const std::string& melting, double dt, long steps) {
  char buf[4096];
  std::snprintf(buf, sizeof buf,
                "simulation_domain low (-0.1,-0.1,-0.1) high (0.1,0.1,0.1)\n"
                "materials {steel}\n"
                "material_properties steel density %g youngsModulus 2e8 poissonsRatio 0.3 coefficientRestitution 0.5 "
                "coefficientFriction 0.5 thermalConductivity 40 thermalCapacity %g latentHeat 270000 Tmelt 1800\n"
                "enable_heat_transfer initial_particle_temperature %g id heat\n"
                "%s"
                "enable_cfd_coupling fluid_temperature %g heat_transfer_coefficient %g fluid_density 7000 cell_size 0.05 "
                "liquid_level 0 %s\n"
                "enable_gravity direction (0,0,-1) magnitude 9.81\n"
                "particle_template id s material steel radius %g\n"
                "%s"
                "simulation_timestep %.17g\n"
                "simulate time_steps %ld\n",
                kRho, kC, kT0, melting.c_str(), kTl, kHl, fluid.c_str(), kR, spheres.c_str(), dt, steps);
  return buf;
}

const std::string kGas = "gas_temperature 900 gas_heat_transfer_coefficient 400";

double relaxed(double Tm, double k, double t) { return Tm + (kT0 - Tm) * std::exp(-k * t); }

}  // namespace

// Sphere 0 above the level in the gas, 1 below it in the melt, 2 cut by it at its centre.
TEST(FluidGas, GasAboveMeltBelowAgainstTheLumpedClosedForm) {
  const double kg = kHg * kArea / (kMass * kC), kl = kHl * kArea / (kMass * kC);
  const double kCut = 0.5 * (kl + kg), Tcut = (kHl * kTl + kHg * kTg) / (kHl + kHg);
  const double dt = 1e-3 / kl;  // dt k <= 1e-3 for every sphere
  const long steps = static_cast<long>(std::ceil(3 / kg / dt));
  const std::string spheres =
      "create_particle template s position (0,0,0.05) fixed yes\n"
      "create_particle template s position (0,0,-0.05) fixed yes\n"
      "create_particle template s position (0.05,0,0) fixed yes\n";
  double worst[3] = {0, 0, 0};
  auto sim = testsupport::runDeck(
      deck(spheres, "initial_liquid_mass 1 " + kGas, "", dt, steps), [&](const Simulation& s) {
        const ParticleStore& p = s.particles();
        const double* T = p.col<double>(p.registry().find("temperature"));
        const double t = s.time();
        for (int i = 0; i < p.nOwned(); ++i) {
          const double z = p.x()[i].z();
          const std::size_t id = z > 0 ? 0 : z < 0 ? 1 : 2;
          const double expected = id == 0 ? relaxed(kTg, kg, t) : id == 1 ? relaxed(kTl, kl, t) : relaxed(Tcut, kCut, t);
          if (t * std::min(kg, kl) > 1e-2) worst[id] = std::max(worst[id], std::abs(T[i] - expected) / std::abs(expected - kT0));
        }
      });
  const double t = sim->time();
  // The gas gave sphere 0 its whole gain, and sphere 2 the integral of hg A/2 (Tg - T).
  const double T0end = relaxed(kTg, kg, t);
  const double gasCut = kMass * kC * (T0end - kT0) +
           0.5 * kHg * kArea * ((kTg - Tcut) * t + (kT0 - Tcut) * -(1 - std::exp(-kCut * t)) / kCut);
  const HeatBooks b = sim->heatBooks();
  std::printf("gas above (k %.4g 1/s): worst |T - closed form| %.2e of T - T0; melt below (k %.4g): %.2e; cut by the level: "
              "%.2e (bound dt k / 2 = %.1e)\n", kg, worst[0], kl, worst[1], worst[2], 0.5 * dt * kl);
  std::printf("books after %.4g s: heat_in %.10g J = convected %.10g J + gas %.10g J (closed form of the gas %.10g J, "
              "%.2e), energy error %.2e\n", t, b.heatIn, b.convected, b.gasHeat, gasCut, std::abs(b.gasHeat - gasCut) / gasCut,
              b.energyError());
  for (double w : worst) EXPECT_LT(w, 5e-3);
  EXPECT_NEAR(b.heatIn, b.convected + b.gasHeat, 1e-12 * b.heatIn);
  EXPECT_LT(std::abs(b.gasHeat - gasCut) / gasCut, 5e-3);
  EXPECT_GT(b.gasHeat, 0);
  EXPECT_LT(std::abs(b.energyError()), 1e-12);
}

// A level over an empty pool (initial_liquid_mass 0, melting on, as in a kiln deck): the
// sphere below it meets no liquid. Without a gas it keeps T0 exactly; with one it relaxes
// towards the gas. Either way the liquid's book gets 0 J exactly.
TEST(FluidGas, LevelOverAnEmptyPoolConvectsNothingAsLiquid) {
  const double kg = kHg * kArea / (kMass * kC);
  const double dt = 1e-3 / kg;
  const long steps = 2000;
  const std::string sphere = "create_particle template s position (0,0,-0.05) fixed yes\n";
  const std::string melting = "enable_particle_melting minimum_radius 1e-4\n";
  for (const bool gas : {false, true}) {
    double worst = 0;
    auto sim = testsupport::runDeck(deck(sphere, gas ? kGas : "", melting, dt, steps), [&](const Simulation& s) {
      const ParticleStore& p = s.particles();
      const double T = p.col<double>(p.registry().find("temperature"))[0];
      worst = std::max(worst, gas ? std::abs(T - relaxed(kTg, kg, s.time())) / (relaxed(kTg, kg, s.time()) - kT0)
                                  : std::abs(T - kT0));
    });
    const HeatBooks b = sim->heatBooks();
    std::printf("empty pool, %s: convected %.17g J, gas %.10g J, heat_in %.10g J, worst %s %.2e, energy error %.2e, "
                "mass error %.2e\n", gas ? "gas above" : "no gas", b.convected, b.gasHeat, b.heatIn,
                gas ? "|T - closed form| / (T - T0)" : "|T - T0| (K)", worst, b.energyError(), b.massError());
    EXPECT_EQ(b.convected, 0.0);
    EXPECT_EQ(b.liquidMass, 0.0);
    EXPECT_LT(std::abs(b.energyError()), 1e-12);
    if (gas) {
      EXPECT_LT(worst, 5e-3);
      EXPECT_EQ(b.heatIn, b.gasHeat);
    } else {
      EXPECT_EQ(worst, 0.0);
      EXPECT_EQ(b.heatIn, 0.0);
    }
  }
}

// A sphere released at rest 3 cm below the level (wholly under it for the 0.05 s run). Over
// an empty pool no liquid pushes or drags it, whatever the gas (fluid_viscosity given, so the
// drag would act if the liquid did); over a filled pool (no viscosity) buoyancy alone acts.
TEST(FluidGas, EmptyPoolExertsNoForceFilledPoolBuoys) {
  const double z0 = -0.03, g = 9.81, dt = 1e-4;
  const long steps = 500;
  const std::string sphere = "create_particle template s position (0,0,-0.03)\n";
  struct Case {
    const char* name;
    std::string fluid;
    double accel;
  };
  const Case cases[] = {{"empty pool, no gas", "fluid_viscosity 0.006", g},
                        {"empty pool, gas above", "fluid_viscosity 0.006 " + kGas, g},
                        {"filled pool", "initial_liquid_mass 1", g * (1 - 7000 / kRho)}};
  for (const Case& c : cases) {
    double worst = 0;
    auto sim = testsupport::runDeck(deck(sphere, c.fluid, "", dt, steps), [&](const Simulation& s) {
      const double t = s.time();
      worst = std::max(worst, std::abs(s.particles().x()[0].z() - (z0 - 0.5 * c.accel * t * t)));
    });
    const double t = sim->time(), z = sim->particles().x()[0].z();
    std::printf("%s: z(%.3g s) = %.12g m, closed form (a = %.6g m/s^2) %.12g m, worst |z - closed form| %.2e m\n", c.name,
                t, z, c.accel, z0 - 0.5 * c.accel * t * t, worst);
    EXPECT_LT(worst, 1e-12) << c.name;
    EXPECT_NEAR(t, steps * dt, 1e-12);
  }
}

// No particle at the first simulate; a rate insertion charges pieces of 6 mm radius: the
// default cell is 4 of their diameters, 48 mm (it was the whole domain, 0.2 m).
TEST(FluidGas, DeckThatStartsEmptyGetsCellsFromItsTemplates) {
  const double r = 0.006;
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "simulation_domain low (-0.1,-0.1,-0.1) high (0.1,0.1,0.1)\n"
                "materials {steel}\n"
                "material_properties steel density 7800 youngsModulus 2e8 poissonsRatio 0.3 coefficientRestitution 0.5 "
                "coefficientFriction 0.5 thermalConductivity 40 thermalCapacity 500\n"
                "enable_heat_transfer initial_particle_temperature 300 id heat\n"
                "enable_cfd_coupling fluid_temperature 1200 heat_transfer_coefficient 100\n"
                "particle_template id small material steel radius 0.004\n"
                "particle_template id big material steel radius %g\n"
                "particle_distribution id mix templates {small,big} fractions {0.5,0.5}\n"
                "region id top type block low (-0.08,-0.08,0.02) high (0.08,0.08,0.08)\n"
                "insertion mode rate_in_region id charge region top particle_distribution mix particle_rate 1000 "
                "insert_every_time 0.001 end_time 0.003\n"
                "simulation_timestep 2e-5\n"
                "simulate time_steps 200\n",
                r);
  auto sim = testsupport::runDeck(buf);
  const fluid::FluidCells* cells = sim->fluid()->cells();
  ASSERT_NE(cells, nullptr);
  std::printf("empty start: %lld particles charged, cell size %.6g m (8 r = %.6g m), %d cells\n",
              static_cast<long long>(sim->insertions().at(0)->inserted()), cells->grid.dx, 8 * r, cells->grid.count());
  EXPECT_EQ(cells->grid.dx, 8 * r);
  EXPECT_GT(sim->insertions().at(0)->inserted(), 0);
}
