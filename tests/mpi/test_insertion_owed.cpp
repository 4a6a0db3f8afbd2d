// What a rate insertion owes at end_time (issue 32 item 2), at 1, 2 and 4 ranks: pieces
// large against one pulse are delivered within half a piece of the schedule (the last pulse
// rounds to the nearest piece); a region that stays full reports its shortfall in the
// summary and the log; a region that frees up after end_time receives what was owed then.
// The schedule is the closed form rate x insert_every_time x pulses; piece masses are
// rho 4/3 pi r^3 computed here.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "support/deck_runner.hpp"
#include "support/temp_dir.hpp"

using namespace meltdem;

namespace {
constexpr double kRho = 7800;
double pieceMass(double r) { return kRho * 4.0 / 3.0 * M_PI * r * r * r; }

// Steel pieces of 8, 12 and 16 mm (0.0167, 0.0565, 0.134 kg) at 1 kg/s, a pulse (0.05 kg)
// every 50 ms over [0, 0.5): 0.5 kg scheduled in 10 pulses.
// With gravity the floor is 0.1 m below the region, so the pieces land at 1.4 m/s.
std::string charge(const std::string& region, const std::string& templates, const std::string& gravity, int seed,
                   double until) {
  const std::string floor = gravity.empty() ? "0" : "0.4";
  char ins[512];
  std::snprintf(ins, sizeof ins,
                "insertion mode rate_in_region id basket region r particle_distribution scrap mass_rate 1 "
                "insert_every_time 0.05 start_time 0 end_time 0.5 seed %d\n",
                seed);
  return "simulation_domain low (-0.2,-0.2,0) high (0.2,0.2,0.6)\n"
         "boundary_conditions x fixed y fixed z fixed\n"
         "materials {steel}\n"
         "material_properties steel density 7800 youngsModulus 2e7 poissonsRatio 0.3 coefficientRestitution 0.3 "
         "coefficientFriction 0.5\n"
         "primitive_wall id floor material steel type plane normal_axis z offset " + floor + "\n"
         "particle_template id s08 material steel radius 0.008\n"
         "particle_template id s12 material steel radius 0.012\n"
         "particle_template id s16 material steel radius 0.016\n" +
         templates + "\n" + region + "\n" + ins + gravity + "simulation_timestep 1e-4\nsimulate time " + std::to_string(until) +
         "\n";
}

const std::string kMix = "particle_distribution id scrap templates {s08,s12,s16} fractions {0.4,0.4,0.2} mode numberbased";
const std::string kBig = "particle_distribution id scrap templates {s16} fractions {1}";
const std::string kRoomy = "region id r type block low (-0.19,-0.19,0.05) high (0.19,0.19,0.55)";
// Room for one 16 mm piece (all_in): 40 mm high, 36 mm wide.
const std::string kNarrow = "region id r type block low (-0.018,-0.018,0.5) high (0.018,0.018,0.54)";

bool sameOnAllRanks(double v) {
  double lo = 0, hi = 0;
  MPI_Allreduce(&v, &lo, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&v, &hi, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return lo == hi;
}
}  // namespace

// No gravity: the pieces stay where they are placed. Tolerance: half the largest piece
// (0.067 kg), the rounding of the last pulse. The old rule (a piece only when a whole one is
// owed) never went above the schedule and fell short by up to a whole piece: some seed must
// overshoot.
TEST(InsertionOwed, LargePiecesEndWithinHalfAPieceOfTheSchedule) {
  const double half = 0.5 * pieceMass(0.016);
  double worst = 0;
  int over = 0;
  for (int seed = 1; seed <= 6; ++seed) {
    auto sim = testsupport::runDeck(charge(kRoomy, kMix, "", seed, 0.6), {}, MPI_COMM_WORLD);
    const RateInsertionModule::Account a = sim->insertions().at(0)->account(1e-4);
    const InsertionRecord& r = sim->summary().insertions.at(0);
    std::printf("seed %d: %lld pieces, delivered %.4f kg of %.4f kg scheduled (err %+.4f kg, half a 16 mm piece %.4f), "
                "shortfall %.3g\n",
                seed, static_cast<long long>(a.count), a.delivered, a.scheduled, a.delivered - 0.5, half, a.shortfall);
    EXPECT_NEAR(a.scheduled, 0.5, 1e-12);  // 10 pulses of 0.05 kg
    EXPECT_LE(std::abs(a.delivered - 0.5), half * (1 + 1e-9));
    EXPECT_EQ(a.shortfall, 0.0);
    EXPECT_EQ(r.delivered, a.delivered);
    EXPECT_TRUE(sameOnAllRanks(a.delivered));
    worst = std::max(worst, std::abs(a.delivered - 0.5));
    over += a.delivered > a.scheduled;
  }
  EXPECT_GT(over, 0) << "the last pulse never rounded up";
  std::printf("worst |delivered - scheduled| over 6 seeds: %.4f kg\n", worst);
}

// The region holds one 16 mm piece and nothing leaves it: 0.5 kg owed, one piece placed, the
// rest reported in summary.json and the log.
TEST(InsertionOwed, RegionThatStaysFullReportsTheShortfall) {
  const testsupport::TempDir dir;
  auto sim = testsupport::runDeck(charge(kNarrow, kBig, "", 1, 0.7), {}, MPI_COMM_WORLD, dir.path());
  const RateInsertionModule::Account a = sim->insertions().at(0)->account(1e-4);
  std::printf("full region: %lld piece(s), delivered %.4f kg of %.4f, shortfall %.4f kg\n", static_cast<long long>(a.count),
              a.delivered, a.scheduled, a.shortfall);
  EXPECT_EQ(a.count, 1);
  EXPECT_NEAR(a.delivered, pieceMass(0.016), 1e-15);
  EXPECT_NEAR(a.shortfall, 0.5 - pieceMass(0.016), 1e-12);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    std::ifstream js(dir.file("summary.json"));
    std::stringstream all;
    all << js.rdbuf();
    EXPECT_NE(all.str().find("\"insertions\": [{\"id\": \"basket\", \"unit\": \"kg\", \"scheduled\": 0.5"), std::string::npos)
        << all.str();
    EXPECT_NE(all.str().find("\"shortfall\": 0.36"), std::string::npos) << all.str();
    std::ifstream lg(dir.file("meltdem.log"));
    std::stringstream log;
    log << lg.rdbuf();
    EXPECT_NE(log.str().find("reached end_time 0.5 owing"), std::string::npos) << log.str();
    EXPECT_NE(log.str().find("found no room in its region"), std::string::npos) << log.str();
  }
}

