// Thermal radiation from the deck (enable_heat_transfer ... enable_radiation yes) against
// closed forms. Steel-like spheres (softened: E = 1 kPa, so the Rayleigh time allows the
// millisecond steps; they never touch), R = 1 mm, rho = 7800, c = 500: C = m c = 1.634e-2 J/K,
// A = 4 pi R^2. The uniform model's heat update is forward Euler, so errors fall as dt.
//   * one sphere into 0 K surroundings: T(t) = T0 (1 + 3 k T0^3 t)^(-1/3), k = eps sigma A / C;
//   * into surroundings at Te: t(T) = (P(T0) - P(T)) / k,
//       P(T) = (ln((T - Te)/(T + Te)) - 2 atan(T/Te)) / (4 Te^3)   (dP/dT = 1/(T^4 - Te^4));
//   * two spheres: one step against the closed rate (pair sigma g A F (T2^4 - T1^4), F from
//     the table, g = eps1 eps2 / (1 - (1 - eps1)(1 - eps2) F^2) the share of one sphere's
//     emission the other absorbs after the reflections between them (Gebhart's factor of a
//     pair in black surroundings, each seeing the other with F); the rest of the view to the
//     surroundings), and the books closing to round-off over many steps.
// Walls, seen through the far field's rays, are checked in test_radiation_enclosure.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

#include "support/deck_runner.hpp"
#include "support/expect_refused.hpp"
#include "support/temp_dir.hpp"
#include "thermal/radiation_network.hpp"
#include "thermal/view_factor.hpp"

using namespace meltdem;
using namespace meltdem::thermal;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kR = 1e-3, kRho = 7800, kC = 500;
const double kCap = kRho * 4.0 / 3.0 * kPi * kR * kR * kR * kC;
const double kArea = 4 * kPi * kR * kR;

std::string fmt(const char* f, auto... v) {
  char b[4096];
  std::snprintf(b, sizeof b, f, v...);
  return b;
}

// Materials a (eps 0.8) and b (eps 0.6); the deck's heat line and particles follow.
std::string head(const std::string& heat) {
  return fmt("simulation_domain low (-0.02,-0.02,-0.02) high (0.02,0.02,0.02)\n"
             "materials {a,b}\n"
             "material_properties a density %g youngsModulus 1e3 poissonsRatio 0.3 coefficientRestitution 0.5 "
             "coefficientFriction 0.5 thermalConductivity 40 thermalCapacity %g emissivity 0.8\n"
             "material_properties b density %g youngsModulus 1e3 poissonsRatio 0.3 coefficientRestitution 0.5 "
             "coefficientFriction 0.5 thermalConductivity 40 thermalCapacity %g emissivity 0.6\n"
             "%s\n"
             "particle_template id pa material a radius %g\n"
             "particle_template id pb material b radius %g\n",
             kRho, kC, kRho, kC, heat.c_str(), kR, kR);
}

double temperatureOf(const Simulation& sim, std::int64_t id) {
  const auto& p = sim.particles();
  const int i = testsupport::findId(p, id);  // create_particle numbers from 1
  EXPECT_GE(i, 0);
  if (i < 0) return -1;
  return p.col<double>(p.registry().find("temperature"))[i];
}

// One sphere cooling from T0 for `steps` steps of dt into surroundings at Te (0: space);
// extra: more enable_heat_transfer keywords.
double coolOne(double T0, double Te, double dt, int steps, const std::string& extra = "") {
  const std::string deck =
      head(fmt("enable_heat_transfer initial_particle_temperature %g enable_radiation yes surroundings_temperature %g%s", T0,
               Te, extra.c_str())) +
      fmt("create_particle template pa position (0,0,0)\nsimulation_timestep %g\nsimulate time_steps %d\n", dt, steps);
  auto sim = testsupport::runDeck(deck);
  EXPECT_LT(std::abs(sim->heatBooks().energyError()), 1e-12);
  return temperatureOf(*sim, 1);
}
}  // namespace

