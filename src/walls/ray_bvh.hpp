#pragma once
// RayBvh: a bounding-volume hierarchy over a mesh's triangles, for the nearest triangle a
// ray meets (thermal radiation's rays, walls/ray.hpp). Built once from the body-frame mesh
// by median splits along the longest axis of the centroids' box, at most kLeaf triangles a
// leaf; a query visits the nearer child first and skips every box beyond the best hit. The
// answer is the exact nearest hit whatever the tree's shape (ties: the lower triangle
// index), so it is a pure function of the mesh and the ray.
#include <vector>

#include "walls/ray.hpp"
#include "walls/triangle_mesh.hpp"

namespace meltdem {

class RayBvh {
 public:
  static constexpr int kLeaf = 4;
  RayBvh() = default;
  explicit RayBvh(const TriangleMesh& mesh);
  // The nearest triangle hit in (tMin, tMax) of the mesh this was built from.
  bool nearest(const TriangleMesh& mesh, const Vec3& o, const Vec3& d, double tMin, double tMax, RayHit& hit) const;

 private:
  struct Node {
    Vec3 lo, hi;
    int first = 0, count = 0;  // a leaf: tris_[first, first + count); else children first, first + 1
  };
  std::vector<Node> nodes_;
  std::vector<int> tris_;
};

}  // namespace meltdem
