// Sphere against triangle mesh geometry: the closest point of a triangle against brute
// force on a dense barycentric grid in every Voronoi region; the mesh topology; the
// contact rule (one contact on a plane however it is triangulated, also exactly over a
// shared edge or a vertex of 6 triangles; 3 in a concave box corner; 2 in a concave 90
// degree edge; 1 on a convex edge or vertex); results bit-identical whatever the order of
// the candidates; the binned lookup against brute force.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/rng.hpp"
#include "walls/triangle_bins.hpp"
#include "walls/triangle_contact.hpp"

using namespace meltdem;

namespace {

// The generator's box (scripts/mesh/box.py): corner i + 2j + 4k at (x_i, y_j, z_k).
TriangleMesh box(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        m.vertices.emplace_back(i ? hi.x() : lo.x(), j ? hi.y() : lo.y(), k ? hi.z() : lo.z());
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

// The generator's plane (scripts/mesh/plane.py): (nx+1)(ny+1) grid vertices, vertex
// i + (nx+1) j at (i sx/nx, j sy/ny, 0), each cell split along its (i,j)-(i+1,j+1)
// diagonal, so every interior vertex is shared by 6 triangles. nx = ny = 1 is the plane of
// 2 triangles.
TriangleMesh plane(int nx, int ny, double sx, double sy) {
  TriangleMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.vertices.emplace_back(i * sx / nx, j * sy / ny, 0.0);
  auto v = [&](int i, int j) { return i + (nx + 1) * j; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return m;
}

void transform(TriangleMesh& m, const Eigen::Matrix3d& R, const Vec3& t) {
  for (Vec3& v : m.vertices) v = R * v + t;
}

std::vector<int> allTriangles(const TriangleMesh& m) {
  std::vector<int> c(m.triangles.size());
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = int(i);
  return c;
}

std::vector<int> bruteWithin(const TriangleMesh& m, const Vec3& p, double cutoff) {
  std::vector<int> r;
  for (int t = 0; t < int(m.triangles.size()); ++t) {
    const auto& tri = m.triangles[t];
    if (closestPointOnTriangle(p, m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]])
            .sqDist <= cutoff * cutoff)
      r.push_back(t);
  }
  return r;
}

std::vector<MeshContact> contacts(const TriangleMesh& m, const MeshTopology& topo, const Vec3& c,
                                  double r) {
  const std::vector<int> cand = allTriangles(m);
  return sphereMeshContacts(m, topo, c, r, cand);
}

bool bitEqual(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool bitEqual(const Vec3& a, const Vec3& b) {
  return bitEqual(a.x(), b.x()) && bitEqual(a.y(), b.y()) && bitEqual(a.z(), b.z());
}
bool bitEqual(const MeshContact& a, const MeshContact& b) {
  return a.triangle == b.triangle && a.feature == b.feature && a.patch == b.patch &&
         bitEqual(a.overlap, b.overlap) && bitEqual(a.normal, b.normal) &&
         bitEqual(a.point, b.point);
}

}  // namespace

// Brute force: the triangle sampled at (N+1)(N+2)/2 barycentric grid points. The grid
// minimum is never below the exact distance and exceeds it by at most the grid's covering
// radius, bounded by (|ab| + |ac|) / N; the exact answer must fall in that bracket (1e-12
// slack for rounding of distances of order 1).
TEST(ClosestPoint, MatchesDenseBarycentricSamplingInEveryRegion) {
  Rng rng(3);
  constexpr int N = 160;
  int perFeature[7] = {};
  for (int trial = 0; trial < 60; ++trial) {
    Vec3 a, b, c;
    for (int k = 0; k < 3; ++k) {
      a[k] = rng.uniform(-1, 1);
      b[k] = rng.uniform(-1, 1);
      c[k] = rng.uniform(-1, 1);
    }
    if ((b - a).cross(c - a).norm() < 0.05) continue;  // not a sliver: keep the bound useful
    const Vec3 n = (b - a).cross(c - a).normalized();
    std::vector<Vec3> grid;
    for (int i = 0; i <= N; ++i)
      for (int j = 0; i + j <= N; ++j)
        grid.push_back(a + (b - a) * (double(i) / N) + (c - a) * (double(j) / N));
    const double cover = ((b - a).norm() + (c - a).norm()) / N;
    for (int s = 0; s < 40; ++s) {
      // Barycentric coordinates in [-1.5, 2.5] reach every region around the triangle.
      const double u = rng.uniform(-1.5, 2.5), v = rng.uniform(-1.5, 2.5);
      const Vec3 p = a + u * (b - a) + v * (c - a) + rng.uniform(-1, 1) * n;
      const ClosestPoint cp = closestPointOnTriangle(p, a, b, c);
      double brute = INFINITY;
      for (const Vec3& g : grid) brute = std::min(brute, (p - g).squaredNorm());
      const double exact = std::sqrt(cp.sqDist);
      EXPECT_LE(exact, std::sqrt(brute) + 1e-12);
      EXPECT_LE(std::sqrt(brute) - exact, cover + 1e-12);
      EXPECT_EQ(cp.sqDist, (p - cp.point).squaredNorm());

      // The feature from the point's barycentric coordinates (solved in the plane).
      Eigen::Matrix<double, 3, 2> E;
      E << b - a, c - a;
      const Eigen::Vector2d bw = E.colPivHouseholderQr().solve(cp.point - a);
      const double w[3] = {1 - bw[0] - bw[1], bw[0], bw[1]};
      for (double x : w) EXPECT_GT(x, -1e-12);  // on the triangle, up to the solve's rounding
      constexpr double tol = 1e-9;  // away from region borders the feature is unambiguous
      int zero = 0, zk = -1;
      bool ambiguous = false;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(w[k]) < tol * 1e-3)
          ++zero, zk = k;
        else if (w[k] <= tol)
          ambiguous = true;
      }
      if (ambiguous) continue;
      TriFeature expect = TriFeature::Face;
      if (zero == 1) expect = TriFeature(1 + (zk + 1) % 3);  // w_k = 0: edge opposite vertex k
      if (zero == 2)
        for (int k = 0; k < 3; ++k)
          if (std::abs(w[k]) >= tol) expect = TriFeature(4 + k);
      EXPECT_EQ(int(cp.feature), int(expect)) << "p=" << p.transpose();
      ++perFeature[int(cp.feature)];
    }
  }
  for (int f = 0; f < 7; ++f) EXPECT_GE(perFeature[f], 20) << "feature " << f << " barely sampled";
}