// Tolerance: forward Euler's global error is first order in dt; at dt = 1 ms and t = 5 s
// (T falls from 1500 K to 1069 K) it is 2.9e-5 relative (measured); 1e-4 bounds it with
// margin, and the error must halve (ratio 2 +- 0.1) when dt halves: the scheme's own order.
TEST(Radiation, SphereCoolsIntoSpaceAsTheClosedForm) {
  const double T0 = 1500, t = 5, k = 0.8 * kStefanBoltzmann * kArea / kCap;
  const double exact = T0 * std::pow(1 + 3 * k * T0 * T0 * T0 * t, -1.0 / 3);
  double prev = 0;
  for (int level = 0; level < 3; ++level) {
    const double dt = 2e-3 / (1 << level);
    const double T = coolOne(T0, 0, dt, static_cast<int>(std::lround(t / dt)));
    const double err = std::abs(T - exact) / exact;
    std::printf("into 0 K, dt %.1e s: T(5 s) = %.6f K vs %.6f K, rel err %.3e%s\n", dt, T, exact, err,
                level ? fmt(", ratio %.3f", prev / err).c_str() : "");
    if (level == 1) {
      EXPECT_LT(err, 1e-4);
    }
    if (level > 0) {
      EXPECT_NEAR(prev / err, 2.0, 0.1);
    }
    prev = err;
  }
}

// As above; the error in t(T) at dt = 1 ms is 1.1e-4 relative (measured), bounded by 3e-4.
TEST(Radiation, SphereCoolsTowardsSurroundingsAsTheClosedFormTime) {
  const double T0 = 1500, Te = 500, k = 0.8 * kStefanBoltzmann * kArea / kCap, t = 8;
  auto P = [&](double T) { return (std::log((T - Te) / (T + Te)) - 2 * std::atan(T / Te)) / (4 * Te * Te * Te); };
  double prev = 0;
  for (int level = 0; level < 3; ++level) {
    const double dt = 2e-3 / (1 << level);
    const double T = coolOne(T0, Te, dt, static_cast<int>(std::lround(t / dt)));
    const double tOfT = (P(T0) - P(T)) / k;
    const double err = std::abs(tOfT - t) / t;
    std::printf("into %g K, dt %.1e s: T(8 s) = %.6f K, closed-form t(T) = %.6f s, rel err %.3e%s\n", Te, dt, T, tOfT, err,
                level ? fmt(", ratio %.3f", prev / err).c_str() : "");
    if (level == 1) {
      EXPECT_LT(err, 3e-4);
    }
    if (level > 0) {
      EXPECT_NEAR(prev / err, 2.0, 0.1);
    }
    prev = err;
  }
}

