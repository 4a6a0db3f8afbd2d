// Values (issue 33): a value a deck or its files give is refused at its file:line:column
// with the limit and a remedy when it is beyond any physical run or would overflow what the
// program derives from it, not met later as a wrapped id or a non-finite book.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/program.hpp"

namespace fs = std::filesystem;

namespace {

using meltdem::testsupport::Result;

fs::path tempDir(const std::string& name) { return meltdem::testsupport::scratchDir("meltdem_input_values", name); }

Result check(const fs::path& deck) { return meltdem::testsupport::shell("timeout 60 " + meltdem::testsupport::meltdemBinary() + " check " + deck.string()); }

// The packed bed of tests/support with its insertion line (line 9) replaced by `lines`.
std::string withLine9(const std::string& lines) {
  std::string d = meltdem::testsupport::packedBedDeck(10, "simulate time_steps 10\n");
  const auto at = d.find("insertion");
  d.replace(at, d.find('\n', at) - at, lines);
  return d;
}

}  // namespace

// The next id after 2^63-1 was INT64_MIN, the contact history's deleted marker.
TEST(InputValues, ACsvIdBeyondWhatLaterIdsCanFollowIsRefusedAtItsCell) {
  const fs::path d = tempDir("id");
  std::ofstream(d / "beads.csv") << "id,x,y,z\n1,0.005,0.005,0.005\n9223372036854775807,0.015,0.015,0.005\n";
  std::ofstream(d / "run.in") << withLine9("read_particles file beads.csv template b\ncreate_particle template b position (0.01,0.01,0.01)");
  const Result r = check(d / "run.in");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("beads.csv:3:1: error: particle id 9223372036854775807 is above the largest id a file may give, 2^62"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("leave the id column out"), std::string::npos) << r.output;
  // 2^62 itself is given, and the particle created after it is numbered 2^62 + 1.
  std::ofstream(d / "beads.csv") << "id,x,y,z\n1,0.005,0.005,0.005\n4611686018427387904,0.015,0.015,0.005\n";
  const Result ok = check(d / "run.in");
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ok.output.find("3 particles at the end of set-up"), std::string::npos) << ok.output;
}

// initial_liquid_mass 1e300 ran with the mass and energy errors null (inf / inf); the same
// for temperatures that make T^4 overflow.
TEST(InputValues, AbsurdPhysicalInputsAreRefusedAtTheirLineWithTheLimit) {
  const fs::path d = tempDir("physical");
  const std::string heat = "enable_heat_transfer initial_particle_temperature 300\n";
  struct Case {
    const char* name;
    std::string lines, at, says;
  };
  const std::vector<Case> cases = {
      {"liquid mass", heat + "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 10 initial_liquid_mass 1e300",
       "run.in:10:92", "'initial_liquid_mass' must be in [0, 1e+27] kg, got '1e300'"},
      {"fluid temperature", heat + "enable_cfd_coupling fluid_temperature 1e300 heat_transfer_coefficient 10", "run.in:10:39",
       "'fluid_temperature' must be in (0, 1000000000] K, got '1e300'"},
  };
  for (const Case& c : cases) {
    std::ofstream(d / "run.in") << withLine9(c.lines);
    const Result r = check(d / "run.in");
    EXPECT_EQ(r.code, 1) << c.name << "\n" << r.output;
    EXPECT_NE(r.output.find(c.at + ": error: " + c.says), std::string::npos) << c.name << "\n" << r.output;
    EXPECT_NE(r.output.find("check the value and its unit (SI)"), std::string::npos) << c.name << "\n" << r.output;
  }
}
