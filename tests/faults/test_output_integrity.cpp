// Output integrity (issue 33, item 2): no name from a deck or an id writes outside
// --out, an empty --out is refused before anything is written, the rotation of periodic
// checkpoints never deletes a file a write_restart named, one run at a time holds a folder,
// and a new run into a used folder never mixes with the files of the run before.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {

using meltdem::testsupport::Result;

fs::path tempDir(const std::string& name) { return meltdem::testsupport::scratchDir("meltdem_output_integrity", name); }

Result program(const fs::path& cwd, const std::string& args) {
  return meltdem::testsupport::shell("cd " + cwd.string() + " && timeout 60 " + meltdem::testsupport::meltdemBinary() + " " + args);
}

std::string deck(const std::string& tail) { return meltdem::testsupport::packedBedDeck(20, tail); }

}  // namespace

// `--out ""` wrote deck.resolved into the current folder before it was refused.
TEST(OutputIntegrity, AnEmptyOutIsRefusedBeforeAnythingIsWritten) {
  const fs::path d = tempDir("empty");
  std::ofstream(d / "run.in") << deck("simulate time_steps 10\n");
  const Result r = program(d, "run run.in --quiet --out ''");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("--out is empty"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "deck.resolved"));
  EXPECT_FALSE(fs::exists(d / "meltdem.log"));
}

// Each of these wrote outside --out (into d/, beside the run's folder d/w/o).
TEST(OutputIntegrity, NamesThatClimbOutOfOutAreRefusedAtTheDeckLine) {
  const fs::path d = tempDir("climb");
  fs::create_directories(d / "w");
  std::ofstream(d / "w" / "floor.stl") << "solid f\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 0.02 0 0\n"
                                          "   vertex 0 0.02 0\n  endloop\n endfacet\nendsolid f\n";
  struct Case {
    const char* name;
    std::string tail, at, says;
  };
  const std::vector<Case> cases = {
      {"write_restart", "write_restart ../x.h5\n", "run.in:12:15", "climbs out of the output folder"},
      {"restart", "restart every_time 1e-4 file ../../cp_%s.h5 keep 2\n", "run.in:12:30", "climbs out of the output folder"},
      {"dumps", "output_settings folder ../../d\n", "run.in:12:24", "climbs out of the output folder"},
      {"mesh", "mesh id x/../../../escaped file floor.stl material m\n", "run.in:12:9", "holds a '/'"},
  };
  for (const Case& c : cases) {
    std::ofstream(d / "w" / "run.in") << deck(c.tail + "simulate time_steps 10\n");
    for (const char* how : {"check run.in", "run run.in --quiet --out o"}) {
      const Result r = program(d / "w", how);
      EXPECT_EQ(r.code, 1) << c.name << " " << how << "\n" << r.output;
      EXPECT_NE(r.output.find(c.at), std::string::npos) << c.name << "\n" << r.output;
      EXPECT_NE(r.output.find(c.says), std::string::npos) << c.name << "\n" << r.output;
    }
  }
  std::vector<std::string> outside;
  for (const auto& e : fs::recursive_directory_iterator(d))
    if (e.path().string().rfind((d / "w").string(), 0) != 0) outside.push_back(e.path().string());
  EXPECT_TRUE(outside.empty()) << outside.front();
}

// A write_restart named cp_20.h5, which the periodic checkpoints (keep 1) also wrote at
// step 20: the rotation deleted it at step 30.
TEST(OutputIntegrity, RotationKeepsTheFilesTheDeckNamed) {
  const fs::path d = tempDir("keep");
  std::ofstream(d / "run.in") << deck("restart every_time 1e-4 file cp_%s.h5 keep 1\nsimulate time_steps 20\n"
                                      "write_restart cp_20.h5\nsimulate time_steps 30\n");
  const Result r = program(d, "run run.in --quiet --out o");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "o" / "cp_20.h5"));
  EXPECT_TRUE(fs::exists(d / "o" / "cp_50.h5"));
}

