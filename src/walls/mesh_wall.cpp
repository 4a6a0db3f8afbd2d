#include "walls/mesh_wall.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meltdem {

MeshWall::MeshWall(std::string name, int material, std::optional<double> temperature, TriangleMesh mesh,
                   double cellSize, MeshMotion motion)
    : Wall(std::move(name), material, temperature), mesh_(std::move(mesh)), topo_(buildTopology(mesh_)),
      bins_(mesh_, cellSize), motion_(motion) {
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
  for (int i = 0; i < n; ++i) {
    const Vec3 xb = moving ? pose.toBody(x[i]) : x[i];
    bins_.query(mesh_, xb, rad[i] + margin, tris);
    if (tris.empty()) continue;
    cand.push_back(i);
    cache.items.insert(cache.items.end(), tris.begin(), tris.end());
    cache.start.push_back(static_cast<int>(cache.items.size()));
  }
  cache.pickTime = time;
  cache.valid = true;
}

void MeshWall::contacts(std::span<const int> cand, const Vec3* x, const double* rad, double time,
                        const WallCache& cache, std::vector<WallHit>& out) const {
  const bool moving = motion_.moves();
  const MeshPose pose = poseAt(motion_, time);
  const auto& V = mesh_.vertices;
  std::vector<MeshContact> mc;
  std::vector<int> near, searched;
  for (std::size_t s = 0; s < cand.size(); ++s) {
    const int i = cand[s];
    const Vec3 xb = moving ? pose.toBody(x[i]) : x[i];
    const double r = rad[i];
    std::span<const int> tris;
    if (cache.valid) {
      tris = {cache.items.data() + cache.start[s], cache.items.data() + cache.start[s + 1]};
    } else {
      bins_.query(mesh_, xb, r, searched);
      tris = searched;
    }
    // Most cached triangles are a skin away: reject them cheaply, then exactly, before
    // sphereMeshContacts allocates.
    near.clear();
    const double r2 = r * r;
    for (const int t : tris) {
      const auto& tri = mesh_.triangles[static_cast<std::size_t>(t)];
      if (bins_.mayReach(t, xb, r) && closestPointOnTriangle(xb, V[tri[0]], V[tri[1]], V[tri[2]]).sqDist < r2)
        near.push_back(t);
    }
    if (near.empty()) continue;
    mc = sphereMeshContacts(mesh_, topo_, xb, r, near);
    // One spring per patch, in ascending patch order (sphereMeshContacts keeps one contact
    // per patch before merging coincident ones, so patches are unique).
    std::sort(mc.begin(), mc.end(), [](const MeshContact& a, const MeshContact& b) { return a.patch < b.patch; });
    for (std::size_t k = 0; k < mc.size(); ++k) {
      if (k > 0 && mc[k].patch == mc[k - 1].patch) continue;
      if (!moving) {
        out.push_back({static_cast<int>(s), mc[k].patch, mc[k].overlap, mc[k].normal, Vec3::Zero()});
        continue;
      }
      const Vec3 n = pose.rotation * mc[k].normal;
      const Vec3 point = pose.toWorld(mc[k].point);
      out.push_back({static_cast<int>(s), mc[k].patch, mc[k].overlap, n, surfaceVelocity(motion_, time, point)});
    }
  }
}

}  // namespace meltdem