// radiation_interval K holds the rates over K steps: for one sphere, forward Euler with the
// step K dt (the first interval one step shorter, the phase being the step count's). At
// dt = 0.1 ms over 5 s (50,000 steps): the error of T(5 s) must grow as K (ratio 10 +- 10 %
// per decade: the first order of the held step), match that of K = 1 at the step K dt
// within 5 % (the shorter first interval and the last one), and the difference from K = 1
// at dt, relative to the temperature change T0 - T, must stay below the documented bound
// (K - 1) dt / (2 tau0), tau0 = C / (4 eps sigma A T0^3) = 2.1 s at 1500 K.
TEST(Radiation, IntervalErrorGrowsAsTheHeldStep) {
  const double T0 = 1500, t = 5, dt = 1e-4, k = 0.8 * kStefanBoltzmann * kArea / kCap;
  const double exact = T0 * std::pow(1 + 3 * k * T0 * T0 * T0 * t, -1.0 / 3);
  const double tau0 = kCap / (4 * 0.8 * kStefanBoltzmann * kArea * T0 * T0 * T0);
  const int steps = static_cast<int>(std::lround(t / dt));
  const double T1 = coolOne(T0, 0, dt, steps, " radiation_interval 1");
  double prev = std::abs(T1 - exact) / exact;
  std::printf("K 1, dt %.0e s: T(5 s) = %.6f K, rel err %.3e\n", dt, T1, prev);
  for (const int K : {10, 100}) {
    const double T = coolOne(T0, 0, dt, steps, fmt(" radiation_interval %d", K));
    const double err = std::abs(T - exact) / exact;
    const double big = coolOne(T0, 0, K * dt, steps / K, " radiation_interval 1");
    const double errBig = std::abs(big - exact) / exact;
    const double held = std::abs(T - T1) / (T0 - T1), bound = (K - 1) * dt / (2 * tau0);
    std::printf("K %d: rel err %.3e (ratio %.3f), K = 1 at dt %.0e s: %.3e; |T - T(K=1)| / (T0 - T) = %.3e, bound %.3e\n",
                K, err, err / prev, K * dt, errBig, held, bound);
    EXPECT_NEAR(err / prev, 10.0, 1.0);
    EXPECT_NEAR(err / errBig, 1.0, 0.05);
    EXPECT_LT(held, bound);
    prev = err;
  }
}

// One step is forward Euler from the initial temperatures, so the closed rates give the
// new temperatures to round-off: tolerance 1e-11 relative on the temperature change (one
// unit in the last place of 1500 K, 2.3e-13 K, is already 1.3e-12 of the hot sphere's).
TEST(Radiation, TwoSpheresExchangeTheClosedRate) {
  const double T1 = 1500, T2 = 500, d = 3e-3, dt = 1e-3;
  const std::string deck =
      head("enable_heat_transfer initial_particle_temperature 500 enable_radiation yes max_relative_radius 3 "
           "surroundings_temperature 0") +
      fmt("create_particle template pa position (0,0,0)\ncreate_particle template pb position (%g,0,0)\n"
          "set particle_property temperature %g region hot\nneighbor_skin 1.2e-3\nsimulation_timestep %g\n",
          d, T1, dt);
  const std::string withRegion = deck.substr(0, deck.find("set particle_property")) +
                                 "region id hot type block low (-0.002,-0.002,-0.002) high (0.001,0.002,0.002)\n" +
                                 deck.substr(deck.find("set particle_property"));
  auto one = testsupport::runDeck(withRegion + "simulate time_steps 1\n");
  const ViewFactorTable table;
  const double AF = table.exchangeArea(kR, kR, d), F = AF / kArea;
  const double g = 0.8 * 0.6 / (1 - 0.2 * 0.4 * F * F);
  const double pair = kStefanBoltzmann * g * AF * (std::pow(T2, 4) - std::pow(T1, 4));  // into sphere 1
  const double env1 = -kStefanBoltzmann * 0.8 * kArea * (1 - F) * std::pow(T1, 4);
  const double env2 = -kStefanBoltzmann * 0.6 * kArea * (1 - F) * std::pow(T2, 4);
  const double want1 = dt * (pair + env1) / kCap, want2 = dt * (-pair + env2) / kCap;
  const double got1 = temperatureOf(*one, 1) - T1, got2 = temperatureOf(*one, 2) - T2;
  std::printf("two spheres, d = 3 R: F = %.5f (quadrature %.5f); dT1 %.9e vs %.9e, dT2 %.9e vs %.9e; net pair rate %.4e W\n", F,
              sphereToSphere(kR, kR, d), got1, want1, got2, want2, pair);
  EXPECT_NEAR(got1, want1, 1e-11 * std::abs(want1));
  EXPECT_NEAR(got2, want2, 1e-11 * std::abs(want2));
  // The log's split: no wall, so all of radiated went to the surroundings; the cold sphere
  // gained -pair dt from the hot one (the only particle with a net gain from the pair).
  const HeatBooks b1 = one->heatBooks();
  EXPECT_EQ(b1.radiatedSurroundings, b1.radiated);
  EXPECT_NEAR(b1.radiatedPairs, -pair * dt, 1e-12 * std::abs(pair * dt));
  // 20,000 steps: the books (thermal energy + radiated = reference) close to round-off.
  auto many = testsupport::runDeck(withRegion + "simulate time_steps 20000\n");
  const HeatBooks b = many->heatBooks();
  std::printf("after 20 s: T1 %.3f K, T2 %.3f K, radiated %.6e J, energy error %.2e\n", temperatureOf(*many, 1),
              temperatureOf(*many, 2), b.radiated, b.energyError());
  EXPECT_LT(std::abs(b.energyError()), 1e-12);
  EXPECT_GT(b.radiated, 0);
}

