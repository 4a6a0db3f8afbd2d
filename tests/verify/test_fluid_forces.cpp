// The builtin liquid's forces (fluid/fluid_forces.hpp) against answers computed here,
// outside the code: one sphere, gravity -z, no contacts (a very soft material keeps the
// time-step guards quiet).
//   Terminal velocity: Schiller-Naumann balance (rho_s - rho_f) V g = 3 pi mu d f(Re) v
//     solved by bisection, Re from 0.01 to 800; relative error < 1e-4 after 40 relaxation
//     times (the implicit drag balances the force exactly at a steady state).
//   Stokes transient (Re < 1e-8, f - 1 < 1e-6): against v_t (1 - exp(-t/tau)) with
//     dt = tau/2000, error < 1e-4 v_t (the implicit half kicks differ at O(dt/tau)); and
//     against the scheme's own discrete recursion (integrate/velocity_verlet.hpp) to 1e-12.
//   Floating equilibrium: rho_s/rho_f = 0.7 released with its centre at the level rests
//     where the cap volume is 0.7 V (depth by bisection here), |error| < 1e-6 r.
//   Spin drag: a sphere spinning in the liquid, w(t) = w0 exp(-t/tau_w) with
//     tau_w = I / (phi 8 pi mu r^3), dt = tau_w/2000, error < 1e-4 w0, and the discrete
//     recursion to 1e-10; fully submerged and half (rho_s = rho_f/2 floating with its centre
//     at the level, phi = 1/2: half the inertia, half the drag, the same tau_w).
//   A tiny light particle (tau = 5e-3 dt) moving against the liquid: no blow-up, it
//     follows the liquid plus its rise velocity to 1e-9 relative after a few steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "support/deck_runner.hpp"

using namespace meltdem;

