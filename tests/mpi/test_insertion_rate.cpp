// Insertion by rate (1, 2 and 4 ranks): the mass (or number) inserted against time follows
// the requested rate to the last particle, the same particles appear on any rank count (the
// checksum of a run on all ranks equals the one-rank run), no pair overlaps at insertion in a
// region too small for the request (the rest stays owed), and a restart in the middle of a
// charge continues it bit for bit with the heat the new particles bring in the energy books.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "files/checkpoint.hpp"
#include "support/deck_runner.hpp"
#include "support/mpi_gather.hpp"

using namespace meltdem;
namespace fs = std::filesystem;

namespace {
constexpr double kRho = 2500;
double sphereMass(double r) { return kRho * 4.0 / 3.0 * M_PI * r * r * r; }

std::string scene(const std::string& gravity, const std::string& tail) {
  return "simulation_domain low (0,0,0) high (0.03,0.03,0.06)\n"
         "boundary_conditions x fixed y fixed z fixed\n"
         "materials {m}\n"
         "material_properties m density 2500 youngsModulus 5e6 poissonsRatio 0.25 coefficientRestitution 0.5 "
         "coefficientFriction 0.5 thermalConductivity 50 thermalCapacity 800\n"
         "primitive_wall id floor material m type plane normal_axis z offset 0\n"
         "primitive_wall id west material m type plane normal_axis x offset 0\n"
         "primitive_wall id east material m type plane normal_axis x offset 0.03 direction -\n"
         "primitive_wall id south material m type plane normal_axis y offset 0\n"
         "primitive_wall id north material m type plane normal_axis y offset 0.03 direction -\n"
         "particle_template id small material m radius 0.001\n"
         "particle_template id big material m radius 0.0015\n"
         "particle_distribution id mix templates {small,big} fractions {0.5,0.5}\n"
         "particle_distribution id one templates {small} fractions {1}\n" +
         gravity + "simulation_timestep 1e-5\n" + tail;
}

// Pulses done by time t: k = 0, 1, ... at start + k every, each taken at the first step whose
// end is within half a step of it.
std::int64_t pulsesBy(double t, double start, double every, double dt) {
  if (t < start - 0.5 * dt) return 0;
  return static_cast<std::int64_t>(std::floor((t - start + 0.5 * dt) / every)) + 1;
}

struct Gathered {
  std::vector<Vec3> x;
  std::vector<double> r, m;
};
Gathered gatherAll(MPI_Comm comm, const Simulation& sim) {
  const auto& p = sim.particles();
  std::vector<double> local;
  for (int i = 0; i < p.nOwned(); ++i) local.insert(local.end(), {p.x()[i].x(), p.x()[i].y(), p.x()[i].z(), p.radius()[i], p.mass()[i]});
  const std::vector<double> all = meltdem::testsupport::gatherAll(comm, local);
  Gathered g;
  for (std::size_t k = 0; k + 4 < all.size(); k += 5) {
    g.x.emplace_back(all[k], all[k + 1], all[k + 2]);
    g.r.push_back(all[k + 3]);
    g.m.push_back(all[k + 4]);
  }
  return g;
}

// The checksum of the same deck on one rank, known on every rank of WORLD.
bool sameAsOneRank(const std::string& deck, const std::string& checksum) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int ok = 1;
  if (rank == 0) ok = testsupport::runDeck(deck, {}, MPI_COMM_SELF)->summary().checksum == checksum;
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return ok != 0;
}

std::string tempDir(const std::string& name) {
  int pid = static_cast<int>(::getpid());
  MPI_Bcast(&pid, 1, MPI_INT, 0, MPI_COMM_WORLD);
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const fs::path d = fs::temp_directory_path() / ("meltdem_insertion_" + name + "_" + std::to_string(pid) + "_" + std::to_string(size));
  if (rank == 0) fs::create_directories(d);
  MPI_Barrier(MPI_COMM_WORLD);
  return d.string();
}
}  // namespace

