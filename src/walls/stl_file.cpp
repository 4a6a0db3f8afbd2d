#include "walls/stl_file.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "core/errors.hpp"

namespace meltdem {
namespace {

constexpr std::size_t kBinaryHeader = 84;
constexpr std::size_t kBinaryRecord = 50;

[[noreturn]] void fail(const std::string& file, int line, int col, const std::string& msg,
                       const std::string& hint) {
  throw InputError(SourceLoc{file, line, col}, msg, hint);
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// One facet as read: three vertices in file coordinates, plus where it came from.
struct RawFacet {
  std::array<Vec3, 3> v;
  int line = 0;
};

// ---- binary ----

std::uint32_t readU32(const unsigned char* p) {
  return std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
         (std::uint32_t(p[3]) << 24);
}
float readF32(const unsigned char* p) { return std::bit_cast<float>(readU32(p)); }

std::vector<RawFacet> parseBinary(const std::string& bytes, const std::string& name,
                                  std::uint32_t n) {
  std::vector<RawFacet> facets(n);
  const auto* base = reinterpret_cast<const unsigned char*>(bytes.data());
  for (std::uint32_t k = 0; k < n; ++k) {
    const unsigned char* rec = base + kBinaryHeader + std::size_t(k) * kBinaryRecord;
    for (int j = 0; j < 3; ++j) {
      for (int c = 0; c < 3; ++c) {
        // Bytes 0..11 are the facet normal, which is not used.
        const float x = readF32(rec + 12 + 12 * j + 4 * c);
        if (!std::isfinite(x))
          fail(name, 0, 0,
               "binary STL facet " + std::to_string(k + 1) + " (byte " +
                   std::to_string(kBinaryHeader + std::size_t(k) * kBinaryRecord + 12 + 12 * j +
                                  4 * c) +
                   ") has a non-finite vertex coordinate (" + formatNumber(x) + ")",
               "re-export the mesh from the CAD tool; a NaN or infinite vertex cannot be a wall");
        facets[k].v[j][c] = double(x);
      }
    }
  }
  return facets;
}

// ---- ASCII ----

struct Token {
  std::string_view text;
  int line = 0;
  int col = 0;
};

class AsciiLexer {
 public:
  AsciiLexer(const std::string& s, std::string name) : s_(s), name_(std::move(name)) {}

  bool next(Token& t) {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) {
      if (s_[pos_] == '\n') {
        ++line_;
        lineStart_ = pos_ + 1;
      }
      ++pos_;
    }
    if (pos_ >= s_.size()) return false;
    const std::size_t b = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    t = Token{std::string_view(s_).substr(b, pos_ - b), line_, int(b - lineStart_) + 1};
    return true;
  }

  // Skips the rest of the current line (the solid name after 'solid' / 'endsolid').
  void skipLine() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  }

  int line() const { return line_; }
  int col() const { return int(pos_ - lineStart_) + 1; }
  const std::string& name() const { return name_; }

 private:
  const std::string& s_;
  std::string name_;
  std::size_t pos_ = 0;
  std::size_t lineStart_ = 0;
  int line_ = 1;
};

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

const char* kAsciiHint =
    "an ASCII STL is 'solid NAME', then per facet 'facet normal nx ny nz' 'outer loop' "
    "3 x 'vertex x y z' 'endloop' 'endfacet', then 'endsolid'; re-export the file or fix "
    "this line";

std::vector<RawFacet> parseAscii(const std::string& bytes, const std::string& name) {
  AsciiLexer lex(bytes, name);
  std::vector<RawFacet> facets;
  Token t;

  auto expectWord = [&](const char* word, const char* context) {
    if (!lex.next(t))
      fail(name, lex.line(), lex.col(),
           std::string("ASCII STL ends early: expected '") + word + "' " + context,
           "the file looks cut short; re-export or copy it again");
    if (!iequals(t.text, word))
      fail(name, t.line, t.col,
           std::string("expected '") + word + "' " + context + ", found '" +
               std::string(t.text.substr(0, 40)) + "'",
           kAsciiHint);
  };
  // The numbers of a 'vertex' or 'facet normal' must be on its line, so that a missing one
  // is reported on the line where it is missing rather than on the next keyword.
  auto number = [&](const char* what, bool mustBeFinite, const Token& keyword) {
    if (!lex.next(t))
      fail(name, lex.line(), lex.col(),
           std::string("ASCII STL ends early: expected a number (") + what + ")",
           "the file looks cut short; re-export or copy it again");
    if (t.line != keyword.line)
      fail(name, keyword.line, keyword.col,
           "line ends early: '" + std::string(keyword.text) + "' needs 3 numbers on its line",
           kAsciiHint);
    double v = 0;
    const char* b = t.text.data();
    const char* e = b + t.text.size();
    if (b != e && *b == '+') ++b;  // from_chars refuses a leading '+', some exporters write it
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e)
      fail(name, t.line, t.col,
           std::string("expected a number (") + what + "), found '" +
               std::string(t.text.substr(0, 40)) + "'",
           kAsciiHint);
    if (mustBeFinite && !std::isfinite(v))
      fail(name, t.line, t.col, "non-finite vertex coordinate '" + std::string(t.text) + "'",
           "re-export the mesh from the CAD tool; a NaN or infinite vertex cannot be a wall");
    return v;
  };

