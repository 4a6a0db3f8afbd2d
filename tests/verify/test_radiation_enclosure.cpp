// Radiation's far field (thermal/radiation_far_field.hpp) against closed forms: walls seen at
// any distance, grey walls that reflect, meshes that enclose. A fixed steel-like sphere, r =
// 1 mm, rho = 7800, c = 500 (C = m c = 1.634e-2 J/K), eps_s = 0.8, uniform model, A = 4 pi r^2.
//   * Inside a closed box of six walls at Tw (any surroundings temperature: they lie beyond
//     the walls), m c dT/dt = eps_eff sigma A (Tw^4 - T^4): the two-surface enclosure
//     1/eps_eff = 1/eps_s + (A/A_w)(1/eps_w - 1) at the centre; beside walls whose gap is
//     comparable to the radius the sphere also meets its own light reflected by them, the
//     first reflection of each wall (an infinite plane at centre distance h) returning
//     (1 - eps_w) r^2 / (8 h^2) of its emission (the integral over the plane of the point
//     source's irradiance times the point-to-sphere view factor), so eps_eff = eps_s (1 -
//     eps_s sum_w (1 - eps_w) r^2 / (8 h_w^2)). T(t) from that rate by RK4 (independent of the
//     code's Euler update); tolerance 1 % of T - T0 (the criterion; Euler's own error
//     is 5e-5, the rays' below 0.3 % at 1024 directions, the neglected second reflections
//     below 0.2 % at eps_w = 0.8).
//   * Inside a faceted spherical shell (an STL icosphere of radius R2, 1280 facets, grey eps_2):
//     the concentric-sphere exchange Q = sigma A (T2^4 - T^4) / (1/eps_s + (A/A_2)(1/eps_2 -
//     1)), A_2 the facets' own area; one step, within 1 % (the shell's facets depart from a
//     sphere by 0.3 % of R2, the rays' error is below 0.3 %).
//   * Over the centre of a black square plate (side 2a) in open surroundings at the sphere's
//     temperature: the plate's share of the view F = atan(a^2 / (h sqrt(2 a^2 + h^2))) / pi
//     (the solid angle of the square over 4 pi: a sphere radiates as a point source from its
//     centre) at h / a = 0.5, 1, 2, 4, from one step's heat; within 1 %.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "support/deck_runner.hpp"
#include "support/temp_dir.hpp"
#include "thermal/radiation_network.hpp"

using namespace meltdem;
using namespace meltdem::thermal;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kR = 1e-3, kRho = 7800, kC = 500, kEps = 0.8;
const double kCap = kRho * 4.0 / 3.0 * kPi * kR * kR * kR * kC;
const double kArea = 4 * kPi * kR * kR;

std::string fmt(const char* f, auto... v) {
  char b[8192];
  std::snprintf(b, sizeof b, f, v...);
  return b;
}

// Steel (eps 0.8) for the sphere, brick (eps_w) for the walls, the heat line with `heat`.
std::string head(double lo, double hi, double ew, const std::string& heat) {
  return fmt("simulation_domain low (%g,%g,%g) high (%g,%g,%g)\n"
             "materials {steel,brick}\n"
             "material_properties steel density %g youngsModulus 1e5 poissonsRatio 0.3 coefficientRestitution 0.5 "
             "coefficientFriction 0.5 thermalConductivity 40 thermalCapacity %g emissivity %g\n"
             "material_properties brick density 2000 youngsModulus 1e5 poissonsRatio 0.3 coefficientRestitution 0.5 "
             "coefficientFriction 0.5 thermalConductivity 1 thermalCapacity 900 emissivity %g\n"
             "enable_heat_transfer initial_particle_temperature %s\n"
             "particle_template id p material steel radius %g\n",
             lo, lo, lo, hi, hi, hi, kRho, kC, kEps, ew, heat.c_str(), kR);
}

double temperatureOf(const Simulation& sim) {
  const auto& p = sim.particles();
  const int i = testsupport::findId(p, 1);
  EXPECT_GE(i, 0);
  return i < 0 ? -1 : p.col<double>(p.registry().find("temperature"))[i];
}