// Mass rate 0.05 kg/s of a 50/50 (by mass) mix of 1 and 1.5 mm beads, a pulse every 2 ms
// from 1 ms: after pulse k the inserted mass lies in (M* - m_big, M*] with M* = rate every k
// (the closed form of the schedule). Tolerance: one big bead below (a pulse stops before the
// particle that would exceed M*), 1e-9 relative above (the slack the pulse allows for
// the round-off of rate * time).
TEST(InsertionRate, MassFollowsTheRateToTheLastParticle) {
  const double rate = 0.05, every = 0.002, start = 0.001, dt = 1e-5;
  const std::string deck = scene("enable_gravity\n",
                                 "region id top type block low (0,0,0.03) high (0.03,0.03,0.06)\n"
                                 "insertion mode rate_in_region id INS region top particle_distribution mix mass_rate 0.05 "
                                 "insert_every_time 0.002 start_time 0.001 velocity uniform (0,0,-0.3) (0.1,0.1,0.1) seed 5\n"
                                 "simulate time 0.03\n");
  int checked = 0, bad = 0;
  auto sim = testsupport::runDeck(
      deck,
      [&](const Simulation& s) {
        const double target = rate * every * static_cast<double>(pulsesBy(s.time(), start, every, dt));
        const double m = s.insertions().at(0)->insertedMass();
        if (!(m <= target * (1 + 1e-9) && m > target - sphereMass(0.0015) * (1 + 1e-9))) ++bad;
        ++checked;
      },
      MPI_COMM_WORLD);
  EXPECT_EQ(checked, 3000);
  EXPECT_EQ(bad, 0) << "the inserted mass left (M* - m_big, M*] on " << bad << " steps";
  const Gathered g = gatherAll(MPI_COMM_WORLD, *sim);
  double sum = 0;
  for (double m : g.m) sum += m;
  const RateInsertionModule& ins = *sim->insertions().at(0);
  EXPECT_EQ(static_cast<std::int64_t>(g.m.size()), ins.inserted());
  EXPECT_NEAR(sum, ins.insertedMass(), 1e-12 * sum) << "the column differs from the particles' masses";
  EXPECT_GT(ins.inserted(), 50);  // 15 pulses of 1e-4 kg: about 4-5 beads each
  EXPECT_TRUE(sameAsOneRank(deck, sim->summary().checksum)) << "other particles than on one rank";
}

// particle_rate 1234 /s, a pulse every 2 ms: 2.468 particles owed per pulse, so after pulse k
// exactly floor(2.468 k) particles (the fractional rest is carried), and the last pulse before
// end_time rounds the schedule's 19.744 to 20; then
// disable_command stops a second insertion at once.
TEST(InsertionRate, ParticleRateCarriesTheFractionAndStops) {
  const std::string deck = scene("",
                                 "region id top type block low (0,0,0.03) high (0.03,0.03,0.06)\n"
                                 "region id chute type block low (0,0,0) high (0.03,0.03,0.02)\n"
                                 "insertion mode rate_in_region id A region top particle_distribution one particle_rate 1234 "
                                 "insert_every_time 0.002 start_time 0 end_time 0.015 seed 9\n"
                                 "insertion mode stream id B region chute particle_distribution one particle_rate 5000 "
                                 "insert_every_time 0.001 insertion_face zhi velocity constant (0,0,-1) seed 10\n"
                                 "simulate time 0.01\n"
                                 "disable_command id B\n"
                                 "simulate time 0.01\n");
  int bad = 0, badStream = 0;
  std::int64_t streamAtDisable = -1;
  auto sim = testsupport::runDeck(
      deck,
      [&](const Simulation& s) {
        const std::int64_t k = std::min<std::int64_t>(pulsesBy(s.time(), 0, 0.002, 1e-5), 8);  // pulses at 0 .. 0.014
        // The last pulse of the schedule rounds 19.744 to the nearest particle.
        const std::int64_t want = k < 8 ? static_cast<std::int64_t>(std::floor(1234 * 0.002 * static_cast<double>(k) + 1e-9)) : 20;
        if (s.insertions().at(0)->inserted() != want) ++bad;
        const std::int64_t nb = s.insertions().at(1)->inserted();
        if (s.step() == 1) {
          // The first stream pulse: centres on the plane one radius below the top face (the
          // slab is one diameter deep), moving in at the stream's velocity.
          const auto& p = s.particles();
          for (int i = 0; i < p.nOwned(); ++i)
            if (p.x()[i].z() < 0.025 && (std::abs(p.x()[i].z() - 0.019) > 1e-15 || p.v()[i].z() > -0.99)) ++badStream;
        }
        if (s.step() <= 1000) {
          // 5 particles per pulse into the 1 ms slab behind the top face (1 mm deep at 1 m/s).
          if (nb != 5 * pulsesBy(s.time(), 0, 0.001, 1e-5)) ++badStream;
          streamAtDisable = nb;
        } else if (nb != streamAtDisable) {
          ++badStream;
        }
      },
      MPI_COMM_WORLD);
  EXPECT_EQ(bad, 0) << "particle count differs from floor(rate every k)";
  EXPECT_EQ(badStream, 0) << "the stream did not follow its rate, or went on after disable_command";
  EXPECT_EQ(sim->insertions().at(0)->inserted(), 20);  // 8 * 2.468 = 19.744 rounded
  EXPECT_EQ(streamAtDisable, 55);                       // 11 pulses (t = 0 .. 0.01) of 5
  EXPECT_TRUE(sameAsOneRank(deck, sim->summary().checksum));
}

