// Load balancing (1, 2 and 4 ranks): a bed in the lower half of a tall box, split into
// slabs along z, starts with the upper ranks empty; `balance` moves the cut planes so the
// ranks hold similar numbers of particles (max/mean below 1.15), and the result stays bit
// identical to a run without balancing.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>

#include "support/deck_runner.hpp"

using namespace meltdem;

namespace {
std::string deck(int ranks, bool balance) {
  return "simulation_domain low (0,0,0) high (0.02,0.02,0.08)\n"
         "boundary_conditions x periodic y periodic z fixed\n"
         "processors 1 1 " + std::to_string(ranks) + "\n" +
         (balance ? "balance every 100 threshold 1.05\n" : "") +
         "materials {m}\n"
         "material_properties m density 2500 youngsModulus 5e6 poissonsRatio 0.25 "
         "coefficientRestitution 0.3 coefficientFriction 0.5\n"
         "primitive_wall id floor material m type plane normal_axis z offset 0\n"
         "particle_template id b material m radius 0.001\n"
         "particle_distribution id d templates {b} fractions {1}\n"
         "region id bottom type block low (0,0,0) high (0.02,0.02,0.05)\n"
         "insertion mode pack region bottom particle_distribution d target_particle_count 1000 seed 6\n"
         "enable_gravity\n"
         "simulation_timestep 1e-5\n"
         "simulate time_steps 1000\n";
}
}  // namespace

TEST(Balance, SettlingBedEndsBalancedAndBitIdentical) {
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  auto plain = testsupport::runDeck(deck(size, false), {}, MPI_COMM_WORLD);
  const double before = plain->imbalance();
  auto balanced = testsupport::runDeck(deck(size, true), {}, MPI_COMM_WORLD);
  const double after = balanced->imbalance();
  if (rank == 0) std::printf("%d ranks: imbalance %.3f without balancing, %.3f with\n", size, before, after);
  if (size >= 2) {
    EXPECT_GT(before, 1.5);  // the upper slabs are empty without balancing
  }
  EXPECT_LT(after, 1.15);
  EXPECT_EQ(plain->summary().checksum, balanced->summary().checksum);
}