// Hand-placed points, one per region, on a triangle with exact coordinates; the closest
// points are exact binary fractions, 1e-15 allows the one rounding of the edge parameter.
TEST(ClosestPoint, FeaturesOfAKnownTriangle) {
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  struct Case {
    Vec3 p;
    TriFeature f;
    Vec3 q;
  };
  const Case cases[] = {
      {Vec3(0.5, 0.5, 3), TriFeature::Face, Vec3(0.5, 0.5, 0)},
      {Vec3(1, -1, 1), TriFeature::Edge0, Vec3(1, 0, 0)},
      {Vec3(2, 2, -1), TriFeature::Edge1, Vec3(1, 1, 0)},
      {Vec3(-1, 1, 0), TriFeature::Edge2, Vec3(0, 1, 0)},
      {Vec3(-1, -1, 0), TriFeature::Vertex0, a},
      {Vec3(3, -1, 0), TriFeature::Vertex1, b},
      {Vec3(-0.5, 3, 2), TriFeature::Vertex2, c},
  };
  for (const Case& k : cases) {
    const ClosestPoint cp = closestPointOnTriangle(k.p, a, b, c);
    EXPECT_EQ(int(cp.feature), int(k.f)) << k.p.transpose();
    EXPECT_LT((cp.point - k.q).norm(), 1e-15) << k.p.transpose();
  }
}

