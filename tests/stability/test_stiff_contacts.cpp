// Stability case 1 (of the stability suite): stiff contacts. A steel sphere (E = 210 GPa, nu = 0.3,
// rho = 7800, r = 0.1 mm, e = 1) bounces 100 times between two steel walls 5 um apart at
// 1 m/s, at dt = 0.05, 0.2 and 0.5 of its Rayleigh time (1.05e-7 s; the Hertz contact time
// at 1 m/s is 0.69 us, so dt is 1/130 to 1/13 of it). Velocity Verlet is symplectic: the
// energy error is bounded, O(dt^2) inside a contact, and does not grow from bounce to bounce.
// A time step above the Rayleigh or the Hertz contact time is refused before step 1, naming
// simulation_timestep's place, the limit and the fix.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "contact/timestep_limits.hpp"
#include "core/timer.hpp"
#include "support/deck_runner.hpp"
#include "support/expect_refused.hpp"

using namespace meltdem;

namespace {
constexpr double kR = 1e-4, kE = 210e9, kNu = 0.3, kRho = 7800, kGap = 5e-6;

double rayleigh() { return contact::rayleighTime(kR, kRho, kE, kNu); }

// The box and the steel of every deck here: its first four lines.
std::string steelBox() {
  std::ostringstream d;
  d.precision(17);
  d << "simulation_domain low (-0.001,-0.001,-0.0001) high (0.001,0.001,0.0004)\n"
       "boundary_conditions x fixed y fixed z fixed\n"
       "materials {steel}\n"
       "material_properties steel density "
    << kRho << " youngsModulus " << kE << " poissonsRatio " << kNu
    << " coefficientRestitution 1 coefficientFriction 0.3\n";
  return d.str();
}

std::string deck(double dt, double v, double time) {
  std::ostringstream d;
  d.precision(17);
  d << steelBox()
    << "wall_contact_model normal hertz tangential history\n"
       "particle_template id ball material steel radius "
    << kR << "\n"
       "primitive_wall id floor material steel type plane normal_axis z offset 0 direction +\n"
       "primitive_wall id lid material steel type plane normal_axis z offset "
    << 2 * kR + kGap << " direction -\n"
    << "create_particle template ball position (0,0," << kR + 0.5 * kGap << ") velocity (0,0," << v << ")\n"
    << "simulation_timestep " << dt << "\n"
    << "simulate time " << time << "\n";
  return d.str();
}

struct Bounces {
  int bounces = 0;
  double driftFlight = 0;     // worst |E - E0| / E0 between contacts
  double driftContact = 0;    // worst |E - E0| / E0 inside contacts
  double driftFirst10 = 0;    // worst between contacts over the first 10 bounces
  double loggedWorst = 0;     // summary's max_abs_mech_energy_drift (log lines only)
  std::int64_t steps = 0;
  double wall = 0;
};

Bounces run(double fraction, int wanted) {
  const double dt = fraction * rayleigh();
  // One bounce: the flight across the gap plus a contact of ~0.69 us.
  const double period = kGap / 1.0 + 0.69e-6;
  Bounces b;
  double e0 = 0, prevVz = 1;
  bool first = true;
  const WallTimer t;
  auto sim = testsupport::runDeck(deck(dt, 1.0, (wanted + 0.5) * period), [&](const Simulation& s) {
    const MechanicsSums m = s.mechanics();
    if (first) e0 = m.mechanical(), first = false;
    const double err = std::abs(m.mechanical() / e0 - 1);
    const double vz = s.particles().v()[0].z();
    if (vz * prevVz < 0) ++b.bounces;
    prevVz = vz;
    if (m.elastic > 0) b.driftContact = std::max(b.driftContact, err);
    else b.driftFlight = std::max(b.driftFlight, err);
    if (m.elastic == 0 && b.bounces <= 10) b.driftFirst10 = b.driftFlight;
  });
  b.loggedWorst = sim->summary().maxMechEnergyDrift;
  b.steps = sim->step();
  b.wall = t.seconds();
  std::printf("dt = %.2f t_Rayleigh (%.3g s, %.3g t_Hertz): %d bounces in %lld steps; energy drift between contacts %.3e "
              "(first 10 bounces %.3e), inside contacts %.3e; wall %.2f s\n",
              fraction, dt, dt / 0.69e-6, b.bounces, static_cast<long long>(b.steps), b.driftFlight, b.driftFirst10,
              b.driftContact, b.wall);
  return b;
}
}  // namespace

