// Deck language: variables, substitution, --var, comments, continuation, vectors,
// resolvedText and the example lines of enable_particle_melting (docs/melting.md).
#include <gtest/gtest.h>

#include <cmath>

#include "deck/deck.hpp"
#include "deck/expr.hpp"

namespace {

using namespace meltdem;
using io::DeckOptions;

const std::string kPre =
    "simulation_domain low (0,0,0) high (1,1,1)\n"
    "materials {steel}\n"
    "material_properties steel density 7800 youngsModulus 2e11 poissonsRatio 0.3 "
    "coefficientRestitution 0.9 coefficientFriction 0.5\n"
    "simulation_timestep 1e-6\n";

io::Deck parse(const std::string& text, const DeckOptions& o = {}) {
  return io::parseDeckString(text, "deck.in", "", o);
}

std::vector<Diagnostic> errorsOf(const std::string& text, const DeckOptions& o = {}) {
  try {
    parse(text, o);
  } catch (const InputError& e) {
    return e.diagnostics();
  }
  return {};
}

// Exactly one diagnostic, at `loc`, whose formatted text contains every word of `words`.
void expectOne(const std::string& text, const std::string& loc,
               std::initializer_list<std::string> words, const DeckOptions& o = {}) {
  const auto ds = errorsOf(text, o);
  ASSERT_EQ(ds.size(), 1u) << (ds.empty() ? std::string("no error") : InputError(ds).what());
  EXPECT_EQ(ds[0].loc.str(), loc) << ds[0].format();
  for (const auto& w : words) EXPECT_NE(ds[0].format().find(w), std::string::npos) << "missing '" << w << "' in " << ds[0].format();
}

// The dt of the last simulation_timestep of a deck.
double lastDt(const io::Deck& d) {
  double dt = -1;
  for (const auto& c : d.commands)
    if (auto* t = std::get_if<cmd::SimulationTimestep>(&c)) dt = t->dt;
  return dt;
}

double evalOk(const std::string& e, const io::VarTable& vars = {}) {
  auto r = io::evaluateExpr(e, vars);
  if (auto* err = std::get_if<io::ExprError>(&r)) {
    ADD_FAILURE() << e << ": " << err->message;
    return NAN;
  }
  return std::get<double>(r);
}

TEST(DeckExpr, ArithmeticPrecedenceAndFunctions) {
  EXPECT_DOUBLE_EQ(evalOk("1 + 2 * 3"), 7);
  EXPECT_DOUBLE_EQ(evalOk("(1 + 2) * 3"), 9);
  EXPECT_DOUBLE_EQ(evalOk("2^3^2"), 512);  // right associative: 2^(3^2)
  EXPECT_DOUBLE_EQ(evalOk("-2^2"), -4);    // ^ binds tighter than unary minus
  EXPECT_DOUBLE_EQ(evalOk("2^-1"), 0.5);
  EXPECT_DOUBLE_EQ(evalOk("10 - -3"), 13);
  EXPECT_DOUBLE_EQ(evalOk("8 / 4 / 2"), 1);  // left associative
  EXPECT_DOUBLE_EQ(evalOk("sqrt(16) + exp(0) + log(1) + sin(0) + cos(0)"), 6);
  EXPECT_DOUBLE_EQ(evalOk("pi"), 3.14159265358979323846);
  EXPECT_DOUBLE_EQ(evalOk("1e-11*2"), 2e-11);
  EXPECT_DOUBLE_EQ(evalOk("r*2", {{"r", 0.25}}), 0.5);
}

TEST(DeckExpr, ErrorsPointAtTheOffendingToken) {
  auto off = [](const std::string& e) {
    auto r = io::evaluateExpr(e, {});
    return std::holds_alternative<io::ExprError>(r) ? std::get<io::ExprError>(r).off : 9999u;
  };
  EXPECT_EQ(off("1 / 0"), 2u);
  EXPECT_EQ(off("sqrt(-1)"), 0u);
  EXPECT_EQ(off("log(0)"), 0u);
  EXPECT_EQ(off("2 * foo"), 4u);
  EXPECT_EQ(off("(1 + 2"), 0u);
  EXPECT_EQ(off("1e999"), 0u);
  EXPECT_EQ(off("1 +"), 3u);
  EXPECT_EQ(off("squrt(2)"), 0u);
  EXPECT_EQ(std::get<io::ExprError>(io::evaluateExpr("squrt(2)", {})).hint, "did you mean 'sqrt'?");
}

TEST(DeckExpr, FormatRoundTripsAndPrintsExactIntegersPlainly) {
  EXPECT_EQ(io::formatNumber(10000), "10000");
  EXPECT_EQ(io::formatNumber(1e15), "1000000000000000");
  EXPECT_EQ(io::formatNumber(-3), "-3");
  EXPECT_EQ(io::formatNumber(0.1), "0.1");
  const double third = 1.0 / 3.0;
  EXPECT_EQ(std::stod(io::formatNumber(third)), third);
  EXPECT_EQ(std::stod(io::formatNumber(273.15)), 273.15);
}

TEST(DeckVariables, SubstitutionUsesTheValue) {
  const auto d = parse(kPre +
                       "variable a equal 2\n"
                       "variable b equal (a + 1) * 1e-7 # 3e-7\n"
                       "simulation_timestep ${b}\n");
  EXPECT_DOUBLE_EQ(lastDt(d), 3e-7);
  EXPECT_NE(d.resolvedText.find("simulation_timestep 3e-07\n"), std::string::npos)
      << d.resolvedText;
}

TEST(DeckVariables, IntegerValueWorksAsACount) {
  const auto d = parse(kPre +
                       "variable n equal 1e4\n"
                       "region id box type block low (0,0,0) high (1,1,1)\n"
                       "particle_template id t material steel radius 0.01\n"
                       "particle_distribution id d templates {t} fractions {1}\n"
                       "insertion mode pack region box particle_distribution d target_particle_count ${n}\n");
  const auto& ins = std::get<cmd::Insertion>(d.commands.back());
  EXPECT_EQ(ins.targetCount, 10000);
  EXPECT_NE(d.resolvedText.find("target_particle_count 10000\n"), std::string::npos);
}

// The deck line carries the whole expression: commas of min/max, '?' ':' and '**' included.
// Python: (3 ** 2 if max(1, 2) > 1 else 0) ** 0.5 * min(2, 1, 5) * 1e-7 = 3e-07.
TEST(DeckVariables, FunctionsAndConditionalsOnADeckLine) {
  const auto d = parse(kPre +
                       "variable a equal max(1, 2) > 1 ? 3 ** 2 : log(-1)\n"
                       "variable b equal pow(a, 0.5) * min(floor(2.7), ceil(0.2), abs(-5)) * 1e-7\n"
                       "simulation_timestep ${b}\n");
  EXPECT_DOUBLE_EQ(lastDt(d), 3e-7);
}

TEST(DeckVariables, BracedReferenceInsideExpressionAndMidWord) {
  const auto d = parse(kPre + "variable a equal 3\nvariable b equal ${a}^2 + a\nsimulation_timestep ${b}e-7\n");
  EXPECT_DOUBLE_EQ(lastDt(d), 12e-7);
}

TEST(DeckVariables, UndefinedVariableIsReportedAtTheDollar) {
  expectOne(kPre + "neighbor_skin ${skin}\n", "deck.in:5:15", {"undefined variable 'skin'"});
}

TEST(DeckVariables, UndefinedVariableGetsDidYouMean) {
  expectOne(kPre + "variable skin equal 0.1\nneighbor_skin ${skn}\n", "deck.in:6:15", {"'skn'", "did you mean 'skin'?"});
}

TEST(DeckVariables, UndefinedBareNameInExpressionAtItsColumn) {
  expectOne(kPre + "variable x equal 2 * yy\n", "deck.in:5:22", {"undefined variable 'yy'"});
}

TEST(DeckVariables, FailedDefinitionDoesNotCascadeIntoItsUses) {
  // One error for the bad definition; the uses of x are silent.
  expectOne(kPre + "variable x equal 1/0\nneighbor_skin ${x}\nvariable y equal x + 1\n", "deck.in:5:19",
            {"division by zero"});
}

TEST(DeckVariables, SelfReferenceBeforeDefinitionIsAnError) {
  expectOne(kPre + "variable x equal x + 1\nneighbor_skin ${x}\n", "deck.in:5:18", {"undefined variable 'x'"});
}

TEST(DeckVariables, RedefinitionUsesTheOldValue) {
  const auto d = parse(kPre + "variable x equal 1\nvariable x equal x + 1\nneighbor_skin ${x}\n");
  EXPECT_DOUBLE_EQ(std::get<cmd::NeighborSkin>(d.commands.back()).skin, 2.0);
}

TEST(DeckVariables, CommandLineVarOverridesDeckSilently) {
  DeckOptions o;
  o.vars = {{"dt", "2*1e-6"}};
  const auto d = parse(kPre + "variable dt equal 5e-6\nsimulation_timestep ${dt}\n", o);
  EXPECT_DOUBLE_EQ(lastDt(d), 2e-6);
  EXPECT_NE(d.resolvedText.find("variable dt equal 2e-06"), std::string::npos) << d.resolvedText;
}

TEST(DeckVariables, CommandLineVarOverridesEvenAnInvalidDeckDefinition) {
  DeckOptions o;
  o.vars = {{"dt", "1e-6"}};
  EXPECT_NO_THROW(parse(kPre + "variable dt equal 1/0\nsimulation_timestep ${dt}\n", o));
}

TEST(DeckVariables, BadCommandLineVarIsReported) {
  DeckOptions o;
  o.vars = {{"dt", "1e-6*q"}};
  const auto ds = errorsOf(kPre, o);
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].loc.str(), "<command line>:1:9");
  EXPECT_NE(ds[0].message.find("undefined variable 'q'"), std::string::npos);
}

