// Output integrity on resume (issue 33, item 2): a resume into the run's own --out keeps
// every earlier row of every thermo CSV and every earlier dump in particles.xdmf, also when
// the columns changed mid-deck or the disk fills while the log is cut back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {

using meltdem::testsupport::Result;

fs::path tempDir(const std::string& name) { return meltdem::testsupport::scratchDir("meltdem_resume_outputs", name); }

Result program(const fs::path& cwd, const std::string& args) {
  return meltdem::testsupport::shell("cd " + cwd.string() + " && timeout 120 " + meltdem::testsupport::meltdemBinary() + " " + args);
}

std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The lines of a CSV that are not comments.
std::vector<std::string> rows(const fs::path& csv) {
  std::vector<std::string> out;
  std::stringstream ss(readText(csv));
  std::string line;
  while (std::getline(ss, line))
    if (line.empty() || line[0] != '#') out.push_back(line);
  return out;
}

// Columns that do not depend on the wall clock, so a resumed log equals the straight one.
const char* kColumnsA = "status_style {time,step,particles,ke}\n";
const char* kColumnsB = "status_style {step,time,particles,max_overlap_ratio}\n";

}  // namespace

// The checkpoint at step 50 is in the second set of columns (thermo_30.csv): the resume
// opened thermo.csv with those columns and truncated the first 30 steps' rows.
TEST(ResumeOutputs, AColumnChangeMidDeckKeepsEveryEarlierRow) {
  const fs::path d = tempDir("columns");
  std::ofstream(d / "run.in") << meltdem::testsupport::packedBedDeck(
      20, std::string("write_to_terminal_timestep 1e-4\n") + kColumnsA + "simulate time_steps 30\n" + kColumnsB +
              "restart every_time 2e-4 file cp_%s.h5 keep 10\nsimulate time_steps 40\n");
  const Result straight = program(d, "run run.in --quiet --out o");
  ASSERT_EQ(straight.code, 0) << straight.output;
  ASSERT_TRUE(fs::exists(d / "o" / "thermo_30.csv"));
  const std::vector<std::string> first = rows(d / "o" / "thermo.csv"), second = rows(d / "o" / "thermo_30.csv");
  ASSERT_EQ(first.size(), 5u);  // header, steps 0, 10, 20, 30
  const Result resumed = program(d, "resume o/cp_50.h5 --quiet --out o");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_EQ(rows(d / "o" / "thermo.csv"), first);
  EXPECT_EQ(rows(d / "o" / "thermo_30.csv"), second);
  EXPECT_NE(readText(d / "o" / "thermo_30.csv").find("# resumed from o/cp_50.h5 at step 50"), std::string::npos)
      << readText(d / "o" / "thermo_30.csv");
}

// A checkpoint written in the first columns, resumed after the change: the first CSV keeps
// its rows up to the checkpoint, the change opens thermo_30.csv as the straight run did.
TEST(ResumeOutputs, AResumeBeforeTheColumnChangeContinuesBothFiles) {
  const fs::path d = tempDir("before");
  std::ofstream(d / "run.in") << meltdem::testsupport::packedBedDeck(
      20, std::string("write_to_terminal_timestep 1e-4\nrestart every_time 2e-4 file cp_%s.h5 keep 10\n") + kColumnsA +
              "simulate time_steps 30\n" + kColumnsB + "simulate time_steps 40\n");
  ASSERT_EQ(program(d, "run run.in --quiet --out o").code, 0);
  const std::vector<std::string> first = rows(d / "o" / "thermo.csv"), second = rows(d / "o" / "thermo_30.csv");
  const Result resumed = program(d, "resume o/cp_20.h5 --quiet --out o");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_EQ(rows(d / "o" / "thermo.csv"), first);
  EXPECT_EQ(rows(d / "o" / "thermo_30.csv"), second);
}

