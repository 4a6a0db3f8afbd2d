// Liquid cells and solidification (seed: enable_liquid_solidification) against numbers from
// outside the code:
//  - uniform model, a particle below Tmelt in a hotter held fluid with constant h: the mass
//    grown in one step is alpha q dt / L with q the backward-Euler convective rate computed
//    here by hand, and the temperature is the mixing value with the latent heat released;
//  - shell model, a cold steel sphere in liquid steel 100 K above Tmelt (scrap in hot
//    metal, Penz et al. 2019): a frozen shell first grows past the initial radius, then
//    remelts and the sphere melts away; mass and energy books close (1e-12, 1e-10) at two
//    time steps; with a tiny initial_liquid_mass the growth is capped at exactly the liquid
//    of the cell;
//  - extremes: a particle that would melt more than its mass in one step leaves cleanly with
//    its energy booked; minimum_volume above a particle's volume at insertion is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/timer.hpp"
#include "support/deck_runner.hpp"
#include "support/expect_refused.hpp"

using namespace meltdem;

namespace {
struct Ball {
  double rho, k, c, L, Tm, R, T0;
};

std::string deck(const Ball& b, const std::string& heat, const std::string& melt, const std::string& fluid,
                 const std::string& extra, double dt, const std::string& run, double half = 0.05) {
  char buf[4096];
  std::snprintf(buf, sizeof buf,
                "simulation_domain low (-%g,-%g,-%g) high (%g,%g,%g)\n"
                "materials {m}\n"
                "material_properties m density %g youngsModulus 1e7 poissonsRatio 0.3 coefficientRestitution 0.5 "
                "coefficientFriction 0.5 thermalConductivity %g thermalCapacity %g latentHeat %g Tmelt %g\n"
                "enable_heat_transfer initial_particle_temperature %g id heat %s\n"
                "enable_particle_melting %s\n"
                "enable_cfd_coupling model builtin %s\n"
                "particle_template id s material m radius %g\n"
                "create_particle template s position (0,0,0) fixed yes\n"
                "%s"
                "simulation_timestep %g\n"
                "%s",
                half, half, half, half, half, half, b.rho, b.k, b.c, b.L, b.Tm, b.T0, heat.c_str(), melt.c_str(),
                fluid.c_str(), b.R, extra.c_str(), dt, run.c_str());
  return buf;
}

double temperatureOf(const Simulation& s) {
  const auto& p = s.particles();
  return p.col<double>(p.registry().find("temperature"))[0];
}
}  // namespace

TEST(Solidification, UniformGrowthOverOneStepIsAlphaQDtOverL) {
  const WallTimer t;
  const Ball b{917, 2.2, 2100, 334e3, 273.15, 0.005, 200};
  const double h = 500, Tf = 280, alpha = 0.5, dt = 1e-3;
  const std::string fluid = "fluid_temperature 280 heat_transfer_coefficient 500 initial_liquid_mass 1";
  auto sim = testsupport::runDeck(deck(b, "", "minimum_radius 1e-5 enable_liquid_solidification yes attenuate_solidification 0.5",
                                       fluid, "", dt, "simulate time_steps 1\n"));
  // By hand: C dT/dt = hA (Tf - T) backward Euler, q = hA (Tf - T1), g = alpha q dt / L.
  const double m0 = b.rho * 4.0 / 3.0 * M_PI * b.R * b.R * b.R, C = m0 * b.c, hA = h * 4 * M_PI * b.R * b.R;
  const double T1 = (C * b.T0 + dt * hA * Tf) / (C + dt * hA);
  const double q = hA * (Tf - T1), g = alpha * q * dt / b.L;
  const double T2 = (m0 * b.c * T1 + g * (b.c * b.Tm + b.L)) / ((m0 + g) * b.c);
  const double grown = sim->particles().mass()[0] - m0;
  const HeatBooks hb = sim->heatBooks();
  const double errG = std::abs(grown / g - 1), errT = std::abs(temperatureOf(*sim) - T2) / (T2 - b.T0);
  std::printf("uniform growth: %.6e kg in one step, alpha q dt / L = %.6e kg (err %.1e), T %.9f K vs %.9f (err %.1e of the rise), "
              "solidified column %.6e, mass error %.1e, energy error %.1e, wall %.3f s\n",
              grown, g, errG, temperatureOf(*sim), T2, errT, hb.solidifiedMass, hb.massError(), hb.energyError(), t.seconds());
  // The mass difference m1 - m0 loses ~ m0/g ~ 1e4 ulps of m0's rounding: 1e-9 of g.
  EXPECT_LT(errG, 1e-9);
  EXPECT_LT(errT, 1e-9);
  EXPECT_NEAR(hb.solidifiedMass / g, 1.0, 1e-12);
  EXPECT_LT(std::abs(hb.massError()), 1e-12);
  EXPECT_LT(std::abs(hb.energyError()), 1e-10);
  const double r = sim->particles().radius()[0];
  EXPECT_NEAR(r, std::cbrt(3 * (m0 + g) / (4 * M_PI * b.rho)), 1e-15);  // constant density
}

