// Stability case 7 (of the stability suite): bad input. Every deck below breaks one value of a valid deck
// (NaN and infinity, negative and zero sizes, zero density, a time step of 0, absurd counts
// and intervals); each must be refused before step 1 with an InputError that names the
// deck's file:line:column, and none may crash, hang or run silently wrong. The second test
// parses every input the deck fuzzer (fuzz_deck.sh) ever crashed on, kept in
// tests/stability/fuzz/regressions.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "support/deck_runner.hpp"

using namespace meltdem;

namespace {
const std::vector<std::string> kBase = {
    "simulation_domain low (0,0,0) high (0.01,0.01,0.01)",
    "boundary_conditions x fixed y fixed z fixed",
    "materials {glass}",
    "material_properties glass density 2500 youngsModulus 5e6 poissonsRatio 0.25 coefficientRestitution 0.5 "
    "coefficientFriction 0.5 thermalConductivity 1 thermalCapacity 800",
    "particle_contact_model normal hertz tangential history",
    "particle_template id s material glass radius 0.0005",
    "particle_distribution id d templates {s} fractions {1}",
    "region id box type block low (0,0,0) high (0.01,0.01,0.01)",
    "insertion mode pack region box particle_distribution d target_particle_count 10 seed 1",
    "simulation_timestep 1e-6",
    "simulate time_steps 10",
};

struct BadCase {
  const char* what;
  int line;              // 1-based line of kBase to change (0: insert `to` before simulate, -1: as line 2)
  const char* from;      // text of that line to replace
  const char* to;
  int errorLine;         // line the error must name
  const char* mustSay;   // a word of the message
};

const BadCase kCases[] = {
    {"NaN density", 4, "density 2500", "density nan", 4, "NaN"},
    {"infinite density", 4, "density 2500", "density inf", 4, "infinity"},
    {"zero density", 4, "density 2500", "density 0", 4, "must be in (0, "},
    {"negative density", 4, "density 2500", "density -2500", 4, "must be in (0, "},
    {"overflowing modulus", 4, "youngsModulus 5e6", "youngsModulus 1e999", 4, "out of range"},
    {"Poisson ratio above 0.5", 4, "poissonsRatio 0.25", "poissonsRatio 0.7", 4, "poissonsRatio"},
    {"restitution 0", 4, "coefficientRestitution 0.5", "coefficientRestitution 0", 4, "coefficientRestitution"},
    {"negative radius", 6, "radius 0.0005", "radius -0.0005", 6, "must be in (0, "},
    {"zero radius", 6, "radius 0.0005", "radius 0", 6, "must be in (0, "},
    {"NaN radius", 6, "radius 0.0005", "radius nan", 6, "NaN"},
    {"radius of 1e-300 m", 6, "radius 0.0005", "radius 1e-300", 10, "Rayleigh time"},
    {"radius larger than the box", 6, "radius 0.0005", "radius 1", 9, "insertion"},
    {"inverted domain", 1, "high (0.01,0.01,0.01)", "high (-0.01,0.01,0.01)", 1, "must exceed"},
    {"NaN domain corner", 1, "high (0.01,0.01,0.01)", "high (nan,0.01,0.01)", 1, "NaN"},
    {"time step 0", 10, "1e-6", "0", 10, "must be > 0"},
    {"negative time step", 10, "1e-6", "-1e-6", 10, "must be > 0"},
    {"NaN time step", 10, "1e-6", "nan", 10, "NaN"},
    {"infinite time step", 10, "1e-6", "inf", 10, "infinity"},
    {"simulate time 1e7 (1e13 steps)", 11, "time_steps 10", "time 1e7", 11, "1e12"},
    {"simulate time 1e300", 11, "time_steps 10", "time 1e300", 11, "1e12"},
    {"1e15 particles", 9, "count 10", "count 1e15", 9, "target_particle_count"},
    {"negative count", 9, "count 10", "count -5", 9, "target_particle_count"},
    {"fractional count", 9, "count 10", "count 10.5", 9, "whole number"},
    {"count the region cannot hold", 9, "count 10", "count 4000", 9, "fills"},
    {"1e13 steps", 11, "time_steps 10", "time_steps 1e13", 11, "time_steps"},
    {"zero steps", 11, "time_steps 10", "time_steps 0", 11, "time_steps"},
    {"division by zero", 4, "density 2500", "density ${x}", 2, "division by zero"},
    {"absurd impact speed", 9, "seed 1", "seed 1 velocity constant (1e200,0,0)", 9, "the speed of light"},
    {"absurd gravity", 0, "", "enable_gravity magnitude 1e300", 10, "Hertz contact time"},
    {"a billion shells", 0, "", "enable_heat_transfer initial_particle_temperature 300 internal_temperature_model shell "
                                "number_of_shells 1000000000", 11, "number_of_shells"},
    {"negative temperature", 0, "", "enable_heat_transfer initial_particle_temperature -5", 11, "must be in (0, 1000000000] K"},
    {"NaN temperature", 0, "", "enable_heat_transfer initial_particle_temperature nan", 11, "NaN"},
    {"zero log interval", 0, "", "write_to_terminal_timestep 0", 11, "must be > 0"},
    {"more ranks than exist", -1, "", "processors 100000 1 1", 2, "100000"},
};

std::string deckFor(const BadCase& c) {
  std::vector<std::string> lines = kBase;
  if (c.line > 0) {
    std::string& l = lines[static_cast<std::size_t>(c.line - 1)];
    const auto at = l.find(c.from);
    if (at == std::string::npos) ADD_FAILURE() << "case '" << c.what << "' does not match line " << c.line;
    else l.replace(at, std::string(c.from).size(), c.to);
  } else {
    lines.insert(c.line == 0 ? lines.end() - 1 : lines.begin() + 1, c.to);
  }
  if (std::string(c.to).find("${x}") != std::string::npos) lines.insert(lines.begin() + 1, "variable x equal 1/0");
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}
}  // namespace

