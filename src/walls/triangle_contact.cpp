#include "walls/triangle_contact.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

namespace meltdem {

ClosestPoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions tested in Ericson's order: vertex a, vertex b, edge ab, vertex c, edge ca,
  // edge bc, face. The dot products are shared between the tests.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  auto make = [&p](const Vec3& q, TriFeature f) {
    return ClosestPoint{q, (p - q).squaredNorm(), f};
  };
  if (d1 <= 0 && d2 <= 0) return make(a, TriFeature::Vertex0);

  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return make(b, TriFeature::Vertex1);

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return make(a + (d1 / (d1 - d3)) * ab, TriFeature::Edge0);

  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return make(c, TriFeature::Vertex2);

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return make(a + (d2 / (d2 - d6)) * ac, TriFeature::Edge2);

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return make(b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), TriFeature::Edge1);

  const double denom = 1.0 / (va + vb + vc);
  return make(a + ab * (vb * denom) + ac * (vc * denom), TriFeature::Face);
}

namespace {

// Angle between the half-planes of two triangles on the edge p0-p1, folded to a bend:
// 0 when they continue each other flat, pi when one lies on the other.
double bendAngle(const Vec3& p0, const Vec3& p1, const Vec3& thirdA, const Vec3& thirdB) {
  const Vec3 e = (p1 - p0).normalized();
  Vec3 wa = thirdA - p0, wb = thirdB - p0;
  wa -= wa.dot(e) * e;
  wb -= wb.dot(e) * e;
  return std::atan2(wa.cross(wb).norm(), -wa.dot(wb));
}

int thirdVertex(const std::array<int, 3>& t, int v0, int v1) {
  for (int v : t)
    if (v != v0 && v != v1) return v;
  return t[0];
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

MeshTopology buildTopology(const TriangleMesh& mesh, double coplanarAngle) {
  MeshTopology topo;
  topo.coplanarAngle = coplanarAngle;
  const int nt = int(mesh.triangles.size());
  const auto& V = mesh.vertices;

  if (!V.empty()) {
    Vec3 lo = V[0], hi = V[0];
    for (const Vec3& v : V) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    topo.lengthScale = (hi - lo).norm();
  }

  topo.normal.resize(nt);
  for (int t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    topo.normal[t] = (V[tri[1]] - V[tri[0]]).cross(V[tri[2]] - V[tri[0]]).normalized();
  }

  // (v0, v1, triangle, k) for every triangle edge, grouped by the vertex pair.
  std::vector<std::tuple<int, int, int, int>> half;
  half.reserve(std::size_t(nt) * 3);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const auto [v0, v1] = std::minmax(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]);
      half.emplace_back(v0, v1, t, k);
    }
  std::sort(half.begin(), half.end());
  topo.triEdges.assign(nt, {-1, -1, -1});
  topo.edgeTriangles.reserve(half.size());
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    MeshTopology::Edge e;
    e.v0 = std::get<0>(half[i]);
    e.v1 = std::get<1>(half[i]);
    e.firstTri = int(topo.edgeTriangles.size());
    while (j < half.size() && std::get<0>(half[j]) == e.v0 && std::get<1>(half[j]) == e.v1) {
      topo.edgeTriangles.push_back(std::get<2>(half[j]));
      topo.triEdges[std::get<2>(half[j])][std::get<3>(half[j])] = int(topo.edges.size());
      ++j;
    }
    e.nTri = int(j - i);
    if (e.nTri == 1) ++topo.boundaryEdges;
    if (e.nTri > 2) ++topo.nonManifoldEdges;
    topo.edges.push_back(e);
    i = j;
  }

  std::vector<int> parent(nt);
  std::iota(parent.begin(), parent.end(), 0);
  for (auto& e : topo.edges) {
    for (int a = 0; a < e.nTri; ++a)
      for (int b = a + 1; b < e.nTri; ++b) {
        const int ta = topo.edgeTriangles[e.firstTri + a];
        const int tb = topo.edgeTriangles[e.firstTri + b];
        const double bend =
            bendAngle(V[e.v0], V[e.v1], V[thirdVertex(mesh.triangles[ta], e.v0, e.v1)],
                      V[thirdVertex(mesh.triangles[tb], e.v0, e.v1)]);
        if (e.nTri == 2) e.bend = bend;
        if (bend < coplanarAngle) {
          // The smaller index becomes the root, so a patch is named by its lowest triangle.
          const int ra = findRoot(parent, ta), rb = findRoot(parent, tb);
          if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        }
      }
  }
  topo.patch.resize(nt);
  for (int t = 0; t < nt; ++t) topo.patch[t] = findRoot(parent, t);
  return topo;
}