namespace {
struct ShellRun {
  double maxRadius = 0, goneAt = -1, maxRadiusAt = 0, minLiquid = 1e300;
  HeatBooks books;
  double worstMass = 0, worstEnergy = 0;
};

ShellRun scrap(double dt, double liquidPerCell, double endTime, double minimumRadius = 1e-3) {
  const Ball b{7800, 30, 600, 270e3, 1800, 0.025, 300};
  const std::string fluid = "fluid_temperature 1900 heat_transfer_coefficient 5000 cell_size 0.1 initial_liquid_mass " +
                            std::to_string(liquidPerCell);
  ShellRun out;
  auto sim = testsupport::runDeck(
      deck(b, "internal_temperature_model shell number_of_shells 10",
           "minimum_radius " + std::to_string(minimumRadius) + " enable_liquid_solidification yes", fluid,
           "", dt, "simulate time " + std::to_string(endTime) + "\n"),
      [&](const Simulation& s) {
        if (s.particles().nOwned() == 0) {
          if (out.goneAt < 0) out.goneAt = s.time();
        } else if (s.particles().radius()[0] > out.maxRadius) {
          out.maxRadius = s.particles().radius()[0];
          out.maxRadiusAt = s.time();
        }
        if (s.step() % 50 == 0) {
          const HeatBooks hb = s.heatBooks();
          out.worstMass = std::max(out.worstMass, std::abs(hb.massError()));
          out.worstEnergy = std::max(out.worstEnergy, std::abs(hb.energyError()));
          out.minLiquid = std::min(out.minLiquid, hb.liquidMass);
        }
      });
  out.books = sim->heatBooks();
  out.worstMass = std::max(out.worstMass, std::abs(out.books.massError()));
  out.worstEnergy = std::max(out.worstEnergy, std::abs(out.books.energyError()));
  return out;
}
}  // namespace

// Freeze then remelt: the shell grows while the surface is below Tmelt, then the sphere
// heats through and melts; the quasi-steady melting estimate rho L R0 / (h dT) = 105 s for
// the sphere at Tmelt (an energy balance of the surface) bounds the melting stage from below once heated.
TEST(Solidification, ShellScrapFreezesThenRemeltsWithBooksClosed) {
  const double R0 = 0.025, m0 = 7800 * 4.0 / 3.0 * M_PI * R0 * R0 * R0;
  for (double dt : {0.02, 0.05}) {
    const WallTimer t;
    const ShellRun r = scrap(dt, 20.0, 260);
    // Remelting from the largest radius at the quasi-steady rate rho L dr/dt = h dT.
    const double remelt = 7800 * 270e3 * r.maxRadius / (5000 * 100);
    std::printf("scrap dt %.2f s: shell grows to r = %.3f mm (R0 25 mm) at t = %.1f s, solidified %.4e kg, gone at %.1f s: "
                "remelt %.1f s vs quasi-steady rho L r_max / (h dT) = %.1f s (err %.2f), worst mass error %.1e, "
                "worst energy error %.1e, wall %.2f s\n",
                dt, 1e3 * r.maxRadius, r.maxRadiusAt, r.books.solidifiedMass, r.goneAt, r.goneAt - r.maxRadiusAt, remelt,
                (r.goneAt - r.maxRadiusAt) / remelt - 1, r.worstMass, r.worstEnergy, t.seconds());
    EXPECT_GT(r.maxRadius, 1.05 * R0) << "no frozen shell grew";
    EXPECT_GT(r.books.solidifiedMass, 0.1 * m0);
    ASSERT_GT(r.goneAt, 0) << "the sphere should have melted away";
    // 25 %: the estimate takes the sphere at Tmelt throughout; its core is still cold when
    // the shell is largest, and the last cell melts on the external flux alone.
    EXPECT_NEAR((r.goneAt - r.maxRadiusAt) / remelt, 1.0, 0.25);
    EXPECT_LT(r.worstMass, 1e-12);
    EXPECT_LT(r.worstEnergy, 1e-10);
    // Everything that was solid or liquid is liquid at the end, all of it as melt: the
    // remnant melted to nothing before it was removed.
    EXPECT_NEAR(r.books.liquidMass / (m0 + 20.0), 1.0, 1e-12);
    EXPECT_EQ(r.books.removedMass, 0.0);
  }
}

