// Heat transfer under MPI (1, 2 and 4 ranks): an insulated bed with a hot lower half
// conserves energy to round-off for 10,000 steps (only conduction between particles, so
// thermal energy is an invariant), relaxes toward its mean temperature, and ends with the
// same temperatures, bit for bit, as the same deck on one rank.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cstring>
#include <map>

#include "support/deck_runner.hpp"
#include "test_temperature_support.hpp"

using namespace meltdem;

namespace {
const char* kDeck =
    "simulation_domain low (0,0,0) high (0.02,0.02,0.03)\n"
    "boundary_conditions x periodic y periodic z fixed\n"
    "materials {glass}\n"
    "material_properties glass density 2500 youngsModulus 5e6 poissonsRatio 0.25 "
    "coefficientRestitution 0.3 coefficientFriction 0.5 thermalConductivity 100 thermalCapacity 800\n"
    "enable_heat_transfer initial_particle_temperature 300\n"
    "primitive_wall id floor material glass type plane normal_axis z offset 0\n"
    "particle_template id b material glass radius 0.001\n"
    "particle_distribution id d templates {b} fractions {1}\n"
    "region id fill type block low (0,0,0) high (0.02,0.02,0.03)\n"
    "region id bottom type block low (0,0,0) high (0.02,0.02,0.01)\n"
    "insertion mode pack region fill particle_distribution d target_particle_count 450 seed 8\n"
    "set particle_property temperature 500 region bottom\n"
    "enable_gravity\n"
    "simulation_timestep 2e-5\n"
    "simulate time_steps 10000\n";

}  // namespace

TEST(HeatMpi, InsulatedBedConservesEnergyAndMatchesOneRank) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  auto sim = testsupport::runDeck(kDeck, {}, MPI_COMM_WORLD);
  const HeatBooks b = sim->heatBooks();
  if (rank == 0)
    std::printf("insulated bed: energy error %.3e, T %.3f .. %.3f (mean %.3f)\n", b.energyError(), b.minT, b.maxT, b.meanT);
  // Round-off only: each step moves heat between particles antisymmetrically (1e-12, the
  // required bound, is ~10^4 x the double epsilon).
  EXPECT_LT(std::abs(b.energyError()), 1e-12);
  EXPECT_EQ(b.heatIn, 0.0);
  // Relaxing: the spread shrank from 200 K, and stays within the initial range.
  EXPECT_LT(b.maxT - b.minT, 200.0);
  EXPECT_GE(b.minT, 300.0);
  EXPECT_LE(b.maxT, 500.0);

  heattest::expectTemperaturesOfOneRank(*sim, kDeck);
}