  bool inSolid = false;
  while (lex.next(t)) {
    if (!inSolid) {
      if (!iequals(t.text, "solid"))
        fail(name, t.line, t.col,
             "expected 'solid' or the end of the file, found '" +
                 std::string(t.text.substr(0, 40)) + "'",
             kAsciiHint);
      lex.skipLine();
      inSolid = true;
      continue;
    }
    if (iequals(t.text, "endsolid")) {
      lex.skipLine();
      inSolid = false;
      continue;
    }
    if (!iequals(t.text, "facet"))
      fail(name, t.line, t.col,
           "expected 'facet' or 'endsolid', found '" + std::string(t.text.substr(0, 40)) + "'",
           kAsciiHint);
    RawFacet f;
    f.line = t.line;
    expectWord("normal", "after 'facet'");
    const Token normalWord = t;
    for (int c = 0; c < 3; ++c) number("facet normal component", false, normalWord);
    expectWord("outer", "after the facet normal");
    expectWord("loop", "after 'outer'");
    for (int j = 0; j < 3; ++j) {
      expectWord("vertex", j == 0 ? "after 'outer loop'" : "(a facet has 3 vertices)");
      const Token vertexWord = t;
      for (int c = 0; c < 3; ++c) f.v[j][c] = number("vertex coordinate", true, vertexWord);
    }
    expectWord("endloop", "after the third vertex (only triangles are allowed)");
    expectWord("endfacet", "after 'endloop'");
    facets.push_back(f);
  }
  if (inSolid)
    fail(name, lex.line(), 1, "ASCII STL ends without 'endsolid'",
         "the file looks cut short; re-export or copy it again");
  return facets;
}

// ---- after parsing ----

// Bit pattern of a coordinate with -0 folded onto +0, so the two zeros merge.
std::uint64_t coordKey(double x) { return std::bit_cast<std::uint64_t>(x == 0.0 ? 0.0 : x); }

struct VertexKey {
  std::uint64_t k[3];
  bool operator==(const VertexKey& o) const {
    return k[0] == o.k[0] && k[1] == o.k[1] && k[2] == o.k[2];
  }
};
struct VertexKeyHash {
  std::size_t operator()(const VertexKey& v) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (std::uint64_t x : v.k) {
      h ^= x + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return std::size_t(h);
  }
};

void validate(const StlTransform& tr, const std::string& name) {
  if (!(std::isfinite(tr.scale) && tr.scale > 0))
    fail(name, 0, 0, "STL scale factor " + formatNumber(tr.scale) + " is not a positive number",
         "give a positive scale (e.g. 0.001 for a file in millimetres)");
  if (!tr.rotationAxis.allFinite() || tr.rotationAxis.norm() == 0)
    fail(name, 0, 0, "STL rotation axis has zero length or is not finite",
         "give a non-zero axis such as 0 0 1");
  if (!std::isfinite(tr.rotationDegrees))
    fail(name, 0, 0, "STL rotation angle is not finite", "give the angle in degrees");
  if (!tr.translate.allFinite())
    fail(name, 0, 0, "STL translation is not finite", "give three finite numbers");
}

