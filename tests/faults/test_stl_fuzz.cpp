// The STL fuzzer (ctest -L faults): a valid ASCII and a valid binary STL, mutated many ways
// (bytes flipped, truncated, hostile words, lines removed or repeated, line ends changed,
// junk inserted, the binary facet count replaced), are read as a deck's mesh by `meltdem
// check`: each case ends with exit 0 or a located error, never a crash, a hang or an
// unbounded allocation (support/file_fuzz.hpp: seed, budget, reproduction).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/file_fuzz.hpp"

namespace fs = std::filesystem;

namespace {

// A bowl of 2 x 24 facets over the 2 cm box: enough triangles for the bins to matter.
std::string asciiStl() {
  std::ostringstream s;
  s << "solid bowl\n";
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j) {
      const double x0 = 0.02 * i / 6, x1 = 0.02 * (i + 1) / 6, y0 = 0.02 * j / 4, y1 = 0.02 * (j + 1) / 4;
      auto z = [](double x, double y) { return 0.002 + 10 * ((x - 0.01) * (x - 0.01) + (y - 0.01) * (y - 0.01)); };
      for (int t = 0; t < 2; ++t) {
        s << " facet normal 0 0 1\n  outer loop\n";
        s << "   vertex " << x0 << " " << y0 << " " << z(x0, y0) << "\n";
        if (t == 0) s << "   vertex " << x1 << " " << y0 << " " << z(x1, y0) << "\n   vertex " << x1 << " " << y1 << " " << z(x1, y1) << "\n";
        else s << "   vertex " << x1 << " " << y1 << " " << z(x1, y1) << "\n   vertex " << x0 << " " << y1 << " " << z(x0, y1) << "\n";
        s << "  endloop\n endfacet\n";
      }
    }
  s << "endsolid bowl\n";
  return s.str();
}

// The same facets as a binary STL: 80-byte header, facet count, 50 bytes a facet.
std::string binaryStl(const std::string& ascii) {
  std::istringstream in(ascii);
  std::string word, facets;
  std::uint32_t n = 0;
  std::vector<float> v;
  while (in >> word) {
    if (word != "vertex") continue;
    for (int k = 0; k < 3; ++k) {
      double c;
      in >> c;
      v.push_back(static_cast<float>(c));
    }
    if (v.size() == 9) {
      const float normal[3] = {0, 0, 1};
      facets.append(reinterpret_cast<const char*>(normal), 12);
      facets.append(reinterpret_cast<const char*>(v.data()), 36);
      facets.append(2, '\0');
      v.clear();
      ++n;
    }
  }
  std::string b(80, ' ');
  b.append(reinterpret_cast<const char*>(&n), 4);
  return b + facets;
}

}  // namespace

TEST(StlFuzz, MutatedStlFilesEndValidOrInALocatedErrorNeverACrash) {
  const fs::path d = meltdem::testsupport::scratchDir("meltdem_fuzz_stl", "run");
  std::string deck = meltdem::testsupport::packedBedDeck(10, "simulate time_steps 10\n");
  const auto at = deck.find("insertion");
  deck.replace(at, deck.find('\n', at) - at, "mesh id bowl file case.stl material m");
  std::ofstream(d / "run.in") << deck;
  const std::string ascii = asciiStl(), binary = binaryStl(ascii);
  for (const std::string* good : {&ascii, &binary}) {  // both bases are valid
    std::ofstream(d / "case.stl", std::ios::binary) << *good;
    const meltdem::testsupport::Result r = meltdem::testsupport::runMeltdem("check " + (d / "run.in").string());
    ASSERT_EQ(r.code, 0) << r.output;
  }
  meltdem::testsupport::fuzzCheck(
      d / "run.in", 20261225ull,
      [&](int c, std::mt19937_64& rng, std::string& what) {
        const bool isBinary = c % 2 == 1;
        std::string b = meltdem::testsupport::mutateBytes(isBinary ? binary : ascii, rng, what);
        if (isBinary && rng() % 4 == 0 && b.size() >= 84) {  // a facet count the bytes do not hold
          const std::uint32_t counts[] = {0, 1, 47, 49, 0xFFFFFFFFu, 1u << 31, 21474836};
          std::memcpy(&b[80], &counts[rng() % 7], 4);
          what += ", facet count replaced";
        }
        what = (isBinary ? "binary, " : "ASCII, ") + what;
        std::ofstream(d / "case.stl", std::ios::binary | std::ios::trunc) << b;
      },
      "STL");
}