// Two runs into one --out: both exited 0 and one run's outputs vanished under the other's.
// The second is now refused before it writes anything, naming the run that holds the
// folder; a run killed with SIGKILL leaves no lock behind (the kernel drops it), so the next
// run into its folder goes ahead.
TEST(OutputIntegrity, ASecondRunIntoABusyOutIsRefusedAndAKilledOneFreesIt) {
  const fs::path d = tempDir("busy");
  std::ofstream(d / "long.in") << deck("simulate time_steps 100000000\n");
  std::ofstream(d / "short.in") << deck("simulate time_steps 10\n");
  // (timeout ends it should the test stop before its kill.)
  const Result first = meltdem::testsupport::shell("cd " + d.string() + " && (timeout 120 " + meltdem::testsupport::meltdemBinary() +
                                                   " run long.in --quiet --out o > long.log 2>&1 &)");
  ASSERT_EQ(first.code, 0) << first.output;
  // The first run holds the folder once its transcript exists.
  for (int k = 0; k < 600 && !fs::exists(d / "o" / "meltdem.log"); ++k) ::usleep(50000);
  ASSERT_TRUE(fs::exists(d / "o" / "meltdem.log"));
  const std::string resolved = [&] {
    std::ifstream f(d / "o" / "deck.resolved");
    return std::string(std::istreambuf_iterator<char>(f), {});
  }();
  std::string word, pid;  // the lock file says "pid N on HOST, started ..."
  std::ifstream(d / "o" / ".meltdem.lock") >> word >> pid;
  ASSERT_EQ(word, "pid");
  const Result second = program(d, "run short.in --quiet --out o");
  EXPECT_EQ(second.code, 2) << second.output;  // as an --out that cannot be written
  EXPECT_NE(second.output.find("the output folder 'o' is in use"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("pid " + pid), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("give this one another --out"), std::string::npos) << second.output;
  const std::string after = [&] {
    std::ifstream f(d / "o" / "deck.resolved");
    return std::string(std::istreambuf_iterator<char>(f), {});
  }();
  EXPECT_EQ(after, resolved) << "the refused run wrote its deck over the running one's";
  EXPECT_FALSE(fs::exists(d / "o" / "summary.json"));
  ASSERT_EQ(meltdem::testsupport::shell("kill -KILL " + pid + " && sleep 0.5").code, 0);
  const Result third = program(d, "run short.in --quiet --out o");
  EXPECT_EQ(third.code, 0) << third.output;
  EXPECT_TRUE(fs::exists(d / "o" / "summary.json"));
}

namespace {
// The files under `dir`, relative, sorted; .meltdem.* left out.
std::vector<std::string> filesUnder(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string().rfind(".meltdem.", 0) != 0) out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}
const char* kOutputs = "write_to_terminal_timestep 1e-4\nrestart every_time 2e-4 file cp_%s.h5 keep 10\n"
                       "output_settings folder dumps particle_properties {radius}\n";
}  // namespace

// A shorter run into the folder of a longer one left the old run's cp_40, cp_60 and its
// dumps of steps 40-60 beside its own, unflagged. The new run removes what the old run
// listed in .meltdem.files, and only that: a file of the user's stays.
TEST(OutputIntegrity, ANewRunIntoAUsedOutRemovesTheEarlierRunsFiles) {
  const fs::path d = tempDir("used");
  std::ofstream(d / "long.in") << deck(std::string(kOutputs) + "simulate time_steps 60\n");
  std::ofstream(d / "short.in") << deck(std::string(kOutputs) + "simulate time_steps 30\n");
  ASSERT_EQ(program(d, "run short.in --quiet --out fresh").code, 0);
  ASSERT_EQ(program(d, "run long.in --quiet --out o").code, 0);
  ASSERT_TRUE(fs::exists(d / "o" / "cp_60.h5"));
  std::ofstream(d / "o" / "notes.txt") << "mine\n";
  const Result r = program(d, "run short.in --out o");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("removed the"), std::string::npos) << r.output;
  std::vector<std::string> expected = filesUnder(d / "fresh");
  expected.push_back("notes.txt");
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(filesUnder(d / "o"), expected);
  EXPECT_EQ(std::ifstream(d / "o" / "dumps" / "particles.xdmf").good(), true);
  std::ifstream x(d / "o" / "dumps" / "particles.xdmf");
  const std::string index((std::istreambuf_iterator<char>(x)), {});
  EXPECT_EQ(index.find("step_40"), std::string::npos) << index;
}

