// A mesh's contacts do not depend on its cache: contacts() from the triangles picked at an
// earlier neighbour-list rebuild (nearest first, with the per-step rejection by the travel
// since the pick) are bit for bit those of a search of the whole mesh at the same instant.
// The scene is the bench drum's kind: a faceted cylinder with fan end caps turning about its
// axis, beads against the side, the caps and the corners between them, each moved up to a
// quarter skin after the pick while the drum turns as far. That is within the pick's margin,
// as between two rebuilds; the reference is the search without a cache (TriangleBins::query
// over every triangle within the radius), a path the cached one shares no rejection with.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/rng.hpp"
#include "walls/mesh_wall.hpp"

using namespace meltdem;

namespace {

// Inner surface of a closed drum: radius R, |y| <= L/2, nSeg facets round, caps as fans.
TriangleMesh drum(double R, double L, int nSeg) {
  TriangleMesh m;
  for (int k = 0; k < nSeg; ++k) {
    const double a = 2 * std::numbers::pi * k / nSeg;
    m.vertices.emplace_back(R * std::cos(a), -L / 2, R * std::sin(a));
    m.vertices.emplace_back(R * std::cos(a), L / 2, R * std::sin(a));
  }
  const int c0 = int(m.vertices.size());
  m.vertices.emplace_back(0, -L / 2, 0);
  m.vertices.emplace_back(0, L / 2, 0);
  for (int k = 0; k < nSeg; ++k) {
    const int a0 = 2 * k, a1 = 2 * k + 1, b0 = 2 * ((k + 1) % nSeg), b1 = b0 + 1;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({c0, b0, a0});
    m.triangles.push_back({c0 + 1, a1, b1});
  }
  return m;
}

bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same(const Vec3& a, const Vec3& b) { return same(a.x(), b.x()) && same(a.y(), b.y()) && same(a.z(), b.z()); }

}  // namespace

TEST(MeshWallCache, CachedContactsAreThoseOfAWholeMeshSearch) {
  constexpr double R = 0.03, L = 0.024, r = 0.001, skin = 0.0005;
  MeshMotion spin;
  spin.axis = Vec3(0, 1, 0);
  spin.omega = 2.5;
  const MeshWall wall("drum", 0, std::nullopt, drum(R, L, 96), 2 * r, spin);

  // Beads within a skin of the side, of a cap, or of both (the rim corner), some deeper.
  Rng rng(11);
  std::vector<Vec3> x;
  std::vector<double> rad;
  for (int i = 0; i < 600; ++i) {
    const double a = rng.uniform(0, 2 * std::numbers::pi);
    const int where = i % 3;
    const double s = where == 1 ? rng.uniform(0, R - 2 * r) : R - r - rng.uniform(-0.3 * r, skin);
    const double y = where == 0 ? rng.uniform(-L / 2 + 2 * r, L / 2 - 2 * r)
                                : (rng.uniform(0, 1) < 0.5 ? -1 : 1) * (L / 2 - r - rng.uniform(-0.3 * r, skin));
    x.emplace_back(s * std::cos(a), y, s * std::sin(a));
    rad.push_back(r * rng.uniform(0.8, 1.0));
  }
  const int n = int(x.size());

  // The margin a moving wall is picked with: the skin plus half of it for its own travel.
  const double t0 = 0.4, margin = 1.5 * skin;
  std::vector<int> cand;
  WallCache cache;
  wall.pick(n, x.data(), rad.data(), margin, t0, cand, cache);
  ASSERT_TRUE(cache.valid);
  ASSERT_GT(cand.size(), 300u);
  // Lists hold triangles out of reach, so the rejection is exercised.
  int beyond = 0;
  for (std::size_t s = 0; s < cand.size(); ++s)
    for (int k = cache.start[s]; k < cache.start[s + 1]; ++k) beyond += cache.gap[k] > rad[cand[s]] + 0.5 * skin;
  EXPECT_GT(beyond, 100);

  WallCache none;
  none.clear();
  int hits = 0, multi = 0;
  for (int trial = 0; trial < 20; ++trial) {
    // The drum turns by up to a quarter skin at its rim, the beads move as far.
    const double t1 = t0 + rng.uniform(0, 0.25 * skin / (spin.omega * R));
    ASSERT_LE(wall.travel(t0, t1), 0.5 * skin);
    std::vector<Vec3> y = x;
    for (Vec3& p : y) {
      Vec3 d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      p += 0.25 * skin * rng.uniform(0, 1) * d.normalized();
    }
    std::vector<WallHit> cached, searched;
    wall.contacts(cand, y.data(), rad.data(), t1, cache, cached);
    wall.contacts(cand, y.data(), rad.data(), t1, none, searched);
    ASSERT_EQ(cached.size(), searched.size()) << "trial " << trial;
    for (std::size_t h = 0; h < cached.size(); ++h) {
      const WallHit &a = cached[h], &b = searched[h];
      ASSERT_TRUE(a.slot == b.slot && a.key == b.key && same(a.overlap, b.overlap) && same(a.n, b.n) &&
                  same(a.velocity, b.velocity))
          << "trial " << trial << ", hit " << h;
      multi += h > 0 && cached[h - 1].slot == a.slot;
    }
    hits += int(cached.size());
  }
  // A third of the beads are placed overlapping (a gap drawn from -0.3 r to a skin), and the
  // rim corners give two contacts (side and cap) to some.
  EXPECT_GT(hits, 20 * 150);
  EXPECT_GT(multi, 20 * 10);
}