// A region that cannot take the request: 150 beads packed first, then 1000 owed per pulse in
// a 20 x 20 x 10 mm box next to the floor (about 380 fit by random addition). At every pulse
// no pair (old or new) and no bead-floor pair overlaps beyond round-off (1e-12 of the contact
// distance), fewer than owed were placed, and the run does not hang.
TEST(InsertionRate, DenseRegionNeverOverlaps) {
  const std::string deck = scene("",
                                 "region id box type block low (0.005,0.005,0) high (0.025,0.025,0.01)\n"
                                 "insertion mode pack region box particle_distribution one target_particle_count 150 seed 2\n"
                                 "insertion mode rate_in_region id D region box particle_distribution one particle_rate 1e6 "
                                 "insert_every_time 0.001 start_time 0 insertion_attempts 300 seed 4\n"
                                 "simulate time_steps 250\n");
  std::int64_t last = 0;
  int pulses = 0, overlaps = 0;
  auto sim = testsupport::runDeck(
      deck,
      [&](const Simulation& s) {
        const std::int64_t n = s.insertions().at(0)->inserted();
        if (n == last) return;  // collective below: every rank sees the same counts
        last = n;
        ++pulses;
        const Gathered g = gatherAll(MPI_COMM_WORLD, s);
        for (std::size_t a = 0; a < g.x.size(); ++a) {
          if (g.x[a].z() < g.r[a] * (1 - 1e-12)) ++overlaps;
          for (std::size_t b = a + 1; b < g.x.size(); ++b)
            if ((g.x[a] - g.x[b]).norm() < (g.r[a] + g.r[b]) * (1 - 1e-12)) ++overlaps;
        }
      },
      MPI_COMM_WORLD);
  const RateInsertionModule& ins = *sim->insertions().at(0);
  EXPECT_GE(pulses, 1);
  EXPECT_EQ(overlaps, 0);
  EXPECT_GT(ins.inserted(), 50);
  EXPECT_LT(ins.inserted() + 150, 500) << "more than random packing can hold: overlap test broken?";
  EXPECT_TRUE(sameAsOneRank(deck, sim->summary().checksum));
}

