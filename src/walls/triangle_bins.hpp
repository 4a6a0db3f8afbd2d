#pragma once
// TriangleBins: the triangles of a mesh binned on a uniform grid of cubic cells (edge
// cellSize) over the mesh's bounding box, so the triangles near a point are found without
// visiting the whole mesh. A triangle is stored in every cell it intersects (exact
// separating-axis test, box slightly enlarged so rounding never loses a cell), not in every
// cell of its bounding box: a large tilted triangle would fill a cube of cells otherwise.
// Only occupied cells are stored (sorted keys), so memory follows the surface area,
// about area / cellSize^2 entries, plus 88 bytes per triangle for its bounds. query()
// returns exactly the triangles within `cutoff` of the point (closest-point distance <=
// cutoff), ascending: pass them to sphereMeshContacts with cutoff >= radius. Before the
// exact closest point, a triangle is rejected when its bounding box or its plane's slab is
// farther than cutoff; both bounds are widened by a rounding slack, so the rejection never drops a
// triangle the exact test keeps and the result is the exact test's alone. Any cellSize is
// correct; one near the cutoff is fastest. Pure: no MPI, the mesh is passed to each call and
// must be the one binned.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "walls/triangle_mesh.hpp"

namespace meltdem {

class TriangleBins {
 public:
  TriangleBins() = default;
  // Throws InputError when cellSize is not positive or the grid would need more than
  // 2^21 cells along an axis (cell size far below the mesh size).
  TriangleBins(const TriangleMesh& mesh, double cellSize);

  std::vector<int> query(const TriangleMesh& mesh, const Vec3& p, double cutoff) const;
  // The same into `out` (cleared first), so a caller querying many points reuses one buffer;
  // with `sqDist`, also each found triangle's squared distance from p (the exact test's).
  void query(const TriangleMesh& mesh, const Vec3& p, double cutoff, std::vector<int>& out,
             std::vector<double>* sqDist = nullptr) const;

  double cellSize() const { return h_; }
  // A length far above the rounding of any distance between a point near the mesh and one of
  // its triangles (1e-9 of the coordinates' magnitude; rounding is a few ulps of it).
  double roundingSlack() const { return slack_; }
  std::size_t occupiedCells() const { return keys_.size(); }
  std::size_t entries() const { return tris_.size(); }

 private:
  // A triangle's axis-aligned box, and the slab [omin, omax] of n.x over its vertices along
  // its unit normal n: the slab holds the triangle whatever the rounding in n, so a sliver
  // with an inexact normal is still never rejected wrongly (n = 0: degenerate, no slab test).
  struct Bound {
    Vec3 lo, hi, n;
    double omin, omax;
  };
  static bool farFrom(const Bound& b, const Vec3& p, double reach) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double e = std::max({b.lo[k] - p[k], 0.0, p[k] - b.hi[k]});
      d2 += e * e;
    }
    const double s = b.n.dot(p);
    return d2 > reach * reach || s < b.omin - reach || s > b.omax + reach;
  }

  Vec3 origin_ = Vec3::Zero();
  double h_ = 0;
  double slack_ = 0;  // rounding allowance of the cheap rejection, a length
  std::int64_t dims_[3] = {0, 0, 0};
  std::vector<std::uint64_t> keys_;  // ascending cell keys ix + nx (iy + ny iz)
  std::vector<int> offsets_;         // keys_.size() + 1 offsets into tris_
  std::vector<int> tris_;            // ascending within a cell
  std::vector<Bound> bounds_;        // per triangle
};

}  // namespace meltdem
