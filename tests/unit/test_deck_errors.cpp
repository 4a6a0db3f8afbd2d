// Every class of deck error: exact file:line:col, the key words of the message and hint,
// one diagnostic per bad word, and no cascades.
#include <gtest/gtest.h>

#include "deck/deck.hpp"

namespace {

using namespace meltdem;

// Four lines, so errors in appended text start at line 5.
const std::string kPre =
    "simulation_domain low (0,0,0) high (1,1,1)\n"
    "materials {steel}\n"
    "material_properties steel density 7800 youngsModulus 2e11 poissonsRatio 0.3 "
    "coefficientRestitution 0.9 coefficientFriction 0.5\n"
    "simulation_timestep 1e-6\n";
// kPre plus a template `t`, a region `box` and a distribution `d` (lines 5-7).
const std::string kParticles = kPre +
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

std::string all(const std::vector<Diagnostic>& ds) { return ds.empty() ? "no error" : InputError(ds).what(); }

void expectWords(const Diagnostic& d, std::initializer_list<std::string> words) {
  for (const auto& w : words)
    EXPECT_NE(d.format().find(w), std::string::npos) << "missing '" << w << "' in " << d.format();
}

// Exactly one diagnostic, at `loc`, containing every word.
void expectOne(const std::string& text, const std::string& loc, std::initializer_list<std::string> words) {
  const auto ds = errorsOf(text);
  ASSERT_EQ(ds.size(), 1u) << all(ds);
  EXPECT_EQ(ds[0].loc.str(), loc) << ds[0].format();
  expectWords(ds[0], words);
}

TEST(DeckErrors, GoodPreambleHasNoErrors) {
  EXPECT_TRUE(errorsOf(kParticles).empty()) << all(errorsOf(kParticles));
}

TEST(DeckErrors, FormatIsFileLineColErrorAndNote) {
  const auto ds = errorsOf(kPre + "simulaton_timestep 1e-6\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].format(),
            "deck.in:5:1: error: unknown command 'simulaton_timestep'\n"
            "  note: did you mean 'simulation_timestep'?");
}

TEST(DeckErrors, UnknownCommandCaseInsensitiveHint) {
  expectOne(kPre + "Simulate time 1\n", "deck.in:5:1", {"unknown command 'Simulate'", "did you mean 'simulate'?"});
}

TEST(DeckErrors, UnknownCommandFarFromAnyGetsNoHint) {
  const auto ds = errorsOf(kPre + "frobnicate 3\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].hint, "");
}

TEST(DeckErrors, UnknownKeyword) {
  expectOne(kPre + "check_timestep rayleigh_fractoin 0.2\n", "deck.in:5:16",
            {"unknown keyword 'rayleigh_fractoin'", "'check_timestep'", "did you mean 'rayleigh_fraction'?"});
}

TEST(DeckErrors, MisspeltRequiredKeywordIsOneErrorNotTwo) {
  // No extra "missing youngsModulus": the typo already explains it.
  expectOne("materials {steel}\n"
            "material_properties steel density 7800 youngsmodulus 2e11 poissonsRatio 0.3 "
            "coefficientRestitution 0.9 coefficientFriction 0.5\n",
            "deck.in:2:40", {"unknown keyword 'youngsmodulus'", "did you mean 'youngsModulus'?"});
}

TEST(DeckErrors, UnknownKeywordFarFromAnyListsTheValidOnes) {
  expectOne(kPre + "check_timestep zzz 0.2\n", "deck.in:5:16", {"'zzz'", "rayleigh_fraction, hertz_fraction, maximum_overlap"});
}

TEST(DeckErrors, MissingValueAtEndOfLine) {
  expectOne(kPre + "check_timestep hertz_fraction\n", "deck.in:5:16", {"missing value for keyword 'hertz_fraction'", "(0, 1]"});
}

TEST(DeckErrors, MissingValueBeforeAnotherKeyword) {
  expectOne(kPre + "check_timestep hertz_fraction maximum_overlap 0.1\n", "deck.in:5:16",
            {"missing value for keyword 'hertz_fraction'", "found the keyword 'maximum_overlap'"});
}

TEST(DeckErrors, MissingPositionalValue) {
  expectOne(kPre + "neighbor_skin\n", "deck.in:5:1", {"missing skin distance S after 'neighbor_skin'"});
}

TEST(DeckErrors, ExtraPositionalValue) {
  expectOne(kPre + "neighbor_skin 0.1 0.2 0.3\n", "deck.in:5:19", {"unexpected '0.2'", "takes 1 value"});
}

TEST(DeckErrors, WordWhereNumberIsNeeded) {
  expectOne(kPre + "neighbor_skin abc\n", "deck.in:5:15", {"expected a number for 'neighbor_skin', got 'abc'"});
}

TEST(DeckErrors, NumberWhereVectorIsNeeded) {
  expectOne(kPre + "region id b type block low 0 high (1,1,1)\n", "deck.in:5:28", {"expected a vector (x,y,z) for 'low', got '0'"});
}

TEST(DeckErrors, VectorWhereNumberIsNeeded) {
  expectOne(kPre + "neighbor_skin (1,2,3)\n", "deck.in:5:15", {"expected a number", "the vector '(1,2,3)'"});
}

TEST(DeckErrors, BadVectorComponentIsReportedAtTheComponent) {
  expectOne(kPre + "region id b type block low (0, x,0) high (1,1,1)\n", "deck.in:5:32", {"component 2 of low", "'x'"});
}

TEST(DeckErrors, VectorWithTooFewComponents) {
  expectOne(kPre + "region id b type block low (0,0) high (1,1,1)\n", "deck.in:5:28", {"'low' needs 3 components", "got 2"});
}

TEST(DeckErrors, NegativeRadius) {
  expectOne(kPre + "particle_template id t material steel radius -1\n", "deck.in:5:46", {"'radius' must be in (0, 1000000] m, got '-1'"});
}

TEST(DeckErrors, MaterialRangesAreChecked) {
  const std::string base = "materials {steel}\nmaterial_properties steel ";
  // "material_properties steel " is 26 columns: the first keyword is at column 27.
  expectOne(base + "density 0 youngsModulus 2e11 poissonsRatio 0.3 coefficientRestitution 0.9 coefficientFriction 0.5\n",
            "deck.in:2:35", {"'density' must be in (0, 1000000000] kg/m^3, got '0'"});
  expectOne(base + "coefficientRestitution 1.5 density 1 youngsModulus 2e11 poissonsRatio 0.3 coefficientFriction 0.5\n",
            "deck.in:2:50", {"'coefficientRestitution' must be in (0, 1], got '1.5'"});
  expectOne(base + "poissonsRatio 0.5 density 1 youngsModulus 2e11 coefficientRestitution 0.9 coefficientFriction 0.5\n",
            "deck.in:2:41", {"'poissonsRatio' must be in (-1, 0.5), got '0.5'"});
  expectOne(base + "coefficientFriction -0.1 density 1 youngsModulus 2e11 poissonsRatio 0.3 coefficientRestitution 0.9\n",
            "deck.in:2:47", {"'coefficientFriction' must be >= 0"});
  expectOne(base + "density 1 youngsModulus 2e11 poissonsRatio 0.3 coefficientRestitution 0.9 coefficientFriction 0.5 Tmelt -5\n",
            "deck.in:2:131", {"'Tmelt' must be in (0, 1000000000] K, got '-5'"});
}

TEST(DeckErrors, NanInfAndHugeNumbersAreRejected) {
  expectOne(kPre + "neighbor_skin nan\n", "deck.in:5:15", {"expected a number", "'nan'", "NaN and infinity are not allowed"});
  expectOne(kPre + "neighbor_skin inf\n", "deck.in:5:15", {"NaN and infinity are not allowed"});
  expectOne(kPre + "neighbor_skin 1e999\n", "deck.in:5:15", {"number '1e999'", "out of range"});
  expectOne(kPre + "neighbor_skin 0x10\n", "deck.in:5:15", {"expected a number", "'0x10'"});
}

TEST(DeckErrors, ZeroTimestep) {
  expectOne("simulation_timestep 0\n", "deck.in:1:21", {"'simulation_timestep' must be > 0, got '0'"});
}

TEST(DeckErrors, IntegerRequired) {
  expectOne(kParticles + "insertion mode pack region box particle_distribution d target_particle_count 2.5\n",
            "deck.in:8:78", {"'target_particle_count' must be a whole number, got '2.5'"});
  expectOne(kPre + "simulate time_steps 0\n", "deck.in:5:21", {"'time_steps' must be in [1, 1000000000000], got '0'"});
  expectOne(kPre + "simulate time_steps 123456789012345678901234567890\n", "deck.in:5:21", {"'time_steps' must be in"});
}

TEST(DeckErrors, InvalidChoiceSuggestsTheClosest) {
  expectOne(kPre + "particle_contact_model normal herz tangential history\n", "deck.in:5:31",
            {"invalid value 'herz' for 'normal'", "did you mean 'hertz'?", "hertz, hooke"});
}

TEST(DeckErrors, MissingRequiredKeyword) {
  expectOne(kPre + "particle_template id t material steel\n", "deck.in:5:1",
            {"'particle_template' is missing the required keyword 'radius'", "radius a number > 0"});
  expectOne(kPre + "boundary_conditions x periodic y periodic\n", "deck.in:5:1", {"missing the required keyword 'z'"});
}

TEST(DeckErrors, DuplicateKeyword) {
  expectOne(kPre + "check_timestep hertz_fraction 0.1 hertz_fraction 0.2\n", "deck.in:5:35",
            {"keyword 'hertz_fraction' given twice", "first given at deck.in:5:16"});
}

TEST(DeckErrors, UndefinedMaterialOncePerUse) {
  const auto ds = errorsOf(kPre + "particle_template id a material stel radius 1\n"
                                  "particle_template id b material stel radius 1\n");
  ASSERT_EQ(ds.size(), 2u) << all(ds);
  EXPECT_EQ(ds[0].loc.str(), "deck.in:5:33");
  EXPECT_EQ(ds[1].loc.str(), "deck.in:6:33");
  expectWords(ds[0], {"undefined material 'stel'", "did you mean 'steel'?"});
}

TEST(DeckErrors, UndefinedTemplateRegionDistribution) {
  expectOne(kPre + "create_particle template tt position (0,0,0)\n", "deck.in:5:26",
            {"undefined particle_template 'tt'", "define it first"});
  expectOne(kParticles + "insertion mode pack region bx particle_distribution d target_particle_count 5\n", "deck.in:8:28",
            {"undefined region 'bx'", "did you mean 'box'?"});
  expectOne(kParticles + "insertion mode pack region box particle_distribution e target_particle_count 5\n", "deck.in:8:54",
            {"undefined particle_distribution 'e'", "defined so far: d"});
}

TEST(DeckErrors, DistributionMayOnlyNameEarlierTemplates) {
  expectOne(kPre + "particle_distribution id d templates {later} fractions {1}\n"
                   "particle_template id later material steel radius 1\n",
            "deck.in:5:39", {"undefined particle_template 'later'"});
}

TEST(DeckErrors, DistributionFractions) {
  expectOne(kParticles + "particle_template id u material steel radius 0.02\n"
                         "particle_distribution id e templates {t,u} fractions {0.5,0.4}\n",
            "deck.in:9:54", {"'fractions' must sum to 1, got 0.9"});
  expectOne(kParticles + "particle_distribution id e templates {t} fractions {0.5,0.5}\n", "deck.in:8:52",
            {"'fractions' has 2 entries but 'templates' has 1"});
  expectOne(kParticles + "particle_distribution id e templates {t} fractions {-1}\n", "deck.in:8:53", {"'fractions' must be > 0"});
}

TEST(DeckErrors, DuplicateIds) {
  expectOne(kParticles + "region id box type sphere center (0,0,0) radius 1\n", "deck.in:8:11",
            {"region id 'box' is already defined", "first defined at deck.in:6:11"});
  expectOne(kParticles + "particle_template id t material steel radius 1\n", "deck.in:8:22", {"particle_template id 't' is already defined"});
  expectOne(kPre + "primitive_wall id w material steel type plane normal_axis z offset 0\n"
                   "primitive_wall id w material steel type plane normal_axis z offset 1\n",
            "deck.in:6:19", {"primitive_wall id 'w' is already defined"});
  expectOne(kParticles + "particle_distribution id d templates {t} fractions {1}\n", "deck.in:8:26",
            {"particle_distribution id 'd' is already defined"});
  expectOne(kPre + "enable_heat_transfer initial_particle_temperature 300\n"
                   "enable_heat_transfer initial_particle_temperature 300\n",
            "deck.in:6:1", {"heat-transfer id 'heat' is already defined", "id OTHER"});
}

TEST(DeckErrors, KeywordNotApplicableToTheType) {
  expectOne(kPre + "region id s type sphere center (0,0,0) radius 1 low (0,0,0)\n", "deck.in:5:49",
            {"keyword 'low' does not apply to region type sphere", "center (x,y,z) radius R"});
  expectOne(kPre + "primitive_wall id w material steel type plane normal_axis z offset 0 radius 2\n", "deck.in:5:70",
            {"'radius' does not apply to primitive_wall type plane"});
  expectOne(kPre + "wall_contact_model normal hertz tangential history characteristic_velocity 2\n", "deck.in:5:52",
            {"'characteristic_velocity' does not apply to 'normal hertz'"});
}

TEST(DeckErrors, DomainAndRegionExtents) {
  expectOne("simulation_domain low (0,0,0) high (1,0,1)\n", "deck.in:1:36", {"'high' must exceed 'low'", "on y"});
  expectOne(kPre + "region id c type cylinder axis z center (0,0) radius 1 low 2 high 1\n", "deck.in:5:67",
            {"cylinder 'high' 1 must exceed 'low' 2"});
}

TEST(DeckErrors, DomainNeededFirstReportedOnce) {
  const auto ds = errorsOf("region id a type block low (0,0,0) high (1,1,1)\n"
                           "region id b type block low (0,0,0) high (1,1,1)\n");
  ASSERT_EQ(ds.size(), 1u) << all(ds);
  EXPECT_EQ(ds[0].loc.str(), "deck.in:1:1");
  expectWords(ds[0], {"'region' needs a simulation_domain command before it"});
}

TEST(DeckErrors, MaterialsNeededFirstReportedOnce) {
  const auto ds = errorsOf("material_properties steel density 7800 youngsModulus 2e11 poissonsRatio 0.3 "
                           "coefficientRestitution 0.9 coefficientFriction 0.5\n"
                           "particle_template id t material steel radius 1\n");
  ASSERT_EQ(ds.size(), 1u) << all(ds);
  EXPECT_EQ(ds[0].loc.str(), "deck.in:1:1");
  expectWords(ds[0], {"needs a materials command before it"});
}

// Heat transfer reads the materials' thermal properties when it starts: before any
// materials command it once crashed on the first inserted particle.
TEST(DeckErrors, HeatTransferNeedsTheMaterialsFirst) {
  const auto ds = errorsOf("simulation_domain low (0,0,0) high (1,1,1)\n"
                           "enable_heat_transfer initial_particle_temperature 300\n");
  ASSERT_EQ(ds.size(), 1u) << all(ds);
  EXPECT_EQ(ds[0].loc.str(), "deck.in:2:1");
  expectWords(ds[0], {"'enable_heat_transfer' needs a materials command before it"});
}

TEST(DeckErrors, SetupCannotChangeAfterSimulate) {
  expectOne(kPre + "simulate time 1\nboundary_conditions x fixed y fixed z fixed\n", "deck.in:6:1",
            {"cannot change boundary_conditions after the simulation started", "deck.in:5:1"});
  expectOne(kPre + "simulate time 1\nparticle_contact_model normal hooke tangential history\n", "deck.in:6:1",
            {"cannot change particle_contact_model after the simulation started"});
}

TEST(DeckErrors, OnceOnlyCommands) {
  expectOne(kPre + "simulation_domain low (0,0,0) high (2,2,2)\n", "deck.in:5:1", {"simulation_domain given twice", "deck.in:1:1"});
  expectOne(kPre + "materials {glass}\n", "deck.in:5:1", {"materials given twice"});
  expectOne(kPre + "material_properties steel density 1 youngsModulus 1 poissonsRatio 0.3 coefficientRestitution 0.9 coefficientFriction 0.5\n",
            "deck.in:5:21", {"material_properties for 'steel' given twice", "deck.in:3:1"});
}

TEST(DeckErrors, SimulateNeedsTimestepAndMaterialProperties) {
  expectOne("simulation_domain low (0,0,0) high (1,1,1)\nsimulate time 1\n", "deck.in:2:1",
            {"simulate before any simulation_timestep"});
  expectOne(kPre + "materials {x}\n", "deck.in:5:1", {"materials given twice"});
  expectOne("simulation_domain low (0,0,0) high (1,1,1)\nmaterials {a,b}\n"
            "material_properties a density 1 youngsModulus 1 poissonsRatio 0.3 coefficientRestitution 0.9 coefficientFriction 0.5\n"
            "simulation_timestep 1e-6\nsimulate time 1\n",
            "deck.in:5:1", {"material 'b' has no material_properties before the first simulate"});
}

TEST(DeckErrors, SimulateTimeOrSteps) {
  expectOne(kPre + "simulate\n", "deck.in:5:1", {"simulate needs 'time T' or 'time_steps N'"});
  expectOne(kPre + "simulate time 1 time_steps 10\n", "deck.in:5:17", {"either 'time' or 'time_steps', not both"});
  expectOne(kPre + "simulate time -1\n", "deck.in:5:15", {"'time' must be > 0"});
}

TEST(DeckErrors, MaterialListNamesUnique) {
  expectOne("materials {a, b, a}\n", "deck.in:1:18", {"material 'a' is listed twice"});
}

TEST(DeckErrors, MeltingRules) {
  const std::string heat = kPre + "enable_heat_transfer initial_particle_temperature 273.15\n";
  expectOne(kPre + "enable_particle_melting minimum_volume 1e-11\n", "deck.in:5:1",
            {"enable_particle_melting needs enable_heat_transfer before it"});
  expectOne(heat + "enable_particle_melting minimum_volume 1e-11 minimum_radius 1e-3\n", "deck.in:6:1",
            {"'minimum_volume' or 'minimum_radius', not both", "mutually exclusive"});
  expectOne(heat + "enable_particle_melting disable_conduction yes\n", "deck.in:6:1",
            {"needs 'minimum_volume V' or 'minimum_radius R'", "mandatory"});
  expectOne(heat + "enable_particle_melting minimum_radius 1e-3 enable_liquid_solidification yes\n", "deck.in:6:45",
            {"enable_liquid_solidification yes needs an enable_cfd_coupling command in the deck"});
  expectOne(heat + "enable_particle_melting minimum_radius 1e-3 attenuate_solidification 0\n", "deck.in:6:70",
            {"'attenuate_solidification' must be > 0"});
  expectOne(heat + "enable_particle_melting minimum_volume -1\n", "deck.in:6:40", {"'minimum_volume' must be in (0, 1e+18] m^3"});
}

// Aspherix's spelling: number_of_shells N alone selects the shell model, N = 1 the uniform one.
TEST(DeckErrors, NumberOfShellsAloneSelectsTheModel) {
  auto heatOf = [](const std::string& line) {
    const io::Deck d = io::parseDeckString(kPre + line + "\n", "deck.in", "", {});
    for (const auto& c : d.commands)
      if (auto* h = std::get_if<cmd::EnableHeatTransfer>(&c)) return *h;
    throw std::runtime_error("no enable_heat_transfer");
  };
  const cmd::EnableHeatTransfer five = heatOf("enable_heat_transfer initial_particle_temperature 300 number_of_shells 5");
  EXPECT_EQ(five.internalModel, cmd::InternalTemperatureModel::Shell);
  EXPECT_EQ(five.numberOfShells, 5);
  const cmd::EnableHeatTransfer one = heatOf("enable_heat_transfer initial_particle_temperature 300 number_of_shells 1");
  EXPECT_EQ(one.internalModel, cmd::InternalTemperatureModel::Uniform);
  const cmd::EnableHeatTransfer ex =
      heatOf("enable_heat_transfer initial_particle_temperature 300 number_of_shells 3 shell_solver explicit");
  EXPECT_EQ(ex.internalModel, cmd::InternalTemperatureModel::Shell);
  EXPECT_EQ(ex.shellSolver, cmd::ShellSolver::Explicit);
}

TEST(DeckErrors, HeatTransferRules) {
  expectOne(kPre + "enable_heat_transfer initial_particle_temperature 300 internal_temperature_model uniform number_of_shells 4\n",
            "deck.in:5:90", {"'number_of_shells' does not apply to internal_temperature_model uniform"});
  expectOne(kPre + "enable_heat_transfer initial_particle_temperature 300 number_of_shells 1 shell_solver explicit\n",
            "deck.in:5:74", {"'shell_solver' does not apply to number_of_shells 1 (the uniform model)"});
  expectOne(kPre + "enable_heat_transfer initial_particle_temperature 300 internal_temperature_model shell number_of_shells 0\n",
            "deck.in:5:105", {"'number_of_shells' must be in [1, 1000]"});
  expectOne(kPre + "enable_heat_transfer initial_particle_temperature 300 maximum_particle_temperature 200\n", "deck.in:5:84",
            {"must exceed 'initial_particle_temperature' 300"});
  expectOne(kPre + "enable_heat_transfer initial_particle_temperature 300 conduction_model liggghs\n", "deck.in:5:72",
            {"did you mean 'liggghts'?"});
  expectOne(kPre + "enable_heat_transfer\n", "deck.in:5:1", {"missing the required keyword 'initial_particle_temperature'"});
}

TEST(DeckErrors, StatusStyleNames) {
  const std::string heat = kPre + "enable_heat_transfer initial_particle_temperature 273.15\n";
  expectOne(heat + "status_style {time, stpe}\n", "deck.in:6:21", {"unknown status column 'stpe'", "did you mean 'step'?"});
  expectOne(heat + "status_style {id_heet.molten_mass}\n", "deck.in:6:15", {"unknown module id 'heet'", "did you mean 'heat'?"});
  expectOne(heat + "status_style {id_heat.molten_mas}\n", "deck.in:6:23", {"unknown member 'molten_mas'", "did you mean 'molten_mass'?"});
  expectOne(kPre + "status_style {id_heat.molten_mass}\nenable_heat_transfer initial_particle_temperature 1\n", "deck.in:5:15",
            {"unknown module id 'heat'", "no enable_heat_transfer precedes"});
}

TEST(DeckErrors, GravityDirectionNonZero) {
  expectOne("enable_gravity direction (0,0,0)\n", "deck.in:1:26", {"'direction' must be a non-zero vector"});
}

TEST(DeckErrors, ThreeIndependentErrorsGiveThreeDiagnostics) {
  const auto ds = errorsOf(kPre +
                           "neighbor_skin -1\n"                                       // range
                           "particle_template id t material steel radius 1 colour 3\n"  // keyword
                           "region id r type box\n");                                  // choice
  ASSERT_EQ(ds.size(), 3u) << all(ds);
  EXPECT_EQ(ds[0].loc.str(), "deck.in:5:15");
  EXPECT_EQ(ds[1].loc.str(), "deck.in:6:48");
  EXPECT_EQ(ds[2].loc.str(), "deck.in:7:18");
}

TEST(DeckErrors, BadLineStillRegistersItsId) {
  // The region has a bad keyword, the template a bad radius: later uses must not complain.
  const auto ds = errorsOf(kPre +
                           "region id box type block low (0,0,0) high (1,1,1) colour red\n"
                           "particle_template id t material steel radius -1\n"
                           "particle_distribution id d templates {t} fractions {1}\n"
                           "insertion mode pack region box particle_distribution d target_particle_count 5\n");
  ASSERT_EQ(ds.size(), 2u) << all(ds);
  expectWords(ds[0], {"unknown keyword 'colour'"});
  expectWords(ds[1], {"'radius' must be in (0, "});
}

TEST(DeckErrors, FailedSubstitutionSilencesTheRestOfItsLine) {
  // One error for ${nope}; the region still registers, so the insertion is fine.
  const auto ds = errorsOf(kPre +
                           "particle_template id t material steel radius 0.01\n"
                           "particle_distribution id d templates {t} fractions {1}\n"
                           "region id box type sphere center (0,0,0) radius ${nope}\n"
                           "insertion mode pack region box particle_distribution d target_particle_count 5\n");
  ASSERT_EQ(ds.size(), 1u) << all(ds);
  EXPECT_EQ(ds[0].loc.str(), "deck.in:7:49");
}

TEST(DeckErrors, TooManyErrorsStopsAfterAHundred) {
  std::string deck;
  for (int i = 0; i < 500; ++i) deck += "bogus_command 1\n";
  const auto ds = errorsOf(deck);
  ASSERT_EQ(ds.size(), 101u);
  EXPECT_NE(ds.back().message.find("too many errors"), std::string::npos);
  EXPECT_EQ(ds[99].loc.str(), "deck.in:100:1");
}

}  // namespace