// T(t) of C dT/dt = eps_eff sigma A (Tw^4 - T^4) by classical RK4 at a step far below the
// radiative time (error < 1e-10 relative).
double enclosureT(double epsEff, double Tw, double T0, double t) {
  auto f = [&](double T) { return epsEff * kStefanBoltzmann * kArea * (std::pow(Tw, 4) - std::pow(T, 4)) / kCap; };
  const int n = 20000;
  const double h = t / n;
  double T = T0;
  for (int k = 0; k < n; ++k) {
    const double k1 = f(T), k2 = f(T + h / 2 * k1), k3 = f(T + h / 2 * k2), k4 = f(T + h * k3);
    T += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return T;
}

// An ASCII STL of the square [-a, a]^2 in the plane z = 0, facing +z: two triangles.
void writeSquarePlate(const std::string& path, double a) {
  std::ofstream f(path);
  f << fmt("solid p\n facet normal 0 0 1\n  outer loop\n   vertex %g %g 0\n   vertex %g %g 0\n   vertex %g %g 0\n"
           "  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   vertex %g %g 0\n   vertex %g %g 0\n   vertex %g %g 0\n"
           "  endloop\n endfacet\nendsolid p\n",
           -a, -a, a, -a, a, a, -a, -a, a, a, -a, a);
}

// A closed box [-L, L]^3 of six plane walls at Tw made of brick (eps_w); the sphere at x.
double heatInBox(double ew, double Tw, double Tenv, const std::array<double, 3>& x, double t, int rays) {
  const double L = 0.05;
  std::string walls;
  const char* ax = "xyz";
  for (int k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side)
      walls += fmt("primitive_wall id w%c%d material brick type plane normal_axis %c offset %g direction %s temperature %g\n",
                   ax[k], side, ax[k], side ? L : -L, side ? "-" : "+", Tw);
  const std::string deck =
      head(-L, L, ew,
           fmt("300 enable_radiation yes surroundings_temperature %g radiation_rays %d", Tenv, rays)) +
      walls + fmt("create_particle template p position (%g,%g,%g) fixed yes\n", x[0], x[1], x[2]) +
      fmt("simulation_timestep 1e-3\nsimulate time %g\n", t);
  auto sim = testsupport::runDeck(deck);
  const HeatBooks b = sim->heatBooks();
  EXPECT_LT(std::abs(b.energyError()), 1e-12);
  // A closed box never sees the surroundings: all the heat came from its walls.
  EXPECT_EQ(b.radiatedSurroundings, 0.0);
  EXPECT_LT(b.radiated, 0.0);
  return temperatureOf(*sim);
}
}  // namespace

TEST(RadiationEnclosure, SphereAnywhereInABlackBoxHeatsAsTheEnclosure) {
  const double Tw = 1500, T0 = 300, t = 5, L = 0.05;
  const double want = enclosureT(kEps, Tw, T0, t);
  for (const auto& [where, x] : std::map<std::string, std::array<double, 3>>{
           {"centre", {0, 0, 0}}, {"beside a wall", {L - 1.5 * kR, 0, 0}}, {"in a corner", {L - 1.5 * kR, L - 1.5 * kR, L - 1.5 * kR}}})
    for (const double Tenv : {0.0, 3000.0}) {
      const double got = heatInBox(1.0, Tw, Tenv, x, t, 64);
      std::printf("black box, %s, surroundings %g K: T(5 s) %.4f K vs %.4f K (%.2e of T - T0)\n", where.c_str(), Tenv, got,
                  want, (got - want) / (want - T0));
      EXPECT_NEAR(got - T0, want - T0, 0.01 * (want - T0)) << where;
    }
}

TEST(RadiationEnclosure, SphereInAGreyBoxHeatsAsTheGreyEnclosure) {
  const double Tw = 1500, T0 = 300, t = 5, L = 0.05, ew = 0.8, h = 1.5 * kR;
  const double Aw = 6 * (2 * L) * (2 * L);
  const double returned = (1 - ew) * kR * kR / (8 * h * h);  // one wall's first reflection, at gap h - r
  struct Case {
    const char* where;
    std::array<double, 3> x;
    double epsEff;
  };
  const Case cases[] = {
      {"centre", {0, 0, 0}, 1 / (1 / kEps + kArea / Aw * (1 / ew - 1))},
      {"beside a wall", {L - h, 0, 0}, kEps * (1 - kEps * returned)},
      {"in a corner", {L - h, L - h, L - h}, kEps * (1 - kEps * 3 * returned)},
  };
  for (const Case& c : cases) {
    const double want = enclosureT(c.epsEff, Tw, T0, t), got = heatInBox(ew, Tw, 0, c.x, t, 1024);
    std::printf("grey box (eps_w %.1f), %s: eps_eff %.5f, T(5 s) %.4f K vs %.4f K (%.2e of T - T0)\n", ew, c.where,
                c.epsEff, got, want, (got - want) / (want - T0));
    EXPECT_NEAR(got - T0, want - T0, 0.01 * (want - T0)) << c.where;
  }
  // Without the reflections (the old near-wall model) the corner would be 2.7 % faster: the
  // tolerance separates the two.
  EXPECT_GT(kEps * 3 * returned, 0.02);
}

