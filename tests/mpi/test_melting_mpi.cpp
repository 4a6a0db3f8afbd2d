// Melting across ranks (1, 2 and 4): a bed of ice spheres on a warm floor with a warm
// fluid melts to nothing. The molten mass, the particle count over time and the final
// state are identical to a one-rank run; particles are deleted while they are ghosts on
// other ranks, ranks run empty, and the mass and energy books close throughout. A
// checkpoint taken while particles are being deleted resumes to the same end.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <hdf5.h>

#include "files/checkpoint.hpp"
#include "support/checksum_log.hpp"
#include "support/deck_runner.hpp"
#include "support/temp_dir.hpp"

using namespace meltdem;

namespace {
// minimumVolume: both beds' remnants are deleted at 3e-10 m^3 (r = 0.42 mm), where their
// Rayleigh time is still above the time step (at 1e-11 m^3 it is half the step: a remnant
// pinched against the floor overlapped it by 59 % and stopped the run). Below it a remnant
// is out of the contacts and melts on until it is gone; the checkpoint test writes its
// checkpoint halfway through the removals.
std::string deck(const std::string& model, const std::string& tail, double fluidT = 360, const std::string& minimumVolume = "1e-11") {
  return "simulation_domain low (0,0,0) high (0.03,0.03,0.02)\n"
         "boundary_conditions x periodic y periodic z fixed\n"
         "materials {ice}\n"
         "material_properties ice density 917 youngsModulus 5e6 poissonsRatio 0.3 coefficientRestitution 0.3 "
         "coefficientFriction 0.5 thermalConductivity 2.2 thermalCapacity 2100 latentHeat 334000 Tmelt 273.15\n"
         "enable_heat_transfer initial_particle_temperature 268 id heat " + model + "\n"
         "enable_particle_melting minimum_volume " + minimumVolume + "\n"
         "enable_cfd_coupling fluid_temperature " + std::to_string(fluidT) + " heat_transfer_coefficient 10000\n"
         "primitive_wall id floor material ice type plane normal_axis z offset 0 temperature 320\n"
         "particle_template id s material ice radius 0.0008\n"
         "particle_template id l material ice radius 0.0012\n"
         "particle_distribution id d templates {s,l} fractions {0.5,0.5}\n"
         "region id fill type block low (0,0,0) high (0.03,0.03,0.02)\n"
         "insertion mode pack region fill particle_distribution d target_particle_count 800 seed 21\n"
         "enable_gravity\n"
         "simulation_timestep 2e-5\n" + tail;
}

struct Trace {
  std::vector<std::int64_t> counts;
};
// Every book bit for bit (the temperatures of an empty run are NaN on both sides).
bool sameBooks(const HeatBooks& x, const HeatBooks& y) {
  auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  return same(x.thermalEnergy, y.thermalEnergy) && same(x.heatIn, y.heatIn) && same(x.reference, y.reference) &&
         same(x.meanT, y.meanT) && same(x.minT, y.minT) && same(x.maxT, y.maxT) && same(x.particleMass, y.particleMass) &&
         same(x.moltenMass, y.moltenMass) && same(x.removedMass, y.removedMass) && same(x.massReference, y.massReference) &&
         same(x.liquidEnergy, y.liquidEnergy) && same(x.removedEnergy, y.removedEnergy) && same(x.liquidMass, y.liquidMass) &&
         same(x.solidifiedMass, y.solidifiedMass) && same(x.fluidHeat, y.fluidHeat);
}

}  // namespace