// Restart in the middle of a charge: 1500 steps straight against 700, checkpoint, resume 800, with
// heat on (new beads at 500 K into a 300 K scene). Same checksum, same counts, and the energy
// books close to round-off (1e-10: the books' own tolerance in the heat tests) because the
// heat each new bead brings joins the reference.
TEST(InsertionRate, RestartMidChargeIsBitForBit) {
  const std::string dir = tempDir("restart");
  const std::string cp = dir + "/cp.h5";
  auto deck = [&](const std::string& run) {
    // The insertion comes after a first run, so its start (the time of the command) is not 0.
    return scene("enable_heat_transfer initial_particle_temperature 300\nenable_gravity\n",
                 "region id top type block low (0,0,0.02) high (0.03,0.03,0.05)\n"
                 "create_particle template big position (0.015,0.015,0.01)\n"
                 "simulate time_steps 130\n"
                 "insertion mode rate_in_region id INS region top particle_distribution mix mass_rate 0.05 "
                 "insert_every_time 0.0015 velocity gaussian (0,0,-0.2) (0.05,0.05,0.05) "
                 "set_particle_property_scalar temperature 500 seed 21\n" +
                     run);
  };
  auto straight = testsupport::runDeck(deck("simulate time_steps 1370\n"), {}, MPI_COMM_WORLD);
  auto first = testsupport::runDeck(deck("simulate time_steps 570\nwrite_restart " + cp + "\nsimulate time_steps 800\n"), {},
                                    MPI_COMM_WORLD);
  EXPECT_EQ(first->summary().checksum, straight->summary().checksum) << "writing a checkpoint changed the run";

  const io::CheckpointInfo info = io::inspectCheckpoint(cp);
  RunOptions opts;
  opts.quiet = true;
  opts.outDir = dir;
  opts.resumeFrom = cp;
  opts.resumeSteps = 800;
  Simulation resumed(MPI_COMM_WORLD, io::parseDeckString(info.deck, cp + ":deck", "", {}), opts);
  resumed.run();
  EXPECT_EQ(resumed.step(), 1500);
  EXPECT_EQ(resumed.summary().checksum, straight->summary().checksum);
  EXPECT_EQ(resumed.insertions().at(0)->inserted(), straight->insertions().at(0)->inserted());
  EXPECT_EQ(resumed.insertions().at(0)->insertedMass(), straight->insertions().at(0)->insertedMass());
  EXPECT_GT(straight->insertions().at(0)->inserted(), 30);
  const thermal::HeatBooks b = resumed.heatBooks();
  EXPECT_LT(std::abs(b.energyError()), 1e-10) << "the heat of the new beads is missing from the books";
  EXPECT_GT(b.maxT, 499.0) << "set_particle_property_scalar temperature was not applied";
  EXPECT_TRUE(sameAsOneRank(deck("simulate time_steps 1370\n"), straight->summary().checksum));

  // Written on all ranks of this run, resumed on one.
  int rank = 0, ok = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    RunOptions one = opts;
    one.outDir = dir + "/one";
    fs::create_directories(one.outDir);
    Simulation single(MPI_COMM_SELF, io::parseDeckString(info.deck, cp + ":deck", "", {}), one);
    single.run();
    ok = single.summary().checksum == straight->summary().checksum;
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(ok) << "resuming the charge on one rank differs";
}

// Periodic x and y: a pulse into a region spanning the whole periodic width must see the
// particles across the boundary (nearest image) as neighbours. After each pulse no pair
// overlaps by the nearest-image distance (1e-12 of the contact distance, round-off).
TEST(InsertionRate, PeriodicRegionNeverOverlapsAcrossTheBoundary) {
  const std::string deck =
      "simulation_domain low (0,0,0) high (0.012,0.012,0.02)\n"
      "boundary_conditions x periodic y periodic z fixed\n"
      "materials {m}\n"
      "material_properties m density 2500 youngsModulus 5e6 poissonsRatio 0.25 coefficientRestitution 0.5 "
      "coefficientFriction 0.5\n"
      "primitive_wall id floor material m type plane normal_axis z offset 0\n"
      "particle_template id b material m radius 0.001\n"
      "particle_distribution id d templates {b} fractions {1}\n"
      "region id all type block low (0,0,0) high (0.012,0.012,0.006)\n"
      "insertion mode rate_in_region id P region all particle_distribution d particle_rate 2e5 all_in no "
      "insert_every_time 0.0005 start_time 0 insertion_attempts 500 seed 6\n"
      "simulation_timestep 1e-5\n"
      "simulate time_steps 120\n";
  std::int64_t last = 0;
  int pulses = 0, overlaps = 0;
  auto sim = testsupport::runDeck(
      deck,
      [&](const Simulation& s) {
        const std::int64_t n = s.insertions().at(0)->inserted();
        if (n == last) return;
        last = n;
        ++pulses;
        const Gathered g = gatherAll(MPI_COMM_WORLD, s);
        for (std::size_t a = 0; a < g.x.size(); ++a)
          for (std::size_t b = a + 1; b < g.x.size(); ++b) {
            Vec3 d = g.x[a] - g.x[b];
            for (int k = 0; k < 2; ++k) d[k] -= 0.012 * std::round(d[k] / 0.012);
            if (d.norm() < (g.r[a] + g.r[b]) * (1 - 1e-12)) ++overlaps;
          }
      },
      MPI_COMM_WORLD);
  EXPECT_GE(pulses, 2);
  EXPECT_EQ(overlaps, 0) << "a new particle overlaps an image across the periodic boundary";
  EXPECT_GT(sim->insertions().at(0)->inserted(), 40);
  EXPECT_TRUE(sameAsOneRank(deck, sim->summary().checksum));
}
