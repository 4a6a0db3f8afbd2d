// A rebuild outside the skin's schedule (here the start of a second simulate) must not lose
// a contact. The schedule's next rebuild comes when a particle is half a skin s from its
// place at the last scheduled one, so after a split a particle that had moved d away may
// travel s/2 + d before it. Bead A (r = 1 mm, s = 0.5 mm) starts 0.44 s from a wall and runs
// into it at 1 m/s; the simulate is split after its bounce, at step 260, when A is d =
// 0.43 s from where it started and B, coming the other way at 0.3 m/s, is 1.11 s from A: not
// a neighbour by the skin alone. They meet about 460 steps later, before any particle is
// s/2 from its start (so before any scheduled rebuild). The straight run (one simulate, no
// split) is the reference: its list holds the pair throughout, and the split run must give
// its bits. Without the wider pair skin after the split, A and B pass into each other unseen.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/deck_runner.hpp"

using namespace meltdem;

namespace {
const std::string kSetup =
    "simulation_domain low (-0.001,-0.003,-0.003) high (0.008,0.003,0.003)\n"
    "boundary_conditions x fixed y fixed z fixed\n"
    "materials {glass}\n"
    "material_properties glass density 2500 youngsModulus 1e9 poissonsRatio 0.25 "
    "coefficientRestitution 0.9 coefficientFriction 0.3\n"
    "particle_contact_model normal hertz tangential history\n"
    "wall_contact_model normal hertz tangential history\n"
    "primitive_wall id left material glass type plane normal_axis x offset 0\n"
    "particle_template id bead material glass radius 0.001\n"
    "create_particle template bead position (0.00122,0,0) velocity (-1,0,0)\n"
    "create_particle template bead position (0.003638,0,0) velocity (-0.3,0,0)\n"
    "neighbor_skin 0.0005\n"
    "simulation_timestep 1e-6\n";
}  // namespace

TEST(RebuildSchedule, SplitJustAfterABounceLosesNoContact) {
  auto straight = testsupport::runDeck(kSetup + "simulate time_steps 1100\n");
  auto split = testsupport::runDeck(kSetup + "simulate time_steps 260\nsimulate time_steps 840\n");
  // The scene does what it is built for: A bounced off the wall and then hit B, which now
  // moves away from the wall (+x) instead of towards it.
  const ParticleStore& s = straight->particles();
  const int b = testsupport::findId(s, 2);
  ASSERT_GE(b, 0);
  EXPECT_GT(s.v()[b].x(), 0.1);
  EXPECT_EQ(split->summary().checksum, straight->summary().checksum);
}