TEST(MeltingMpi, IceBedMeltsAwayIdenticallyOnAnyRankCount) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const std::string d = deck("", "simulate time 0.5\n", 360, "3e-10");
  std::vector<std::int64_t> counts;
  auto sim = testsupport::runDeck(d, [&](const Simulation& s) {
    if (s.step() % 2500 == 0) counts.push_back(s.globalCount());
  }, MPI_COMM_WORLD);
  const HeatBooks b = sim->heatBooks();
  const std::int64_t left = sim->globalCount();  // collective: every rank calls it
  if (rank == 0)
    std::printf("ice bed: %lld particles left, molten %.6e kg, removed %.3e kg, mass error %.2e, energy error %.2e\n",
                static_cast<long long>(left), b.moltenMass, b.removedMass, b.massError(), b.energyError());
  EXPECT_EQ(left, 0) << "the bed should melt away completely";
  EXPECT_LT(std::abs(b.massError()), 1e-12);
  EXPECT_LT(std::abs(b.energyError()), 1e-10);
  // Particles disappear progressively (some in between 800 and 0).
  EXPECT_TRUE(std::any_of(counts.begin(), counts.end(), [](std::int64_t c) { return c > 0 && c < 800; }));

  int same = 1;
  if (rank == 0) {
    std::vector<std::int64_t> ref;
    auto one = testsupport::runDeck(d, [&](const Simulation& s) {
      if (s.step() % 2500 == 0) ref.push_back(s.globalCount());
    }, MPI_COMM_SELF);
    const HeatBooks rb = one->heatBooks();
    // The books are exact sums: every one is bitwise that of one rank, like the particles.
    same = ref == counts && sameBooks(rb, b) && one->summary().checksum == sim->summary().checksum;
    if (!same) {
      std::printf("one rank: molten %.17g vs %.17g; counts equal %d\n", rb.moltenMass, b.moltenMass, ref == counts ? 1 : 0);
      for (std::size_t k = 0; k < ref.size() && k < counts.size(); ++k)
        if (ref[k] != counts[k]) std::printf("  sample %zu: %lld vs %lld\n", k, static_cast<long long>(ref[k]), static_cast<long long>(counts[k]));
    }
  }
  MPI_Bcast(&same, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(same) << "particle counts over time or molten mass differ from one rank";
}

TEST(MeltingMpi, ShellBedCheckpointWhileDeletingResumesToTheSameEnd) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const testsupport::TempDir scratch;
  const std::string dir = scratch.path();
  const std::string model = "internal_temperature_model shell number_of_shells 6";
  // The checkpoint falls halfway between the first and the last removal of the straight run
  // (global counts: the same step on every rank).
  std::int64_t firstDrop = -1, lastDrop = -1, seen = 800;
  auto straight = testsupport::runDeck(deck(model, "simulate time_steps 20000\n", 360, "3e-10"),
                                       [&](const Simulation& s) {
                                         const std::int64_t n = s.globalCount();
                                         if (n < seen) {
                                           if (firstDrop < 0) firstDrop = s.step();
                                           lastDrop = s.step();
                                         }
                                         seen = n;
                                       },
                                       MPI_COMM_WORLD);
  ASSERT_GT(firstDrop, 0);
  const std::int64_t at = (firstDrop + lastDrop) / 2;
  const std::string cp = dir + "/melt.h5";
  auto first = testsupport::runDeck(deck(model, "simulate time_steps " + std::to_string(at) + "\nwrite_restart " + cp +
                                                    "\nsimulate time_steps " + std::to_string(20000 - at) + "\n",
                                         360, "3e-10"),
                                    {}, MPI_COMM_WORLD);
  const std::int64_t atCheckpointLeft = first->globalCount();
  const io::CheckpointInfo info = io::inspectCheckpoint(cp);
  io::Deck stored = io::parseDeckString(info.deck, cp, "", {});
  RunOptions opts;
  opts.quiet = true;
  opts.outDir = dir;
  opts.resumeFrom = cp;
  auto resumed = std::make_unique<Simulation>(MPI_COMM_WORLD, std::move(stored), opts);
  resumed->run();
  testsupport::logChecksum(*resumed, MPI_COMM_WORLD, info.deck);
  const HeatBooks a = straight->heatBooks(), r = resumed->heatBooks();
  const std::int64_t straightLeft = straight->globalCount(), resumedLeft = resumed->globalCount();
  if (rank == 0)
    std::printf("shell bed: %lld -> %lld particles, removals from step %lld to %lld (checkpoint at step %lld with %lld in the "
                "file), molten %.6e / %.6e kg\n",
                static_cast<long long>(800), static_cast<long long>(straightLeft), static_cast<long long>(firstDrop),
                static_cast<long long>(lastDrop), static_cast<long long>(at),
                static_cast<long long>(info.particles), a.moltenMass, r.moltenMass);
  EXPECT_LT(info.particles, 800) << "no particle was deleted before the checkpoint";
  EXPECT_GT(info.particles, straightLeft) << "no particle was deleted after the checkpoint";
  EXPECT_EQ(resumed->summary().checksum, straight->summary().checksum);
  EXPECT_EQ(resumedLeft, straightLeft);
  EXPECT_TRUE(sameBooks(r, a)) << "molten " << r.moltenMass << " vs " << a.moltenMass << ", heat_in " << r.heatIn << " vs "
                                << a.heatIn;
  EXPECT_LT(std::abs(r.massError()), 1e-12);
  EXPECT_LT(std::abs(r.energyError()), 1e-10);
  (void)atCheckpointLeft;

  // docs/melting.md (Restarts): the initial radius is written to restart files; so are the molten mass and
  // the contact histories. Read them back with the HDF5 C API.
  if (rank == 0) {
    const hid_t f = H5Fopen(cp.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    for (const char* name : {"/particles/initial_radius", "/particles/radius", "/particles/shell_temperature", "/contacts/history",
                             "/state/molten_mass"})
      EXPECT_GT(H5Lexists(f, name, H5P_DEFAULT), 0) << name;
    const hid_t d = H5Dopen2(f, "/particles/initial_radius", H5P_DEFAULT);
    const hid_t sp = H5Dget_space(d);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(sp, &n, nullptr);
    std::vector<double> r0(n);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r0.data());
    EXPECT_EQ(static_cast<std::int64_t>(n), info.particles);
    for (double ri : r0) EXPECT_TRUE(ri == 0.0008 || ri == 0.0012) << ri;  // the templates' radii, unchanged by melting
    H5Sclose(sp);
    H5Dclose(d);
    double molten = 0;
    const hid_t m = H5Dopen2(f, "/state/molten_mass", H5P_DEFAULT);
    H5Dread(m, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &molten);
    H5Dclose(m);
    H5Fclose(f);
    EXPECT_GT(molten, 0);
    EXPECT_LT(molten, a.moltenMass);
  }
}

