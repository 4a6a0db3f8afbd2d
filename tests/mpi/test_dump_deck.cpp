// output_settings through a deck (1, 2 and 4 ranks): dumps every 0.001 s of a 0.003 s run
// give four HDF5 files (t = 0 and three more) and an XDMF index that lists them in order
// with the requested fields; a property that does not exist in the run is an input error.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"
#include "support/deck_runner.hpp"

using namespace meltdem;
namespace fs = std::filesystem;

namespace {
std::string deck(const std::string& props) {
  return "simulation_domain low (0,0,0) high (0.02,0.02,0.02)\n"
         "boundary_conditions x periodic y periodic z fixed\n"
         "materials {m}\n"
         "material_properties m density 2500 youngsModulus 5e6 poissonsRatio 0.25 coefficientRestitution 0.5 "
         "coefficientFriction 0.5 thermalConductivity 1 thermalCapacity 800\n"
         "enable_heat_transfer initial_particle_temperature 300\n"
         "particle_template id b material m radius 0.001\n"
         "particle_distribution id d templates {b} fractions {1}\n"
         "region id fill type block low (0,0,0) high (0.02,0.02,0.02)\n"
         "insertion mode pack region fill particle_distribution d target_particle_count 200 seed 1\n"
         "output_settings folder dumps particle_properties {" + props + "} every_time 0.001\n"
         "simulation_timestep 1e-5\n"
         "simulate time 0.003\n";
}
}  // namespace

TEST(DumpDeck, WritesDumpsAndAnXdmfIndex) {
  int pid = static_cast<int>(::getpid()), rank = 0, size = 1;
  MPI_Bcast(&pid, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const fs::path out = fs::temp_directory_path() / ("meltdem_dumpdeck_" + std::to_string(pid) + "_" + std::to_string(size));
  auto sim = testsupport::runDeck(deck("temperature,radius"), {}, MPI_COMM_WORLD, out.string());
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) {
    int h5 = 0;
    for (const auto& e : fs::directory_iterator(out / "dumps")) h5 += e.path().extension() == ".h5";
    EXPECT_EQ(h5, 4);
    std::stringstream x;
    x << std::ifstream(out / "dumps" / "particles.xdmf").rdbuf();
    const std::string xml = x.str();
    std::size_t grids = 0;
    for (std::size_t at = xml.find("<Time Value="); at != std::string::npos; at = xml.find("<Time Value=", at + 1)) ++grids;
    EXPECT_EQ(grids, 4u) << xml;
    EXPECT_NE(xml.find("Name=\"temperature\""), std::string::npos) << xml;
    EXPECT_NE(xml.find("Name=\"radius\""), std::string::npos) << xml;
    EXPECT_NE(xml.find("particles_300.h5:/x"), std::string::npos) << xml;
  }
  EXPECT_THROW(testsupport::runDeck(deck("temperature,colour"), {}, MPI_COMM_WORLD, out.string() + "_bad"), InputError);
}
