// Stability case 4 (of the stability suite): overlaps. Hertz theory gives the peak overlap of an elastic
// head-on impact, delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (K. L. Johnson,
// Contact Mechanics, 1985). Soft
// spheres (E = 1 MPa, r = 1 mm, rho = 1000) at a relative speed of 1 m/s reach 12 % of the
// radius: the run warns once, naming both particle ids (a wall by its id) and the step. At 10 m/s they would
// reach 76 %: the run stops past 50 %, naming them. The same for a sphere and a wall.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "support/deck_runner.hpp"

using namespace meltdem;

namespace {
constexpr double kR = 1e-3, kE = 1e6, kNu = 0.3, kRho = 1000;

double peakOverlapRatio(double v, bool wall) {
  const double m = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;
  const double meff = wall ? m : m / 2, Reff = wall ? kR : kR / 2, Estar = kE / (2 * (1 - kNu * kNu));
  return std::pow(15 * meff * v * v / (16 * Estar * std::sqrt(Reff)), 0.4) / kR;
}

// `pairs` head-on pairs side by side (ids 1,2 then 3,4, ...), or spheres falling on a wall.
std::string deck(double v, bool wall, int pairs, const std::string& extra = "") {
  std::ostringstream d;
  d << "simulation_domain low (-0.05,-0.01,-0.01) high (0.05,0.01,0.01)\n"
       "boundary_conditions x fixed y fixed z fixed\n"
       "materials {soft}\n"
       "material_properties soft density "
    << kRho << " youngsModulus " << kE << " poissonsRatio " << kNu
    << " coefficientRestitution 1 coefficientFriction 0.3\n"
       "particle_contact_model normal hertz tangential history\n"
       "wall_contact_model normal hertz tangential history\n"
       "particle_template id ball material soft radius "
    << kR << "\n";
  if (wall) d << "primitive_wall id floor material soft type plane normal_axis z offset -0.002 direction +\n";
  for (int k = 0; k < pairs; ++k) {
    const double x = -0.04 + 0.01 * k;
    if (wall) {
      d << "create_particle template ball position (" << x << ",0,-0.00099) velocity (0,0," << -v << ")\n";
    } else {
      d << "create_particle template ball position (" << x << ",0,-0.00101) velocity (0,0," << 0.5 * v << ")\n";
      d << "create_particle template ball position (" << x << ",0,0.00101) velocity (0,0," << -0.5 * v << ")\n";
    }
  }
  d << extra << "simulation_timestep 2e-6\nsimulate time 1e-3\n";
  return d.str();
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
}  // namespace

TEST(OverlapLimits, TenPercentWarnsOnceWithTheIds) {
  for (bool wall : {false, true}) {
    const double theory = peakOverlapRatio(wall ? 0.8 : 1.0, wall);
    testing::internal::CaptureStderr();
    auto sim = testsupport::runDeck(deck(wall ? 0.8 : 1.0, wall, 3));
    const std::string err = testing::internal::GetCapturedStderr();
    const double got = sim->summary().maxOverlapRatio;
    std::printf("%s: peak overlap %.4f of the radius (Hertz %.4f, err %.2e); warnings: %d\n%s", wall ? "sphere-wall" : "two spheres",
                got, theory, got / theory - 1, count(err, "warning: overlap"), err.c_str());
    ASSERT_GT(theory, 0.1);
    ASSERT_LT(theory, 0.5);
    EXPECT_NEAR(got / theory, 1.0, 0.02);  // Hertz is exact for the law; dt resolves t_c in ~180 steps
    EXPECT_EQ(count(err, "warning: overlap"), 1) << "three equal impacts warn once";
    EXPECT_NE(err.find(wall ? "between particle 1 and wall floor" : "between particle 1 and particle 2"), std::string::npos) << err;
    EXPECT_NE(err.find("at step"), std::string::npos) << err;
  }
}

TEST(OverlapLimits, FiftyPercentStopsNamingThePair) {
  for (bool wall : {false, true}) {
    const double v = wall ? 7.0 : 10.0;
    ASSERT_GT(peakOverlapRatio(v, wall), 0.6);
    std::int64_t lastStep = 0;
    testing::internal::CaptureStderr();
    try {
      testsupport::runDeck(deck(v, wall, 1), [&](const Simulation& s) { lastStep = s.step(); });
      (void)testing::internal::GetCapturedStderr();
      FAIL() << "not stopped";
    } catch (const RuntimeFailure& e) {
      (void)testing::internal::GetCapturedStderr();
      const std::string msg = e.what();
      std::printf("%s stopped at step %lld: %s\n", wall ? "sphere-wall" : "two spheres", static_cast<long long>(lastStep), msg.c_str());
      EXPECT_NE(msg.find(wall ? "between particle 1 and wall floor" : "between particle 1 and particle 2"), std::string::npos) << msg;
      EXPECT_NE(msg.find("limit is 50 %"), std::string::npos) << msg;
      EXPECT_NE(msg.find("raise youngsModulus"), std::string::npos) << msg;
      // Stopped right after the overlap passed 50 % (checked once per step), not at the end.
      const std::string at = "at step " + std::to_string(lastStep);
      EXPECT_NE(msg.find(at), std::string::npos) << msg;
    }
  }
}

// check_timestep maximum_overlap moves the warning threshold.
TEST(OverlapLimits, WarningThresholdFromCheckTimestep) {
  testing::internal::CaptureStderr();
  testsupport::runDeck(deck(1.0, false, 1, "check_timestep maximum_overlap 0.3\n"));
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(count(err, "warning: overlap"), 0) << err;
}

// A warning about the deck prints once, not once per simulate that checks it again.
TEST(OverlapLimits, TimestepWarningOncePerRun) {
  testing::internal::CaptureStderr();
  testsupport::runDeck(deck(0.1, false, 1, "check_timestep rayleigh_fraction 0.001\n") + "simulate time 1e-4\nsimulate time 1e-4\n");
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(count(err, "of the Rayleigh time, above rayleigh_fraction 0.001"), 1) << err;
}
