// Bounded input (issue 33, item 3): work and memory a deck asks for are estimated before
// step 1 and an excess is refused at the deck line with the estimate, by `check` as by
// `run`; and files that are almost right are read, or reported for what they are.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {

using meltdem::testsupport::Result;

fs::path tempDir(const std::string& name) { return meltdem::testsupport::scratchDir("meltdem_bounded_input", name); }

Result program(const std::string& args) {
  return meltdem::testsupport::shell("timeout 60 " + meltdem::testsupport::meltdemBinary() + " " + args);
}

// The packed bed of tests/support with its insertion line (line 9) replaced by `line`.
std::string withLine9(const std::string& line) {
  std::string d = meltdem::testsupport::packedBedDeck(10, "simulate time_steps 10\n");
  const auto at = d.find("insertion");
  d.replace(at, d.find('\n', at) - at, line);
  return d;
}

}  // namespace

// insert_every_time 1e-300 owed 1e295 pulses at step 1 (a loop SIGTERM could not end) and
// `check` said ok; a triangle far larger than the particles (hopper.stl scale 1000) asked
// for gigabytes of bins, then bad_alloc, in `check` too.
TEST(BoundedInput, WorkAndMemoryBeyondTheirBoundAreRefusedAtTheDeckLine) {
  const fs::path d = tempDir("bounds");
  struct Case {
    const char* name;
    std::string line, says;
  };
  const std::vector<Case> cases = {
      {"pulses", "insertion mode rate_in_region id I region fill particle_distribution d particle_rate 100 insert_every_time 1e-300",
       "owes 1e+295 pulses at every time step"},
      {"bins", std::string("mesh id h file ") + MELTDEM_SOURCE_DIR + "/inputs/hopper.stl material m scale 1000",
       "would need about 4.8e+09 cells, 154 GB"},
  };
  for (const Case& c : cases) {
    std::ofstream(d / "run.in") << withLine9(c.line);
    for (const std::string& how : {std::string("check "), std::string("run ")}) {
      const Result r = program(how + (d / "run.in").string() + (how == "run " ? " --quiet --out " + (d / "o").string() : ""));
      EXPECT_EQ(r.code, 1) << c.name << " " << how << "\n" << r.output;
      EXPECT_NE(r.output.find("run.in:9:1: error: "), std::string::npos) << c.name << "\n" << r.output;
      EXPECT_NE(r.output.find(c.says), std::string::npos) << c.name << "\n" << r.output;
    }
  }
}

// A CSV saved by a spreadsheet starts with a UTF-8 byte order mark ("no column 'x'"
// before); an ASCII STL with one stray control byte was read as binary ("truncated,
// 807434341 facets").
TEST(BoundedInput, ABomCsvIsReadAndAStrayByteInAnAsciiStlIsNamed) {
  const fs::path d = tempDir("bytes");
  std::ofstream(d / "beads.csv") << "\xEF\xBB\xBFx,y,z\n0.005,0.005,0.005\n0.015,0.015,0.005\n";
  std::ofstream(d / "csv.in") << withLine9("read_particles file beads.csv template b");
  const Result csv = program("check " + (d / "csv.in").string());
  EXPECT_EQ(csv.code, 0) << csv.output;
  EXPECT_NE(csv.output.find("2 particles at the end of set-up"), std::string::npos) << csv.output;

  std::ofstream(d / "stray.stl") << "solid s\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 0.02 0 0\n"
                                    "   vertex 0 0.02 \x01 0\n  endloop\n endfacet\nendsolid s\n";
  std::ofstream(d / "stl.in") << withLine9("mesh id h file stray.stl material m");
  const Result stl = program("check " + (d / "stl.in").string());
  EXPECT_EQ(stl.code, 1) << stl.output;
  EXPECT_NE(stl.output.find("stl.in:9:1: error: mesh h: "), std::string::npos) << stl.output;
  EXPECT_NE(stl.output.find("stray.stl:6:18: ASCII STL holds a byte 0x01 that is not text"), std::string::npos) << stl.output;
}

// Thirty files, each naming the next twice, expand to 1.6e9 lines: the parser expanded them
// until it was killed, `check` too. Refused at the include that would expand them, with
// the estimate, before a line of them is expanded.
TEST(BoundedInput, AnIncludeFanOutIsRefusedAtItsLineWithTheEstimate) {
  const fs::path d = tempDir("fanout");
  for (int k = 0; k < 29; ++k)
    std::ofstream(d / ("l" + std::to_string(k) + ".in")) << "include l" << k + 1 << ".in\ninclude l" << k + 1 << ".in\n";
  std::ofstream(d / "l29.in") << "simulation_timestep 1e-5\n";
  std::ofstream(d / "run.in") << withLine9("include l0.in");
  for (const std::string& how : {std::string("check "), std::string("run ")}) {
    const Result r = program(how + (d / "run.in").string() + (how == "run " ? " --quiet --out " + (d / "o").string() : ""));
    EXPECT_EQ(r.code, 1) << how << "\n" << r.output;
    EXPECT_NE(r.output.find("run.in:9:9: error: include"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("expands to 1.61e+09 lines with its includes"), std::string::npos) << r.output;
  }
  // The same files three levels deep are read as before.
  std::ofstream(d / "l3.in") << "# the end of the chain\n";
  std::ofstream(d / "ok.in") << withLine9("include l0.in");
  const Result ok = program("check " + (d / "ok.in").string());
  EXPECT_EQ(ok.code, 0) << ok.output;
}

// A rate insertion with check_overlap no places all a pulse owes, however full the region:
// 1e9 particles at step 1 (gigabytes, then bad_alloc). Refused before step 1, by `check`
// too, with the count and the memory.
TEST(BoundedInput, AnUncheckedRateInsertionOfAHugePulseIsRefusedBeforeStepOne) {
  const fs::path d = tempDir("pulse");
  std::ofstream(d / "run.in") << withLine9(
      "insertion mode rate_in_region id I region fill particle_distribution d particle_rate 1e9 insert_every_time 1 check_overlap no");
  for (const std::string& how : {std::string("check "), std::string("run ")}) {
    const Result r = program(how + (d / "run.in").string() + (how == "run " ? " --quiet --out " + (d / "o").string() : ""));
    EXPECT_EQ(r.code, 1) << how << "\n" << r.output;
    EXPECT_NE(r.output.find("run.in:9:1: error: with check_overlap no a pulse places all it owes: 1e+09 particles every 1 s"),
              std::string::npos) << r.output;
    EXPECT_NE(r.output.find("or set check_overlap yes"), std::string::npos) << r.output;
  }
}