// The shell model's front on 1, 2 and 4 ranks: the bed warms to the melting point and melts
// from the surface (a front in every sphere by step 3000); the particle checksum is that of
// a one-rank run, and no melting sphere's surface, on any rank, is above Tmelt.
TEST(MeltingMpi, ShellFrontIsIdenticalOnAnyRankCount) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const std::string d = deck("internal_temperature_model shell number_of_shells 6", "simulate time_steps 3000\n", 360, "3e-10");
  double hottest = 0;
  auto watch = [&](const Simulation& s) {
    const ParticleStore& p = s.particles();
    const double* T = p.col<double>(p.registry().find("temperature"));
    for (int i = 0; i < p.nOwned(); ++i) hottest = std::max(hottest, T[i]);
  };
  auto sim = testsupport::runDeck(d, watch, MPI_COMM_WORLD);
  double hottestAll = 0;
  MPI_Allreduce(&hottest, &hottestAll, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  const HeatBooks b = sim->heatBooks();
  int same = 1;
  if (rank == 0) {
    auto one = testsupport::runDeck(d, {}, MPI_COMM_SELF);
    const HeatBooks rb = one->heatBooks();
    std::printf("shell front: molten %.17g kg (one rank %.17g), hottest surface %.17g K, checksum %s (one rank %s)\n",
                b.moltenMass, rb.moltenMass, hottestAll, sim->summary().checksum.c_str(), one->summary().checksum.c_str());
    // Molten mass: per-rank partial sums, as above (1e-12); the particles bitwise.
    same = one->summary().checksum == sim->summary().checksum && std::abs(rb.moltenMass - b.moltenMass) <= 1e-12 * b.moltenMass;
  }
  MPI_Bcast(&same, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(same) << "the shell front differs from one rank";
  EXPECT_GT(b.moltenMass, 0.0);
  EXPECT_LE(hottestAll, 273.15);
  EXPECT_LT(std::abs(b.energyError()), 1e-10);
}