// The README's way, twice: the same deck into the same --out leaves the same files, and a
// new run that reads a checkpoint of the earlier run in that folder still finds it.
TEST(OutputIntegrity, TheSameRunTwiceAndARunThatReadsTheEarlierCheckpoint) {
  const fs::path d = tempDir("twice");
  std::ofstream(d / "run.in") << deck(std::string(kOutputs) + "simulate time_steps 30\n");
  ASSERT_EQ(program(d, "run run.in --quiet --out o").code, 0);
  const std::vector<std::string> first = filesUnder(d / "o");
  ASSERT_EQ(program(d, "run run.in --quiet --out o").code, 0);
  EXPECT_EQ(filesUnder(d / "o"), first);
  std::string again = deck("simulate time_steps 0\n");
  again = again.substr(0, again.find("particle_template")) + "read_restart o/cp_20.h5\nsimulation_timestep 1e-5\nsimulate time_steps 10\n";
  std::ofstream(d / "again.in") << again;
  const Result r = program(d, "run again.in --quiet --out o");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "o" / "cp_20.h5"));
}

// A folder an earlier run wrote without a list (a meltdem before .meltdem.files, or the
// list removed): the new run removed nothing and its files mixed with the old run's
// (cp_40, cp_60 and dumps 40-60 beside a 30-step run's). It is refused before anything is
// written, with the remedy; once emptied, the run goes ahead.
TEST(OutputIntegrity, ANewRunIntoAFolderAnEarlierRunLeftUnlistedIsRefused) {
  const fs::path d = tempDir("unlisted");
  std::ofstream(d / "long.in") << deck(std::string(kOutputs) + "simulate time_steps 60\n");
  std::ofstream(d / "short.in") << deck(std::string(kOutputs) + "simulate time_steps 30\n");
  ASSERT_EQ(program(d, "run long.in --quiet --out o").code, 0);
  fs::remove(d / "o" / ".meltdem.files");
  const std::vector<std::string> before = filesUnder(d / "o");
  Result r = program(d, "run short.in --quiet --out o");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("the output folder 'o' holds the outputs of an earlier run (deck.resolved) but no .meltdem.files"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("remove the folder (rm -r 'o'), or give this run another --out"), std::string::npos) << r.output;
  EXPECT_EQ(filesUnder(d / "o"), before);
  // The user's own files alone in a folder are no earlier run.
  fs::remove_all(d / "o");
  fs::create_directories(d / "o");
  std::ofstream(d / "o" / "notes.txt") << "mine\n";
  r = program(d, "run short.in --quiet --out o");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "o" / "cp_20.h5"));
}

