#include "walls/ray_bvh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace meltdem {

namespace {
const Vec3& vertex(const TriangleMesh& m, int t, int k) {
  return m.vertices[static_cast<std::size_t>(m.triangles[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)])];
}
// Where the ray enters the box [lo, hi], or +inf when it misses it within (tMin, tMax). inv
// holds 1/d, a huge finite number of d's sign where d is 0 (so no 0 x inf makes a NaN).
double entry(const Vec3& lo, const Vec3& hi, const Vec3& o, const Vec3& inv, double tMin, double tMax) {
  double t0 = tMin, t1 = tMax;
  for (int k = 0; k < 3; ++k) {
    const double a = (lo[k] - o[k]) * inv[k], b = (hi[k] - o[k]) * inv[k];
    t0 = std::max(t0, std::min(a, b));
    t1 = std::min(t1, std::max(a, b));
  }
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

double inverse(double d) { return d != 0 ? 1 / d : std::copysign(1e300, d); }
}  // namespace

RayBvh::RayBvh(const TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.triangles.size());
  tris_.resize(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t) tris_[static_cast<std::size_t>(t)] = t;
  std::vector<Vec3> centroid(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t)
    centroid[static_cast<std::size_t>(t)] = (vertex(mesh, t, 0) + vertex(mesh, t, 1) + vertex(mesh, t, 2)) / 3;
  if (n == 0) return;
  // Depth-first build with an explicit stack: the nodes of a split are adjacent.
  nodes_.push_back({Vec3::Zero(), Vec3::Zero(), 0, n});
  std::vector<int> stack{0};
  while (!stack.empty()) {
    Node& node = nodes_[static_cast<std::size_t>(stack.back())];
    const int self = stack.back();
    stack.pop_back();
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    Vec3 clo = lo, chi = hi;
    for (int e = node.first; e < node.first + node.count; ++e) {
      const int t = tris_[static_cast<std::size_t>(e)];
      for (int k = 0; k < 3; ++k) {
        lo = lo.cwiseMin(vertex(mesh, t, k));
        hi = hi.cwiseMax(vertex(mesh, t, k));
      }
      clo = clo.cwiseMin(centroid[static_cast<std::size_t>(t)]);
      chi = chi.cwiseMax(centroid[static_cast<std::size_t>(t)]);
    }
    // Rounding in the ray-box test must never drop a triangle the exact test would hit.
    const Vec3 pad = 1e-9 * (hi - lo).cwiseAbs().cwiseMax(Vec3::Constant(1e-30)) +
                     1e-12 * lo.cwiseAbs().cwiseMax(hi.cwiseAbs());
    node.lo = lo - pad;
    node.hi = hi + pad;
    if (node.count <= kLeaf) continue;
    int axis = 0;
    const Vec3 ext = chi - clo;
    if (ext[1] > ext[axis]) axis = 1;
    if (ext[2] > ext[axis]) axis = 2;
    const int first = node.first, count = node.count, mid = first + count / 2;
    auto b = tris_.begin();
    std::nth_element(b + first, b + mid, b + first + count, [&](int p, int q) {
      const double cp = centroid[static_cast<std::size_t>(p)][axis], cq = centroid[static_cast<std::size_t>(q)][axis];
      return cp < cq || (cp == cq && p < q);
    });
    const int left = static_cast<int>(nodes_.size());
    nodes_.push_back({Vec3::Zero(), Vec3::Zero(), first, mid - first});
    nodes_.push_back({Vec3::Zero(), Vec3::Zero(), mid, first + count - mid});
    Node& parent = nodes_[static_cast<std::size_t>(self)];  // push_back may have moved it
    parent.first = left;
    parent.count = -1;
    stack.push_back(left + 1);
    stack.push_back(left);
  }
}

bool RayBvh::nearest(const TriangleMesh& mesh, const Vec3& o, const Vec3& d, double tMin, double tMax,
                     RayHit& hit) const {
  if (nodes_.empty()) return false;
  const Vec3 inv(inverse(d[0]), inverse(d[1]), inverse(d[2]));
  double best = tMax;
  int bestTri = -1;
  RayHit h;
  std::array<std::pair<int, double>, 128> stack;
  int top = 0;
  const double t0 = entry(nodes_[0].lo, nodes_[0].hi, o, inv, tMin, best);
  if (std::isinf(t0)) return false;
  stack[static_cast<std::size_t>(top++)] = {0, t0};
  while (top > 0) {
    const auto [ni, tin] = stack[static_cast<std::size_t>(--top)];
    if (tin > best) continue;
    const Node& node = nodes_[static_cast<std::size_t>(ni)];
    if (node.count >= 0) {
      for (int e = node.first; e < node.first + node.count; ++e) {
        const int t = tris_[static_cast<std::size_t>(e)];
        // A hit at the same distance keeps the lower index: the answer is the tree's alone.
        if (rayTriangle(o, d, vertex(mesh, t, 0), vertex(mesh, t, 1), vertex(mesh, t, 2), tMin,
                        std::nextafter(best, std::numeric_limits<double>::infinity()), h) &&
            (h.t < best || (h.t == best && t < bestTri))) {
          best = h.t;
          bestTri = t;
          hit = h;
        }
      }
      continue;
    }
    const int c0 = node.first, c1 = node.first + 1;
    const double e0 = entry(nodes_[static_cast<std::size_t>(c0)].lo, nodes_[static_cast<std::size_t>(c0)].hi, o, inv, tMin, best);
    const double e1 = entry(nodes_[static_cast<std::size_t>(c1)].lo, nodes_[static_cast<std::size_t>(c1)].hi, o, inv, tMin, best);
    if (top + 2 > static_cast<int>(stack.size())) continue;  // deeper than any median tree of 2^64 triangles
    // The nearer child is popped first.
    if (e0 <= e1) {
      if (!std::isinf(e1)) stack[static_cast<std::size_t>(top++)] = {c1, e1};
      if (!std::isinf(e0)) stack[static_cast<std::size_t>(top++)] = {c0, e0};
    } else {
      if (!std::isinf(e0)) stack[static_cast<std::size_t>(top++)] = {c0, e0};
      if (!std::isinf(e1)) stack[static_cast<std::size_t>(top++)] = {c1, e1};
    }
  }
  return bestTri >= 0;
}

}  // namespace meltdem
