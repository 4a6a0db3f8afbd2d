// Rays through packings (thermal/radiation_far_field.hpp with thermal/radiation_medium.hpp)
// against the packing itself: the spheres of a random packing are placed explicitly and every
// ray is traced through all of them (brute force, nothing of the code's medium), which gives
// the exact share of a sphere's emission that reaches a black plate behind the packing, for
// this very packing. The far field sees the packing only as a medium on its coarse grid.
//   * A slab 8 a thick of hard spheres of radius a (random sequential addition, solid
//     fraction phi = 0.25), a black plate 8 a above it, the emitter 8 a below: the plate's
//     share through the medium, times the (1 - phi) of the slab's face that a ray from outside
//     finds open (the medium leaves that out), within 15 % of the explicit one (a
//     Beer-Lambert medium of hard spheres against one realisation: the slab is two mean free
//     paths thick, the chords' lengths are not exactly exponential), where a transparent far
//     field (the medium left out) sees twelve times too much.
//   * An emitter buried in the middle of a cube of 40 a of such spheres, the plates all round:
//     explicitly, almost nothing of its view reaches them; through the medium below 0.5 % as
//     well, where a transparent far field gives the plates every free direction.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/rng.hpp"
#include "thermal/radiation_far_field.hpp"
#include "thermal/radiation_medium.hpp"
#include "walls/ray.hpp"

using namespace meltdem;
using namespace meltdem::thermal;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kA = 1e-3;

// Hard spheres of radius kA with centres in [lo, hi], added at random until `fraction` of the
// box [lo - a, hi + a] (in z; lo, hi in x and y) is solid.
std::vector<Vec3> randomPacking(const Vec3& lo, const Vec3& hi, double fraction, std::uint64_t seed) {
  const double volume = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2] + 2 * kA);
  const auto want = static_cast<std::size_t>(fraction * volume / (4.0 / 3.0 * kPi * kA * kA * kA));
  std::vector<Vec3> x;
  Rng rng(seed);
  for (int tries = 0; x.size() < want && tries < 5'000'000; ++tries) {
    const Vec3 p(lo[0] + (hi[0] - lo[0]) * rng.uniform(), lo[1] + (hi[1] - lo[1]) * rng.uniform(),
                 lo[2] + (hi[2] - lo[2]) * rng.uniform());
    bool free = true;
    for (const Vec3& q : x)
      if ((p - q).squaredNorm() < 4 * kA * kA) {
        free = false;
        break;
      }
    if (free) x.push_back(p);
  }
  return x;
}

// The share of a point emitter's isotropic emission from c (directions of the Fibonacci
// lattice) that reaches surface `target` before any sphere of the packing or the domain's end.
double explicitShare(const FarScene& sc, const Vec3& c, const std::vector<Vec3>& spheres, std::size_t target,
                     int rays) {
  int reach = 0;
  for (int k = 0; k < rays; ++k) {
    const Vec3 d = fibonacciDirection(k, rays);
    RayHit h;
    double t = 1e300;
    int hit = -1;
    for (std::size_t s = 0; s < sc.surfaces.size(); ++s)
      if (sc.surfaces[s].hit(c, d, 0, t, 0, h)) t = h.t, hit = static_cast<int>(s);
    if (hit != static_cast<int>(target)) continue;
    const Vec3 p = c + t * d;  // beyond the domain's end the ray has left the scene
    if ((p.array() < sc.lo.array() - 1e-12).any() || (p.array() > sc.hi.array() + 1e-12).any()) continue;
    bool blocked = false;
    for (const Vec3& q : spheres)
      if (raySphere(c, d, q, kA, 0, t, h)) {
        blocked = true;
        break;
      }
    reach += !blocked;
  }
  return static_cast<double>(reach) / rays;
}

FarSurface plane(const Vec3& n, double offset) {
  FarSurface f;
  f.n = n;
  f.offset = offset;
  f.emissivity = 1;
  return f;
}

MediumGrid mediumOf(const FarScene& sc, const std::vector<Vec3>& spheres, double rmax) {
  MediumGrid g = mediumShape(sc.lo, sc.hi, rmax);
  std::vector<double> r(spheres.size(), kA);
  std::vector<std::int64_t> sums(2 * g.cells(), 0);
  binParticles(g, spheres, r, sums);
  setExtinction(g, sums);
  return g;
}
}  // namespace

