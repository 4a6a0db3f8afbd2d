#include "walls/mesh_wall.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meltdem {

MeshWall::MeshWall(std::string name, int material, std::optional<double> temperature, TriangleMesh mesh,
                   double cellSize, MeshMotion motion)
    : Wall(std::move(name), material, temperature), mesh_(std::move(mesh)), topo_(buildTopology(mesh_)),
      bins_(mesh_, cellSize), bvh_(mesh_), motion_(motion) {
  for (const Vec3& v : mesh_.vertices) reach_ = std::max(reach_, (v - motion_.point).norm());
}

double MeshWall::overlap(const Vec3& xw, double r, double time) const {
  const Vec3 x = motion_.moves() ? poseAt(motion_, time).toBody(xw) : xw;
  double best = -std::numeric_limits<double>::infinity();
  for (const int t : bins_.query(mesh_, x, r)) {
    const auto& tri = mesh_.triangles[static_cast<std::size_t>(t)];
    const ClosestPoint cp = closestPointOnTriangle(x, mesh_.vertices[static_cast<std::size_t>(tri[0])],
                                                   mesh_.vertices[static_cast<std::size_t>(tri[1])],
                                                   mesh_.vertices[static_cast<std::size_t>(tri[2])]);
    best = std::max(best, r - std::sqrt(cp.sqDist));
  }
  return std::isinf(best) ? -r : best;
}

bool MeshWall::rayHit(const Vec3& o, const Vec3& d, double tMin, double tMax, double time, RayHit& hit) const {
  if (!motion_.moves()) return bvh_.nearest(mesh_, o, d, tMin, tMax, hit);
  // In the body frame, where the tree was built: a rigid motion keeps distances along the ray.
  const MeshPose pose = poseAt(motion_, time);
  if (!bvh_.nearest(mesh_, pose.toBody(o), pose.rotation.transpose() * d, tMin, tMax, hit)) return false;
  hit.n = pose.rotation * hit.n;
  return true;
}

bool MeshWall::reaches(const Vec3& x, double r, double margin) const {
  if (!std::isfinite(margin)) return true;
  return !bins_.query(mesh_, x, r + margin).empty();
}

void MeshWall::pick(int n, const Vec3* x, const double* rad, double margin, double time, std::vector<int>& cand,
                    WallCache& cache) const {
  cache.clear();
  if (!std::isfinite(margin)) {  // no rebuild yet: every particle, searched each step
    for (int i = 0; i < n; ++i) cand.push_back(i);
    return;
  }
  const bool moving = motion_.moves();
  const MeshPose pose = poseAt(motion_, time);
  std::vector<int> tris;
  std::vector<double> d2;
  std::vector<std::pair<double, int>> byGap;
  for (int i = 0; i < n; ++i) {
    const Vec3 xb = moving ? pose.toBody(x[i]) : x[i];
    bins_.query(mesh_, xb, rad[i] + margin, tris, &d2);
    if (tris.empty()) continue;
    cand.push_back(i);
    // Nearest first, so that the per-step test stops at the first triangle out of reach.
    byGap.clear();
    for (std::size_t k = 0; k < tris.size(); ++k) byGap.emplace_back(std::sqrt(d2[k]), tris[k]);
    std::sort(byGap.begin(), byGap.end());
    for (const auto& [g, t] : byGap) {
      cache.items.push_back(t);
      cache.gap.push_back(g);
    }
    cache.start.push_back(static_cast<int>(cache.items.size()));
    cache.anchor.push_back(xb);
  }
  cache.pickTime = time;
  cache.valid = true;
}

void MeshWall::contacts(std::span<const int> cand, const Vec3* x, const double* rad, double time,
                        const WallCache& cache, std::vector<WallHit>& out) const {
  const bool moving = motion_.moves();
  const MeshPose pose = poseAt(motion_, time);
  const SurfaceVelocity surface = surfaceVelocityAt(motion_, time);
  const auto& V = mesh_.vertices;
  std::vector<MeshContact> mc;
  std::vector<NearTriangle> near;
  std::vector<int> searched;
  ContactScratch scratch;
  const double slack = bins_.roundingSlack();
  for (std::size_t s = 0; s < cand.size(); ++s) {
    const int i = cand[s];
    const Vec3 xb = moving ? pose.toBody(x[i]) : x[i];
    const double r = rad[i];
    const double r2 = r * r;
    near.clear();
    auto test = [&](int t) {
      const auto& tri = mesh_.triangles[static_cast<std::size_t>(t)];
      const ClosestPoint cp = closestPointOnTriangle(xb, V[tri[0]], V[tri[1]], V[tri[2]]);
      if (cp.sqDist < r2) near.push_back({t, cp});
    };
    if (cache.valid) {
      // A triangle's distance changes by at most the candidate's travel (in the body frame)
      // since the pick: one whose gap then, less that travel, still exceeds the radius
      // cannot touch, nor can any farther in the list. The rounding allowance keeps every
      // triangle the exact test would keep, so the contacts do not depend on the pick.
      // (Squared: gap - reach > travel, with no square root per candidate.)
      const double moved2 = (xb - cache.anchor[s]).squaredNorm();
      const double reach = r + slack + 1e-9 * r;
      for (int k = cache.start[s]; k < cache.start[s + 1]; ++k) {
        const double beyond = cache.gap[static_cast<std::size_t>(k)] - reach;
        if (beyond > 0 && beyond * beyond > moved2) break;
        test(cache.items[static_cast<std::size_t>(k)]);
      }
      // sphereMeshContacts takes them ascending (one or two, mostly).
      if (near.size() > 1)
        std::sort(near.begin(), near.end(),
                  [](const NearTriangle& a, const NearTriangle& b) { return a.triangle < b.triangle; });
    } else {
      bins_.query(mesh_, xb, r, searched);
      for (const int t : searched) test(t);
    }
    if (near.empty()) continue;
    sphereMeshContacts(mesh_, topo_, xb, r, near, scratch, mc);
    // One spring per patch, in ascending patch order (sphereMeshContacts keeps one contact
    // per patch before merging coincident ones, so patches are unique).
    if (mc.size() > 1)
      std::sort(mc.begin(), mc.end(), [](const MeshContact& a, const MeshContact& b) { return a.patch < b.patch; });
    for (std::size_t k = 0; k < mc.size(); ++k) {
      if (k > 0 && mc[k].patch == mc[k - 1].patch) continue;
      if (!moving) {
        out.push_back({static_cast<int>(s), mc[k].patch, mc[k].overlap, mc[k].normal, Vec3::Zero()});
        continue;
      }
      const Vec3 n = pose.rotation * mc[k].normal;
      const Vec3 point = pose.toWorld(mc[k].point);
      out.push_back({static_cast<int>(s), mc[k].patch, mc[k].overlap, n, surface.at(point)});
    }
  }
}

}  // namespace meltdem