TEST(MeshTopology, BoxAndPlane) {
  const TriangleMesh b = box(Vec3(0, 0, 0), Vec3(1, 2, 3));
  const MeshTopology tb = buildTopology(b);
  EXPECT_EQ(tb.edges.size(), 18u);
  EXPECT_EQ(tb.boundaryEdges, 0);
  EXPECT_EQ(tb.nonManifoldEdges, 0);
  int flat = 0, right = 0;  // 1e-12: atan2 of axis-aligned vectors is exact to a few ulps
  for (const auto& e : tb.edges) {
    ASSERT_EQ(e.nTri, 2);
    if (e.bend < 1e-12) ++flat;
    if (std::abs(e.bend - std::numbers::pi / 2) < 1e-12) ++right;
  }
  EXPECT_EQ(flat, 6);                                              // the face diagonals
  EXPECT_EQ(right, 12);                                            // the box edges
  for (int t = 0; t < 12; ++t) EXPECT_EQ(tb.patch[t], t - t % 2);  // the two triangles of a face
  for (int t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k) {
      const auto& e = tb.edges[tb.triEdges[t][k]];
      const std::pair<int, int> ends = std::minmax(b.triangles[t][k], b.triangles[t][(k + 1) % 3]);
      EXPECT_EQ(ends, std::make_pair(e.v0, e.v1));
    }

  const TriangleMesh p = plane(7, 5, 1.0, 1.0);
  const MeshTopology tp = buildTopology(p);
  EXPECT_EQ(tp.boundaryEdges, 2 * (7 + 5));
  for (int t = 0; t < int(p.triangles.size()); ++t) EXPECT_EQ(tp.patch[t], 0);

  // A fold of 1e-3 rad is a real edge at the default tolerance, 1e-8 rad is not.
  for (double fold : {1e-3, 1e-8}) {
    TriangleMesh f = plane(2, 1, 2.0, 1.0);
    for (Vec3& v : f.vertices)
      if (v.x() > 1.5) v.z() = std::tan(fold);
    const MeshTopology tf = buildTopology(f);
    double maxBend = 0;
    for (const auto& e : tf.edges)
      if (e.nTri == 2) maxBend = std::max(maxBend, e.bend);
    EXPECT_NEAR(maxBend, fold, 1e-3 * fold);
    EXPECT_EQ(tf.patch[3] == 0, fold < kDefaultCoplanarAngle);
  }
}