TEST(DeckVariables, UnusedCommandLineVarIsAnErrorWithDidYouMean) {
  DeckOptions o;
  o.vars = {{"radius", "1e-3"}, {"tend", "0.1"}};
  const auto ds = errorsOf(kPre + "variable t_end equal 0.2\nvariable radius equal 2e-3\nneighbor_skin ${radius}\n"
                                  "simulate time ${t_end}\n", o);
  ASSERT_EQ(ds.size(), 1u) << (ds.empty() ? std::string("no error") : InputError(ds).what());
  EXPECT_EQ(ds[0].loc.str(), "<command line>:2:1");
  EXPECT_NE(ds[0].message.find("--var tend is not used"), std::string::npos) << ds[0].format();
  EXPECT_NE(ds[0].hint.find("t_end"), std::string::npos) << ds[0].format();
}

TEST(DeckVariables, CommandLineVarCountsAsUsedInExpressionsAndOtherVars) {
  DeckOptions o;
  o.vars = {{"n", "4"}, {"m", "n*2"}};
  EXPECT_NO_THROW(parse(kPre + "variable k equal m + 1\nneighbor_skin ${k}\n", o));
  o.vars = {{"scale", "2"}};
  const auto ds = errorsOf(kPre, o);
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_NE(ds[0].hint.find("uses no variables"), std::string::npos) << ds[0].format();
}