// Dumps and checkpoints named by an absolute folder outside --out are on no list: a new run
// wrote its own beside an earlier run's there (dumps 40-60 of a 60-step run beside those
// of a 30-step one). Refused at the line that names the folder; a resume continues them.
TEST(OutputIntegrity, AnEarlierRunsFilesInAFolderOutsideOutAreRefused) {
  const fs::path d = tempDir("outside");
  const std::string dumps = "write_to_terminal_timestep 1e-4\noutput_settings folder " + (d / "dumps").string() + "\n";
  const std::string cps = "restart every_time 2e-4 file " + (d / "cps" / "cp_%s.h5").string() + " keep 10\n";
  std::ofstream(d / "dumps.in") << deck(dumps + "simulate time_steps 60\n");
  std::ofstream(d / "cps.in") << deck(cps + "simulate time_steps 60\n");
  ASSERT_EQ(program(d, "run dumps.in --quiet --out o1").code, 0);
  ASSERT_EQ(program(d, "run cps.in --quiet --out o2").code, 0);
  Result r = program(d, "run dumps.in --quiet --out o3");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("dumps.in:13:1: error: the folder '" + (d / "dumps").string() +
                          "', outside --out, already holds particle dumps of an earlier run (particles_"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("remove them (" + (d / "dumps").string() + "/particles_*.h5)"), std::string::npos) << r.output;
  r = program(d, "run cps.in --quiet --out o4");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("cps.in:12:1: error: the folder '" + (d / "cps").string() + "', outside --out, already holds checkpoints"),
            std::string::npos) << r.output;
  const Result resumed = program(d, "resume " + (d / "cps" / "cp_40.h5").string() + " --quiet --out o2");
  EXPECT_EQ(resumed.code, 0) << resumed.output;
}

// The README's first command (inputs/scrap_charge.in, on 2 ranks), run twice into one --out
// at a tenth of the scrap and 0.06 s (two pulses): the second run leaves the same files, each written
// by it (none kept from the first), a log with one header and no gap, and a dump index
// naming exactly the dumps in the folder.
TEST(OutputIntegrity, TheReadmeCommandTwiceIntoOneOut) {
  const fs::path d = tempDir("readme");
  // mpirun from this (MPI singleton) process: without its OMPI/PMIX variables.
  const std::string cmd = "env $(env | grep -E '^(OMPI|PMIX|OPAL|ORTE)_' | grep -v ALLOW_RUN_AS_ROOT | cut -d= -f1 | sed 's/^/-u /') "
                          "timeout 300 mpirun --allow-run-as-root --oversubscribe -np 2 " + meltdem::testsupport::meltdemBinary() + " run " +
                          std::string(MELTDEM_SOURCE_DIR) + "/inputs/scrap_charge.in --out out/scrap --quiet --var scale=0.1 "
                          "--var t_end=0.06 --var log_dt=0.01";
  ASSERT_EQ(meltdem::testsupport::shell("cd " + d.string() + " && " + cmd).code, 0);
  const fs::path o = d / "out" / "scrap";
  const std::vector<std::string> first = filesUnder(o);
  fs::file_time_type newest = fs::file_time_type::min();
  for (const std::string& f : first) newest = std::max(newest, fs::last_write_time(o / f));
  const Result r = meltdem::testsupport::shell("cd " + d.string() + " && " + cmd);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(filesUnder(o), first);
  for (const std::string& f : filesUnder(o)) EXPECT_GT(fs::last_write_time(o / f), newest) << f << " is the first run's";
  std::ifstream csv(o / "thermo.csv");
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0].rfind("time,", 0), 0u) << rows[0];
  // Rows every 0.01 s, 0 to 0.06, and nothing else (no second header, no resume mark): each at
  // the first step of the deck's 6e-5 s at or after its time.
  ASSERT_EQ(rows.size(), 8u) << rows.size();
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double t = std::stod(rows[k]), due = 0.01 * static_cast<double>(k - 1);
    EXPECT_TRUE(t > due - 1e-9 && t < due + 6e-5) << rows[k];
  }
  std::ifstream x(o / "dumps" / "particles.xdmf");
  const std::string index((std::istreambuf_iterator<char>(x)), {});
  int dumps = 0;
  for (const std::string& f : filesUnder(o / "dumps"))
    if (f.rfind("particles_", 0) == 0 && f.size() > 3 && f.substr(f.size() - 3) == ".h5") {
      ++dumps;
      EXPECT_NE(index.find(f), std::string::npos) << f << " is not in the index";
    }
  // The deck's every_time 0.5: the dumps at 0 and at the end.
  EXPECT_EQ(dumps, 2) << index;
}