namespace {
// An icosphere of radius R (subdivided n times: 20 4^n facets) as an ASCII STL; returns the
// facets' total area.
double writeIcosphere(const std::string& path, double R, int n) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                         {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                       {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                       {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& x : v) x.normalize();
  for (int level = 0; level < n; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (auto it = mid.find(key); it != mid.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& t : f) {
      const int a = middle(t[0], t[1]), b = middle(t[1], t[2]), c = middle(t[2], t[0]);
      g.push_back({t[0], a, c});
      g.push_back({t[1], b, a});
      g.push_back({t[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  std::ofstream out(path);
  out.precision(17);
  out << "solid shell\n";
  double area = 0;
  for (const auto& t : f) {
    const Vec3 a = R * v[static_cast<std::size_t>(t[0])], b = R * v[static_cast<std::size_t>(t[1])],
               c = R * v[static_cast<std::size_t>(t[2])];
    const Vec3 nrm = (b - a).cross(c - a);
    area += 0.5 * nrm.norm();
    out << " facet normal " << nrm.normalized().transpose() << "\n  outer loop\n";
    for (const Vec3* q : {&a, &b, &c}) out << "   vertex " << q->transpose() << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid shell\n";
  return area;
}
}  // namespace

TEST(RadiationEnclosure, ConcentricGreySpheresExchangeTheClosedRate) {
  testsupport::TempDir dir;
  const double R2 = 2e-3, T0 = 400, T2 = 1200, dt = 1e-3;
  const std::string stl = dir.path() + "/shell.stl";
  const double A2 = writeIcosphere(stl, R2, 3);
  for (const double e2 : {0.3, 0.8}) {
    const std::string deck =
        head(-0.003, 0.003, e2, "400 enable_radiation yes surroundings_temperature 0 radiation_rays 4096") +
        fmt("mesh id shell file %s material brick temperature %g\n", stl.c_str(), T2) +
        "create_particle template p position (0,0,0) fixed yes\nsimulation_timestep 1e-3\nsimulate time_steps 1\n";
    auto sim = testsupport::runDeck(deck);
    const double rate = kStefanBoltzmann * kArea * (std::pow(T2, 4) - std::pow(T0, 4)) / (1 / kEps + kArea / A2 * (1 / e2 - 1));
    const double want = dt * rate / kCap, got = temperatureOf(*sim) - T0;
    std::printf("concentric spheres, eps_2 %.1f (A/A2 %.4f): dT %.6e K vs %.6e K (%+.2e); without reflections %.6e K\n", e2,
                kArea / A2, got, want, got / want - 1, dt * kStefanBoltzmann * kEps * e2 * kArea * (std::pow(T2, 4) - std::pow(T0, 4)) / kCap);
    EXPECT_NEAR(got, want, 0.01 * want) << "eps_2 " << e2;
  }
}

TEST(RadiationEnclosure, FinitePlateTakesItsViewFactorAtAnyDistance) {
  testsupport::TempDir dir;
  const double a = 0.01, T0 = 400, Tw = 1200, dt = 1e-3;
  const std::string stl = dir.path() + "/plate.stl";
  writeSquarePlate(stl, a);
  for (const double hOverA : {0.5, 1.0, 2.0, 4.0}) {
    const double h = hOverA * a;
    // Surroundings at the sphere's temperature: only the plate exchanges heat with it.
    const std::string deck = head(-0.1, 0.1, 1.0, "400 enable_radiation yes surroundings_temperature 400 radiation_rays 16384") +
                             fmt("mesh id hot file %s material brick temperature %g\n", stl.c_str(), Tw) +
                             fmt("create_particle template p position (0,0,%g) fixed yes\n", h) +
                             "simulation_timestep 1e-3\nsimulate time_steps 1\n";
    auto sim = testsupport::runDeck(deck);
    const double F = std::atan(a * a / (h * std::sqrt(2 * a * a + h * h))) / kPi;
    const double got = (temperatureOf(*sim) - T0) * kCap / (dt * kEps * kStefanBoltzmann * kArea * (std::pow(Tw, 4) - std::pow(T0, 4)));
    std::printf("plate of side 2a, sphere at h = %.1f a: F %.6f vs %.6f (%+.2e)\n", hOverA, got, F, got / F - 1);
    EXPECT_NEAR(got, F, 0.01 * F) << "h/a " << hOverA;
  }
}

// The same plate, the sphere flying towards it from h = 4 a to 0.5 a in 0.1 s (its
// temperature rises by 2 K, which changes T^4 - Tw^4 by 0.03 %): the heat the plate gives,
// Q = eps sigma A (Tw^4 - T0^4) int F(h(t)) dt (Simpson), must be followed by the traces
// the sphere's motion calls for. With radiation_far_tolerance 0.002 each trace lags by at
// most 0.2 % of the distance, within 1 % (the rays' error below 0.3 %, the step's offset
// of v dt / 2 below 0.1 % of F); the default 0.02 lags by 2 % of it, so F by up to 4 %, and
// it must stay within 3 %; a tolerance of 1 (traced about once per distance travelled) must
// be more than 3 % off, or the check cannot tell a held trace from a fresh one.
TEST(RadiationEnclosure, AFlyingSphereIsTracedAgainAsItNearsThePlate) {
  testsupport::TempDir dir;
  const double a = 0.01, T0 = 400, Tw = 1200, t = 0.1, h0 = 4 * a, h1 = 0.5 * a, v = (h0 - h1) / t;
  const std::string stl = dir.path() + "/plate.stl";
  writeSquarePlate(stl, a);
  auto F = [&](double h) { return std::atan(a * a / (h * std::sqrt(2 * a * a + h * h))) / kPi; };
  double intF = 0;
  const int m = 4000;
  for (int k = 0; k <= m; ++k) {
    const double w = (k == 0 || k == m) ? 1 : (k % 2 ? 4 : 2);
    intF += w * F(h0 - v * t * k / m);
  }
  intF *= t / m / 3;
  const double want = kEps * kStefanBoltzmann * kArea * (std::pow(Tw, 4) - std::pow(T0, 4)) * intF;
  for (const double tol : {0.002, 0.02, 1.0}) {
    const std::string deck =
        head(-0.1, 0.1, 1.0,
             fmt("400 enable_radiation yes surroundings_temperature 400 radiation_rays 16384 radiation_interval 1 "
                 "radiation_far_tolerance %g",
                 tol)) +
        fmt("mesh id hot file %s material brick temperature %g\n", stl.c_str(), Tw) +
        fmt("create_particle template p position (0,0,%g) velocity (0,0,%g)\n", h0, -v) +
        fmt("simulation_timestep 2e-5\nsimulate time %g\n", t);
    auto sim = testsupport::runDeck(deck);
    const HeatBooks b = sim->heatBooks();
    const double got = -(b.radiated - b.radiatedSurroundings - b.radiatedPairs);
    std::printf("sphere flying from h = 4 a to 0.5 a, radiation_far_tolerance %g: Q %.6e J vs %.6e J (%+.2e)\n", tol,
                got, want, got / want - 1);
    if (tol < 0.01) EXPECT_NEAR(got, want, 0.01 * want);
    else if (tol < 0.1) EXPECT_NEAR(got, want, 0.03 * want);
    else EXPECT_GT(std::abs(got / want - 1), 0.03);
  }
}

// Refractory walls (refractory_walls yes): a box whose floor alone is held at Tw (black) and
// whose five other walls have no temperature. They send back all they receive, so all the
// sphere emits ends in the floor (or returns to it): it heats as in a black enclosure at
// Tw, whatever the surroundings (within 1 % of T - T0, as above). Without the keyword the
// five walls are transparent: the floor fills its solid angle from the centre, 1/6 of the
// view, and the surroundings (here at T0) the rest, so the first step takes 1/6 of the rate.
TEST(RadiationEnclosure, RefractoryWallsSendEverythingToTheHotFloor) {
  const double L = 0.05, Tw = 1500, T0 = 300, t = 5;
  auto deck = [&](const char* refractory, double Tenv, double time, int rays) {
    std::string walls;
    const char* ax = "xyz";
    for (int k = 0; k < 3; ++k)
      for (int side = 0; side < 2; ++side)
        walls += fmt("primitive_wall id w%c%d material brick type plane normal_axis %c offset %g direction %s%s\n", ax[k], side,
                     ax[k], side ? L : -L, side ? "-" : "+", k == 2 && side == 0 ? fmt(" temperature %g", Tw).c_str() : "");
    return head(-L, L, 1.0,
                fmt("300 enable_radiation yes surroundings_temperature %g radiation_rays %d refractory_walls %s", Tenv,
                    rays, refractory)) +
           walls + "create_particle template p position (0,0,0) fixed yes\n" +
           fmt("simulation_timestep 1e-3\nsimulate time %g\n", time);
  };
  const double want = enclosureT(kEps, Tw, T0, t);
  for (const double Tenv : {0.0, 3000.0}) {
    auto sim = testsupport::runDeck(deck("yes", Tenv, t, 1024));
    const double got = temperatureOf(*sim);
    std::printf("refractory box, surroundings %g K: T(5 s) %.4f K vs %.4f K (%.2e of T - T0)\n", Tenv, got, want,
                (got - want) / (want - T0));
    EXPECT_NEAR(got - T0, want - T0, 0.01 * (want - T0));
    EXPECT_LT(std::abs(sim->heatBooks().energyError()), 1e-12);
  }
  // A cube face's share from 1024 lattice directions scatters by 1 % between rotations; 16384
  // bring it to 0.13 % (rms over 50 rotations, computed independently).
  auto open = testsupport::runDeck(deck("no", T0, 1e-3, 16384));
  const double rate = kEps * kStefanBoltzmann * kArea * (std::pow(Tw, 4) - std::pow(T0, 4)) / 6;
  const double got = temperatureOf(*open) - T0, wantOpen = 1e-3 * rate / kCap;
  std::printf("transparent walls: dT %.6e K vs %.6e K (1/6 of the view)\n", got, wantOpen);
  EXPECT_NEAR(got, wantOpen, 0.01 * wantOpen);
}

// A liquid's free surface (enable_cfd_coupling ... liquid_level 0 liquid_emissivity 0.3) held
// at 1800 K, under a sphere at h = 5 r above it in the middle of the domain's section (side
// 2a, a = 20 mm), open surroundings at the sphere's temperature: the surface absorbs eps_l of
// the sphere's light that reaches it, the solid angle of the square F = atan(a^2 / (h sqrt(2
// a^2 + h^2))) / pi, so the first step takes eps sigma A eps_l F (T_l^4 - T^4); what the
// surface reflects leaves (back to the sphere: (1 - eps_l) r^2 / (8 h^2) = 0.35 %, times
// (1 - eps) and eps_l again). Within 1 %, as the plate above.
TEST(RadiationEnclosure, LiquidSurfaceRadiatesAtItsTemperature) {
  const double a = 0.02, h = 5 * kR, T0 = 400, Tl = 1800, el = 0.3, dt = 1e-3;
  const std::string deck =
      head(-a, a, 1.0, "400 enable_radiation yes surroundings_temperature 400 radiation_rays 16384") +
      fmt("enable_cfd_coupling fluid_temperature %g heat_transfer_coefficient 1000 fluid_density 7000 liquid_level 0 "
          "initial_liquid_mass 1 liquid_emissivity %g\n",
          Tl, el) +
      fmt("enable_gravity\ncreate_particle template p position (0,0,%g) fixed yes\n", h) +
      "simulation_timestep 1e-3\nsimulate time_steps 1\n";
  auto sim = testsupport::runDeck(deck);
  const double F = std::atan(a * a / (h * std::sqrt(2 * a * a + h * h))) / kPi;
  const double want = dt * kEps * kStefanBoltzmann * kArea * el * F * (std::pow(Tl, 4) - std::pow(T0, 4)) / kCap;
  const double got = temperatureOf(*sim) - T0;
  std::printf("above a 1800 K liquid (eps_l %.1f, F %.5f): dT %.6e K vs %.6e K (%+.2e)\n", el, F, got, want, got / want - 1);
  EXPECT_NEAR(got, want, 0.01 * want);
  EXPECT_LT(std::abs(sim->heatBooks().energyError()), 1e-12);
  // Without liquid_emissivity the surface does not radiate: the sphere exchanges nothing.
  std::string dark = deck;
  dark.erase(dark.find(" liquid_emissivity"), std::string(" liquid_emissivity 0.3").size());
  EXPECT_EQ(temperatureOf(*testsupport::runDeck(dark)), T0);
  // Over an empty pool (no liquid in the cells) there is no surface to radiate either.
  std::string empty = deck;
  empty.erase(empty.find(" initial_liquid_mass"), std::string(" initial_liquid_mass 1").size());
  EXPECT_EQ(temperatureOf(*testsupport::runDeck(empty)), T0);
}