// The pair geometry is cached at reference positions that follow each particle within
// kRefresh of its radius. Sphere 2 moves away from the fixed sphere 1 at 1.3 mm/s (1.3e-3
// R per step) from 2.5 R to about 3.4 R; the rate of step N + 1 (the difference of runs of N and
// N + 1 steps, forward Euler from the temperatures of step N) must lie within the spread of
// the closed rate over distances within kRefresh R of the true one (the reference lag),
// plus round-off (1e-12 relative), and the books close to round-off.
TEST(Radiation, MovingPairStaysWithinTheReferenceLag) {
  const double T1 = 1500, d0 = 2.5e-3, v = 1.3e-3, dt = 1e-3;
  const int N = 700;
  const std::string deck =
      head("enable_heat_transfer initial_particle_temperature 500 enable_radiation yes max_relative_radius 4 "
           "surroundings_temperature 0") +
      fmt("region id hot type block low (-0.002,-0.002,-0.002) high (0.001,0.002,0.002)\n"
          "create_particle template pa position (0,0,0) fixed yes\ncreate_particle template pb position (%g,0,0) velocity (%g,0,0)\n"
          "set particle_property temperature %g region hot\nneighbor_skin 1e-3\nsimulation_timestep %g\n",
          d0, v, T1, dt);
  auto a = testsupport::runDeck(deck + fmt("simulate time_steps %d\n", N));
  auto b = testsupport::runDeck(deck + fmt("simulate time_steps %d\n", N + 1));
  const double Ta = temperatureOf(*a, 1), Tb = temperatureOf(*a, 2);
  const double got = kCap * (temperatureOf(*b, 1) - Ta) / dt;
  const ViewFactorTable table;
  auto rate = [&](double d) {  // into sphere 1
    const double AF = table.exchangeArea(kR, kR, d), F = AF / kArea;
    return kStefanBoltzmann * 0.8 * (0.6 * AF * (std::pow(Tb, 4) - std::pow(Ta, 4)) - kArea * (1 - F) * std::pow(Ta, 4));
  };
  const double d = d0 + v * (N + 1) * dt, lag = RadiationNetwork::kRefresh * kR;
  const double lo = std::min(rate(d - lag), rate(d + lag)), hi = std::max(rate(d - lag), rate(d + lag));
  std::printf("moving pair at d = %.4f R: rate %.9e W, closed form %.9e W at d (%.9e - %.9e within the lag)\n", d / kR, got,
              rate(d), lo, hi);
  EXPECT_GE(got, lo - 1e-12 * std::abs(lo));
  EXPECT_LE(got, hi + 1e-12 * std::abs(hi));
  EXPECT_LT(std::abs(b->heatBooks().energyError()), 1e-12);
}

