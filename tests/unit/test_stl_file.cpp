// The STL reader: ASCII and binary copies of one mesh read to the same triangles bit for
// bit; the format is told from the content (a binary header starting with "solid" stays
// binary); exact vertex merging; the load transform (scale, then rotate, then translate)
// against hand-computed vertices; every malformed file a user can produce gives InputError
// naming the file (and the line for ASCII); degenerate facets are dropped and reported.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "core/rng.hpp"
#include "sim/mesh_file.hpp"
#include "walls/stl_file.hpp"

using namespace meltdem;
namespace fs = std::filesystem;

namespace {

fs::path tempDir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("meltdem_stl_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string writeBytes(const std::string& name, const std::string& bytes) {
  const fs::path p = tempDir() / name;
  std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  return p.string();
}

// The generator's box (scripts/mesh/box.py): corner i + 2j + 4k at (x_i, y_j, z_k), two
// triangles per face, outward winding.
TriangleMesh unitBox() {
  TriangleMesh m;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) m.vertices.emplace_back(i, j, k);
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

// Random triangles with coordinates that are floats, so the binary copy is exact too.
TriangleMesh randomFloatMesh(int n) {
  Rng rng(11);
  TriangleMesh m;
  for (int t = 0; t < n; ++t) {
    std::array<int, 3> tri{};
    for (int j = 0; j < 3; ++j) {
      if (t > 0 && j == 0) {  // share a vertex with the previous triangle
        tri[0] = m.triangles.back()[2];
        continue;
      }
      Vec3 v;
      for (int c = 0; c < 3; ++c) v[c] = double(float(rng.uniform(-3.0, 3.0)));
      tri[j] = int(m.vertices.size());
      m.vertices.push_back(v);
    }
    m.triangles.push_back(tri);
  }
  return m;
}

// Triangles as coordinate triples, independent of the vertex numbering.
std::vector<std::array<Vec3, 3>> soup(const TriangleMesh& m) {
  std::vector<std::array<Vec3, 3>> s;
  for (const auto& t : m.triangles)
    s.push_back({m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]});
  return s;
}

bool bitEqual(const Vec3& a, const Vec3& b) {
  for (int c = 0; c < 3; ++c)
    if (std::bit_cast<std::uint64_t>(a[c]) != std::bit_cast<std::uint64_t>(b[c])) return false;
  return true;
}

// The message of the InputError `f` throws ("" when it throws nothing).
template <class F>
std::string inputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string binaryHeader(const std::string& text, std::uint32_t n) {
  std::string h(80, '\0');
  std::memcpy(h.data(), text.data(), std::min<std::size_t>(80, text.size()));
  for (int b = 0; b < 4; ++b) h.push_back(char((n >> (8 * b)) & 0xff));
  return h;
}

std::string binaryFacet(const std::array<Vec3, 3>& v) {
  std::string r;
  auto f32 = [&](float x) {
    const auto u = std::bit_cast<std::uint32_t>(x);
    for (int b = 0; b < 4; ++b) r.push_back(char((u >> (8 * b)) & 0xff));
  };
  for (int c = 0; c < 3; ++c) f32(0.0f);
  for (const Vec3& p : v)
    for (int c = 0; c < 3; ++c) f32(float(p[c]));
  r.append(2, '\0');
  return r;
}

const char* kOneFacet =
    "solid one\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid one\n";

}  // namespace

TEST(StlFile, AsciiAndBinaryCopiesReadToTheSameTriangles) {
  for (const TriangleMesh& m : {unitBox(), randomFloatMesh(300)}) {
    const std::string a = (tempDir() / "same.ascii.stl").string();
    const std::string b = (tempDir() / "same.binary.stl").string();
    writeStlAscii(a, m);
    writeStlBinary(b, m);
    const StlReadResult ra = readMeshFile(a), rb = readMeshFile(b);
    EXPECT_EQ(ra.format, StlFormat::Ascii);
    EXPECT_EQ(rb.format, StlFormat::Binary);
    ASSERT_EQ(ra.mesh.triangles.size(), m.triangles.size());
    EXPECT_EQ(ra.mesh.triangles, rb.mesh.triangles);
    ASSERT_EQ(ra.mesh.vertices.size(), rb.mesh.vertices.size());
    for (std::size_t i = 0; i < ra.mesh.vertices.size(); ++i)
      EXPECT_TRUE(bitEqual(ra.mesh.vertices[i], rb.mesh.vertices[i])) << i;
    const auto sa = soup(ra.mesh), sm = soup(m);
    for (std::size_t t = 0; t < sm.size(); ++t)
      for (int j = 0; j < 3; ++j) EXPECT_TRUE(bitEqual(sa[t][j], sm[t][j])) << t;
    EXPECT_TRUE(ra.warnings.empty());
  }
}

