// `meltdem help`: the command reference cut into one section per command, from a small
// manual written here and from the real docs/deck.md (every parser's command has an entry).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "deck/command_parsers.hpp"
#include "deck/reference.hpp"
#include "support/program.hpp"

using meltdem::io::referenceSection;
using meltdem::io::referenceWords;

namespace {
const char* kManual =
    "# Reference\n"
    "## Syntax\n"
    "### Variables: `variable`, `${NAME}` and `--var`\n"
    "variable text\n"
    "## Walls\n"
    "### `mesh`\n"
    "```\n"
    "### `not_a_heading` inside a fence\n"
    "```\n"
    "mesh text\n"
    "#### Mesh details\n"
    "still mesh\n"
    "### `particle_contact_model`, `wall_contact_model`\n"
    "contact text\n"
    "## Run\n"
    "### `insertion mode rate_in_region|stream`\n"
    "rate text\n";

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST(Reference, SectionsRunToTheNextHeadingOfLevelThreeOrAbove) {
  EXPECT_EQ(referenceWords(kManual),
            (std::vector<std::string>{"variable", "mesh", "particle_contact_model", "wall_contact_model", "insertion"}));
  EXPECT_EQ(*referenceSection(kManual, "mesh"),
            "### `mesh`\n```\n### `not_a_heading` inside a fence\n```\nmesh text\n#### Mesh details\nstill mesh\n");
  EXPECT_EQ(*referenceSection(kManual, "wall_contact_model"), "### `particle_contact_model`, `wall_contact_model`\ncontact text\n");
  EXPECT_EQ(*referenceSection(kManual, "variable"), "### Variables: `variable`, `${NAME}` and `--var`\nvariable text\n");
  EXPECT_EQ(*referenceSection(kManual, "insertion"), "### `insertion mode rate_in_region|stream`\nrate text\n");
  EXPECT_FALSE(referenceSection(kManual, "not_a_heading"));
  EXPECT_FALSE(referenceSection(kManual, "${NAME}"));
  EXPECT_FALSE(referenceSection(kManual, "mes"));
}

TEST(Reference, EveryCommandOfTheParsersHasAnEntry) {
  const std::string manual = readFile(std::string(MELTDEM_SOURCE_DIR) + "/docs/deck.md");
  ASSERT_GT(manual.size(), 10000u);
  for (const std::string& c : meltdem::io::commandNames()) EXPECT_TRUE(referenceSection(manual, c)) << c;
  for (const char* c : {"variable", "include"}) EXPECT_TRUE(referenceSection(manual, c)) << c;
}

TEST(Reference, HelpPrintsOneCommandOrTheListAndRefusesAnUnknownOne) {
  const std::string manual = readFile(std::string(MELTDEM_SOURCE_DIR) + "/docs/deck.md");
  auto r = meltdem::testsupport::runMeltdem("help mesh");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.output, *referenceSection(manual, "mesh"));  // the built-in reference is today's docs/deck.md
  r = meltdem::testsupport::runMeltdem("help");
  EXPECT_EQ(r.code, 0);
  for (const std::string& c : meltdem::io::commandNames()) EXPECT_NE(r.output.find(" " + c), std::string::npos) << c;
  r = meltdem::testsupport::runMeltdem("help mesch");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("no deck command 'mesch'; did you mean 'mesh'?"), std::string::npos) << r.output;
}
