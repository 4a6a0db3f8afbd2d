// Radiation under MPI (1, 2 and 4 ranks): a settling bed with a 1500 K lower half, between
// a floor held at 1200 K and surroundings at 300 K, conducting and radiating (pairs across
// subdomain and periodic boundaries, the wall, the surroundings) for 3,000 steps. The books
// close to round-off (thermal energy + radiated = reference + heat from the floor's
// conduction), and the temperatures are the same, bit for bit, as the same deck on one rank.
// A run of 2N steps straight and N steps, checkpoint, resume for N steps end in the same
// temperature bits, with the radiated book carried through the file. Held rates (the default
// radiation interval) while beads fall out through the open floor and others melt away: the
// rates are evaluated again on the step a particle goes, on every rank, so the books still
// close and the temperatures are those of one rank.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <unistd.h>

#include "files/checkpoint.hpp"
#include "support/deck_runner.hpp"
#include "test_temperature_support.hpp"

using namespace meltdem;

namespace {
const char* kDeckHead =
    "simulation_domain low (0,0,0) high (0.02,0.02,0.03)\n"
    "boundary_conditions x periodic y periodic z fixed\n"
    "materials {glass}\n"
    "material_properties glass density 2500 youngsModulus 5e6 poissonsRatio 0.25 "
    "coefficientRestitution 0.3 coefficientFriction 0.5 thermalConductivity 100 thermalCapacity 800 emissivity 0.7\n"
    "enable_heat_transfer initial_particle_temperature 300 enable_radiation yes max_relative_radius 3 "
    "surroundings_temperature 300\n"
    "primitive_wall id floor material glass type plane normal_axis z offset 0 temperature 1200\n"
    "particle_template id b material glass radius 0.001\n"
    "particle_distribution id d templates {b} fractions {1}\n"
    "region id fill type block low (0,0,0) high (0.02,0.02,0.03)\n"
    "region id bottom type block low (0,0,0) high (0.02,0.02,0.01)\n"
    "insertion mode pack region fill particle_distribution d target_particle_count 450 seed 8\n"
    "set particle_property temperature 1500 region bottom\n"
    "neighbor_skin 0.001\n"
    "enable_gravity\n"
    "simulation_timestep 2e-5\n";
const std::string kDeck = std::string(kDeckHead) + "simulate time_steps 3000\n";

}  // namespace

TEST(RadiationMpi, RadiatingBedClosesBooksAndMatchesOneRank) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  auto sim = testsupport::runDeck(kDeck, {}, MPI_COMM_WORLD);
  const HeatBooks b = sim->heatBooks();
  if (rank == 0)
    std::printf("radiating bed: energy error %.3e, radiated %.4e J, heat in %.4e J, T %.3f .. %.3f (mean %.3f)\n",
                b.energyError(), b.radiated, b.heatIn, b.minT, b.maxT, b.meanT);
  // Round-off only (1e-12 is ~10^4 x the double epsilon): every exchange is booked.
  EXPECT_LT(std::abs(b.energyError()), 1e-12);
  EXPECT_GT(b.radiated, 0.0);  // the hot half radiates to the 300 K surroundings
  EXPECT_LT(b.maxT, 1500.0);
  EXPECT_GE(b.minT, 300.0);  // nothing is colder than the surroundings and the start

  heattest::expectTemperaturesOfOneRank(*sim, kDeck);
}