StlReadResult build(std::vector<RawFacet>&& facets, StlFormat format, const std::string& name,
                    const StlTransform& tr) {
  StlReadResult out;
  out.format = format;
  out.facetsInFile = int(facets.size());
  if (facets.empty())
    fail(name, 0, 0, "STL file contains no facets",
         "export the surface again; an empty solid cannot be a wall");

  // Merge on the coordinates as read: the transform maps equal inputs to equal outputs, so
  // merging first is the same and transforms each shared vertex once.
  std::unordered_map<VertexKey, int, VertexKeyHash> index;
  index.reserve(facets.size() * 2);
  std::vector<Vec3> raw;
  std::vector<std::array<int, 3>> tris(facets.size());
  for (std::size_t f = 0; f < facets.size(); ++f)
    for (int j = 0; j < 3; ++j) {
      const Vec3& p = facets[f].v[j];
      const VertexKey key{{coordKey(p.x()), coordKey(p.y()), coordKey(p.z())}};
      auto [it, inserted] = index.try_emplace(key, int(raw.size()));
      if (inserted) raw.push_back(p);
      tris[f][j] = it->second;
    }

  const Eigen::Matrix3d R = Eigen::AngleAxisd(tr.rotationDegrees * (std::numbers::pi / 180.0),
                                              tr.rotationAxis.normalized())
                                .toRotationMatrix();
  out.mesh.vertices.resize(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i)
    out.mesh.vertices[i] = R * (tr.scale * raw[i]) + tr.translate;

  Vec3 lo = out.mesh.vertices[0], hi = lo;
  for (const Vec3& v : out.mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double L = (hi - lo).norm();
  const double minArea = kDegenerateArea * L * L;

  // Vertices only used by dropped triangles stay in the table; they are harmless and keep
  // the vertex numbering independent of which triangles were dropped.
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const auto& t = tris[f];
    const Vec3& a = out.mesh.vertices[t[0]];
    const Vec3& b = out.mesh.vertices[t[1]];
    const Vec3& c = out.mesh.vertices[t[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const bool repeated = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (repeated || !(area > minArea)) {
      const int line = facets[f].line;
      std::string where = name + (line > 0 ? ":" + std::to_string(line) : std::string()) +
                          ": warning: facet " + std::to_string(f + 1);
      out.warnings.push_back(
          StlWarning{int(f + 1), line,
                     where +
                         (repeated ? " has two equal vertices"
                                   : " has zero area (area " + formatNumber(area) + ")") +
                         "; it is dropped (it carries no wall surface)"});
      continue;
    }
    out.mesh.triangles.push_back(t);
    out.facetOfTriangle.push_back(int(f + 1));
  }
  if (out.mesh.triangles.empty())
    fail(name, 0, 0,
         "all " + std::to_string(facets.size()) + " facets of the STL file are degenerate",
         "the mesh has no area; check the export (units, or a 2-D drawing exported as STL)");
  return out;
}

}  // namespace

StlReadResult parseStl(const std::string& bytes, const std::string& name,
                       const StlTransform& transform) {
  validate(transform, name);
  if (bytes.empty())
    fail(name, 0, 0, "STL file is empty", "check the path and that the export finished");

  if (bytes.size() >= kBinaryHeader) {
    const std::uint32_t n = readU32(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
    if (bytes.size() == kBinaryHeader + kBinaryRecord * std::size_t(n)) {
      if (n == 0)
        fail(name, 0, 0, "binary STL file contains no facets (its count at byte 80 is 0)",
             "export the surface again; an empty solid cannot be a wall");
      return build(parseBinary(bytes, name, n), StlFormat::Binary, name, transform);
    }
  }

  std::size_t first = 0;
  while (first < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[first]))) ++first;
  const bool saysSolid =
      bytes.size() - first >= 5 && iequals(std::string_view(bytes).substr(first, 5), "solid");
  // Float data is full of control bytes; text (even with a UTF-8 solid name) has none.
  const bool looksText = std::none_of(bytes.begin(), bytes.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return u == 0x7f || (u < 0x20 && !std::isspace(u));
  });
  if (saysSolid && looksText)
    return build(parseAscii(bytes, name), StlFormat::Ascii, name, transform);
  // Text that says 'solid' and is not a binary STL of its size (checked above) is an ASCII
  // STL with stray bytes: say where, rather than read its words as a facet count.
  if (saysSolid) {
    const auto bad = std::find_if(bytes.begin(), bytes.end(), [](char ch) {
      const auto u = static_cast<unsigned char>(ch);
      return u == 0x7f || (u < 0x20 && !std::isspace(u));
    });
    const auto nonText = std::count_if(bytes.begin(), bytes.end(), [](char ch) {
      const auto u = static_cast<unsigned char>(ch);
      return u == 0x7f || (u < 0x20 && !std::isspace(u));
    });
    if (static_cast<std::size_t>(nonText) * 100 < bytes.size()) {
      int line = 1, col = 1;
      for (auto it = bytes.begin(); it != bad; ++it) {
        if (*it == '\n') ++line, col = 1;
        else ++col;
      }
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned>(static_cast<unsigned char>(*bad)));
      fail(name, line, col,
           "ASCII STL holds a byte " + std::string(hex) + " that is not text (" + std::to_string(nonText) +
               " such byte(s) in the file)",
           "the file was damaged or edited with a binary tool; remove the byte or export the file again");
    }
  }

  if (bytes.size() < kBinaryHeader)
    fail(name, 0, 0,
         "file is " + std::to_string(bytes.size()) +
             " bytes: too short for a binary STL (84-byte header) and not an ASCII STL (which "
             "starts with 'solid')",
         "check that this is an STL file and that it was copied completely");
  const std::uint32_t n = readU32(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
  const std::size_t want = kBinaryHeader + kBinaryRecord * std::size_t(n);
  if (bytes.size() < want)
    fail(name, 0, 0,
         "binary STL is truncated: its header announces " + std::to_string(n) +
             " facets, which need " + std::to_string(want) + " bytes, but the file has " +
             std::to_string(bytes.size()),
         "the file was cut short; export or copy it again");
  fail(name, 0, 0,
       "binary STL has " + std::to_string(bytes.size() - want) + " bytes after the last of the " +
           std::to_string(n) + " facets its header announces (expected " + std::to_string(want) +
           " bytes)",
       "the file is corrupt or not an STL; export it again");
}