TEST(Radiation, RefusesWhatItCannotDo) {
  // A step radiation cannot sub-cycle: a 1 um sphere (eps 0.6) at 3000 K with 1000 shells,
  // whose outer cell (C = 4.9e-17 J/K) radiates 4 eps sigma A T^3 = 4.6e-11 W/K: limit
  // 1.06e-6 s, sub-steps of half that, so a 0.1 s step would need 1.9e5 (the cap is 1e5).
  std::string tiny = head("enable_heat_transfer initial_particle_temperature 3000 internal_temperature_model shell "
                          "number_of_shells 1000 enable_radiation yes surroundings_temperature 300");
  tiny.replace(tiny.rfind("radius 0.001"), 12, "radius 1e-6");
  testsupport::expectRefused(tiny + "create_particle template pb position (0,0,0)\nsimulation_timestep 0.1\nsimulate time_steps 1\n",
                             {"test.in:5", "radiation at 3000 K", "sub-steps", "reduce simulation_timestep below"});
  // A material without emissivity and no default.
  std::string noEps = head("enable_heat_transfer initial_particle_temperature 500 enable_radiation yes");
  noEps.replace(noEps.find(" emissivity 0.6"), 15, "");
  testsupport::expectRefused(noEps + "simulation_timestep 1e-3\nsimulate time_steps 1\n",
                             {"test.in:5", "material 'b' has no emissivity", "test.in:4"});
  // A radiation interval that would hold the rates beyond half the radiative time scale
  // (2.1 s at 1500 K for sphere a): 2000 steps of 1 ms.
  const std::string held = "enable_heat_transfer initial_particle_temperature 1500 enable_radiation yes radiation_interval 2000";
  testsupport::expectRefused(head(held) + "create_particle template pa position (0,0,0)\nsimulation_timestep 1e-3\nsimulate time_steps 1\n",
                             {fmt("test.in:5:%d", static_cast<int>(held.find("2000")) + 1).c_str(), "radiation_interval 2000",
                              "half the radiative time scale",
                              fmt("use radiation_interval %d or less", static_cast<int>(0.5 * kCap / (4 * 0.8 * kStefanBoltzmann * kArea * 1500.0 * 1500 * 1500) / 1e-3)).c_str()});
  // Radiation keywords without enable_radiation yes.
  testsupport::expectRefused(head("enable_heat_transfer initial_particle_temperature 500 emissivity 0.5") +
                                 "simulation_timestep 1e-3\nsimulate time_steps 1\n",
                             {"test.in:5:55", "does not apply", "enable_radiation yes"});
  // A far-field tolerance outside [0, 1], and far-field keywords without radiation.
  const std::string loose = "enable_heat_transfer initial_particle_temperature 500 enable_radiation yes radiation_far_tolerance 2";
  testsupport::expectRefused(head(loose) + "simulation_timestep 1e-3\nsimulate time_steps 1\n",
                             {fmt("test.in:5:%d", static_cast<int>(loose.find(" 2")) + 2).c_str(), "radiation_far_tolerance",
                              "in [0, 1]"});
  testsupport::expectRefused(head("enable_heat_transfer initial_particle_temperature 500 radiation_far_tolerance 0.1") +
                                 "simulation_timestep 1e-3\nsimulate time_steps 1\n",
                             {"test.in:5:55", "does not apply", "enable_radiation yes"});
  // More radiating walls than a particle's far-field slots hold (15): refused before step 1 at
  // the line that enables radiation, naming them, and 15 run.
  auto planes = [](int n) {
    std::string w;
    for (int k = 0; k < n; ++k)
      w += fmt("primitive_wall id plate%d material a type plane normal_axis z offset %g temperature 1000\n", k,
               -0.019 + 0.0001 * k);
    return w;
  };
  const std::string radiating = head("enable_heat_transfer initial_particle_temperature 500 enable_radiation yes") +
                                "create_particle template pa position (0,0,0)\nsimulation_timestep 1e-4\n";
  testsupport::expectRefused(radiating + planes(16) + "simulate time_steps 1\n",
                             {"test.in:5:1", "radiation sees 16 surfaces", "plate0, plate1", "plate15", "more than the 15",
                              "join some walls into one mesh"});
  EXPECT_NO_THROW(testsupport::runDeck(radiating + planes(15) + "simulate time_steps 1\n"));
}