// A sphere on a flat triangulated plane touches it once, with the overlap and normal of the
// infinite plane, wherever it sits: inside a triangle, exactly over a shared edge (grid
// lines and diagonals) and exactly over a vertex shared by 6 triangles. Also rotated off
// the axes, where rounding puts the closest points a few ulps either side of the shared
// features. Tolerance 1e-12 on overlap and normal: coordinates of order 1 after the
// rotation are rounded at 1e-16, and nothing amplifies that by more than a few hundred.
TEST(SphereMesh, OneContactOnAPlaneHoweverTriangulated) {
  const double r = 0.05;
  Rng rng(5);
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (int n : {1, 20, 32}) {
    for (bool rotated : {false, true}) {
      TriangleMesh m = plane(n, n, 1.0, 1.0);
      const Eigen::Matrix3d R = rotated ? tilt : Eigen::Matrix3d::Identity();
      const Vec3 t = rotated ? Vec3(0.3, -2.0, 1.25) : Vec3::Zero();
      transform(m, R, t);
      const MeshTopology topo = buildTopology(m);
      const Vec3 nPlane = R * Vec3(0, 0, 1);
      const double h = 1.0 / n;
      std::vector<Vec3> spots;  // positions in the plane's own coordinates
      for (int k = 0; k < 30; ++k)
        spots.emplace_back(rng.uniform(0.1, 0.9), rng.uniform(0.1, 0.9), 0);
      for (int i = 1; i < n; ++i) {
        spots.emplace_back(i * h, 0.5, 0);  // over a grid line
        spots.emplace_back(0.5, i * h, 0);
        spots.emplace_back(i * h, i * h, 0);                  // over a vertex shared by 6 triangles
        spots.emplace_back((i + 0.5) * h, (i + 0.5) * h, 0);  // over a diagonal
      }
      spots.emplace_back(0.5, 0.5, 0);  // the diagonal of the 2-triangle plane
      std::vector<int> keys;
      for (const Vec3& s : spots) {
        for (double depth : {1e-6 * r, 0.01 * r, 0.3 * r}) {
          const Vec3 c = R * (s + Vec3(0, 0, r - depth)) + t;
          const auto cs = contacts(m, topo, c, r);
          ASSERT_EQ(cs.size(), 1u)
              << "n=" << n << " rotated=" << rotated << " at " << s.transpose();
          const double planeOverlap = r - (c - t).dot(nPlane);
          EXPECT_NEAR(cs[0].overlap, planeOverlap, 1e-12);
          EXPECT_LT((cs[0].normal - nPlane).norm(), 1e-12);
          EXPECT_LT((cs[0].point - (c - (r - planeOverlap) * nPlane)).norm(), 1e-12);
          keys.push_back(cs[0].patch);
        }
      }
      // Sliding anywhere over the plane keeps one history key.
      EXPECT_TRUE(std::all_of(keys.begin(), keys.end(), [&](int k) { return k == keys[0]; }));
      // From the other side as well (contacts are two-sided).
      const Vec3 below = R * Vec3(0.37, 0.61, -(r - 0.1 * r)) + t;
      const auto cb = contacts(m, topo, below, r);
      ASSERT_EQ(cb.size(), 1u);
      EXPECT_LT((cb[0].normal + nPlane).norm(), 1e-12);
      // Apart.
      EXPECT_TRUE(contacts(m, topo, R * Vec3(0.5, 0.5, 1.01 * r) + t, r).empty());
    }
  }
}

// A plane whose triangles share no vertex (a soup, as an export whose copies of a vertex
// differ would give after exact merging) has no topology and one patch per triangle; the
// geometric dominance and merge steps must still give one contact, also exactly over a
// vertex of 6 triangles. Same tolerance as above.
TEST(SphereMesh, UnmergedPlaneStillGivesOneContact) {
  const TriangleMesh grid = plane(8, 8, 1.0, 1.0);
  TriangleMesh soup;
  for (const auto& t : grid.triangles) {
    const int b = int(soup.vertices.size());
    for (int j = 0; j < 3; ++j) soup.vertices.push_back(grid.vertices[t[j]]);
    soup.triangles.push_back({b, b + 1, b + 2});
  }
  const MeshTopology topo = buildTopology(soup);
  EXPECT_EQ(topo.boundaryEdges, 3 * int(soup.triangles.size()));
  const double r = 0.05;
  for (const Vec3& s : {Vec3(0.375, 0.5, 0), Vec3(0.5, 0.4375, 0), Vec3(0.4, 0.3, 0),
                        Vec3(0.5625, 0.5625, 0), Vec3(0.5, 0.5, 0), Vec3(0.25, 0.75, 0)}) {
    const auto cs = contacts(soup, topo, s + Vec3(0, 0, 0.8 * r), r);
    ASSERT_EQ(cs.size(), 1u) << s.transpose();
    EXPECT_NEAR(cs[0].overlap, 0.2 * r, 1e-12);
    EXPECT_LT((cs[0].normal - Vec3(0, 0, 1)).norm(), 1e-12);
  }
}