TEST(DeckSyntax, ADeckEndingOnAContinuationIsAnError) {
  expectOne(kPre + "neighbor_skin 0.001 &   # more to come\n\n", "deck.in:5:21", {"ends with a '&'"});
  EXPECT_NO_THROW(parse(kPre + "neighbor_skin &\n 0.001\n"));
}

TEST(DeckVariables, UnsupportedStyleAndReservedName) {
  expectOne(kPre + "variable x string abc\n", "deck.in:5:12", {"unsupported variable style 'string'"});
  expectOne(kPre + "variable pi equal 3\n", "deck.in:5:10", {"'pi'", "reserved"});
}

TEST(DeckSyntax, CommentsAndBlankLinesAreIgnored) {
  const auto d = parse("# header\n\n   \nsimulation_domain low (0,0,0) high (1,1,1) # trailing\n#last");
  ASSERT_EQ(d.commands.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<cmd::SimulationDomain>(d.commands[0]));
}

TEST(DeckSyntax, ContinuationJoinsLinesAndKeepsColumns) {
  const std::string deck =
      "simulation_domain low (0,0,0) &   # comment after the ampersand\n"
      "    high (1,1,1)\n"
      "neighbor_skin &\n"
      "  -1\n";
  const auto ds = errorsOf(deck);
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].loc.str(), "deck.in:4:3");  // the value on the continuation line
  EXPECT_NE(ds[0].message.find("'neighbor_skin' must be in (0, "), std::string::npos);
}

