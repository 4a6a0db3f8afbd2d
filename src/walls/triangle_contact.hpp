#pragma once
// Sphere against a triangle mesh, pure geometry (no particles, no MPI).
//
// closestPointOnTriangle: Ericson's region test (Real-Time Collision Detection, 5.1.5);
// returns the point, its squared distance and the feature it lies on.
//
// MeshTopology: built once per mesh. Unique edges from the merged vertices, the triangles on
// each edge, the bend angle of each shared edge (0 flat, pi/2 a box edge, pi a folded fin;
// measured between the two half-planes, so independent of the winding), and coplanar
// patches: triangles joined across edges that bend less than coplanarAngle form one patch,
// named by its lowest triangle index.
//
// sphereMeshContacts, the rule for one sphere touching several triangles. A contact is kept
// when its closest point is a local minimum of the distance from the centre over the
// touching part of the mesh, and each such minimum is reported once:
//   1. dominance: the contact of triangle t at point q_t is dropped when another touching
//      triangle u contains q_t and u's own closest point lies elsewhere (then u is strictly
//      closer, so q_t is no local minimum). This removes the edge or vertex contact of a
//      neighbour next to a face contact (flat joint or convex edge seen from one face) and
//      needs no topology, so it also holds across T-junctions and unmerged vertices.
//   2. one contact per coplanar patch: the closest one (ties: lowest triangle index). A flat
//      or nearly flat surface is one wall however it is triangulated; this also removes the
//      double face contact in a concave joint bending less than coplanarAngle.
//   3. merge: contacts whose points coincide (a convex edge or vertex reached from two
//      patches) are one contact, kept on the lowest triangle index.
// So a sphere on a plane of any triangulation has one contact (also exactly over a shared
// edge or vertex), in a concave box corner three (one per wall), in a concave 90-degree
// edge two, on a convex box edge or vertex one (the edge or vertex itself).
// Points coincide within kMergeTolerance * topology.lengthScale.
// Contacts are two-sided: the normal points from the closest point to the centre whatever
// the winding (the winding normal is used only when the centre lies on the surface).
// Determinism: the candidates are sorted and deduplicated first, so the result is bit for
// bit the same whatever order (or duplicates) a rank passes. The candidates must include
// every triangle within `radius` of the centre (TriangleBins::query with cutoff >= radius);
// extra far ones are harmless.
// Tangential history: key it by MeshContact::patch. A sphere sliding across flat edges
// keeps one contact with one key while the surface stays coplanar; crossing a real edge
// (bend >= coplanarAngle) starts a new contact, as at any wall corner.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec3.hpp"
#include "walls/triangle_mesh.hpp"

namespace meltdem {

// Edge k joins vertices k and (k + 1) % 3.
enum class TriFeature : std::uint8_t { Face, Edge0, Edge1, Edge2, Vertex0, Vertex1, Vertex2 };

inline bool isEdge(TriFeature f) { return f >= TriFeature::Edge0 && f <= TriFeature::Edge2; }
inline bool isVertex(TriFeature f) { return f >= TriFeature::Vertex0; }
inline int featureIndex(TriFeature f) {  // k of edge k or vertex k; -1 for the face
  return f == TriFeature::Face ? -1 : isEdge(f) ? int(f) - 1 : int(f) - 4;
}

struct ClosestPoint {
  Vec3 point;
  double sqDist = 0;
  TriFeature feature = TriFeature::Face;
};

// a, b, c must not be collinear (the STL reader drops degenerate triangles).
ClosestPoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

inline constexpr double kDefaultCoplanarAngle = 1e-6;  // rad
inline constexpr double kMergeTolerance = 1e-9;        // relative to lengthScale

struct MeshTopology {
  struct Edge {
    int v0 = 0, v1 = 0;          // vertex indices, v0 < v1
    int firstTri = 0, nTri = 0;  // into edgeTriangles
    double bend = -1;            // 2 triangles: bend angle in [0, pi]; otherwise -1
  };
  std::vector<Edge> edges;                   // sorted by (v0, v1)
  std::vector<int> edgeTriangles;            // triangles of each edge, ascending
  std::vector<std::array<int, 3>> triEdges;  // edge index of edge k of each triangle
  std::vector<int> patch;                    // lowest triangle index of its coplanar patch
  std::vector<Vec3> normal;                  // unit winding normal per triangle
  double coplanarAngle = kDefaultCoplanarAngle;
  double lengthScale = 0;    // bounding-box diagonal of the mesh
  int boundaryEdges = 0;     // used by one triangle (open mesh or unmerged)
  int nonManifoldEdges = 0;  // used by three or more
};

MeshTopology buildTopology(const TriangleMesh& mesh, double coplanarAngle = kDefaultCoplanarAngle);

struct MeshContact {
  int triangle = 0;
  TriFeature feature = TriFeature::Face;
  double overlap = 0;  // radius - distance, > 0
  Vec3 normal;         // unit, from the wall towards the sphere centre
  Vec3 point;          // closest point on the wall
  int patch = 0;       // history key: topology.patch[triangle]
};

// Contacts sorted by triangle index (see the rule above).
std::vector<MeshContact> sphereMeshContacts(const TriangleMesh& mesh, const MeshTopology& topo,
                                            const Vec3& centre, double radius,
                                            std::span<const int> candidates);

// The same rule for a caller that has the closest points already (a contact loop that
// rejected the far triangles by them): `near` holds closestPointOnTriangle(centre, ...) of
// each triangle, ascending by triangle and unique, and must include every triangle within
// `radius`. The contacts go to `out` (cleared first); `scratch` keeps its buffers between
// calls, so a loop over many spheres allocates nothing once they have grown.
struct NearTriangle {
  int triangle = 0;
  ClosestPoint cp;
};
struct ContactScratch {
  std::vector<double> dist;
  std::vector<char> alive, keep;
};
void sphereMeshContacts(const TriangleMesh& mesh, const MeshTopology& topo, const Vec3& centre, double radius,
                        std::span<const NearTriangle> near, ContactScratch& scratch, std::vector<MeshContact>& out);

}  // namespace meltdem