// With gravity the pieces fall out of the narrow region: pulses after end_time place what
// was owed at end_time, until the charge is within half a piece of the schedule.
TEST(InsertionOwed, RegionThatFreesUpReceivesWhatWasOwed) {
  std::int64_t atEnd = -1;
  double lastInsert = 0;
  std::int64_t seen = 0;
  auto sim = testsupport::runDeck(
      charge(kNarrow, kBig, "enable_gravity\n", 1, 1.2),
      [&](const Simulation& s) {
        const std::int64_t n = s.insertions().at(0)->inserted();
        if (s.time() < 0.5 - 1e-6) atEnd = n;  // the pulses of the schedule: t < end_time
        if (n != seen) seen = n, lastInsert = s.time();
      },
      MPI_COMM_WORLD);
  const RateInsertionModule::Account a = sim->insertions().at(0)->account(1e-4);
  std::printf("freeing region: %lld piece(s) by end_time, %lld at the end (last at %.3f s), delivered %.4f kg of %.4f, "
              "shortfall %.3g\n",
              static_cast<long long>(atEnd), static_cast<long long>(a.count), lastInsert, a.delivered, a.scheduled, a.shortfall);
  EXPECT_LT(atEnd, a.count) << "nothing was placed after end_time";
  EXPECT_GT(lastInsert, 0.5 - 1e-6);
  EXPECT_LE(std::abs(a.delivered - 0.5), 0.5 * pieceMass(0.016) * (1 + 1e-9));
  EXPECT_EQ(a.shortfall, 0.0);
  EXPECT_TRUE(sameOnAllRanks(a.delivered));
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int ok = 1;
  if (rank == 0)
    ok = testsupport::runDeck(charge(kNarrow, kBig, "enable_gravity\n", 1, 1.2), {}, MPI_COMM_SELF)->summary().checksum ==
         sim->summary().checksum;
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(ok) << "the pulses after end_time place other pieces than on one rank";
}