// Tolerance 1e-15 on overlaps and normals: the box is axis-aligned with vertices at 0 and 1,
// so each distance carries one or two roundings of numbers below 1 (ulp 1.1e-16).
TEST(SphereMesh, BoxCornersAndEdges) {
  const TriangleMesh m = box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const MeshTopology topo = buildTopology(m);
  const double r = 0.1;
  auto sortedNormals = [](const std::vector<MeshContact>& cs) {
    std::vector<std::array<double, 3>> ns;
    for (const auto& c : cs) ns.push_back({c.normal.x(), c.normal.y(), c.normal.z()});
    std::sort(ns.begin(), ns.end());
    return ns;
  };

  // Inside, in a corner: one contact per wall, each with that wall's overlap. Also with the
  // centre exactly over the walls' diagonals (x = y = z).
  for (const Vec3& c : {Vec3(0.09, 0.08, 0.07), Vec3(0.06, 0.06, 0.06), Vec3(0.93, 0.92, 0.95)}) {
    const auto cs = contacts(m, topo, c, r);
    ASSERT_EQ(cs.size(), 3u) << c.transpose();
    for (const auto& k : cs) {
      // Over a wall's diagonal the foot lies on that shared edge: face or edge, one contact.
      EXPECT_FALSE(isVertex(k.feature));
      int axis = 0;
      k.normal.cwiseAbs().maxCoeff(&axis);
      const double wall = k.normal[axis] > 0 ? 0.0 : 1.0;
      EXPECT_NEAR(k.overlap, r - std::abs(c[axis] - wall), 1e-15);
    }
  }

  // Inside, along a concave 90-degree edge (floor and wall): two contacts.
  {
    const auto cs = contacts(m, topo, Vec3(0.5, 0.08, 0.09), r);
    ASSERT_EQ(cs.size(), 2u);
    EXPECT_EQ(sortedNormals(cs), (std::vector<std::array<double, 3>>{{0, 0, 1}, {0, 1, 0}}));
  }

  // Outside, beyond a convex edge: one contact, on the edge, pointing away from it.
  {
    const Vec3 c(0.4, 1.05, 1.05);
    const auto cs = contacts(m, topo, c, r);
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_TRUE(isEdge(cs[0].feature));
    EXPECT_NEAR(cs[0].overlap, r - std::sqrt(2 * 0.05 * 0.05), 1e-15);
    EXPECT_LT((cs[0].normal - Vec3(0, 1, 1).normalized()).norm(), 1e-15);
  }
  // Outside, beyond a convex corner: one contact, on the vertex.
  {
    const Vec3 c(1.04, 1.04, 1.04);
    const auto cs = contacts(m, topo, c, r);
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_TRUE(isVertex(cs[0].feature));
    EXPECT_NEAR(cs[0].overlap, r - std::sqrt(3) * 0.04, 1e-15);
  }
  // On the top face next to its convex edge, with the edge inside the sphere: only the
  // face touches (the side's edge contact is dominated). Also exactly in the side's plane.
  for (double x : {0.97, 1.0}) {
    const Vec3 c(x, 0.5, 1.06);
    const auto cs = contacts(m, topo, c, r);
    ASSERT_EQ(cs.size(), 1u) << x;
    EXPECT_LT((cs[0].normal - Vec3(0, 0, 1)).norm(), 1e-15);
    EXPECT_NEAR(cs[0].overlap, r - 0.06, 1e-15);
  }
}

// Two faces of a concave fold, both touched face-on (the sphere sits in the band where both
// feet fall inside their triangles). Bending 5e-7 rad, below the coplanar angle, they are one
// wall and give one contact; bending 0.2 rad they are two facets and give two.
TEST(SphereMesh, NearlyCoplanarFoldIsOneWall) {
  const double r = 0.1;
  for (double fold : {5e-7, 0.2}) {
    TriangleMesh m = plane(2, 1, 2.0, 1.0);
    for (Vec3& v : m.vertices)
      if (v.x() > 1.5) v.z() = std::tan(fold);  // the second cell rises from x = 1
    const MeshTopology topo = buildTopology(m);
    // Feet: x0 on the flat cell, about x0 + 0.09 fold on the rising one (past x = 1).
    const double x0 = fold < kDefaultCoplanarAngle ? 1 - 2e-8 : 0.995;
    const auto cs = contacts(m, topo, Vec3(x0, 0.5, 0.09), r);
    ASSERT_EQ(cs.size(), fold < kDefaultCoplanarAngle ? 1u : 2u) << fold;
    for (const auto& c : cs) EXPECT_EQ(c.feature, TriFeature::Face);
  }
}

