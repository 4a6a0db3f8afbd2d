#pragma once
// The command reference (docs/deck.md) as `meltdem help` reads it. A command's entry is the
// section under a level-3 heading that names it in backticks ("### `mesh`", or several
// commands in one heading: "### `particle_contact_model`, `wall_contact_model`"), up to the
// next heading of level 1 to 3. Pure functions of the manual's text.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace meltdem::io {

// The words the level-3 headings name, in the manual's order: the first word of each
// backticked span that is a command word (a-z and _): "`insertion mode rate_in_region|stream`"
// names "insertion", "`${NAME}`" nothing.
std::vector<std::string> referenceWords(std::string_view manual);
// The section of `word` (heading included), or nothing when no heading names it.
std::optional<std::string> referenceSection(std::string_view manual, std::string_view word);

}  // namespace meltdem::io