// The shell model takes radiation as a surface flux into its outer cell. The surface
// radiates at the mean temperature less q R / (5 k) (the parabolic steady profile), a
// relative lag eps sigma T^3 R / (5 k): 3e-4 at k = 40 (measured 3.5e-4 in the mean after
// 5 s), 3e-6 at k = 4000, used here so the mean (thermal energy / C) follows the lumped
// closed form; tolerance 1e-4 relative = the time step's 3e-5 (as above) with margin.
TEST(Radiation, ShellModelCoolsAsTheClosedForm) {
  const double T0 = 1500, t = 5, dt = 1e-3, k = 0.8 * kStefanBoltzmann * kArea / kCap;
  const std::string deck =
      head("enable_heat_transfer initial_particle_temperature 1500 internal_temperature_model shell number_of_shells 10 "
           "enable_radiation yes surroundings_temperature 0") +
      fmt("create_particle template pa position (0,0,0)\nsimulation_timestep %g\nsimulate time_steps %d\n", dt,
          static_cast<int>(std::lround(t / dt)));
  std::string stiff = deck;
  stiff.replace(stiff.find("thermalConductivity 40"), 22, "thermalConductivity 4000");
  auto sim = testsupport::runDeck(stiff);
  const HeatBooks b = sim->heatBooks();
  const double mean = b.thermalEnergy / kCap, exact = T0 * std::pow(1 + 3 * k * T0 * T0 * T0 * t, -1.0 / 3);
  std::printf("shell model into 0 K: mean T(5 s) %.6f K vs %.6f K (rel err %.2e), surface %.6f K, energy error %.2e\n", mean,
              exact, std::abs(mean - exact) / exact, temperatureOf(*sim, 1), b.energyError());
  EXPECT_NEAR(mean / exact, 1.0, 1e-4);
  EXPECT_LT(std::abs(b.energyError()), 1e-12);
}

// Melting by radiation: a sphere at 990 K (Tmelt 1000 K, L = 2.5e5 J/kg) beside a 2000 K
// wall. It heats to Tmelt (C x 10 K = 0.16 J) and melts (L m = 8.2 J for all of it) under
// ~2.5 W from the wall (more than 30 % of it melts in 20 s); the energy books (the molten
// mass's c Tmelt + L joins them)
// and the mass books close to round-off (1e-12), in both the uniform and the shell model.
TEST(Radiation, MeltsBesideAHotWallWithClosedBooks) {
  for (const char* model : {"uniform", "shell number_of_shells 8"}) {
    std::string deck =
        head(fmt("enable_heat_transfer initial_particle_temperature 990 internal_temperature_model %s enable_radiation yes "
                 "max_relative_radius 3.5 surroundings_temperature 990",
                 model)) +
        "enable_particle_melting minimum_radius 4e-4\n"
        "primitive_wall id hot material b type plane normal_axis z offset 0 temperature 2000\n"
        "create_particle template pa position (0,0,1.5e-3)\nneighbor_skin 1.6e-3\nsimulation_timestep 1e-3\n"
        "simulate time_steps 20000\n";
    for (const char* e : {"emissivity 0.8", "emissivity 0.6"})
      deck.replace(deck.find(e), 14, std::string(e) + " latentHeat 2.5e5 Tmelt 1000");
    auto sim = testsupport::runDeck(deck);
    const HeatBooks b = sim->heatBooks();
    std::printf("%s: molten %.4e kg of %.4e, radiated %.5e J, energy error %.2e, mass error %.2e\n", model, b.moltenMass,
                b.massReference, b.radiated, b.energyError(), b.massError());
    EXPECT_GT(b.moltenMass, 0.3 * b.massReference);
    EXPECT_LT(std::abs(b.energyError()), 1e-12);
    EXPECT_LT(std::abs(b.massError()), 1e-12);
  }
}
