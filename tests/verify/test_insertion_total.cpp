// A rate insertion spelt as a total over its interval (mass M or particle_count N from
// start_time to end_time, Aspherix's spelling): the rate is M / (end_time - start_time), so
// where the interval is a whole number of pulses the charge is the same bits as with that
// rate; where the last pulse's interval reaches past end_time the schedule stops at the
// total, and the charge ends within half a piece of it (the last pulse's rounding). Piece
// masses are rho 4/3 pi r^3 computed here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "support/deck_runner.hpp"

using namespace meltdem;

namespace {

double pieceMass(double r) { return 7800 * 4.0 / 3.0 * M_PI * r * r * r; }

// Steel pieces of 8 and 12 mm in a roomy region without gravity; `amount` is the charge's keywords.
std::string charge(const std::string& amount) {
  return "simulation_domain low (-0.2,-0.2,0) high (0.2,0.2,0.6)\n"
         "materials {steel}\n"
         "material_properties steel density 7800 youngsModulus 2e7 poissonsRatio 0.3 coefficientRestitution 0.3 "
         "coefficientFriction 0.5\n"
         "particle_template id s08 material steel radius 0.008\n"
         "particle_template id s12 material steel radius 0.012\n"
         "particle_distribution id scrap templates {s08,s12} fractions {0.5,0.5} mode numberbased\n"
         "region id r type block low (-0.19,-0.19,0.05) high (0.19,0.19,0.55)\n"
         "insertion mode rate_in_region id basket region r particle_distribution scrap " + amount + " seed 3\n"
         "simulation_timestep 1e-4\nsimulate time 0.6\n";
}

struct Charge {
  RateInsertionModule::Account account;
  std::vector<double> x;  // the pieces' positions
};

Charge run(const std::string& amount) {
  auto sim = testsupport::runDeck(charge(amount));
  Charge c{sim->insertions().at(0)->account(1e-4), {}};
  const ParticleStore& p = sim->particles();
  for (int i = 0; i < p.nOwned(); ++i) c.x.insert(c.x.end(), {p.x()[i].x(), p.x()[i].y(), p.x()[i].z()});
  return c;
}

}  // namespace

TEST(InsertionTotal, MassOverTheIntervalIsItsRate) {
  // 0.5 kg over [0, 0.5) in pulses of 0.05 s: 1 kg/s.
  const Charge total = run("mass 0.5 insert_every_time 0.05 start_time 0 end_time 0.5");
  const Charge rate = run("mass_rate 1 insert_every_time 0.05 start_time 0 end_time 0.5");
  std::printf("mass 0.5: %lld pieces, %.6f kg (scheduled %.6f); mass_rate 1: %lld pieces, %.6f kg\n",
              static_cast<long long>(total.account.count), total.account.delivered, total.account.scheduled,
              static_cast<long long>(rate.account.count), rate.account.delivered);
  EXPECT_EQ(total.account.scheduled, 0.5);
  EXPECT_EQ(total.account.delivered, rate.account.delivered);
  EXPECT_EQ(total.x, rate.x);
}

TEST(InsertionTotal, ScheduleStopsAtTheTotal) {
  // Pulses of 0.03 s over [0, 0.5): 17 pulses would owe 0.51 kg at 1 kg/s; the total is 0.5.
  const Charge c = run("mass 0.5 insert_every_time 0.03 start_time 0 end_time 0.5");
  const double half = 0.5 * pieceMass(0.012);
  std::printf("mass 0.5 in pulses of 0.03 s: scheduled %.6f kg, delivered %.6f kg (error %+.4f, half a 12 mm piece %.4f)\n",
              c.account.scheduled, c.account.delivered, c.account.delivered - 0.5, half);
  EXPECT_EQ(c.account.scheduled, 0.5);
  EXPECT_LE(std::abs(c.account.delivered - 0.5), half * (1 + 1e-9));
  EXPECT_EQ(c.account.shortfall, 0.0);
}

TEST(InsertionTotal, ParticleCountIsExact) {
  const Charge c = run("particle_count 25 insert_every_time 0.03 start_time 0 end_time 0.5");
  std::printf("particle_count 25: %lld pieces (scheduled %.6g)\n", static_cast<long long>(c.account.count), c.account.scheduled);
  EXPECT_EQ(c.account.count, 25);
  EXPECT_EQ(c.account.scheduled, 25.0);
}