namespace {
Vec3 windingNormal(const TriangleMesh& m, const std::array<int, 3>& t) {
  const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}
}  // namespace

void writeStlAscii(const std::string& path, const TriangleMesh& mesh,
                   const std::string& solidName) {
  std::ofstream out(path);
  if (!out) throw RuntimeFailure("cannot write STL file '" + path + "'");
  char buf[160];
  out << "solid " << solidName << "\n";
  for (const auto& t : mesh.triangles) {
    const Vec3 n = windingNormal(mesh, t);
    std::snprintf(buf, sizeof buf, "  facet normal %.9g %.9g %.9g\n", n.x(), n.y(), n.z());
    out << buf << "    outer loop\n";
    for (int j = 0; j < 3; ++j) {
      const Vec3& v = mesh.vertices[t[j]];
      std::snprintf(buf, sizeof buf, "      vertex %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
      out << buf;
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid " << solidName << "\n";
  if (!out) throw RuntimeFailure("error while writing STL file '" + path + "'");
}

void writeStlBinary(const std::string& path, const TriangleMesh& mesh, const std::string& header) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw RuntimeFailure("cannot write STL file '" + path + "'");
  char head[80] = {};
  std::memcpy(head, header.data(), std::min<std::size_t>(80, header.size()));
  out.write(head, 80);
  auto putU32 = [&](std::uint32_t v) {
    const char b[4] = {char(v & 0xff), char((v >> 8) & 0xff), char((v >> 16) & 0xff),
                       char((v >> 24) & 0xff)};
    out.write(b, 4);
  };
  auto putF32 = [&](double v) { putU32(std::bit_cast<std::uint32_t>(float(v))); };
  putU32(std::uint32_t(mesh.triangles.size()));
  for (const auto& t : mesh.triangles) {
    const Vec3 n = windingNormal(mesh, t);
    for (int c = 0; c < 3; ++c) putF32(n[c]);
    for (int j = 0; j < 3; ++j)
      for (int c = 0; c < 3; ++c) putF32(mesh.vertices[t[j]][c]);
    out.write("\0\0", 2);
  }
  if (!out) throw RuntimeFailure("error while writing STL file '" + path + "'");
}

TriangleSizes summarizeTriangleSizes(const TriangleMesh& mesh) {
  TriangleSizes s;
  s.triangles = int(mesh.triangles.size());
  if (mesh.triangles.empty()) return s;
  std::vector<std::pair<int, int>> edges;
  edges.reserve(mesh.triangles.size() * 3);
  s.minArea = INFINITY;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(t[k], t[(k + 1) % 3]));
    const Vec3& a = mesh.vertices[t[0]];
    const double area = 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
    s.minArea = std::min(s.minArea, area);
    s.maxArea = std::max(s.maxArea, area);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<double> len(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i)
    len[i] = (mesh.vertices[edges[i].first] - mesh.vertices[edges[i].second]).norm();
  std::sort(len.begin(), len.end());
  s.edges = int(len.size());
  s.minEdge = len.front();
  s.maxEdge = len.back();
  const std::size_t m = len.size() / 2;
  s.medianEdge = len.size() % 2 ? len[m] : 0.5 * (len[m - 1] + len[m]);
  return s;
}

}  // namespace meltdem
