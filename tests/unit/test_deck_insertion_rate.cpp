// Deck errors of insertion mode rate_in_region | stream and disable_command: each at its
// file:line:column with the remedy, and a good deck parses.
#include <gtest/gtest.h>

#include "deck/deck.hpp"

namespace {

using namespace meltdem;

// Seven lines, so the line under test is line 8.
const std::string kPre =
    "simulation_domain low (0,0,0) high (1,1,1)\n"
    "materials {steel}\n"
    "material_properties steel density 7800 youngsModulus 2e11 poissonsRatio 0.3 "
    "coefficientRestitution 0.9 coefficientFriction 0.5\n"
    "simulation_timestep 1e-6\n"
    "particle_template id t material steel radius 0.01\n"
    "region id box type block low (0,0,0) high (1,1,1)\n"
    "particle_distribution id d templates {t} fractions {1}\n";

std::vector<Diagnostic> errorsOf(const std::string& text) {
  try {
    io::parseDeckString(text, "deck.in", "", {});
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}

void expectOne(const std::string& line, const std::string& loc, std::initializer_list<std::string> words) {
  const auto ds = errorsOf(kPre + line);
  ASSERT_EQ(ds.size(), 1u) << (ds.empty() ? "no error" : InputError(ds).what());
  EXPECT_EQ(ds[0].loc.str(), loc) << ds[0].format();
  for (const auto& w : words) EXPECT_NE(ds[0].format().find(w), std::string::npos) << "missing '" << w << "' in " << ds[0].format();
}

TEST(DeckRateInsertion, GoodDeckParses) {
  const auto ds = errorsOf(kPre +
                           "insertion mode rate_in_region id I region box particle_distribution d mass_rate 2 "
                           "insert_every_time 0.1 start_time 0 end_time 1 velocity gaussian (0,0,-1) (0.1,0.1,0.1) "
                           "check_overlap yes insertion_attempts 50 all_in no seed 3\n"
                           "insertion mode stream id S region box particle_distribution d particle_rate 100 "
                           "insertion_face zhi velocity constant (0,0,-2) extrude_length 0.05\n"
                           "status_style {time,id_I.inserted,id_S.inserted_mass}\n"
                           "simulate time 0.1\n"
                           "disable_command id I\n");
  EXPECT_TRUE(ds.empty()) << (ds.empty() ? "" : InputError(ds).what());
}

TEST(DeckRateInsertion, NeedsExactlyOneRate) {
  expectOne("insertion mode rate_in_region id I region box particle_distribution d\n", "deck.in:8:1",
            {"mass_rate", "particle_rate"});
  expectOne("insertion mode rate_in_region id I region box particle_distribution d mass_rate 1 particle_rate 3\n",
            "deck.in:8:83", {"not 'mass_rate' and 'particle_rate'"});
}

// Aspherix's spelling of the charge: a total over [start_time, end_time).
TEST(DeckRateInsertion, TotalOverTheInterval) {
  const std::string ins = "insertion mode rate_in_region id I region box particle_distribution d ";  // col 71 on
  EXPECT_TRUE(errorsOf(kPre + ins + "mass 2 end_time 1\n").empty());
  EXPECT_TRUE(errorsOf(kPre + ins + "particle_count 40 start_time 0.5 end_time 1\n").empty());
  expectOne(ins + "mass 2\n", "deck.in:8:71", {"'mass' is the total charged from start_time to end_time", "add 'end_time T'"});
  expectOne(ins + "particle_count 40\n", "deck.in:8:71", {"no end_time is given", "particle_rate N_PER_S"});
  expectOne(ins + "mass_rate 1 mass 2 end_time 1\n", "deck.in:8:83", {"not 'mass_rate' and 'mass'"});
  expectOne(ins + "particle_count 2.5 end_time 1\n", "deck.in:8:86", {"particle_count"});
  expectOne(ins + "mass 0 end_time 1\n", "deck.in:8:76", {"'mass' must be in (0, 1e+27] kg"});
}

TEST(DeckRateInsertion, StreamVelocityMustEnterThroughTheFace) {
  expectOne("insertion mode stream id S region box particle_distribution d mass_rate 1 insertion_face zhi "
            "velocity constant (0,0,1)\n",
            "deck.in:8:90", {"into the region", "negative z"});
}

TEST(DeckRateInsertion, FaceOnlyForStreamAndTemperatureNeedsHeat) {
  expectOne("insertion mode rate_in_region id I region box particle_distribution d mass_rate 1 insertion_face zhi\n",
            "deck.in:8:83", {"insertion_face", "stream"});
  expectOne("insertion mode rate_in_region id I region box particle_distribution d mass_rate 1 "
            "set_particle_property_scalar temperature 500\n",
            "deck.in:8:83", {"enable_heat_transfer", "move"});
}

TEST(DeckRateInsertion, ProcessorsMustComeBefore) {
  const auto ds = errorsOf(kPre + "insertion mode rate_in_region id I region box particle_distribution d mass_rate 1\n"
                                  "processors 1 1 1\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].loc.str(), "deck.in:9:1") << ds[0].format();
  EXPECT_NE(ds[0].format().find("insertion"), std::string::npos) << ds[0].format();
}

TEST(DeckRateInsertion, DisableNamesAnInsertion) {
  expectOne("disable_command id nothing\n", "deck.in:8:20", {"nothing"});
  expectOne("insertion mode rate_in_region id I region box particle_distribution d mass_rate 1\n"
            "status_style {time,id_I.inserted_volume}\n",
            "deck.in:9:25", {"inserted_volume", "inserted, inserted_mass, melted"});
}

}  // namespace
