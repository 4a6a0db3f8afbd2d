// One reading of each input for all ranks (issue 33, item 3): rank 0 opens the deck, its
// includes, its meshes and its particle CSVs, and every rank parses the bytes rank 0 read,
// so no rank can run on other bytes (a file edited between two ranks' reads, a copy local
// to a node, /proc files). Seen from outside: under strace, only rank 0 opens them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {

std::string readText(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Whether a trace shows `name` opened (an openat that did not fail).
bool opened(const std::string& trace, const std::string& name) {
  std::stringstream ss(trace);
  std::string line;
  while (std::getline(ss, line))
    if (line.find("openat(") != std::string::npos &&
        (line.find("/" + name + "\"") != std::string::npos || line.find("\"" + name + "\"") != std::string::npos) &&
        line.find("= -1") == std::string::npos)
      return true;
  return false;
}

}  // namespace

// Each rank read every file itself (`include /dev/stdin` on 2 ranks gave 51 particles
// instead of 52); now rank 0 alone opens them, `check` and `run` alike.
TEST(SharedFiles, OnlyRankZeroOpensTheDecksFiles) {
  if (meltdem::testsupport::shell("strace -V").code != 0) GTEST_SKIP() << "needs strace";
  const fs::path d = meltdem::testsupport::scratchDir("meltdem_shared_files", "strace");
  std::ofstream(d / "floor.stl") << "solid f\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 0.04 0 0\n"
                                    "   vertex 0 0.04 0\n  endloop\n endfacet\nendsolid f\n";
  std::ofstream(d / "beads.csv") << "x,y,z\n0.005,0.005,0.005\n0.015,0.015,0.005\n";
  std::ofstream(d / "inc.in") << "mesh id base file floor.stl material m\nread_particles file beads.csv template b\n";
  std::string deck = meltdem::testsupport::packedBedDeck(10, "simulate time_steps 5\n");
  const auto at = deck.find("insertion");
  deck.replace(at, deck.find('\n', at) - at, "include inc.in");
  std::ofstream(d / "run.in") << deck;
  // This test is an MPI singleton: its Open MPI variables must not reach mpirun.
  const std::string clean =
      "env $(env | grep -E '^(OMPI|PMIX|OPAL|ORTE)_' | grep -v ALLOW_RUN_AS_ROOT | cut -d= -f1 | sed 's/^/-u /') ";
  for (const std::string how : {"check run.in", "run run.in --quiet --out o"}) {
    const meltdem::testsupport::Result r = meltdem::testsupport::shell(
        "cd " + d.string() + " && " + clean + "timeout 120 mpirun --allow-run-as-root --oversubscribe -np 2 sh -c 'exec strace -f -qq " +
        "-e trace=openat -o trace.$OMPI_COMM_WORLD_RANK " + meltdem::testsupport::meltdemBinary() + " " + how + "'");
    ASSERT_EQ(r.code, 0) << how << "\n" << r.output;
    const std::string rank0 = readText(d / "trace.0"), rank1 = readText(d / "trace.1");
    ASSERT_FALSE(rank1.empty()) << "no trace of rank 1";
    for (const char* name : {"run.in", "inc.in", "floor.stl", "beads.csv"}) {
      EXPECT_TRUE(opened(rank0, name)) << how << ": rank 0 did not open " << name;
      EXPECT_FALSE(opened(rank1, name)) << how << ": rank 1 opened " << name << " itself";
    }
  }
}
