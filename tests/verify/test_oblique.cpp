// Oblique impact on a wall (frictional Coulomb limit): a sphere arriving with a large
// tangential speed slides through the whole contact, so the wall's tangential impulse is
// mu times the normal impulse: the tangential speed drops by mu (1 + e) v_n and the spin
// picks up omega R = 5/2 mu (1 + e) v_n (solid sphere, I = 2/5 m R^2). With a small
// tangential speed the contact sticks and ends rolling-consistent (|omega R| close to v_t,
// within the Mindlin spring's oscillation), never exceeding the Coulomb bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/deck_runner.hpp"

using namespace meltdem;

namespace {
struct Out {
  double vt, vn, w;
};
Out impact(double vt0, double vn0, double e, double mu) {
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "simulation_domain low (-0.1,-0.1,-0.01) high (0.1,0.1,0.05)\n"
                "materials {m}\n"
                "material_properties m density 2500 youngsModulus 1e8 poissonsRatio 0.3 coefficientRestitution %g "
                "coefficientFriction %g\n"
                "wall_contact_model normal hertz tangential history\n"
                "primitive_wall id floor material m type plane normal_axis z offset 0\n"
                "particle_template id b material m radius 0.005\n"
                "create_particle template b position (0,0,0.0051) velocity (%g,0,%g)\n"
                "simulation_timestep 1e-7\n"
                "simulate time 2e-3\n",
                e, mu, vt0, -vn0);
  auto sim = testsupport::runDeck(buf);
  const auto& p = sim->particles();
  return {p.v()[0].x(), p.v()[0].z(), p.omega()[0].y()};
}
}  // namespace

TEST(ObliqueImpact, SlidingContactTransfersMuTimesTheNormalImpulse) {
  const double vn = 1.0, e = 0.8, mu = 0.2, vt0 = 3.0, R = 0.005;
  const Out o = impact(vt0, vn, e, mu);
  const double dvt = mu * (1 + e) * vn;
  std::printf("sliding: vt %.5f (expected %.5f), omega R %.5f (expected %.5f), vn %.5f (expected %.5f)\n", o.vt, vt0 - dvt, o.w * R,
              2.5 * dvt, o.vn, e * vn);
  // 1 %: the Coulomb cap is exact; the rest is the restitution's own accuracy (1e-4).
  EXPECT_NEAR(o.vn / (e * vn), 1.0, 0.01);
  EXPECT_NEAR((vt0 - o.vt) / dvt, 1.0, 0.01);
  // 5 %: the friction acts at the contact point, R - overlap from the centre, and the
  // overlap peaks at 8 % of R here (Hertz, 1 m/s), so the spin falls a few % short of R.
  EXPECT_NEAR(o.w * R / (2.5 * dvt), 1.0, 0.05);
  EXPECT_LT(o.w * R, 2.5 * dvt);
}

TEST(ObliqueImpact, StickingContactStaysWithinTheCoulombBound) {
  const double vn = 1.0, e = 0.8, mu = 0.5, vt0 = 0.3, R = 0.005;
  const Out o = impact(vt0, vn, e, mu);
  std::printf("sticking: vt %.5f, omega R %.5f, tangential impulse / (mu normal impulse) = %.4f\n", o.vt, o.w * R,
              (vt0 - o.vt) / (mu * (1 + e) * vn));
  EXPECT_LE(vt0 - o.vt, mu * (1 + e) * vn * 1.0001);  // never more than Coulomb allows
  EXPECT_GT(vt0 - o.vt, 0.0);
  EXPECT_GT(o.w, 0.0);  // friction spins the sphere forward
}
