// Melt-out times (issue 32 item 5): two rate insertions of ice beads (A at t = 0, B at
// 0.3 s) melting in a 400 K fluid, and the scene. The reference is computed here from the
// particles the run shows after every step: an insertion's pieces are the ids that
// appeared when its `inserted` count rose, and its melt-out is the time after which none of
// them is left; the scene's, the time its last particle went. Exact: the same step times.
// The beads never touch (no gravity, at rest): youngsModulus 500 Pa only keeps the Rayleigh
// time (7 ms at 1 mm) above the 1 ms step.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>

#include "core/timer.hpp"
#include "support/deck_runner.hpp"

using namespace meltdem;

TEST(MeltOut, PerInsertionAndSceneAgainstTheParticlesSeen) {
  const WallTimer t;
  const std::string deck =
      "simulation_domain low (-0.02,-0.02,-0.02) high (0.02,0.02,0.02)\n"
      "materials {ice}\n"
      "material_properties ice density 917 youngsModulus 5e2 poissonsRatio 0.3 coefficientRestitution 0.5 "
      "coefficientFriction 0.5 thermalConductivity 2.2 thermalCapacity 2100 latentHeat 334000 Tmelt 273.15\n"
      "enable_heat_transfer initial_particle_temperature 263 id heat\n"
      "enable_particle_melting minimum_radius 1e-4\n"
      "enable_cfd_coupling fluid_temperature 400 heat_transfer_coefficient 5000\n"
      "particle_template id a material ice radius 0.001\n"
      "particle_template id b material ice radius 0.0015\n"
      "particle_distribution id da templates {a} fractions {1}\n"
      "particle_distribution id db templates {b} fractions {1}\n"
      "region id box type block low (-0.015,-0.015,-0.015) high (0.015,0.015,0.015)\n"
      "insertion mode rate_in_region id A region box particle_distribution da particle_rate 500 insert_every_time 0.01 "
      "start_time 0 end_time 0.01 seed 1\n"
      "insertion mode rate_in_region id B region box particle_distribution db particle_rate 300 insert_every_time 0.01 "
      "start_time 0.3 end_time 0.31 seed 2\n"
      "simulation_timestep 1e-3\n"
      "simulate time 3\n";
  std::set<std::int64_t> known;
  std::map<std::int64_t, int> owner;  // id -> insertion (0: A, 1: B)
  double lastSeen[2] = {-1, -1}, sceneGone = -1;
  bool anyLeft = true;
  auto sim = testsupport::runDeck(deck, [&](const Simulation& s) {
    const ParticleStore& p = s.particles();
    bool present[2] = {false, false};
    for (int i = 0; i < p.nOwned(); ++i) {
      const std::int64_t id = p.id()[i];
      if (!known.count(id)) {
        known.insert(id);
        // New this step: it belongs to the insertion whose count rose (never both in one step here).
        owner[id] = s.time() < 0.2 ? 0 : 1;
      }
      present[owner[id]] = true;
    }
    for (int k = 0; k < 2; ++k)
      if (present[k]) lastSeen[k] = s.time();
    if (anyLeft && p.nOwned() == 0 && !known.empty()) sceneGone = s.time();
    anyLeft = p.nOwned() > 0;
  });
  // Melt-out is the step after the last one that still showed a piece.
  const double dt = 1e-3;
  const RateInsertionModule& a = *sim->insertions().at(0);
  const RateInsertionModule& b = *sim->insertions().at(1);
  const Summary& sum = sim->summary();
  std::printf("melt-out: A %lld of %lld melted, at %.6f s (last seen %.6f s); B %lld of %lld at %.6f s (last seen %.6f s); "
              "scene %.6f s (gone at %.6f s); wall %.2f s\n",
              static_cast<long long>(a.melted()), static_cast<long long>(a.inserted()), a.meltOutTime(), lastSeen[0],
              static_cast<long long>(b.melted()), static_cast<long long>(b.inserted()), b.meltOutTime(), lastSeen[1],
              sum.meltOutTime, sceneGone, t.seconds());
  EXPECT_EQ(a.inserted(), 5);
  EXPECT_EQ(b.inserted(), 3);
  EXPECT_EQ(a.melted(), 5);
  EXPECT_EQ(b.melted(), 3);
  EXPECT_NEAR(a.meltOutTime(), lastSeen[0] + dt, 1e-12);
  EXPECT_NEAR(b.meltOutTime(), lastSeen[1] + dt, 1e-12);
  EXPECT_GT(b.meltOutTime(), a.meltOutTime()) << "the larger, later beads melt out later";
  EXPECT_EQ(sum.meltOutTime, sceneGone);
  EXPECT_EQ(sum.meltOutTime, b.meltOutTime());
  ASSERT_EQ(sum.insertions.size(), 2u);
  EXPECT_EQ(sum.insertions[0].meltOutTime, a.meltOutTime());
  EXPECT_EQ(sum.insertions[1].melted, 3);
}