TEST(Solidification, TinyLiquidInventoryCapsTheGrowthExactly) {
  const WallTimer t;
  const double liquid = 1e-3;  // kg in the one cell, far less than the shell would take
  const ShellRun r = scrap(0.05, liquid, 20);
  std::printf("capped: solidified %.17g kg of %.17g kg of liquid (rel err %.1e), least liquid seen %.3e kg, max r %.4f mm, "
              "mass error %.1e, energy error %.1e, wall %.2f s\n",
              r.books.solidifiedMass, liquid, r.books.solidifiedMass / liquid - 1, r.minLiquid, 1e3 * r.maxRadius, r.worstMass,
              r.worstEnergy, t.seconds());
  EXPECT_NEAR(r.books.solidifiedMass / liquid, 1.0, 1e-12);
  EXPECT_GE(r.minLiquid, 0.0);
  EXPECT_LT(r.minLiquid, 1e-12 * liquid) << "the cell should run dry";
  EXPECT_LT(r.worstMass, 1e-12);
  EXPECT_LT(r.worstEnergy, 1e-10);
}

TEST(Solidification, ParticleMeltingMoreThanItsMassInOneStepLeavesCleanly) {
  const WallTimer t;
  const Ball b{917, 2.2, 2100, 334e3, 273.15, 0.002, 273.15};
  const double m0 = b.rho * 4.0 / 3.0 * M_PI * b.R * b.R * b.R;
  bool finite = true;
  auto sim = testsupport::runDeck(
      deck(b, "", "minimum_volume 1e-12", "fluid_temperature 300 heat_transfer_coefficient 0", "set particle_property heat_source 1e9\n",
           1e-3, "simulate time_steps 3\n"),
      [&](const Simulation& s) {
        for (int i = 0; i < s.particles().nOwned(); ++i)
          finite = finite && std::isfinite(s.particles().mass()[i]) && s.particles().mass()[i] >= 0 && s.particles().radius()[i] >= 0;
      });
  const HeatBooks hb = sim->heatBooks();
  std::printf("1 GW on %.3e kg: %d particle(s) left, molten %.6e, liquid %.6e, removed %.1e kg, mass error %.1e, energy error %.1e, "
              "wall %.3f s\n",
              m0, sim->particles().nOwned(), hb.moltenMass, hb.liquidMass, hb.removedMass, hb.massError(), hb.energyError(), t.seconds());
  EXPECT_TRUE(finite);
  EXPECT_EQ(sim->particles().nOwned(), 0);
  EXPECT_NEAR(hb.liquidMass / m0, 1.0, 1e-12);
  EXPECT_LT(std::abs(hb.massError()), 1e-12);
  EXPECT_LT(std::abs(hb.energyError()), 1e-10);
  EXPECT_EQ(sim->summary().meltedParticles, 1);
}

TEST(Solidification, MinimumVolumeAboveAnInsertedParticleIsRefused) {
  const Ball b{917, 2.2, 2100, 334e3, 273.15, 0.002, 260};
  testsupport::expectRefused(deck(b, "", "minimum_volume 1e-6", "fluid_temperature 300 heat_transfer_coefficient 10", "", 1e-3,
                                  "simulate time_steps 1\n"),
                             {"test.in:5:1", "below the deletion threshold"});
}

namespace {
// A tin bed of 2 x 2 x 2 fixed spheres on a plate at 480 K, in gas at 600 K (above Tmelt
// 505 K) and no liquid anywhere (initial_liquid_mass 0). `flag` is appended to
// enable_particle_melting.
std::string dryBed(const std::string& model, const std::string& flag) {
  std::string d =
      "simulation_domain low (-0.02,-0.02,0) high (0.02,0.02,0.04)\n"
      "materials {tin}\n"
      "material_properties tin density 7300 youngsModulus 5e7 poissonsRatio 0.3 coefficientRestitution 0.5 "
      "coefficientFriction 0.5 thermalConductivity 67 thermalCapacity 230 latentHeat 59e3 Tmelt 505\n"
      "primitive_wall id plate material tin type plane normal_axis z offset 0 temperature 480\n"
      "enable_heat_transfer initial_particle_temperature 300 id heat " +
      model +
      "\n"
      "enable_particle_melting minimum_radius 1e-4" +
      flag +
      "\n"
      "enable_cfd_coupling model builtin fluid_temperature 600 heat_transfer_coefficient 200 initial_liquid_mass 0 "
      "cell_size 0.01\n"
      "particle_template id s material tin radius 0.005\n";
  for (int k = 0; k < 8; ++k) {
    char buf[160];
    // Overlapping by 1 % of a radius, the bottom layer on the plate: contacts conduct.
    std::snprintf(buf, sizeof buf, "create_particle template s position (%g,%g,%g) fixed yes\n", (k & 1 ? 1 : -1) * 0.00495,
                  (k & 2 ? 1 : -1) * 0.00495, (k & 4 ? 0.01485 : 0.00495));
    d += buf;
  }
  return d + "simulation_timestep 1e-4\nsimulate time 0.2\n";
}
}  // namespace

