// The builtin liquid's forces on any rank count: a bed of light (600 kg/m^3) and heavy
// (2500 kg/m^3) spheres in a liquid with a free surface and a cross flow, light ones rising
// to float at the level through the heavy ones settling, ends in the bitwise positions
// and velocities (summary checksum) of a one-rank run. The forces are per particle, and
// their implicit drag coefficients travel with migrating particles.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <cstring>

#include "support/deck_runner.hpp"

using namespace meltdem;

TEST(FluidForcesMpi, FloatingBedIdenticalOnAnyRankCount) {
  const std::string deck =
      "simulation_domain low (0,0,0) high (0.04,0.02,0.05)\n"
      "boundary_conditions x fixed y periodic z fixed\n"
      "materials {wood,glass}\n"
      "material_properties wood density 600 youngsModulus 5e6 poissonsRatio 0.3 "
      "coefficientRestitution 0.5 coefficientFriction 0.5 thermalConductivity 0.2 thermalCapacity 1700\n"
      "material_properties glass density 2500 youngsModulus 5e6 poissonsRatio 0.25 "
      "coefficientRestitution 0.5 coefficientFriction 0.5 thermalConductivity 1 thermalCapacity 800\n"
      "particle_contact_model normal hertz tangential history\n"
      "wall_contact_model normal hertz tangential history\n"
      "primitive_wall id floor material glass type plane normal_axis z offset 0\n"
      "primitive_wall id left material glass type plane normal_axis x offset 0\n"
      "primitive_wall id right material glass type plane normal_axis x offset 0.04 direction -\n"
      "particle_template id w material wood radius 0.001\n"
      "particle_template id g material glass radius 0.0009\n"
      "particle_distribution id d templates {w,g} fractions {0.5,0.5}\n"
      "region id fill type block low (0,0,0) high (0.04,0.02,0.03)\n"
      "insertion mode pack region fill particle_distribution d target_particle_count 600 seed 7 "
      "velocity uniform (0,0,0) (0.05,0.05,0.05)\n"
      "enable_heat_transfer initial_particle_temperature 300\n"
      "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 0 cell_size 0.01 "
      "fluid_density 1000 fluid_viscosity 1e-3 fluid_velocity (0.01,0,0) liquid_level 0.02 "
      "initial_liquid_mass 1e-4\n"
      "enable_gravity\n"
      "simulation_timestep 1e-5\n"
      "simulate time_steps 8000\n";
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  auto sim = testsupport::runDeck(deck, {}, MPI_COMM_WORLD);
  const std::string parallel = sim->summary().checksum;
  // The liquid acts: the wood (the lighter particles) rises on average, the glass sinks.
  const ParticleStore& p = sim->particles();
  double local[4] = {0, 0, 0, 0}, global[4];
  for (int i = 0; i < p.nOwned(); ++i) {
    const int k = p.mass()[i] < 4e-6 ? 0 : 2;
    local[k] += p.v()[i].z();
    local[k + 1] += 1;
  }
  MPI_Allreduce(local, global, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  if (rank == 0) std::printf("mean vz: wood %.3g m/s (%g), glass %.3g m/s (%g)\n", global[0] / global[1], global[1],
                             global[2] / global[3], global[3]);
  EXPECT_GT(global[0], 0);
  EXPECT_LT(global[2], 0);
  char serial[17] = {0};
  if (rank == 0) std::strncpy(serial, testsupport::runDeck(deck, {}, MPI_COMM_SELF)->summary().checksum.c_str(), 16);
  MPI_Bcast(serial, 17, MPI_CHAR, 0, MPI_COMM_WORLD);
  EXPECT_EQ(parallel.size(), 16u);
  EXPECT_EQ(parallel, std::string(serial));
}