// The required bound: drift < 1e-3 over 100 bounces at 0.05 t_Rayleigh.
TEST(StiffContacts, SmallestStepConservesEnergyOver100Bounces) {
  const Bounces b = run(0.05, 100);
  EXPECT_GE(b.bounces, 100);
  EXPECT_LT(b.driftFlight, 1e-3);
  EXPECT_LT(b.driftContact, 1e-3);
}

// Larger steps stay bounded: the error inside a contact scales as (pi dt / t_c)^2 / 8
// (0.6 % at 0.5 t_Rayleigh), and between contacts it does not grow with the bounce count
// (the worst over 100 bounces stays within 3x the worst over the first 10, and below 1 %).
TEST(StiffContacts, LargerStepsStayBounded) {
  for (double f : {0.2, 0.5}) {
    const Bounces b = run(f, 100);
    EXPECT_GE(b.bounces, 100) << f;
    EXPECT_LT(b.driftFlight, 1e-2) << f;
    EXPECT_LT(b.driftContact, 5e-2) << f;
    EXPECT_LT(b.driftFlight, 3 * b.driftFirst10 + 1e-12) << f;
  }
}

// Above the Rayleigh time: refused before step 1 at simulation_timestep's place.
TEST(StiffContacts, StepAboveRayleighTimeRefusedBeforeStep1) {
  bool stepped = false;
  try {
    testsupport::runDeck(deck(2 * 0.69e-6, 1.0, 1e-5), [&](const Simulation&) { stepped = true; });
    FAIL() << "not refused";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    std::printf("refused: %s\n", msg.c_str());
    EXPECT_NE(msg.find("test.in:10:1"), std::string::npos) << msg;  // simulation_timestep
    EXPECT_NE(msg.find("Rayleigh time"), std::string::npos) << msg;
    EXPECT_NE(msg.find("use a time step below"), std::string::npos) << msg;
  }
  EXPECT_FALSE(stepped);
}

// Above the Hertz contact time but below the Rayleigh time: only an absurd impact speed
// (2e4 m/s, so 4e4 m/s head on) makes the contact shorter than the Rayleigh time of steel.
TEST(StiffContacts, StepAboveHertzTimeRefusedBeforeStep1) {
  const double tHertz = contact::hertzContactTime(kRho * 4.0 / 3.0 * M_PI * kR * kR * kR, kR, kE / (2 * (1 - kNu * kNu)), 4e4);
  const double dt = 0.95 * rayleigh();
  ASSERT_GT(dt, tHertz);
  testsupport::expectRefused(deck(dt, 2e4, 1e-6), {"test.in:10:1", "Hertz contact time", "soften youngsModulus"});
}

// A scene that starts empty and is charged later (rate insertion from t = 1 s): the time
// step is checked against the particles to come, before step 1, not when they arrive.
// The same deck at a tenth of the Rayleigh time runs (the check is on their Rayleigh time).
namespace {
std::string chargedLaterDeck(double dt) {
  std::ostringstream d;
  d.precision(17);
  d << steelBox()
    << "particle_template id ball material steel radius "
    << kR << "\n"
       "region id top type block low (-0.0008,-0.0008,0.0001) high (0.0008,0.0008,0.0003)\n"
       "particle_distribution id d templates {ball} fractions {1}\n"
       "insertion mode rate_in_region id charge region top particle_distribution d particle_rate 10 "
       "insert_every_time 0.5 start_time 1\n"
    << "simulation_timestep " << dt << "\n"
    << "simulate time_steps 20\n";
  return d.str();
}
}  // namespace

TEST(StiffContacts, StepAboveRayleighTimeOfParticlesToComeRefusedBeforeStep1) {
  testsupport::expectRefused(chargedLaterDeck(2 * rayleigh()), {"test.in:9:1", "Rayleigh time", "use a time step below"});
  bool stepped = false;
  testsupport::runDeck(chargedLaterDeck(0.1 * rayleigh()), [&](const Simulation&) { stepped = true; });
  EXPECT_TRUE(stepped);
}