TEST(RadiationMpi, RestartContinuesBitForBit) {
  int rank = 0, size = 1, pid = static_cast<int>(::getpid());
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Bcast(&pid, 1, MPI_INT, 0, MPI_COMM_WORLD);
  const auto dir = std::filesystem::temp_directory_path() / ("meltdem_radiation_" + std::to_string(pid) + "_" + std::to_string(size));
  if (rank == 0) std::filesystem::create_directories(dir);
  MPI_Barrier(MPI_COMM_WORLD);
  const std::string cp = (dir / "cp.h5").string();
  auto straight = testsupport::runDeck(std::string(kDeckHead) + "simulate time_steps 1200\n", {}, MPI_COMM_WORLD);
  testsupport::runDeck(std::string(kDeckHead) + "simulate time_steps 600\nwrite_restart " + cp + "\n", {}, MPI_COMM_WORLD);
  auto resumed = heattest::resumeFor(MPI_COMM_WORLD, cp, 600, (dir / "out").string());
  const HeatBooks a = straight->heatBooks(), b = resumed->heatBooks();
  if (rank == 0)
    std::printf("restart: radiated %.17g vs %.17g J, energy error %.3e\n", a.radiated, b.radiated, b.energyError());
  EXPECT_LT(std::abs(b.energyError()), 1e-12) << "the radiated book did not survive the restart";
  EXPECT_GT(b.radiated, 0.0);
  EXPECT_EQ(straight->summary().checksum, resumed->summary().checksum);
  const auto ta = heattest::temperatures(MPI_COMM_WORLD, *straight), tb = heattest::temperatures(MPI_COMM_WORLD, *resumed);
  EXPECT_TRUE(heattest::sameBits(ta, tb)) << "temperatures differ after the restart";
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::filesystem::remove_all(dir);
}

// 300 beads at 1500 K falling through an open floor (z fixed, no wall), the upper ones heated
// to melt away (Tmelt 1510 K), radiating to each other and to 300 K surroundings with the rates
// held over the default interval (22 steps here). By step 1100 about half have left and some
// have melted away, each in the middle of an interval.
TEST(RadiationMpi, HeldRatesEndWhenParticlesGo) {
  const std::string deck =
      "simulation_domain low (0,0,0) high (0.02,0.02,0.03)\n"
      "boundary_conditions x periodic y periodic z fixed\n"
      "materials {steel}\n"
      "material_properties steel density 7800 youngsModulus 5e6 poissonsRatio 0.3 coefficientRestitution 0.5 "
      "coefficientFriction 0.5 thermalConductivity 30 thermalCapacity 500 emissivity 0.8 latentHeat 2.7e5 Tmelt 1510\n"
      "enable_heat_transfer initial_particle_temperature 1500 enable_radiation yes max_relative_radius 4 "
      "surroundings_temperature 300\n"
      "enable_particle_melting minimum_radius 5e-4\n"
      "particle_template id b material steel radius 0.001\n"
      "particle_distribution id d templates {b} fractions {1}\n"
      "region id fill type block low (0,0,0.001) high (0.02,0.02,0.02)\n"
      "region id hot type block low (0,0,0.012) high (0.02,0.02,0.02)\n"
      "insertion mode pack region fill particle_distribution d target_particle_count 300 seed 3 "
      "velocity uniform (0,0,-0.2) (0,0,0.1)\n"
      "set particle_property heat_source 600 region hot\n"
      "neighbor_skin 0.001\n"
      "enable_gravity\n"
      "simulation_timestep 2e-5\n"
      "simulate time_steps 1100\n";
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  auto sim = testsupport::runDeck(deck, {}, MPI_COMM_WORLD);
  const HeatBooks b = sim->heatBooks();
  if (rank == 0)
    std::printf("held rates, particles going: interval %d, %lld left, %lld melted away, %lld remain, energy error %.3e, "
                "mass error %.3e, radiated %.4e J\n",
                sim->heat()->radiationInterval(), static_cast<long long>(sim->summary().lostParticles),
                static_cast<long long>(sim->summary().meltedParticles), static_cast<long long>(sim->summary().particles),
                b.energyError(), b.massError(), b.radiated);
  ASSERT_GT(sim->heat()->radiationInterval(), 1) << "the rates are not held: the case tests nothing";
  EXPECT_GT(sim->summary().lostParticles, 0);
  EXPECT_GT(sim->summary().meltedParticles, 0);
  EXPECT_GT(sim->summary().particles, 0);
  // Round-off only (1e-12, as above): a partner's held share towards a particle that went
  // would open the energy book by the radiated heat of the rest of the interval.
  EXPECT_LT(std::abs(b.energyError()), 1e-12);
  EXPECT_LT(std::abs(b.massError()), 1e-12);

  heattest::expectTemperaturesOfOneRank(*sim, deck);
}
