// Values (issue 33): a value a deck or its files give is refused at its file:line:column
// with the limit and a remedy when it is beyond any physical run or would overflow what the
// program derives from it, not met later as a wrapped id or a non-finite book.
#include <gtest/gtest.h>

#include <algorithm>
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
// for temperatures that make T^4 overflow, and for every other thermal and fluid property.
// Each case puts a value of a deck that `check` accepts beyond the range docs/deck.md gives;
// every one is expected reported at its own line and column, with the range.
TEST(InputValues, AbsurdPhysicalInputsAreRefusedAtTheirLineWithTheLimit) {
  const fs::path d = tempDir("physical");
  const std::string thermal = "thermalConductivity 1 thermalCapacity 1000 latentHeat 3e5 Tmelt 1000 emissivity 0.5 ";
  auto base = [&](const std::string& insertion, const std::string& fluid) {
    std::string deck = withLine9(
        insertion + "\nenable_heat_transfer initial_particle_temperature 300 enable_radiation yes surroundings_temperature 300\n"
        "enable_particle_melting minimum_volume 1e-12\nset particle_property heat_source 1\n" + fluid);
    const auto at = deck.find("coefficientFriction 0.5");
    deck.insert(at, thermal);
    deck.insert(deck.find("enable_gravity"), "particle_contact_model normal hooke tangential history characteristic_velocity 2\n");
    return deck;
  };
  // Ranz-Marshall for the liquid and the gas, and constant coefficients.
  const std::string rate = "insertion mode rate_in_region id I region fill particle_distribution d insert_every_time 1e-3 ";
  const std::string ranz = base(rate + "mass_rate 0.01",
      "enable_cfd_coupling fluid_temperature 300 ranz_marshall fluid_conductivity 0.6 fluid_viscosity 1e-3 "
      "fluid_density 1000 fluid_heat_capacity 4180 fluid_velocity (0,0,0.1) cell_heat_capacity 50 liquid_level 0.01 "
      "gas_temperature 1500 gas_ranz_marshall gas_conductivity 0.08 gas_viscosity 5e-5 gas_density 0.3 "
      "gas_heat_capacity 1200 gas_velocity (0,0,0.2)");
  const std::string constant = base(rate + "mass 0.01 end_time 0.01",
      "enable_cfd_coupling fluid_temperature 300 heat_transfer_coefficient 100 fluid_heat_capacity 50 "
      "fluid_density 1000 liquid_level 0.01 liquid_cross_section 4e-4 gas_temperature 1500 gas_heat_transfer_coefficient 30 "
      "initial_liquid_mass 1e-3");
  struct Case {
    const std::string* deck;
    std::string from, to;  // the accepted text and the one put in its place
    std::string says;      // the report, after "error: "
  };
  const std::vector<Case> cases = {
      {&ranz, "mass_rate 0.01", "mass_rate 1e300", "'mass_rate' must be in (0, 1e+27] kg/s, got '1e300'"},
      {&ranz, "minimum_volume 1e-12", "minimum_volume 1e19", "'minimum_volume' must be in (0, 1e+18] m^3, got '1e19'"},
      {&constant, "mass 0.01", "mass 1e28", "'mass' must be in (0, 1e+27] kg, got '1e28'"},
      {&constant, "liquid_cross_section 4e-4", "liquid_cross_section 1e300",
       "'liquid_cross_section' must be in (0, 1000000000000] m^2, got '1e300'"},
      {&ranz, "thermalConductivity 1 ", "thermalConductivity 1e7 ", "'thermalConductivity' must be in (0, 1000000] W/(m K), got '1e7'"},
      {&ranz, "thermalCapacity 1000", "thermalCapacity 2e6", "'thermalCapacity' must be in (0, 1000000] J/(kg K), got '2e6'"},
      {&ranz, "latentHeat 3e5", "latentHeat 1e10", "'latentHeat' must be in (0, 1000000000] J/kg, got '1e10'"},
      {&ranz, "Tmelt 1000", "Tmelt 1e300", "'Tmelt' must be in (0, 1000000000] K, got '1e300'"},
      {&ranz, "surroundings_temperature 300", "surroundings_temperature 1e10",
       "'surroundings_temperature' must be in [0, 1000000000] K, got '1e10'"},
      {&ranz, "heat_source 1", "heat_source -1e300", "'heat_source' must be in [-1e+20, 1e+20] W, got '-1e300'"},
      {&ranz, "fluid_temperature 300", "fluid_temperature 1e300", "'fluid_temperature' must be in (0, 1000000000] K, got '1e300'"},
      {&ranz, "fluid_conductivity 0.6", "fluid_conductivity 1e300", "'fluid_conductivity' must be in (0, 1000000] W/(m K), got '1e300'"},
      {&ranz, "fluid_viscosity 1e-3", "fluid_viscosity 1e16", "'fluid_viscosity' must be in (0, 1000000000000000] Pa s, got '1e16'"},
      {&ranz, "fluid_density 1000", "fluid_density 1e300", "'fluid_density' must be in (0, 1000000000] kg/m^3, got '1e300'"},
      {&ranz, "fluid_heat_capacity 4180", "fluid_heat_capacity 1e7", "'fluid_heat_capacity' must be in (0, 1000000] J/(kg K), got '1e7'"},
      {&ranz, "(0,0,0.1)", "(0,0,1e9)", "'component 3 of fluid_velocity' must be in [-299792458, 299792458] m/s"},
      {&ranz, "cell_heat_capacity 50", "cell_heat_capacity 1e300", "'cell_heat_capacity' must be in (0, 1e+33] J/K, got '1e300'"},
      {&ranz, "liquid_level 0.01", "liquid_level 1e300", "'liquid_level' must be in [-1000000, 1000000] m, got '1e300'"},
      {&ranz, "gas_temperature 1500", "gas_temperature 1e300", "'gas_temperature' must be in (0, 1000000000] K, got '1e300'"},
      {&ranz, "gas_conductivity 0.08", "gas_conductivity 1e300", "'gas_conductivity' must be in (0, 1000000] W/(m K), got '1e300'"},
      {&ranz, "gas_viscosity 5e-5", "gas_viscosity 1e300", "'gas_viscosity' must be in (0, 1000000000000000] Pa s, got '1e300'"},
      {&ranz, "gas_density 0.3", "gas_density 1e300", "'gas_density' must be in (0, 1000000000] kg/m^3, got '1e300'"},
      {&ranz, "gas_heat_capacity 1200", "gas_heat_capacity 1e300", "'gas_heat_capacity' must be in (0, 1000000] J/(kg K), got '1e300'"},
      {&ranz, "(0,0,0.2)", "(0,0,-1e300)", "'component 3 of gas_velocity' must be in [-299792458, 299792458] m/s"},
      {&constant, "heat_transfer_coefficient 100", "heat_transfer_coefficient 1e300",
       "'heat_transfer_coefficient' must be in [0, 1000000000] W/(m^2 K), got '1e300'"},
      {&constant, "fluid_heat_capacity 50", "fluid_heat_capacity 1e34", "'fluid_heat_capacity' must be in (0, 1e+33] J/K, got '1e34'"},
      {&constant, "gas_heat_transfer_coefficient 30", "gas_heat_transfer_coefficient 2e9",
       "'gas_heat_transfer_coefficient' must be in [0, 1000000000] W/(m^2 K), got '2e9'"},
      {&constant, "initial_liquid_mass 1e-3", "initial_liquid_mass 1e300", "'initial_liquid_mass' must be in [0, 1e+27] kg, got '1e300'"},
      {&constant, "characteristic_velocity 2", "characteristic_velocity 1e9",
       "'characteristic_velocity' must be in (0, 299792458] m/s (the speed of light), got '1e9'"},
  };
  for (const std::string* deck : {&ranz, &constant}) {
    std::ofstream(d / "run.in") << *deck;
    const Result r = check(d / "run.in");
    ASSERT_EQ(r.code, 0) << *deck << "\n" << r.output;
  }
  // One check per deck with every value replaced: each is reported at its own place.
  for (const std::string* accepted : {&ranz, &constant}) {
    std::string deck = *accepted;
    for (const Case& c : cases) {
      if (c.deck != accepted) continue;
      const auto at = deck.find(c.from);
      ASSERT_NE(at, std::string::npos) << c.from;
      deck.replace(at, c.from.size(), c.to);
    }
    std::ofstream(d / "run.in") << deck;
    const Result r = check(d / "run.in");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("check the value and its unit (SI)"), std::string::npos) << r.output;
    for (const Case& c : cases) {
      if (c.deck != accepted) continue;
      // The value's place: after the keyword, or at the bad vector component.
      const auto at = deck.find(c.to);
      const auto value = c.to.front() == '(' ? at + c.to.rfind(',') + 1 : at + c.to.find(' ') + 1;
      const auto lineStart = deck.rfind('\n', value) + 1;
      const std::string where = "run.in:" + std::to_string(1 + std::count(deck.begin(), deck.begin() + lineStart, '\n')) + ":" +
                                std::to_string(value - lineStart + 1);
      EXPECT_NE(r.output.find(where + ": error: " + c.says), std::string::npos) << where << " " << c.to << "\n" << r.output;
    }
  }
}