TEST(RadiationPacking, APlateSeenThroughASlabTakesWhatThePackingLetsThrough) {
  FarScene sc;
  sc.lo = Vec3(0, 0, 0);
  sc.hi = Vec3(40 * kA, 40 * kA, 40 * kA);
  sc.surfaces = {plane({0, 0, 1}, 32 * kA)};
  sc.rays = 65536;
  // Cells of 8 a (rmax given as 2 a): the slab, z in [16 a, 24 a], is one layer of them.
  const std::vector<Vec3> slab = randomPacking({0, 0, 17 * kA}, {40 * kA, 40 * kA, 23 * kA}, 0.25, 3);
  const MediumGrid g = mediumOf(sc, slab, 2 * kA);
  ASSERT_FALSE(g.clear());
  const Vec3 c(20 * kA, 20 * kA, 8 * kA);
  const double exact = explicitShare(sc, c, slab, 0, sc.rays);
  std::vector<double> shares;
  FarWork work;
  sc.medium = &g;
  farShares(sc, c, kA, 1.0, {}, 1, shares, work);  // the emitter is not in the packing: no hole
  const double medium = shares[0];
  sc.medium = nullptr;
  farShares(sc, c, kA, 1.0, {}, 1, shares, work);
  const double transparent = shares[0];
  std::printf("slab of %zu spheres: the plate's share explicit %.5f, through the medium %.5f, transparent %.5f\n",
              slab.size(), exact, medium, transparent);
  // A ray from outside meets the slab's first layer at once with the probability phi of its
  // face being solid; the medium, a Beer-Lambert law for rays inside the voids, lets that
  // through (a limit of the model, docs/radiation.md): corrected by it, within 15 %.
  EXPECT_NEAR(medium * (1 - 0.25), exact, 0.15 * exact);
  EXPECT_GT(medium, exact);
  EXPECT_GT(transparent, 3 * exact);
}

TEST(RadiationPacking, AParticleBuriedInAPackingSeesNoWalls) {
  FarScene sc;
  sc.lo = Vec3(0, 0, 0);
  sc.hi = Vec3(48 * kA, 48 * kA, 48 * kA);
  for (int k = 0; k < 3; ++k) {
    Vec3 n(0, 0, 0);
    n[k] = 1;
    sc.surfaces.push_back(plane(n, 0.5 * kA));
    sc.surfaces.push_back(plane(n, 47.5 * kA));
  }
  sc.rays = 4096;
  const Vec3 c(24 * kA, 24 * kA, 24 * kA);
  std::vector<Vec3> cube = randomPacking({4 * kA, 4 * kA, 4 * kA}, {44 * kA, 44 * kA, 44 * kA}, 0.3, 5);
  // The emitter sits in a hole of the packing: its near neighbours are the spheres within 4 a.
  std::erase_if(cube, [&](const Vec3& q) { return (q - c).norm() < 2 * kA; });
  std::vector<NearSphere> near;
  for (const Vec3& q : cube)
    if ((q - c).norm() <= 4 * kA) near.push_back({q, kA});
  const MediumGrid g = mediumOf(sc, cube, 2 * kA);
  double exact = 0;
  for (std::size_t s = 0; s < sc.surfaces.size(); ++s) exact += explicitShare(sc, c, cube, s, sc.rays);
  std::vector<double> shares;
  FarWork work;
  // The emitter and its near neighbours leave their holes in the medium (the emitter is not
  // binned here: no hole of its own).
  std::vector<MediumHole> holes;
  for (const NearSphere& q : near) holes.push_back(mediumHole(g, q.x, q.r));
  sc.medium = &g;
  const int free = farShares(sc, c, kA, 1.0, near, 1, shares, work, holes);
  double medium = 0;
  for (std::size_t s = 0; s < sc.surfaces.size(); ++s) medium += shares[s];
  medium *= static_cast<double>(free) / sc.rays;  // of the whole view, not only the free directions
  sc.medium = nullptr;
  farShares(sc, c, kA, 1.0, near, 1, shares, work);
  double transparent = 0;
  for (std::size_t s = 0; s < sc.surfaces.size(); ++s) transparent += shares[s];
  transparent *= static_cast<double>(free) / sc.rays;
  std::printf("buried among %zu spheres (%d of %d directions free of the near ones): walls' share explicit %.5f, "
              "through the medium %.5f, transparent %.5f\n",
              cube.size(), free, sc.rays, exact, medium, transparent);
  EXPECT_LT(exact, 0.005);
  EXPECT_LT(medium, 0.005);
  EXPECT_GT(transparent, 0.02);
}
