// Floating ice melting in water on any rank count (1, 2 and 4): Di Felice drag from the
// liquid cells' solid fraction (summed over ranks), heat through the wetted surface only,
// and a level that rises with the melt. The particle checksum and the level are bitwise
// those of a one-rank run; a run with a checkpoint in the middle resumes bit for bit, level
// included; the books close. With a furnace gas above the level (gas_temperature,
// gas_heat_transfer_coefficient) the dry caps take its heat: the gas's book and the checksum
// are bitwise those of one rank too.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <cstring>

#include "files/checkpoint.hpp"
#include "support/checksum_log.hpp"
#include "support/deck_runner.hpp"
#include "support/temp_dir.hpp"

using namespace meltdem;

namespace {
std::string deck(const std::string& tail, const std::string& gas = "") {
  return "simulation_domain low (0,0,0) high (0.03,0.03,0.03)\n"
         "boundary_conditions x periodic y periodic z fixed\n"
         "materials {ice}\n"
         "material_properties ice density 917 youngsModulus 5e6 poissonsRatio 0.3 coefficientRestitution 0.3 "
         "coefficientFriction 0.5 thermalConductivity 2.2 thermalCapacity 2100 latentHeat 334000 Tmelt 273.15\n"
         "particle_contact_model normal hertz tangential history\n"
         "wall_contact_model normal hertz tangential history\n"
         "enable_heat_transfer initial_particle_temperature 272.5 id heat\n"
         "enable_particle_melting minimum_radius 0.0002\n"
         "enable_cfd_coupling fluid_temperature 350 heat_transfer_coefficient 10000 cell_size 0.01 "
         "initial_liquid_mass 0.001 fluid_density 1000 fluid_viscosity 1e-3 drag_model di_felice liquid_level 0.015 "
         "liquid_cross_section 9e-4" + gas + "\n"
         "primitive_wall id floor material ice type plane normal_axis z offset 0\n"
         "particle_template id s material ice radius 0.0008\n"
         "particle_template id l material ice radius 0.0012\n"
         "particle_distribution id d templates {s,l} fractions {0.5,0.5}\n"
         "region id fill type block low (0,0,0) high (0.03,0.03,0.03)\n"
         "insertion mode pack region fill particle_distribution d target_particle_count 400 seed 5\n"
         "enable_gravity\n"
         "simulation_timestep 2e-5\n" + tail;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST(FluidBedMpi, GasAboveTheLevelIsIdenticalOnAnyRankCount) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string d = deck("simulate time_steps 600\n", " gas_temperature 400 gas_heat_transfer_coefficient 50");
  auto sim = testsupport::runDeck(d, {}, MPI_COMM_WORLD);
  const HeatBooks b = sim->heatBooks();
  if (rank == 0)
    std::printf("np %d: gas heat %.17g J, molten %.6e kg, energy error %.2e, checksum %s\n", size, b.gasHeat,
                b.moltenMass, b.energyError(), sim->summary().checksum.c_str());
  EXPECT_GT(b.gasHeat, 0) << "the floating ice's dry caps should take heat from the 400 K gas";
  EXPECT_LT(std::abs(b.energyError()), 1e-10);
  int same = 1;
  if (rank == 0) {
    auto one = testsupport::runDeck(d, {}, MPI_COMM_SELF);
    same = sameBits(one->heatBooks().gasHeat, b.gasHeat) && one->summary().checksum == sim->summary().checksum;
    if (!same)
      std::printf("one rank: gas heat %.17g J, checksum %s\n", one->heatBooks().gasHeat, one->summary().checksum.c_str());
  }
  MPI_Bcast(&same, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(same) << "the gas's heat or the checksum differs from one rank";
}

TEST(FluidBedMpi, FloatingMeltingBedIdenticalOnAnyRankCount) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string d = deck("simulate time_steps 600\n");
  auto sim = testsupport::runDeck(d, {}, MPI_COMM_WORLD);
  const HeatBooks b = sim->heatBooks();
  const double level = *sim->fluid()->level();
  if (rank == 0)
    std::printf("np %d: level %.17g m, molten %.6e kg, mass error %.2e, energy error %.2e, checksum %s\n", size, level,
                b.moltenMass, b.massError(), b.energyError(), sim->summary().checksum.c_str());
  EXPECT_GT(b.moltenMass, 0);
  EXPECT_GT(level, 0.015) << "the melt should raise the level";
  EXPECT_LT(std::abs(b.massError()), 1e-12);
  EXPECT_LT(std::abs(b.energyError()), 1e-10);
  int same = 1;
  if (rank == 0) {
    auto one = testsupport::runDeck(d, {}, MPI_COMM_SELF);
    same = sameBits(*one->fluid()->level(), level) && one->summary().checksum == sim->summary().checksum;
    if (!same)
      std::printf("one rank: level %.17g, checksum %s\n", *one->fluid()->level(), one->summary().checksum.c_str());
  }
  MPI_Bcast(&same, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(same) << "the level or the checksum differs from one rank";
}

TEST(FluidBedMpi, FloatingMeltingBedResumesBitForBit) {
  const testsupport::TempDir scratch;
  const std::string cp = scratch.path() + "/bed.h5";
  auto straight = testsupport::runDeck(deck("simulate time_steps 600\n"), {}, MPI_COMM_WORLD);
  testsupport::runDeck(deck("simulate time_steps 300\nwrite_restart " + cp + "\nsimulate time_steps 300\n"), {},
                       MPI_COMM_WORLD);
  const io::CheckpointInfo info = io::inspectCheckpoint(cp);
  RunOptions opts;
  opts.quiet = true;
  opts.outDir = scratch.path();
  opts.resumeFrom = cp;
  auto resumed = std::make_unique<Simulation>(MPI_COMM_WORLD, io::parseDeckString(info.deck, cp, "", {}), opts);
  resumed->run();
  testsupport::logChecksum(*resumed, MPI_COMM_WORLD, info.deck);
  EXPECT_EQ(resumed->summary().checksum, straight->summary().checksum);
  EXPECT_TRUE(sameBits(*resumed->fluid()->level(), *straight->fluid()->level()));
  EXPECT_GT(*straight->fluid()->level(), 0.015);
}