TEST(BadInput, RefusedBeforeStep1WithFileLineColumn) {
  int refused = 0;
  for (const BadCase& c : kCases) {
    const std::string deck = deckFor(c);
    bool stepped = false;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      testsupport::runDeck(deck, [&](const Simulation&) { stepped = true; });
      ADD_FAILURE() << c.what << ": not refused";
    } catch (const InputError& e) {
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const Diagnostic& d = e.diagnostics().front();
      std::printf("%-40s -> %s (%.0f ms)\n", c.what, d.format().substr(0, 150).c_str(), ms);
      EXPECT_EQ(d.loc.file, "test.in") << c.what;
      EXPECT_EQ(d.loc.line, c.errorLine) << c.what << ": " << e.what();
      EXPECT_GE(d.loc.col, 1) << c.what;
      EXPECT_NE(std::string(e.what()).find(c.mustSay), std::string::npos) << c.what << ": " << e.what();
      EXPECT_LT(ms, 5000) << c.what << ": refusing took too long";
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.what << ": not an InputError: " << e.what();
    }
    EXPECT_FALSE(stepped) << c.what << ": a step ran";
  }
  EXPECT_EQ(refused, static_cast<int>(std::size(kCases)));
}

// Intervals far below the time step log, checkpoint or dump every step; they must not
// loop for ever choosing the next time (they once did).
TEST(BadInput, TinyIntervalsDoNotHang) {
  std::vector<std::string> lines = kBase;
  lines.insert(lines.end() - 1, "write_to_terminal_timestep 1e-300");
  std::string deck;
  for (const auto& l : lines) deck += l + "\n";
  std::int64_t steps = 0;
  auto sim = testsupport::runDeck(deck, [&](const Simulation&) { ++steps; });
  EXPECT_EQ(steps, 10);
}

TEST(BadInput, FuzzRegressions) {
  const std::filesystem::path dir = std::filesystem::path(MELTDEM_SOURCE_DIR) / "tests/stability/fuzz/regressions";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().filename().string().rfind("README", 0) == 0) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    try {
      io::Deck d = io::parseDeckString(text.str(), "fuzz.in", "", {});
      io::parseDeckString(d.resolvedText, "resolved.in", "", {});  // the resolved text parses too
    } catch (const InputError& e) {
      for (const auto& diag : e.diagnostics())
        EXPECT_TRUE(diag.loc.valid() || diag.message.rfind("too many errors", 0) == 0) << entry.path() << ": " << diag.format();
    }
    ++n;
  }
  std::printf("%d fuzz regression inputs parsed without a crash\n", n);
  EXPECT_GT(n, 0);
}