// The candidates in any order, with duplicates and far triangles mixed in, give the same
// contacts bit for bit (sphere over a 6-triangle vertex of a rotated plane, in a box corner,
// and on a convex box edge).
TEST(SphereMesh, CandidateOrderDoesNotChangeTheResult) {
  Rng rng(9);
  TriangleMesh p = plane(12, 12, 1.0, 1.0);
  transform(p, Eigen::AngleAxisd(0.3, Vec3(0.2, 1, 0.4).normalized()).toRotationMatrix(),
            Vec3(0.1, 0.2, 0.3));
  const TriangleMesh b = box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  struct Setup {
    const TriangleMesh* m;
    Vec3 c;
  };
  const Eigen::Matrix3d Rp =
      Eigen::AngleAxisd(0.3, Vec3(0.2, 1, 0.4).normalized()).toRotationMatrix();
  const Setup setups[] = {{&p, Rp * Vec3(5.0 / 12, 7.0 / 12, 0.04) + Vec3(0.1, 0.2, 0.3)},
                          {&b, Vec3(0.05, 0.06, 0.07)},
                          {&b, Vec3(0.5, 1.03, 1.04)}};
  for (const Setup& s : setups) {
    const MeshTopology topo = buildTopology(*s.m);
    std::vector<int> cand = bruteWithin(*s.m, s.c, 0.3);
    const auto ref = sphereMeshContacts(*s.m, topo, s.c, 0.1, cand);
    ASSERT_FALSE(ref.empty());
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<int> shuffled = cand;
      for (int k = 0; k < 3; ++k) shuffled.push_back(cand[rng.next() % cand.size()]);
      for (std::size_t i = shuffled.size() - 1; i > 0; --i)
        std::swap(shuffled[i], shuffled[rng.next() % (i + 1)]);
      const auto got = sphereMeshContacts(*s.m, topo, s.c, 0.1, shuffled);
      ASSERT_EQ(got.size(), ref.size());
      for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_TRUE(bitEqual(got[i], ref[i]));
    }
    // All triangles as candidates: the same again.
    const auto all = contacts(*s.m, topo, s.c, 0.1);
    ASSERT_EQ(all.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_TRUE(bitEqual(all[i], ref[i]));
  }
}

