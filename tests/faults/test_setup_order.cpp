// Set-up order (issue 33): what a deck line sets takes effect whatever lines come after it,
// and from where the deck says: a rate insertion avoids a mesh declared after it, and a log
// or dump interval changed between simulate lines counts from the start of the next simulate.
#include <gtest/gtest.h>

#include <algorithm>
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

// The steps of the particles_STEP.h5 dumps in `folder`, in order.
std::vector<long> dumpSteps(const fs::path& folder) {
  std::vector<long> out;
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("particles_", 0) == 0 && n.size() > 13 && n.substr(n.size() - 3) == ".h5")
      out.push_back(std::stol(n.substr(10, n.size() - 13)));
  }
  std::sort(out.begin(), out.end());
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

// The dumps follow the log's interval when output_settings gives none: after the interval
// went from 1e-4 s (10 steps) to 5e-5 s (5 steps) at step 30, the first dump of the second
// simulate came at step 40, the old interval's next one, instead of 35. An output_settings
// with its own every_time, given again between the simulates, counts from there too.
TEST(SetupOrder, ADumpIntervalChangedBetweenSimulatesCountsFromTheNextStart) {
  const fs::path d = tempDir("dump");
  std::ofstream(d / "default.in") << meltdem::testsupport::packedBedDeck(
      10, "write_to_terminal_timestep 1e-4\noutput_settings folder dumps\nsimulate time_steps 30\n"
          "write_to_terminal_timestep 5e-5\nsimulate time_steps 20\n");
  Result r = program(d, "run default.in --quiet --out o1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(dumpSteps(d / "o1" / "dumps"), (std::vector<long>{0, 10, 20, 30, 35, 40, 45, 50}));
  std::ofstream(d / "own.in") << meltdem::testsupport::packedBedDeck(
      10, "output_settings folder dumps every_time 1e-4\nsimulate time_steps 30\n"
          "output_settings folder dumps every_time 5e-5\nsimulate time_steps 20\n");
  r = program(d, "run own.in --quiet --out o2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(dumpSteps(d / "o2" / "dumps"), (std::vector<long>{0, 10, 20, 30, 35, 40, 45, 50}));
}