// Solidification needs liquid: a deck with enable_liquid_solidification and no liquid in
// any cell runs the same bits as without it (issue 32 item 3). Compared bit for bit:
// every temperature (shells too), mass, radius and the heat books. Before the fix the flag
// held every cold shell surface in the hot gas at Tmelt from step 1.
TEST(Solidification, NoLiquidToFreezeGivesTheSameBitsAsWithoutTheFlag) {
  for (const std::string model : {"internal_temperature_model shell number_of_shells 5", "internal_temperature_model uniform"}) {
    const WallTimer t;
    auto off = testsupport::runDeck(dryBed(model, ""));
    auto on = testsupport::runDeck(dryBed(model, " enable_liquid_solidification yes"));
    const ParticleStore& a = off->particles();
    const ParticleStore& b = on->particles();
    ASSERT_EQ(a.nOwned(), b.nOwned());
    std::vector<std::string> fields{"temperature"};
    if (model.find("shell") != std::string::npos) fields.push_back("shell_temperature");
    int differ = 0;
    for (const std::string& f : fields) {
      const FieldId fa = a.registry().find(f), fb = b.registry().find(f);
      const int w = a.registry().info(fa).width;
      for (int k = 0; k < a.nOwned() * w; ++k) differ += a.col<double>(fa)[k] != b.col<double>(fb)[k];
    }
    for (int i = 0; i < a.nOwned(); ++i) differ += (a.mass()[i] != b.mass()[i]) + (a.radius()[i] != b.radius()[i]);
    const HeatBooks ha = off->heatBooks(), hb = on->heatBooks();
    std::printf("%s: %d values differ; mean T %.17g vs %.17g K, max T %.6f K (Tmelt 505), wall heat %.17g vs %.17g J, "
                "molten %.3e kg, solidified %.3e kg, wall %.2f s\n",
                model.c_str(), differ, ha.meanT, hb.meanT, hb.maxT, ha.wallHeat, hb.wallHeat, hb.moltenMass, hb.solidifiedMass,
                t.seconds());
    EXPECT_EQ(differ, 0);
    EXPECT_EQ(ha.meanT, hb.meanT);
    EXPECT_EQ(ha.wallHeat, hb.wallHeat);
    EXPECT_EQ(ha.convected, hb.convected);
    EXPECT_EQ(ha.thermalEnergy, hb.thermalEnergy);
    EXPECT_EQ(hb.solidifiedMass, 0.0);
    // The deck stays dry: nothing melted, so no cell ever held liquid to freeze.
    EXPECT_EQ(hb.moltenMass, 0.0);
    EXPECT_GT(hb.wallHeat, 0.0) << "the plate should heat the bed";
  }
}

// A remnant below minimum_radius keeps melting until its mass is gone (issue 32 item 1):
// the scrap piece above at the threshold 5 mm (the scene's) and 0.5 mm. Melt-out must not
// depend on it beyond 0.5 % (before, the piece was deleted at the threshold: gone at
// 161.35 s with 5 mm, 180.20 s with 0.5 mm, 10 % apart), and every kilogram is melt:
// molten = initial + frozen-on to 1e-12, removed 0.
TEST(Solidification, RemnantMeltsOutWhateverTheThreshold) {
  const double R0 = 0.025, m0 = 7800 * 4.0 / 3.0 * M_PI * R0 * R0 * R0;
  double gone[2] = {0, 0};
  int k = 0;
  for (double rmin : {5e-3, 5e-4}) {
    const WallTimer t;
    const ShellRun r = scrap(0.05, 20.0, 260, rmin);
    gone[k++] = r.goneAt;
    std::printf("minimum_radius %.1e m: melted out at %.2f s, molten %.12e kg = initial %.12e + frozen %.12e (rel err %.1e), "
                "removed %.1e kg, worst mass error %.1e, worst energy error %.1e, wall %.2f s\n",
                rmin, r.goneAt, r.books.moltenMass, m0, r.books.solidifiedMass,
                r.books.moltenMass / (m0 + r.books.solidifiedMass) - 1, r.books.removedMass, r.worstMass, r.worstEnergy, t.seconds());
    ASSERT_GT(r.goneAt, 0) << "the piece should have melted out";
    EXPECT_NEAR(r.books.moltenMass / (m0 + r.books.solidifiedMass), 1.0, 1e-12);
    EXPECT_EQ(r.books.removedMass, 0.0);
    EXPECT_LT(r.worstMass, 1e-12);
    EXPECT_LT(r.worstEnergy, 1e-10);
  }
  std::printf("melt-out at 5 mm vs 0.5 mm: %.3f vs %.3f s (%.2e relative)\n", gone[0], gone[1], gone[0] / gone[1] - 1);
  EXPECT_NEAR(gone[0] / gone[1], 1.0, 5e-3);
}
