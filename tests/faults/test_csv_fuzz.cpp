// The particle CSV fuzzer (ctest -L faults): a valid read_particles file, mutated many ways
// (bytes flipped, truncated, hostile words in its cells, rows removed or repeated, line
// ends changed, junk inserted, columns swapped), is read by `meltdem check`: each case ends
// with exit 0 or a located error, never a crash, a hang or an unbounded allocation
// (support/file_fuzz.hpp: seed, budget, reproduction).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/file_fuzz.hpp"

namespace fs = std::filesystem;

TEST(CsvFuzz, MutatedParticleFilesEndValidOrInALocatedErrorNeverACrash) {
  const fs::path d = meltdem::testsupport::scratchDir("meltdem_fuzz_csv", "run");
  std::string deck = meltdem::testsupport::packedBedDeck(10, "simulate time_steps 10\n");
  const auto at = deck.find("insertion");
  deck.replace(at, deck.find('\n', at) - at, "read_particles file case.csv template b\ncreate_particle template b position (0.01,0.01,0.025)");
  std::ofstream(d / "run.in") << deck;
  std::ostringstream csv;
  csv << "id,x,y,z,vx,vy,vz,radius\n";
  for (int k = 0; k < 12; ++k)
    csv << k + 1 << "," << 0.002 + 0.003 * (k % 6) << "," << 0.005 + 0.008 * (k / 6) << ",0.004,0,0,-0.1," << (k % 3 ? 0.001 : 0.0008) << "\n";
  const std::string good = csv.str();
  std::ofstream(d / "case.csv") << good;
  const meltdem::testsupport::Result base = meltdem::testsupport::runMeltdem("check " + (d / "run.in").string());
  ASSERT_EQ(base.code, 0) << base.output;
  meltdem::testsupport::fuzzCheck(
      d / "run.in", 20261226ull,
      [&](int, std::mt19937_64& rng, std::string& what) {
        std::string b = meltdem::testsupport::mutateBytes(good, rng, what);
        if (rng() % 5 == 0) {  // two header names swapped: the columns are found by name
          const std::string names[] = {"id", "x", "y", "z", "vx", "vy", "vz", "radius"};
          const std::string& a = names[rng() % 8];
          const std::string& c = names[rng() % 8];
          const auto pa = b.find(a), pc = b.find(c);
          if (pa != std::string::npos && pc != std::string::npos && a != c && pa < b.find('\n') && pc < b.find('\n')) {
            b.replace(std::max(pa, pc), (pa > pc ? a : c).size(), pa > pc ? c : a);
            b.replace(std::min(pa, pc), (pa > pc ? c : a).size(), pa > pc ? a : c);
          }
          what += ", header names swapped";
        }
        std::ofstream(d / "case.csv", std::ios::binary | std::ios::trunc) << b;
      },
      "CSV");
}
