// Rays against the scene's surfaces (walls/ray.hpp, walls/ray_bvh.hpp), for radiation's far
// field: the tree's nearest hit against a brute-force pass over every triangle, and each
// primitive against the point it must return, computed here.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rng.hpp"
#include "thermal/radiation_far_field.hpp"
#include "walls/ray.hpp"
#include "walls/ray_bvh.hpp"

using namespace meltdem;

namespace {
Vec3 randomUnit(Rng& rng) {
  const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * M_PI), s = std::sqrt(1 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}
}  // namespace

// 3,000 random triangles in a unit cube and 5,000 random rays (a fifth of them along an
// axis, a fifth with one zero component: the slab test's 1/0 cases): the tree finds the same
// triangle distance as testing every triangle (exactly: both call the same triangle test on
// the same ray; ties broken the same way), hit or miss.
TEST(RayBvh, NearestHitIsTheBruteForceOne) {
  Rng rng(11);
  TriangleMesh m;
  for (int t = 0; t < 3000; ++t) {
    const Vec3 c(rng.uniform(), rng.uniform(), rng.uniform());
    const int v = static_cast<int>(m.vertices.size());
    for (int k = 0; k < 3; ++k) m.vertices.push_back(c + 0.05 * randomUnit(rng));
    m.triangles.push_back({v, v + 1, v + 2});
  }
  const RayBvh bvh(m);
  int hits = 0;
  for (int q = 0; q < 5000; ++q) {
    const Vec3 o(rng.uniform(-0.2, 1.2), rng.uniform(-0.2, 1.2), rng.uniform(-0.2, 1.2));
    Vec3 d = randomUnit(rng);
    const int axis = q % 3;
    if (q % 5 == 1) d = Vec3::Unit(axis) * (q % 2 ? 1.0 : -1.0);
    if (q % 5 == 2) {
      d[axis] = 0;
      d.normalize();
    }
    const double tMax = q % 3 == 0 ? 0.3 : std::numeric_limits<double>::infinity();
    double best = tMax;
    bool any = false;
    RayHit h;
    for (const auto& t : m.triangles)
      if (rayTriangle(o, d, m.vertices[static_cast<std::size_t>(t[0])], m.vertices[static_cast<std::size_t>(t[1])],
                      m.vertices[static_cast<std::size_t>(t[2])], 0.0, best, h)) {
        best = h.t;
        any = true;
      }
    RayHit got;
    const bool found = bvh.nearest(m, o, d, 0.0, tMax, got);
    ASSERT_EQ(found, any) << "ray " << q;
    if (found) {
      ++hits;
      EXPECT_EQ(got.t, best) << "ray " << q;
      EXPECT_LT(got.n.dot(d), 0) << "the normal faces the ray's origin";
    }
  }
  std::printf("%d of 5000 rays hit\n", hits);
  EXPECT_GT(hits, 1000);  // the case tests hits, not only misses
}

TEST(Ray, PrimitivesHitWhereTheGeometrySays) {
  RayHit h;
  // Plane z = 2 from below, along (0.6, 0, 0.8): t = 2 / 0.8.
  ASSERT_TRUE(rayPlane(Vec3(0, 0, 0), Vec3(0.6, 0, 0.8), 2, 2.0, 0.0, 10.0, h));
  EXPECT_DOUBLE_EQ(h.t, 2.5);
  EXPECT_EQ(h.n, Vec3(0, 0, -1));
  EXPECT_FALSE(rayPlane(Vec3(0, 0, 0), Vec3(0.6, 0, 0.8), 2, 2.0, 0.0, 2.0, h));  // beyond tMax
  // Any plane n . x = c: the same plane given by its normal.
  ASSERT_TRUE(rayPlane(Vec3(0, 0, 0), Vec3(0.6, 0, 0.8), Vec3(0, 0, 1), 2.0, 0.0, 10.0, h));
  EXPECT_DOUBLE_EQ(h.t, 2.5);
  // A cylinder of radius 2 about the z axis through (1, 0), from a point inside at (1.5, 0):
  // along +x it meets the mantle at x = 3, t = 1.5; the normal points back inwards.
  ASSERT_TRUE(rayCylinder(Vec3(1.5, 0, 7), Vec3(1, 0, 0), 2, 1.0, 0.0, 2.0, 0.0, 100.0, h));
  EXPECT_NEAR(h.t, 1.5, 1e-15);
  EXPECT_NEAR(h.n[0], -1, 1e-15);
  // Along the axis it never meets the mantle.
  EXPECT_FALSE(rayCylinder(Vec3(1.5, 0, 7), Vec3(0, 0, 1), 2, 1.0, 0.0, 2.0, 0.0, 100.0, h));
  // A sphere of radius 1 at (5, 0, 0) from the origin: t = 4; from its centre outwards: t = 1.
  ASSERT_TRUE(raySphere(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(5, 0, 0), 1.0, 0.0, 100.0, h));
  EXPECT_DOUBLE_EQ(h.t, 4.0);
  ASSERT_TRUE(raySphere(Vec3(5, 0, 0), Vec3(0, 1, 0), Vec3(5, 0, 0), 1.0, 0.0, 100.0, h));
  EXPECT_DOUBLE_EQ(h.t, 1.0);
  // A triangle hit inside, missed outside its edges.
  EXPECT_TRUE(rayTriangle(Vec3(0.2, 0.2, 1), Vec3(0, 0, -1), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), 0, 10, h));
  EXPECT_DOUBLE_EQ(h.t, 1.0);
  EXPECT_FALSE(rayTriangle(Vec3(0.6, 0.6, 1), Vec3(0, 0, -1), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), 0, 10, h));
}

// The lattice the far field turns: unit vectors, ordered by z (the far field relies on it to
// find a neighbour's directions), and as isotropic as a lattice of n points gets: the mean of
// z^2 is 1/3 within 1/n^2 (its midpoint z makes the sum (n^2 - 1) / (3 n^2)).
TEST(Ray, FibonacciLatticeIsUnitOrderedAndIsotropic) {
  const int n = 1024;
  double z2 = 0, prev = 2;
  Vec3 mean = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 d = thermal::fibonacciDirection(i, n);
    EXPECT_NEAR(d.norm(), 1.0, 1e-15);
    EXPECT_LT(d[2], prev);
    prev = d[2];
    z2 += d[2] * d[2] / n;
    mean += d / n;
  }
  EXPECT_NEAR(z2, (1.0 - 1.0 / (double(n) * n)) / 3, 1e-15);
  EXPECT_LT(mean.norm(), 2.0 / n);
}
