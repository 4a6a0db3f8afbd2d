// Restart identity (issue 33, item 1): a resume continues the run it names, with the files
// that run read, from any folder and through any number of resumes; its command-line stop
// is a stop, not the deck's end; and it continues the uninterrupted run exactly, beads on
// their way out of the domain and the log's mesh loads included.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {

using meltdem::testsupport::Result;
using meltdem::testsupport::shell;

// meltdem ARGS in folder `cwd` (a fresh shell: the relative paths are the user's).
Result launchIn(const fs::path& cwd, const std::string& args, int ranks = 1) {
  const std::string mpi = ranks > 1 ? "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " " : "";
  const std::string clean =
      "env $(env | grep -E '^(OMPI|PMIX|OPAL|ORTE)_' | grep -v ALLOW_RUN_AS_ROOT | cut -d= -f1 | sed 's/^/-u /') ";
  return shell("cd " + cwd.string() + " && " + clean + "timeout 120 " + mpi + meltdem::testsupport::meltdemBinary() + " " + args);
}

fs::path tempDir(const std::string& name) { return meltdem::testsupport::scratchDir("meltdem_restart_identity", name); }

std::string readText(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string summaryValue(const fs::path& out, const std::string& key) {
  const std::string s = readText(out / "summary.json");
  const auto at = s.find("\"" + key + "\": ");
  if (at == std::string::npos) return {};
  const auto from = at + key.size() + 4;
  return s.substr(from, s.find_first_of(",\n}", from) - from);
}

// A square floor of two facets over the 2 cm x 2 cm box, at height z.
std::string floorStl(double z) {
  std::ostringstream s;
  auto v = [&](double x, double y) { s << "   vertex " << x << " " << y << " " << z << "\n"; };
  s << "solid floor\n";
  for (int t = 0; t < 2; ++t) {
    s << " facet normal 0 0 1\n  outer loop\n";
    v(0, 0);
    if (t == 0) v(0.02, 0), v(0.02, 0.02);
    else v(0.02, 0.02), v(0, 0.02);
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid floor\n";
  return s.str();
}

// The packed bed of tests/support on the floor mesh `floor.stl` (a relative name) instead
// of its plane, packed in its lowest 3 mm so it lands at once.
std::string meshDeck(int n, const std::string& tail) {
  std::string d = meltdem::testsupport::packedBedDeck(n, tail);
  const auto at = d.find("primitive_wall");
  d.replace(at, d.find('\n', at) - at, "mesh id floor file floor.stl material m");
  d.replace(d.find("high (0.02,0.02,0.03)\ninsertion"), 21, "high (0.02,0.02,0.003)");
  return d;
}

// The values of `column` in a thermo.csv, by step.
std::vector<std::pair<long, std::string>> column(const fs::path& csv, const std::string& name) {
  std::vector<std::pair<long, std::string>> out;
  std::stringstream ss(readText(csv));
  std::string line;
  int index = -1;
  while (std::getline(ss, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (index < 0) {
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == name) index = static_cast<int>(k);
      if (index < 0) return out;
      continue;
    }
    out.emplace_back(std::stol(cells[1]), cells[static_cast<std::size_t>(index)]);
  }
  return out;
}

}  // namespace

// `meltdem run run.in --out o` (a bare name, the README's way), then resumes from other
// folders, each of a checkpoint the previous resume wrote: every generation finds floor.stl
// beside the deck (not the decoy of the same name in o/) and the end is the straight run's.
TEST(RestartIdentity, BareDeckNameResumesWithItsMeshThroughGenerations) {
  const fs::path d = tempDir("generations");
  std::ofstream(d / "floor.stl") << floorStl(0);
  std::ofstream(d / "run.in") << meshDeck(60, "write_to_terminal_timestep 1e-3\n"
                                              "status_style {time,step,particles,id_floor.force_z}\n"
                                              "restart every_time 1e-3 file cp_%s.h5 keep 20\n"
                                              "simulate time_steps 800\n");
  ASSERT_EQ(launchIn(d, "run run.in --quiet --out o").code, 0);
  const std::string straight = summaryValue(d / "o", "checksum");
  ASSERT_FALSE(straight.empty());
  fs::create_directories(d / "elsewhere");
  std::ofstream(d / "o" / "floor.stl") << floorStl(0.01);  // a decoy where the checkpoint lies
  const Result first = launchIn(d / "elsewhere", "resume ../o/cp_400.h5 --steps 150 --quiet --out g1");
  ASSERT_EQ(first.code, 0) << first.output;
  ASSERT_TRUE(fs::exists(d / "elsewhere" / "g1" / "cp_500.h5"));
  const Result second = launchIn("/", "resume " + (d / "elsewhere" / "g1" / "cp_500.h5").string() + " --quiet --out " +
                                          (d / "g2").string(), 2);
  ASSERT_EQ(second.code, 0) << second.output;
  EXPECT_EQ(summaryValue(d / "g2", "checksum"), straight) << second.output;
  EXPECT_EQ(summaryValue(d / "g2", "step"), "800");

  // The first log row of a resume carries the mesh's load at the checkpoint's step, as the
  // straight run's row there does (not 0: the resume takes no force evaluation first).
  const auto straightRows = column(d / "o" / "thermo.csv", "id_floor.force_z");
  const auto resumedRows = column(d / "g2" / "thermo.csv", "id_floor.force_z");
  ASSERT_FALSE(resumedRows.empty());
  EXPECT_EQ(resumedRows.front().first, 500);
  std::string atCheckpoint;
  for (const auto& [step, v] : straightRows)
    if (step == 500) atCheckpoint = v;
  EXPECT_NE(std::stod(resumedRows.front().second), 0.0);
  EXPECT_EQ(resumedRows.front().second, atCheckpoint);
}

// A file the run read (the deck, an include, the STL, a particle CSV) edited before the
// resume: refused with exit 1, naming the file, unless --allow-changed-files. A file that is
// gone and not needed (the deck) is no reason to refuse.
TEST(RestartIdentity, AChangedInputFileIsRefusedUnlessAllowed) {
  const fs::path d = tempDir("changed");
  std::ofstream(d / "floor.stl") << floorStl(0);
  std::ofstream(d / "gravity.in") << "enable_gravity\n";
  std::ofstream(d / "beads.csv") << "x,y,z\n0.005,0.005,0.005\n0.015,0.015,0.005\n";
  std::string text = meshDeck(1, "write_restart half.h5\nsimulate time_steps 20\n");
  text.replace(text.find("enable_gravity"), 14, "include gravity.in");
  text.replace(text.find("insertion"), text.find('\n', text.find("insertion")) - text.find("insertion"),
               "read_particles file beads.csv template b");
  text.replace(text.find("write_restart"), 0, "simulate time_steps 20\n");
  std::ofstream(d / "run.in") << text;
  ASSERT_EQ(launchIn(d, "run run.in --quiet --out o").code, 0);
  const std::string cp = (d / "o" / "half.h5").string();
  for (const char* name : {"floor.stl", "gravity.in", "beads.csv", "run.in"}) {
    const std::string before = readText(d / name);
    std::ofstream(d / name, std::ios::app) << "\n";
    const Result r = launchIn(d, "resume " + cp + " --quiet --out r");
    EXPECT_EQ(r.code, 1) << name << "\n" << r.output;
    EXPECT_NE(r.output.find((d / name).string() + ", which has changed"), std::string::npos) << name << "\n" << r.output;
    EXPECT_NE(r.output.find("--allow-changed-files"), std::string::npos) << r.output;
    std::ofstream(d / name) << before;
  }
  std::ofstream(d / "floor.stl", std::ios::app) << "\n";
  const Result allowed = launchIn(d, "resume " + cp + " --allow-changed-files --quiet --out a");
  EXPECT_EQ(allowed.code, 0) << allowed.output;
  fs::remove(d / "floor.stl");
  std::ofstream(d / "floor.stl") << floorStl(0);
  fs::remove(d / "run.in");
  const Result gone = launchIn(d, "resume " + cp + " --quiet --out g");
  EXPECT_EQ(gone.code, 0) << gone.output;
}

// A checkpoint written during `resume --steps N` continues the deck, not the stop: resumed,
// it runs to the deck's step 500. Counts and times that cannot be run are refused by name.
TEST(RestartIdentity, TheCommandLineStopNeverBecomesTheDecksEnd) {
  const fs::path d = tempDir("stop");
  std::ofstream(d / "run.in") << meltdem::testsupport::packedBedDeck(
      30, "restart every_time 1e-3 file cp_%s.h5 keep 20\nsimulate time_steps 500\n");
  ASSERT_EQ(launchIn(d, "run run.in --quiet --out o").code, 0);
  const std::string straight = summaryValue(d / "o", "checksum");
  const Result part = launchIn(d, "resume o/cp_100.h5 --steps 250 --quiet --out p");
  ASSERT_EQ(part.code, 0) << part.output;
  EXPECT_EQ(summaryValue(d / "p", "step"), "350");
  const Result rest = launchIn(d, "resume p/cp_300.h5 --quiet --out q");
  ASSERT_EQ(rest.code, 0) << rest.output;
  EXPECT_EQ(summaryValue(d / "q", "step"), "500") << rest.output;
  EXPECT_EQ(summaryValue(d / "q", "checksum"), straight);
  // Past the deck's end: a checkpoint of those steps resumes as done (no steps left).
  ASSERT_EQ(launchIn(d, "resume o/cp_400.h5 --steps 250 --quiet --out x").code, 0);
  const Result after = launchIn(d, "resume x/cp_600.h5 --quiet --out y");
  EXPECT_EQ(after.code, 0) << after.output;
  EXPECT_EQ(summaryValue(d / "y", "step"), "600") << after.output;

  struct Case {
    std::string args, says;
  };
  const std::vector<Case> refused = {
      {"--steps 0", "--steps 0 is not"},
      {"--steps -5", "--steps -5 is not"},
      {"--steps 9223372036854775807", "is not a number of steps"},
      {"--until-time inf", "--until-time is not a finite time"},
      {"--until-time nan", "--until-time is not a finite time"},
      {"--until-time 1e30", "a resume runs 1 to 1e12 steps"},
      {"--until-time 1e16", "a resume runs 1 to 1e12 steps"},
      {"--until-time 0.001", "a resume runs 1 to 1e12 steps"},  // the checkpoint's own time
  };
  for (const Case& c : refused) {
    const Result r = launchIn(d, "resume o/cp_100.h5 " + c.args + " --quiet --out z");
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
  }
}

// Beads fall out through the open bottom of the box. A checkpoint holds some already past
// the boundary (the next rebuild removes them): a resume keeps them until then, so it
// counts every lost bead and ends in the straight run's bits, on 1 and 2 ranks.
TEST(RestartIdentity, OutflowContinuesExactlyAcrossAResume) {
  const fs::path d = tempDir("outflow");
  std::string text = meltdem::testsupport::packedBedDeck(
      150, "restart every_time 1e-2 file cp_%s.h5 keep 20\nsimulate time_steps 6000\n");
  text.erase(text.find("primitive_wall"), text.find('\n', text.find("primitive_wall")) + 1 - text.find("primitive_wall"));
  std::ofstream(d / "run.in") << text;
  ASSERT_EQ(launchIn(d, "run run.in --quiet --out o").code, 0);
  const std::string lost = summaryValue(d / "o", "lost_particles"), sum = summaryValue(d / "o", "checksum");
  ASSERT_NE(lost, "0");
  for (int k = 1; k <= 5; ++k) {
    const int ranks = k % 2 ? 1 : 2;
    const std::string cp = "o/cp_" + std::to_string(1000 * k) + ".h5";
    const fs::path out = d / ("r" + std::to_string(k));
    const Result r = launchIn(d, "resume " + cp + " --quiet --out " + out.string(), ranks);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(summaryValue(out, "lost_particles"), lost) << cp << " on " << ranks << " rank(s)";
    EXPECT_EQ(summaryValue(out, "checksum"), sum) << cp << " on " << ranks << " rank(s)";
  }
}
