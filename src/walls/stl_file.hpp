#pragma once
// STL parser: ASCII or binary, told apart by the content, never by the extension.
//   * binary when the file is at least 84 bytes and its length is exactly 84 + 50 n, n being
//     the triangle count at byte 80 (this holds for binary files whose 80-byte header starts
//     with "solid", and practically never for text);
//   * otherwise ASCII when it starts with "solid" and holds no control byte (binary float
//     data practically always has some);
//   * otherwise a binary file of the wrong length (truncated or with trailing bytes).
// Vertices are merged exactly: equal coordinates (bit for bit after reading, -0 == +0)
// become one vertex, so triangles cut from one CAD vertex table share their vertices. No
// tolerance merge: it depends on the order vertices are visited and can weld the ends of
// short edges. A mesh whose copies of a vertex differ only gets fewer shared edges: the
// contact rule (triangle_contact.hpp) finds dominated and coincident contacts geometrically,
// so a flat surface still gives one contact. Facet normals in the file are ignored
// (recomputed from the winding where needed).
// Transform on load, in this order: x' = R(axis, angle) (scale * x) + translate, the rotation
// about the origin, right-handed about the axis.
// Degenerate triangles (area <= kDegenerateArea * L^2, L the bounding-box diagonal, which
// includes triangles with a repeated vertex) are dropped and each is reported in warnings:
// their closest-point problem is ill-posed and, having no area, they carry no wall.
// Every error a user can cause throws InputError naming the file (and the line, for ASCII)
// with a hint what to do.
#include <cstddef>
#include <string>
#include <vector>

#include "core/vec3.hpp"
#include "walls/triangle_mesh.hpp"

namespace meltdem {

struct StlTransform {
  double scale = 1.0;          // > 0, finite
  Vec3 rotationAxis{0, 0, 1};  // any non-zero length
  double rotationDegrees = 0.0;
  Vec3 translate{0, 0, 0};
};

enum class StlFormat { Ascii, Binary };

struct StlWarning {
  int facet = 0;        // 1-based facet number in the file
  int line = 0;         // ASCII: line of its 'facet' keyword; 0 for binary
  std::string message;  // complete sentence naming the file and the facet
};

struct StlReadResult {
  TriangleMesh mesh;
  StlFormat format = StlFormat::Ascii;
  int facetsInFile = 0;
  // index in mesh.triangles -> 1-based facet number in the file (drops shift the numbering)
  std::vector<int> facetOfTriangle;
  std::vector<StlWarning> warnings;  // one per dropped degenerate facet
  std::string contentHash;           // of the bytes parsed, set by the reader (sim/mesh_file.hpp)
};

// Relative area below which a triangle counts as degenerate (see above). Single-precision
// coordinates resolve about 6e-8 L, so a genuine triangle is far above this.
inline constexpr double kDegenerateArea = 1e-14;

// The triangles of an STL file's bytes (the program reads the file through its one file
// path, sim/mesh_file.hpp); `name` is used in messages.
StlReadResult parseStl(const std::string& bytes, const std::string& name,
                       const StlTransform& transform = {});

// Writers (tests, tools). ASCII prints %.17g so a reread gives the same doubles; binary
// rounds to float. Facet normals are written from the winding. Throw RuntimeFailure on I/O
// failure.
void writeStlAscii(const std::string& path, const TriangleMesh& mesh,
                   const std::string& solidName = "meltdem");
void writeStlBinary(const std::string& path, const TriangleMesh& mesh,
                    const std::string& header = "meltdem binary STL");

// Edge lengths over the unique edges of the mesh, so a caller can warn when triangles are
// much larger or smaller than the particles.
struct TriangleSizes {
  int triangles = 0;
  int edges = 0;
  double minEdge = 0, medianEdge = 0, maxEdge = 0;
  double minArea = 0, maxArea = 0;
};
TriangleSizes summarizeTriangleSizes(const TriangleMesh& mesh);

}  // namespace meltdem