namespace {

constexpr double kG = 9.81;

struct Case {
  Case(double rhoS_, double rhoF_, double radius_, double mu_, double dt_, long steps_)
      : rhoS(rhoS_), rhoF(rhoF_), radius(radius_), mu(mu_), dt(dt_), steps(steps_) {}
  double rhoS, rhoF, radius, mu, dt;
  long steps;
  double z0 = 0, zLow = -1, zHigh = 1;
  std::string extra;       // more enable_cfd_coupling keywords
  std::string velocity = "(0,0,0)";
};

std::string deckOf(const Case& c) {
  char buf[4096];
  std::snprintf(buf, sizeof buf,
                "simulation_domain low (-0.05,-0.05,%.17g) high (0.05,0.05,%.17g)\n"
                "materials {glass}\n"
                "material_properties glass density %.17g youngsModulus 1e-2 poissonsRatio 0.3 coefficientRestitution 0.5 "
                "coefficientFriction 0.5 thermalConductivity 1 thermalCapacity 800 latentHeat 1e5 Tmelt 1000\n"
                "enable_heat_transfer initial_particle_temperature 300\n"
                "enable_cfd_coupling model builtin fluid_temperature 300 heat_transfer_coefficient 0 cell_size 1 "
                "fluid_density %.17g fluid_viscosity %.17g %s\n"
                "enable_gravity direction (0,0,-1) magnitude %.17g\n"
                "particle_template id s material glass radius %.17g\n"
                "create_particle template s position (0,0,%.17g) velocity %s\n"
                "neighbor_skin 0.01\n"
                "simulation_timestep %.17g\n"
                "simulate time_steps %ld\n",
                c.zLow, c.zHigh, c.rhoS, c.rhoF, c.mu, c.extra.c_str(), kG, c.radius, c.z0, c.velocity.c_str(), c.dt, c.steps);
  return buf;
}

double factor(double re) { return re < 1000 ? 1 + 0.15 * std::pow(re, 0.687) : 0.44 * re / 24; }

// Speed of the Schiller-Naumann balance (along g for rho_s > rho_f, against it below), by bisection.
double terminalSpeed(double rhoS, double rhoF, double r, double mu) {
  const double d = 2 * r, weight = std::abs(rhoS - rhoF) * 4.0 / 3.0 * M_PI * r * r * r * kG;
  auto excess = [&](double v) { return weight - 3 * M_PI * mu * d * factor(rhoF * v * d / mu) * v; };
  double lo = 0, hi = weight / (3 * M_PI * mu * d);  // the Stokes speed bounds it (f >= 1)
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST(FluidForces, TerminalVelocitySchillerNaumann) {
  const double rhoS = 2500, rhoF = 1000;
  struct Target { double radius, mu; };
  // Re ~ 0.01, 0.3, 12, 115, 750.
  const Target targets[] = {{0.5e-3, 0.29}, {0.5e-3, 0.05}, {0.5e-3, 6e-3}, {0.5e-3, 1.2e-3}, {1.2e-3, 1e-3}};
  double lastRe = 0;
  for (const Target& t : targets) {
    const double vt = terminalSpeed(rhoS, rhoF, t.radius, t.mu);
    const double re = rhoF * vt * 2 * t.radius / t.mu;
    const double m = rhoS * 4.0 / 3.0 * M_PI * std::pow(t.radius, 3);
    const double tau = m / (3 * M_PI * t.mu * 2 * t.radius * factor(re));
    Case c{rhoS, rhoF, t.radius, t.mu, tau / 20, 800};
    c.zLow = -(vt * 40 * tau + 0.1);
    double v = 0;
    testsupport::runDeck(deckOf(c), [&](const Simulation& s) { v = -s.particles().v()[0].z(); });
    const double err = std::abs(v - vt) / vt;
    std::printf("settling Re %.4g: v %.10g m/s, balance %.10g m/s, relative error %.2e\n", re, v, vt, err);
    EXPECT_LT(err, 1e-4) << "Re " << re;
    EXPECT_GT(re, lastRe);
    lastRe = re;
  }
  EXPECT_GT(lastRe, 500);
}

TEST(FluidForces, StokesTransient) {
  const double rhoS = 2500, rhoF = 1000, r = 0.5e-3, mu = 10;
  const double m = rhoS * 4.0 / 3.0 * M_PI * r * r * r;
  const double beta0 = 3 * M_PI * mu * 2 * r, tau = m / beta0;
  const double vt = (rhoS - rhoF) * 4.0 / 3.0 * M_PI * r * r * r * kG / beta0;
  const double dt = tau / 2000;
  const long steps = 20000;  // 10 tau
  Case c{rhoS, rhoF, r, mu, dt, steps};
  // The scheme's recursion, written here from the header: bodyForces at the half-step
  // velocity sets beta; both half kicks are backward Euler with it.
  const double h = 0.5 * dt, fConst = (rhoF - rhoS) * 4.0 / 3.0 * M_PI * r * r * r * kG;  // along z
  auto betaAt = [&](double vz) { return beta0 * factor(rhoF * std::abs(vz) * 2 * r / mu); };
  double vRec = 0, beta = betaAt(0);
  double worstExact = 0, worstRec = 0;
  long k = 0;
  testsupport::runDeck(deckOf(c), [&](const Simulation& s) {
    vRec = (vRec + h * fConst / m) / (1 + h * beta / m);
    beta = betaAt(vRec);
    vRec = (vRec + h * fConst / m) / (1 + h * beta / m);
    ++k;
    const double v = s.particles().v()[0].z();
    const double t = s.time();
    worstExact = std::max(worstExact, std::abs(v + vt * (1 - std::exp(-t / tau))) / vt);
    worstRec = std::max(worstRec, std::abs(v - vRec) / vt);
  });
  EXPECT_EQ(k, steps);
  std::printf("Stokes transient: tau %.4g s, dt = tau/2000: worst |v - v_t(1-exp(-t/tau))| %.2e v_t, "
              "worst |v - discrete recursion| %.2e v_t\n", tau, worstExact, worstRec);
  EXPECT_LT(worstExact, 1e-4);
  EXPECT_LT(worstRec, 1e-12);
}

TEST(FluidForces, FloatingEquilibrium) {
  const double rhoS = 700, rhoF = 1000, r = 5e-3, mu = 0.5, level = 0;
  // Immersion depth h with h^2 (3r - h) / (4 r^3) = rho_s/rho_f (increasing in h on [0, 2r]).
  double lo = 0, hi = 2 * r;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (mid * mid * (3 * r - mid) / (4 * r * r * r) < rhoS / rhoF ? lo : hi) = mid;
  }
  const double depth = 0.5 * (lo + hi), zEq = level + r - depth;
  Case c{rhoS, rhoF, r, mu, 1e-4, 30000};
  c.z0 = level;
  c.zLow = -0.1;
  c.zHigh = 0.1;
  c.extra = "liquid_level 0 initial_liquid_mass 1";  // a filled pool: an empty one exerts no force
  double z = 0, v = 0;
  testsupport::runDeck(deckOf(c), [&](const Simulation& s) {
    z = s.particles().x()[0].z();
    v = s.particles().v()[0].z();
  });
  const double err = std::abs(z - zEq) / r;
  std::printf("floating: immersion depth %.10g r (bisection), centre at %.12g m vs %.12g m, error %.2e r, v %.2e m/s\n",
              depth / r, z, zEq, err, v);
  EXPECT_LT(err, 1e-6);
}

TEST(FluidForces, TinyLightParticleIsStable) {
  const double rhoS = 100, rhoF = 1000, r = 5e-6, mu = 1e-3, dt = 1e-4;
  const double m = rhoS * 4.0 / 3.0 * M_PI * r * r * r;
  const double beta = 3 * M_PI * mu * 2 * r, tau = m / beta;
  ASSERT_LT(tau, 1e-2 * dt);
  const double rise = terminalSpeed(rhoS, rhoF, r, mu);
  const double ux = 0.01;
  Case c{rhoS, rhoF, r, mu, dt, 200};
  c.extra = "fluid_velocity (0.01,0,0)";
  c.velocity = "(-1,0,0.5)";  // far from the liquid's velocity
  long k = 0;
  double worst = 0;
  testsupport::runDeck(deckOf(c), [&](const Simulation& s) {
    const Vec3 v = s.particles().v()[0];
    ASSERT_TRUE(std::isfinite(v.norm()));
    ASSERT_LT(v.norm(), 1.2);  // never amplified
    if (++k < 5) return;
    worst = std::max({worst, std::abs(v.x() - ux) / ux, std::abs(v.z() - rise) / rise, std::abs(v.y())});
  });
  std::printf("tiny particle: tau = %.2e dt; after 5 steps worst relative |v - (u + rise)| %.2e\n", tau / dt, worst);
  EXPECT_LT(worst, 1e-9);
}

TEST(FluidForces, SpinDragDecay) {
  const double rhoF = 1000, r = 1e-3, mu = 0.1, w0 = 10;
  for (const bool half : {false, true}) {
    // Whole: neutrally buoyant. Half: rho_s = rho_f/2 with the centre at the level, where
    // the cap's buoyancy holds the weight, so the sphere stays half submerged.
    const double rhoS = half ? 500 : 1000, phi = half ? 0.5 : 1.0;
    const double m = rhoS * 4.0 / 3.0 * M_PI * r * r * r, inertia = 0.4 * m * r * r;
    const double tau = inertia / (phi * 8 * M_PI * mu * r * r * r), dt = tau / 2000;
    Case c(rhoS, rhoF, r, mu, dt, 10000);  // 5 tau
    if (half) c.extra = "liquid_level 0 initial_liquid_mass 1";
    c.velocity = "(0,0,0) angular_velocity (0,0,10)";
    const double step = 1 / ((1 + 0.5 * dt / tau) * (1 + 0.5 * dt / tau));  // both implicit half kicks
    double worstExact = 0, worstRec = 0, wRec = w0;
    testsupport::runDeck(deckOf(c), [&](const Simulation& s) {
      const double w = s.particles().omega()[0].z();
      wRec *= step;
      worstExact = std::max(worstExact, std::abs(w - w0 * std::exp(-s.time() / tau)) / w0);
      worstRec = std::max(worstRec, std::abs(w - wRec) / w0);
    });
    std::printf("spin drag (%s submerged): tau_w %.4g s, dt = tau_w/2000: worst |w - w0 exp(-t/tau_w)| %.2e w0, "
                "|w - discrete recursion| %.2e w0\n", half ? "half" : "fully", tau, worstExact, worstRec);
    EXPECT_LT(worstExact, 1e-4);
    EXPECT_LT(worstRec, 1e-10);
  }
}