std::vector<MeshContact> sphereMeshContacts(const TriangleMesh& mesh, const MeshTopology& topo,
                                            const Vec3& centre, double radius,
                                            std::span<const int> candidates) {
  std::vector<int> cand(candidates.begin(), candidates.end());
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  const auto& V = mesh.vertices;
  std::vector<NearTriangle> near;
  near.reserve(cand.size());
  for (int t : cand) {
    const auto& tri = mesh.triangles[t];
    near.push_back({t, closestPointOnTriangle(centre, V[tri[0]], V[tri[1]], V[tri[2]])});
  }
  ContactScratch scratch;
  std::vector<MeshContact> out;
  sphereMeshContacts(mesh, topo, centre, radius, near, scratch, out);
  return out;
}

void sphereMeshContacts(const TriangleMesh& mesh, const MeshTopology& topo, const Vec3& centre, double radius,
                        std::span<const NearTriangle> near, ContactScratch& scratch, std::vector<MeshContact>& out) {
  const auto& V = mesh.vertices;
  // The touching contacts are gathered in `out`, which the rule below then compacts.
  std::vector<MeshContact>& hits = out;
  std::vector<double>& dist = scratch.dist;
  hits.clear();
  dist.clear();
  for (const NearTriangle& nt : near) {
    const int t = nt.triangle;
    const ClosestPoint& cp = nt.cp;
    const auto& tri = mesh.triangles[t];
    if (!(cp.sqDist < radius * radius)) continue;
    MeshContact c;
    c.triangle = t;
    c.feature = cp.feature;
    c.patch = topo.patch[t];
    const Vec3& n = topo.normal[t];
    double d = 0;
    if (cp.feature == TriFeature::Face) {
      // From the plane, so that every triangle of a flat patch gives the plane's normal
      // rather than one re-derived from a rounded foot point.
      const double s = (centre - V[tri[0]]).dot(n);
      d = std::abs(s);
      c.normal = s < 0 ? Vec3(-n) : n;
      c.point = centre - s * n;
    } else {
      const Vec3 diff = centre - cp.point;
      d = diff.norm();
      c.normal = d > 0 ? Vec3(diff / d) : n;
      c.point = cp.point;
    }
    if (!(d < radius)) continue;
    c.overlap = radius - d;
    hits.push_back(c);
    dist.push_back(d);
  }
  if (hits.size() <= 1) return;

  const double eps = kMergeTolerance * topo.lengthScale;
  const double eps2 = eps * eps;
  const std::size_t n = hits.size();

  // 1. dominance
  std::vector<char>& alive = scratch.alive;
  alive.assign(n, 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n && alive[i]; ++j) {
      if (j == i || (hits[j].point - hits[i].point).squaredNorm() <= eps2) continue;
      const auto& tri = mesh.triangles[hits[j].triangle];
      if (closestPointOnTriangle(hits[i].point, V[tri[0]], V[tri[1]], V[tri[2]]).sqDist <= eps2)
        alive[i] = 0;
    }

  // 2. one per coplanar patch: the lowest triangle index within eps of the patch's closest.
  std::vector<char>& keep = scratch.keep;
  keep.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!alive[i]) continue;
    double dmin = dist[i];
    for (std::size_t j = 0; j < n; ++j)
      if (alive[j] && hits[j].patch == hits[i].patch) dmin = std::min(dmin, dist[j]);
    bool first = dist[i] <= dmin + eps;
    for (std::size_t j = 0; j < i && first; ++j)  // hits are in ascending triangle order
      if (alive[j] && hits[j].patch == hits[i].patch && dist[j] <= dmin + eps) first = false;
    keep[i] = first;
  }

  // 3. merge coincident points across patches, keeping the lowest triangle index. In place:
  // the kept contacts move to the front, in order.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep[i]) continue;
    bool dup = false;
    for (std::size_t k = 0; k < kept; ++k)
      if ((hits[k].point - hits[i].point).squaredNorm() <= eps2) {
        dup = true;
        break;
      }
    if (!dup) hits[kept++] = hits[i];
  }
  hits.resize(kept);
}

}  // namespace meltdem