// Writing the cut-back log aside failed on a full disk, and the resume then truncated
// thermo.csv to its header. It must stop with the file named and leave the log as it was.
// The full disk is a small tmpfs (mounting one needs root; elsewhere the test is skipped).
TEST(ResumeOutputs, AFullDiskWhileCuttingTheLogBackLeavesItWhole) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  const fs::path d = tempDir("full");
  std::ofstream(d / "run.in") << meltdem::testsupport::packedBedDeck(
      20, "write_to_terminal_timestep 1e-5\nrestart every_time 1e-3 file cp_%s.h5 keep 10\n"
          "status_style {time,step,particles,ke,mech_energy,mech_energy_drift,momentum_drift,max_overlap_ratio,"
          "dt_rayleigh_fraction,dt_hertz_fraction,wall_s,steps_per_s}\nsimulate time_steps 400\n");
  ASSERT_EQ(program(d, "run run.in --quiet --out o").code, 0);
  const std::string before = readText(d / "o" / "thermo.csv");
  ASSERT_GT(before.size(), 60000u);
  fs::create_directories(d / "disk");
  struct Mount {
    fs::path at;
    ~Mount() { meltdem::testsupport::shell("umount " + at.string()); }
  } disk{d / "disk"};
  // The run's folder on a disk with 12 KiB left: the lock, the deck and the transcript fit,
  // the cut-back log (the first 100 steps' rows, > 20 KB) does not.
  const Result filled = meltdem::testsupport::shell(
      "mount -t tmpfs -o size=1m tmpfs " + disk.at.string() + " && cp -r " + (d / "o").string() + " " + disk.at.string() +
      " && rm " + (disk.at / "o" / "cp_*00.h5").string() + " && cp " + (d / "o" / "cp_100.h5").string() + " " + d.string() +
      " && (dd if=/dev/zero of=" + (disk.at / "filler").string() + " bs=4k 2>/dev/null; truncate -s -12K " +
      (disk.at / "filler").string() + ")");
  ASSERT_EQ(filled.code, 0) << filled.output;
  const Result r = program(d, "resume cp_100.h5 --quiet --out disk/o");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("thermo.csv"), std::string::npos) << r.output;
  const std::string after = readText(disk.at / "o" / "thermo.csv");
  EXPECT_TRUE(after == before) << "thermo.csv holds " << after.size() << " bytes, " << before.size() << " before the resume";
  EXPECT_FALSE(fs::exists(disk.at / "o" / "thermo.csv.resume_tmp"));
}

// The resume rewrote particles.xdmf and mesh_base.xdmf with its own dumps only: ParaView
// lost the steps before the checkpoint.
TEST(ResumeOutputs, EarlierDumpsStayInTheIndex) {
  const fs::path d = tempDir("xdmf");
  std::ofstream(d / "floor.stl") << "solid f\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 0.04 0 0\n"
                                    "   vertex 0 0.04 0\n  endloop\n endfacet\nendsolid f\n";
  std::string deck = meltdem::testsupport::packedBedDeck(
      20, "write_to_terminal_timestep 1e-4\nrestart every_time 2e-4 file cp_%s.h5 keep 10\n"
          "output_settings folder dumps particle_properties {radius,v}\nsimulate time_steps 30\n"
          "output_settings folder dumps particle_properties {radius}\nsimulate time_steps 40\n");
  const auto wall = deck.find("primitive_wall");
  deck.insert(wall, "mesh id base file floor.stl material m\n");
  std::ofstream(d / "run.in") << deck;
  const Result run = program(d, "run run.in --quiet --out o");
  ASSERT_EQ(run.code, 0) << run.output;
  const std::string straight = readText(d / "o" / "dumps" / "particles.xdmf");
  const std::string mesh = readText(d / "o" / "dumps" / "mesh_base.xdmf");
  ASSERT_NE(straight.find("step_70"), std::string::npos) << straight;
  ASSERT_NE(mesh.find("70"), std::string::npos) << mesh;
  for (const char* cp : {"cp_40.h5", "cp_20.h5"}) {
    const Result resumed = program(d, std::string("resume o/") + cp + " --quiet --out o");
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    EXPECT_EQ(readText(d / "o" / "dumps" / "particles.xdmf"), straight) << cp;
    EXPECT_EQ(readText(d / "o" / "dumps" / "mesh_base.xdmf"), mesh) << cp;
  }
}