TEST(StlFile, RepeatedVerticesAreMergedExactly) {
  // A box written as a CAD export writes it: 36 vertex records, 8 distinct corners.
  const StlReadResult r = parseStl(
      [] {
        const std::string p = (tempDir() / "box.stl").string();
        writeStlAscii(p, unitBox());
        std::ifstream in(p);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      }(),
      "box.stl");
  EXPECT_EQ(r.mesh.vertices.size(), 8u);
  EXPECT_EQ(r.mesh.triangles.size(), 12u);
  EXPECT_EQ(r.facetsInFile, 12);

  // -0 and +0 are one coordinate; 1 and the next double up are not.
  const std::string text =
      "solid z\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex -0 -0 -0\nvertex 0 1 0\n"
      "vertex -1 0 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\n"
      "vertex 1.0000000000000002 0 0\nvertex 2 0 0\nvertex 2 1 0\nendloop\nendfacet\nendsolid\n";
  const StlReadResult z = parseStl(text, "zeros.stl");
  EXPECT_EQ(z.mesh.vertices.size(), 7u);
  EXPECT_EQ(z.mesh.triangles[0][0], z.mesh.triangles[1][0]);
}

TEST(StlFile, BinaryWhoseHeaderStartsWithSolidIsReadAsBinary) {
  const std::array<Vec3, 3> f0{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const std::array<Vec3, 3> f1{Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  const std::string bytes =
      binaryHeader("solid exported by a CAD tool that starts binary headers so", 2) +
      binaryFacet(f0) + binaryFacet(f1);
  const std::string path = writeBytes("solid_header.stl", bytes);
  const StlReadResult r = readMeshFile(path);
  EXPECT_EQ(r.format, StlFormat::Binary);
  EXPECT_EQ(r.mesh.triangles.size(), 2u);
  EXPECT_EQ(r.mesh.vertices.size(), 4u);

  // Cut short, the same file must be reported as a truncated binary, not as bad ASCII.
  const std::string cut = writeBytes("solid_header_cut.stl", bytes.substr(0, bytes.size() - 7));
  const std::string msg = inputErrorOf([&] { readMeshFile(cut); });
  EXPECT_NE(msg.find(cut), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

  // The extension plays no part: ASCII text in a file called .bin is ASCII.
  EXPECT_EQ(readMeshFile(writeBytes("text.bin", kOneFacet)).format, StlFormat::Ascii);
}

TEST(StlFile, AsciiVariantsExportersWrite) {
  // Upper-case keywords, CRLF line ends, '+' signs, exponents, two solids in one file.
  const std::string text =
      "SOLID part\r\nFACET NORMAL 0 0 1\r\nOUTER LOOP\r\nVERTEX +0.0e+0 0 0\r\n"
      "VERTEX 1E0 0 0\r\nVERTEX 0 1.0 0\r\nENDLOOP\r\nENDFACET\r\nENDSOLID part\r\n"
      "solid second with spaces\n facet normal nan nan nan\n outer loop\n vertex 5 5 5\n"
      " vertex 6 5 5\n vertex 5 6 5\n endloop\n endfacet\nendsolid\n";
  const StlReadResult r = parseStl(text, "variants.stl");
  ASSERT_EQ(r.mesh.triangles.size(), 2u);
  EXPECT_EQ(r.mesh.vertices[r.mesh.triangles[1][1]], Vec3(6, 5, 5));
}

TEST(StlFile, TransformScalesThenRotatesThenTranslates) {
  StlTransform tr;
  tr.scale = 2;
  tr.rotationAxis = Vec3(0, 0, 5);  // any length
  tr.rotationDegrees = 90;
  tr.translate = Vec3(10, 20, 30);
  const StlReadResult r = parseStl(
      "solid t\nfacet normal 0 0 0\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\n"
      "endloop\nendfacet\nendsolid\n",
      "t.stl", tr);
  // By hand: scale (1,0,0) -> (2,0,0); +90 deg about z maps (x, y) -> (-y, x): (0,2,0);
  // + t = (10,22,30). Likewise (0,1,0) -> (8,20,30) and (0,0,1) -> (10,20,32).
  // Tolerance 1e-14: cos(90 deg) evaluates to 6e-17, not 0, times coordinates of order 10.
  const auto& v = r.mesh.vertices;
  const auto& t = r.mesh.triangles[0];
  EXPECT_LT((v[t[0]] - Vec3(10, 22, 30)).norm(), 1e-14);
  EXPECT_LT((v[t[1]] - Vec3(8, 20, 30)).norm(), 1e-14);
  EXPECT_LT((v[t[2]] - Vec3(10, 20, 32)).norm(), 1e-14);

  // 120 deg about (1,1,1) cycles the axes x -> y -> z -> x; the order matters: translating
  // before rotating would move (1,0,0) + t elsewhere.
  StlTransform cyc;
  cyc.scale = 0.5;
  cyc.rotationAxis = Vec3(1, 1, 1);
  cyc.rotationDegrees = 120;
  cyc.translate = Vec3(1, 0, 0);
  const StlReadResult c = parseStl(
      "solid t\nfacet normal 0 0 0\nouter loop\nvertex 2 0 0\nvertex 0 4 0\nvertex 0 0 6\n"
      "endloop\nendfacet\nendsolid\n",
      "cyc.stl", cyc);
  const auto& w = c.mesh.vertices;
  const auto& s = c.mesh.triangles[0];
  EXPECT_LT((w[s[0]] - Vec3(1, 1, 0)).norm(), 1e-14);  // (2,0,0) -> (1,0,0) -> (0,1,0) -> +t
  EXPECT_LT((w[s[1]] - Vec3(1, 0, 2)).norm(), 1e-14);  // (0,4,0) -> (0,2,0) -> (0,0,2)
  EXPECT_LT((w[s[2]] - Vec3(4, 0, 0)).norm(), 1e-14);  // (0,0,6) -> (0,0,3) -> (3,0,0)

  for (double bad : {0.0, -1.0, double(NAN)}) {
    StlTransform b;
    b.scale = bad;
    EXPECT_NE(inputErrorOf([&] { parseStl(kOneFacet, "s.stl", b); }).find("s.stl"),
              std::string::npos);
  }
  StlTransform zeroAxis;
  zeroAxis.rotationAxis = Vec3::Zero();
  zeroAxis.rotationDegrees = 10;
  EXPECT_NE(inputErrorOf([&] { parseStl(kOneFacet, "s.stl", zeroAxis); }).find("axis"),
            std::string::npos);
}

TEST(StlFile, EveryMalformedFileNamesTheFileAndTheLine) {
  struct Case {
    const char* name;
    std::string bytes;
    int line;  // expected line for ASCII, 0 for none
    const char* words;
  };
  const std::string head = "solid s\nfacet normal 0 0 1\nouter loop\n";
  const std::vector<Case> cases = {
      {"empty.stl", "", 0, "empty"},
      {"blank.stl", "solid\n\n", 0, "endsolid"},
      {"nofacets.stl", "solid x\nendsolid x\n", 0, "no facets"},
      {"short.stl", "hello", 0, "too short"},
      {"missing_coord.stl", head + "vertex 0 0 0\nvertex 1 0\nvertex 0 1 0\n", 5, "number"},
      {"bad_number.stl", head + "vertex 0 0 0\nvertex 1 x 0\n", 5, "found 'x'"},
      {"number_junk.stl", head + "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0.5.5\n", 6, "0.5.5"},
      {"four_vertices.stl",
       head + "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\nendloop\n", 7,
       "only triangles"},
      {"no_endfacet.stl", head + "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendsolid\n", 8,
       "endfacet"},
      {"cut_short.stl", head + "vertex 0 0 0\nvertex 1 0 0\n", 0, "ends early"},
      {"nan.stl", head + "vertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\n", 5, "non-finite"},
      {"inf.stl", head + "vertex 0 0 0\nvertex 1 0 0\nvertex 0 -inf 0\n", 6, "non-finite"},
      {"garbage.stl", "solid s\nfacet normal 0 0 1\nouter lop\n", 3, "expected 'loop'"},
      {"stray_word.stl", "solid s\nfacets\n", 2, "expected 'facet'"},
      {"after_endsolid.stl", std::string(kOneFacet) + "trailing words\n", 10, "'solid'"},
      {"bin_zero.stl", binaryHeader("zero", 0), 0, "no facets"},
      {"bin_truncated.stl",
       binaryHeader("two", 2) + binaryFacet({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}), 0,
       "truncated"},
      {"bin_trailing.stl",
       binaryHeader("one", 1) + binaryFacet({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}) + "xx",
       0, "bytes after"},
      {"bin_nan.stl",
       binaryHeader("nan", 1) + binaryFacet({Vec3(0, 0, 0), Vec3(NAN, 0, 0), Vec3(0, 1, 0)}), 0,
       "non-finite"},
      {"bin_inf.stl",
       binaryHeader("inf", 1) + binaryFacet({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, INFINITY, 0)}),
       0, "non-finite"},
      {"degenerate_only.stl",
       "solid d\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\n"
       "endloop\nendfacet\nendsolid\n",
       0, "degenerate"},
  };
  for (const Case& c : cases) {
    const std::string path = writeBytes(c.name, c.bytes);
    const std::string msg = inputErrorOf([&] { readMeshFile(path); });
    ASSERT_FALSE(msg.empty()) << c.name << " was accepted";
    EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;  // starts with the file name
    if (c.line > 0) {
      EXPECT_EQ(msg.rfind(path + ":" + std::to_string(c.line) + ":", 0), 0u) << msg;
    }
    EXPECT_NE(msg.find(c.words), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find("note: "), std::string::npos) << c.name << " has no hint: " << msg;
  }

  const std::string missing = (tempDir() / "does_not_exist.stl").string();
  EXPECT_NE(inputErrorOf([&] { readMeshFile(missing); }).find(missing + ": error: cannot read the STL file: no such file"),
            std::string::npos);
  EXPECT_NE(inputErrorOf([&] { readMeshFile(tempDir().string()); }).find("directory"),
            std::string::npos);
}

TEST(StlFile, UnreadableFileIsAnInputError) {
  const std::string path = writeBytes("unreadable.stl", kOneFacet);
  fs::permissions(path, fs::perms::none);
  if (std::ifstream(path).good()) {
    fs::permissions(path, fs::perms::owner_all);
    GTEST_SKIP() << "running with permission to read any file (root)";
  }
  const std::string msg = inputErrorOf([&] { readMeshFile(path); });
  fs::permissions(path, fs::perms::owner_all);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot be opened for reading"), std::string::npos) << msg;
}

TEST(StlFile, DegenerateFacetsAreDroppedAndReported) {
  // Facet 2 is collinear, facet 3 repeats a vertex, facet 4 is a sliver far above the
  // threshold (height 1e-6 of the size) and must stay.
  const std::string text =
      "solid d\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 "
      "0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.5 0 0\nvertex 1 0 "
      "0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 1 0\nvertex 0 1 0\nvertex 1 0 "
      "0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0.5 1e-6 "
      "0\nendloop\nendfacet\n"
      "endsolid\n";
  const StlReadResult r = parseStl(text, "deg.stl");
  ASSERT_EQ(r.mesh.triangles.size(), 2u);
  EXPECT_EQ(r.facetOfTriangle, (std::vector<int>{1, 4}));
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_EQ(r.warnings[0].facet, 2);
  EXPECT_EQ(r.warnings[0].line, 9);
  EXPECT_EQ(r.warnings[1].facet, 3);
  EXPECT_EQ(r.warnings[1].line, 16);
  EXPECT_EQ(r.warnings[0].message.rfind("deg.stl:9: warning: facet 2", 0), 0u)
      << r.warnings[0].message;
  EXPECT_NE(r.warnings[1].message.find("two equal vertices"), std::string::npos);
}

TEST(StlFile, TriangleSizeSummary) {
  // The unit box: 12 edges of length 1 and 6 face diagonals of sqrt(2), each counted once.
  const TriangleSizes s = summarizeTriangleSizes(unitBox());
  EXPECT_EQ(s.triangles, 12);
  EXPECT_EQ(s.edges, 18);
  EXPECT_EQ(s.minEdge, 1.0);
  EXPECT_EQ(s.medianEdge, 1.0);
  EXPECT_DOUBLE_EQ(s.maxEdge, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(s.minArea, 0.5);
  EXPECT_DOUBLE_EQ(s.maxArea, 0.5);
}

// The generators of scripts/mesh/ write files this reader accepts, with the documented
// counts; a closed drum has no boundary edge once its vertices are merged.
TEST(StlFile, GeneratorScriptsWriteReadableMeshes) {
  if (std::system("python3 --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  const std::string scripts = std::string(MELTDEM_SOURCE_DIR) + "/scripts/mesh/";
  struct Gen {
    std::string args;
    std::size_t triangles, vertices;
  };
  const Gen gens[] = {
      {"box.py --lo -1 -2 -3 --hi 1 2 3", 12, 8},
      {"plane.py", 2, 4},
      {"plane.py --size 2 1 --nx 40 --ny 25 --ascii", 2000, 41 * 26},
      {"hopper.py --top-radius 0.1 --orifice-radius 0.02 --cone-height 0.1 "
       "--cylinder-height 0.1 --segments 64",
       256, 192},
      {"drum.py --radius 0.1 --length 0.05 --axis y --segments 96 --rings 2", 96 * 4 + 2 * 96,
       96 * 3 + 2},
  };
  int k = 0;
  for (const Gen& g : gens) {
    const std::string out = (tempDir() / ("gen" + std::to_string(k++) + ".stl")).string();
    const std::string cmd = "python3 " + scripts + g.args + " --out " + out + " 2> /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const StlReadResult r = readMeshFile(out);
    EXPECT_EQ(r.mesh.triangles.size(), g.triangles) << g.args;
    EXPECT_EQ(r.mesh.vertices.size(), g.vertices) << g.args;
    EXPECT_TRUE(r.warnings.empty()) << g.args;
  }
}