// Binning against brute force: a tilted plane of 2,000 triangles, a box of 12 large ones
// and a soup of random triangles of sizes from 1e-3 to 1, queried at random points (inside,
// on and far outside the meshes) with cell sizes from well below to above the cutoff.
TEST(TriangleBins, MatchesBruteForce) {
  Rng rng(21);
  std::vector<TriangleMesh> meshes;
  {
    TriangleMesh p = plane(40, 25, 2.0, 1.0);
    transform(p, Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized()).toRotationMatrix(),
              Vec3(0.1, -0.2, 0.3));
    ASSERT_EQ(p.triangles.size(), 2000u);
    meshes.push_back(p);
  }
  meshes.push_back(box(Vec3(-1, -0.5, 0), Vec3(1, 0.5, 2)));
  {
    TriangleMesh s;
    for (int t = 0; t < 400; ++t) {
      const Vec3 c(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      const double size = std::pow(10.0, rng.uniform(-3, 0));
      for (int j = 0; j < 3; ++j)
        s.vertices.push_back(
            c + size * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
      s.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    }
    meshes.push_back(s);
  }
  for (const TriangleMesh& m : meshes) {
    for (double cell : {0.02, 0.07, 0.3}) {
      const TriangleBins bins(m, cell);
      for (int q = 0; q < 300; ++q) {
        const Vec3 p(rng.uniform(-1.6, 1.6), rng.uniform(-1.6, 1.6), rng.uniform(-1.2, 2.4));
        const double cutoff = rng.uniform(0.0, 0.15);
        EXPECT_EQ(bins.query(m, p, cutoff), bruteWithin(m, p, cutoff))
            << "cell " << cell << " p " << p.transpose() << " cutoff " << cutoff;
      }
      // Points on the surface itself, where cell boundaries cut through triangles.
      for (int q = 0; q < 100; ++q) {
        const auto& tri = m.triangles[rng.next() % m.triangles.size()];
        const double u = rng.uniform(), v = rng.uniform() * (1 - u);
        const Vec3 p = m.vertices[tri[0]] + u * (m.vertices[tri[1]] - m.vertices[tri[0]]) +
                       v * (m.vertices[tri[2]] - m.vertices[tri[0]]);
        EXPECT_EQ(bins.query(m, p, 0.01), bruteWithin(m, p, 0.01));
        EXPECT_EQ(bins.query(m, p, 0.0), bruteWithin(m, p, 0.0));
      }
    }
  }
  // Memory follows the area: the 2,000-triangle plane in 0.02 cells fills about
  // area / cell^2 = 2 / 4e-4 = 5,000 cells, not its bounding box's ~120,000.
  const TriangleBins fine(meshes[0], 0.02);
  EXPECT_LT(fine.occupiedCells(), 20000u);
}

// The cheap box and plane rejection in front of the exact distance must never drop a
// triangle the exact test keeps: cutoffs set to a triangle's own computed distance (and one
// ulp either side), at points right above faces (where the plane and an axis-aligned box are
// as close as the triangle), beside edges, on a mesh far from the origin (larger
// rounding) and on slivers (an inexact normal). The expectation is equality with brute force, so there is no tolerance.
TEST(TriangleBins, KeepsTrianglesAtExactlyTheCutoff) {
  Rng rng(33);
  std::vector<TriangleMesh> meshes;
  meshes.push_back(box(Vec3(-1, -0.5, 0), Vec3(1, 0.5, 2)));
  {
    TriangleMesh p = plane(20, 10, 2.0, 1.0);
    transform(p, Eigen::AngleAxisd(0.7, Vec3(1, -2, 1).normalized()).toRotationMatrix(), Vec3(0.2, 0.1, -0.3));
    meshes.push_back(p);
  }
  {
    TriangleMesh far = box(Vec3(-1, -0.5, 0), Vec3(1, 0.5, 2));
    transform(far, Eigen::AngleAxisd(0.3, Vec3(0, 0, 1)).toRotationMatrix(), Vec3(1e3, -2e3, 5e2));
    meshes.push_back(far);
  }
  {
    // Slivers: the apex 1e-7 to 1e-11 of the length off the base, so the normal is inexact.
    TriangleMesh s;
    for (int t = 0; t < 60; ++t) {
      const Vec3 a(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      const Vec3 e = 0.3 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      const Vec3 off = e.cross(Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))).normalized();
      s.vertices.push_back(a);
      s.vertices.push_back(a + e);
      s.vertices.push_back(a + rng.uniform(0.1, 0.9) * e + std::pow(10.0, rng.uniform(-11, -7)) * e.norm() * off);
      s.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    }
    meshes.push_back(s);
  }
  for (const TriangleMesh& m : meshes) {
    const TriangleBins bins(m, 0.05);
    for (int q = 0; q < 400; ++q) {
      const auto& tri = m.triangles[rng.next() % m.triangles.size()];
      const Vec3 &a = m.vertices[tri[0]], &b = m.vertices[tri[1]], &c = m.vertices[tri[2]];
      const Vec3 n = (b - a).cross(c - a).normalized();
      const double u = rng.uniform(-0.2, 1.0), v = rng.uniform(-0.2, 1.0 - u);  // some beside an edge
      const Vec3 p = a + u * (b - a) + v * (c - a) + rng.uniform(-0.1, 0.1) * n;
      const double d = std::sqrt(closestPointOnTriangle(p, a, b, c).sqDist);
      for (double cutoff : {d, std::nextafter(d, 0.0), std::nextafter(d, 1.0)})
        EXPECT_EQ(bins.query(m, p, cutoff), bruteWithin(m, p, cutoff)) << "p " << p.transpose() << " cutoff " << cutoff;
    }
  }
}