TEST(DeckSyntax, ContinuedLineIsOneCommandInResolvedText) {
  const auto d = parse("simulation_domain low (0,0,0) &\n high (1,1,1)\n");
  EXPECT_NE(d.resolvedText.find("simulation_domain low (0,0,0) high (1,1,1)\n"), std::string::npos);
}

TEST(DeckSyntax, VectorsMayContainSpaces) {
  const auto d = parse("simulation_domain low ( -1 , -2.5,  0 ) high (1 ,2, 3e0)\n");
  const auto& dom = std::get<cmd::SimulationDomain>(d.commands[0]);
  EXPECT_EQ(dom.low, Vec3(-1, -2.5, 0));
  EXPECT_EQ(dom.high, Vec3(1, 2, 3));
}

TEST(DeckSyntax, ListsMayContainSpaces) {
  const auto d = parse("materials { steel ,  glass }\n");
  EXPECT_EQ(std::get<cmd::Materials>(d.commands[0]).names, (std::vector<std::string>{"steel", "glass"}));
}

TEST(DeckSyntax, UnclosedVectorIsReportedAtTheParen) {
  expectOne("simulation_domain low (0,0,0 high (1,1,1)\n", "deck.in:1:35", {"unexpected '('", "deck.in:1:23 is not closed"});
  expectOne("simulation_domain low (0,0,0) high (1,1,1\n", "deck.in:1:36", {"unclosed '('"});
}

TEST(DeckSyntax, ResolvedTextStartsWithSourceCommentAndDropsComments) {
  const auto d = parse("# my comment\nvariable L equal 2\nsimulation_domain low (0,0,0) high (${L},${L},${L}) # c\n");
  EXPECT_EQ(d.resolvedText.rfind("# meltdem resolved deck of deck.in\n", 0), 0u) << d.resolvedText;
  EXPECT_EQ(d.resolvedText.find("my comment"), std::string::npos);
  EXPECT_NE(d.resolvedText.find("variable L equal 2\n"), std::string::npos);
  EXPECT_NE(d.resolvedText.find("simulation_domain low (0,0,0) high (2,2,2)\n"), std::string::npos);
}

TEST(DeckSyntax, ResolvedTextReparsesToTheSameCommands) {
  DeckOptions o;
  o.vars = {{"r", "0.5e-2"}};
  const auto d = parse(kPre + "variable r equal 1\nvariable d equal 2*r\nneighbor_skin ${d}\n", o);
  const auto again = parse(d.resolvedText);
  ASSERT_EQ(again.commands.size(), d.commands.size());
  EXPECT_DOUBLE_EQ(std::get<cmd::NeighborSkin>(again.commands.back()).skin, 0.01);
}

TEST(DeckSeed, HeatTransferAndMeltingLinesParse) {
  const auto d = parse(kPre +
                       "enable_heat_transfer initial_particle_temperature 273.15\n"
                       "enable_particle_melting minimum_volume 1e-11\n");
  const auto& h = std::get<cmd::EnableHeatTransfer>(d.commands[d.commands.size() - 2]);
  EXPECT_DOUBLE_EQ(h.initialParticleTemperature, 273.15);
  EXPECT_EQ(h.id, "heat");
  EXPECT_EQ(h.internalModel, cmd::InternalTemperatureModel::Uniform);
  EXPECT_EQ(h.numberOfShells, 1);
  EXPECT_EQ(h.shellSolver, cmd::ShellSolver::Implicit);
  EXPECT_EQ(h.conductionModel, cmd::ConductionModel::Batchelor);
  EXPECT_FALSE(h.areaCorrection);
  EXPECT_FALSE(h.maximumParticleTemperature);
  const auto& m = std::get<cmd::EnableParticleMelting>(d.commands.back());
  ASSERT_TRUE(m.minimumVolume);
  EXPECT_DOUBLE_EQ(*m.minimumVolume, 1e-11);
  EXPECT_FALSE(m.minimumRadius);
  EXPECT_FALSE(m.disableConduction);
  EXPECT_FALSE(m.enableLiquidSolidification);
  EXPECT_DOUBLE_EQ(m.attenuateSolidification, 1.0);
  EXPECT_EQ(m.loc.str(), "deck.in:6:1");
}

}  // namespace
