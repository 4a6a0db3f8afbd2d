// Radiation's far field under MPI (1, 2 and 4 ranks): 150 beads at 300 K settle in a closed
// box whose floor is a mesh (two triangles, an ASCII STL) held at 1400 K, one side a grey
// primitive wall held at 900 K and the other walls refractory (refractory_walls yes), with
// surroundings at 3000 K that the closed box never lets in. Every bead traces its far field
// (it sees the walls at any distance, through grey reflections), the beads' references move
// as they fall, and the rates are held over radiation_interval 7.
//   * the books close to round-off and nothing reached the surroundings;
//   * the temperatures are the bits of the same deck on one rank;
//   * 300 steps straight and 150 + checkpoint + 150 (step 150 is in the middle of a held
//     interval: 150 = 7 x 21 + 3) end in the same temperature bits.
#include <gtest/gtest.h>
#include <mpi.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "files/checkpoint.hpp"
#include "support/deck_runner.hpp"
#include "test_temperature_support.hpp"

using namespace meltdem;

namespace {
std::string deckHead(const std::string& stl) {
  return "simulation_domain low (0,0,0) high (0.02,0.02,0.03)\n"
         "materials {steel,brick}\n"
         "material_properties steel density 7800 youngsModulus 5e6 poissonsRatio 0.3 coefficientRestitution 0.5 "
         "coefficientFriction 0.5 thermalConductivity 30 thermalCapacity 500 emissivity 0.8\n"
         "material_properties brick density 2000 youngsModulus 5e6 poissonsRatio 0.3 coefficientRestitution 0.5 "
         "coefficientFriction 0.5 thermalConductivity 1 thermalCapacity 900 emissivity 0.6\n"
         "enable_heat_transfer initial_particle_temperature 300 enable_radiation yes surroundings_temperature 3000 "
         "refractory_walls yes radiation_interval 7\n"
         "mesh id floor file " + stl + " material brick temperature 1400\n"
         "primitive_wall id hot material brick type plane normal_axis x offset 0 direction + temperature 900\n"
         "primitive_wall id e material brick type plane normal_axis x offset 0.02 direction -\n"
         "primitive_wall id s material brick type plane normal_axis y offset 0 direction +\n"
         "primitive_wall id n material brick type plane normal_axis y offset 0.02 direction -\n"
         "primitive_wall id top material brick type plane normal_axis z offset 0.03 direction -\n"
         "particle_template id b material steel radius 0.001\n"
         "particle_distribution id d templates {b} fractions {1}\n"
         "region id fill type block low (0.001,0.001,0.001) high (0.019,0.019,0.029)\n"
         "insertion mode pack region fill particle_distribution d target_particle_count 150 seed 5\n"
         "neighbor_skin 0.001\n"
         "enable_gravity\n"
         "simulation_timestep 2e-5\n";
}

// The floor, z = 0 over the domain's section, as two triangles; written by rank 0.
std::string writeFloor(const std::filesystem::path& dir) {
  const std::string stl = (dir / "floor.stl").string();
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    std::ofstream f(stl);
    f << "solid floor\n";
    for (const char* t : {"0 0 0\n   vertex 0.02 0 0\n   vertex 0.02 0.02 0", "0 0 0\n   vertex 0.02 0.02 0\n   vertex 0 0.02 0"})
      f << " facet normal 0 0 1\n  outer loop\n   vertex " << t << "\n  endloop\n endfacet\n";
    f << "endsolid floor\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return stl;
}

std::filesystem::path scratch() {
  int rank = 0, size = 1, pid = static_cast<int>(::getpid());
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Bcast(&pid, 1, MPI_INT, 0, MPI_COMM_WORLD);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("meltdem_radiation_enclosure_" + std::to_string(pid) + "_" + std::to_string(size));
  if (rank == 0) std::filesystem::create_directories(dir);
  MPI_Barrier(MPI_COMM_WORLD);
  return dir;
}
}  // namespace

TEST(RadiationEnclosureMpi, ClosedBoxBedMatchesOneRankAndRestartsBitForBit) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const auto dir = scratch();
  const std::string head = deckHead(writeFloor(dir));
  auto straight = testsupport::runDeck(head + "simulate time_steps 300\n", {}, MPI_COMM_WORLD);
  const HeatBooks b = straight->heatBooks();
  if (rank == 0)
    std::printf("closed box: energy error %.3e, radiated %.5e J (walls %.5e, surroundings %.3e), T %.3f .. %.3f\n",
                b.energyError(), b.radiated, b.radiated - b.radiatedSurroundings, b.radiatedSurroundings, b.minT, b.maxT);
  ASSERT_EQ(straight->heat()->radiationInterval(), 7);
  EXPECT_LT(std::abs(b.energyError()), 1e-12);
  EXPECT_EQ(b.radiatedSurroundings, 0.0);  // 3000 K surroundings beyond closed walls
  EXPECT_LT(b.radiated, 0.0);              // the hot floor and side heat the beads
  EXPECT_GT(b.maxT, 300.0);
  heattest::expectTemperaturesOfOneRank(*straight, head + "simulate time_steps 300\n");

  const std::string cp = (dir / "cp.h5").string();
  testsupport::runDeck(head + "simulate time_steps 150\nwrite_restart " + cp + "\n", {}, MPI_COMM_WORLD);
  auto resumed = heattest::resumeFor(MPI_COMM_WORLD, cp, 150, (dir / "out").string());
  EXPECT_EQ(straight->summary().checksum, resumed->summary().checksum);
  const auto ta = heattest::temperatures(MPI_COMM_WORLD, *straight), tb = heattest::temperatures(MPI_COMM_WORLD, *resumed);
  EXPECT_TRUE(heattest::sameBits(ta, tb)) << "temperatures differ after the restart";
  EXPECT_LT(std::abs(resumed->heatBooks().energyError()), 1e-12);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) std::filesystem::remove_all(dir);
}
