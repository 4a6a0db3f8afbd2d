// Set-up order (issue 33): what a deck line sets takes effect whatever lines come after it,
// and from where the deck says: a rate insertion avoids a mesh declared after it, and a log
// interval changed between simulate lines counts from the start of the next simulate.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {

using meltdem::testsupport::Result;

fs::path tempDir(const std::string& name) { return meltdem::testsupport::scratchDir("meltdem_setup_order", name); }

Result program(const fs::path& cwd, const std::string& args) {
  return meltdem::testsupport::shell("cd " + cwd.string() + " && timeout 120 " + meltdem::testsupport::meltdemBinary() + " " + args);
}

// The packed bed of tests/support with its insertion line (line 9) replaced by `lines`.
std::string withLine9(const std::string& lines, const std::string& tail) {
  std::string d = meltdem::testsupport::packedBedDeck(10, tail);
  const auto at = d.find("insertion");
  d.replace(at, d.find('\n', at) - at, lines);
  return d;
}

// The `step` column of a thermo CSV.
std::vector<long> steps(const fs::path& csv) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  std::stringstream header(line);
  std::string name;
  int col = 0;
  while (std::getline(header, name, ',') && name != "step") ++col;
  std::vector<long> out;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream row(line);
    std::string v;
    for (int k = 0; k <= col; ++k) std::getline(row, v, ',');
    out.push_back(std::stol(v));
  }
  return out;
}

}  // namespace

// A pulse placed 100 beads (of 300 in three pulses) through the floor mesh of the next line (the insertion copied
// the walls there were when its line ran); the overlap stopped the run at step 1, advising
// a smaller time step.
TEST(SetupOrder, ARateInsertionAvoidsAMeshDeclaredAfterIt) {
  const fs::path d = tempDir("mesh");
  std::ofstream(d / "floor.stl") << "solid f\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0.01\n   vertex 0.04 0 0.01\n"
                                    "   vertex 0 0.04 0.01\n  endloop\n endfacet\nendsolid f\n";
  std::ofstream(d / "run.in") << withLine9(
      "insertion mode rate_in_region id I region fill particle_distribution d particle_rate 1e6 insert_every_time 1e-4\n"
      "mesh id base file floor.stl material m",
      "simulate time_steps 20\n");
  const Result r = program(d, "run run.in --quiet --out o");
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream s(d / "o" / "summary.json");
  const std::string summary((std::istreambuf_iterator<char>(s)), {});
  EXPECT_NE(summary.find("\"particles\": 300"), std::string::npos) << summary;
}

// The rows of the second simulate (5e-5 s = 5 steps) began at step 40, the old interval's
// next line, instead of 35.
TEST(SetupOrder, ALogIntervalChangedBetweenSimulatesCountsFromTheNextStart) {
  const fs::path d = tempDir("log");
  std::ofstream(d / "run.in") << meltdem::testsupport::packedBedDeck(
      10, "write_to_terminal_timestep 1e-4\nsimulate time_steps 30\nwrite_to_terminal_timestep 5e-5\nsimulate time_steps 20\n");
  const Result r = program(d, "run run.in --quiet --out o");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(steps(d / "o" / "thermo.csv"), (std::vector<long>{0, 10, 20, 30, 35, 40, 45, 50}));
}
