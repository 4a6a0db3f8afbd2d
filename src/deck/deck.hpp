#pragma once
// The input deck: text -> validated typed commands (io/commands.hpp). Contract:
//  - parseDeckFile/parseDeckString either return every command of the deck in order (with
//    includes flattened) or throw meltdem::InputError holding every diagnostic found
//    (capped at about 100, then "too many errors"); they never crash or hang on any bytes.
//  - `variable NAME equal EXPR` defines a number; ${NAME} is substituted anywhere in a line;
//    DeckOptions::vars (--var NAME=EXPR) are evaluated first and win over deck definitions.
//  - `include FILE` is resolved against the including file's folder, as is read_particles.
//  - resolvedText is the deck as it ran: one command per line after include expansion and
//    substitution, comments dropped, variables written with their values; re-parsing it
//    without --var gives the same commands.
#include <string>
#include <utility>
#include <vector>

#include "core/errors.hpp"
#include "config/commands.hpp"
#include "deck/deck_sources.hpp"

namespace meltdem::io {

struct DeckOptions {
  // --var NAME=VALUE, in command-line order; override deck `variable`s of the same name.
  std::vector<std::pair<std::string, std::string>> vars;
  // false: read_particles keeps its file name and the file is read when the command runs
  // (meltdem resume: the checkpoint holds the particles, the CSV may be gone).
  bool readParticleFiles = true;
};

struct Deck {
  std::string path;                    // the top deck file as given
  std::vector<cmd::Command> commands;  // in deck order (includes flattened)
  std::string resolvedText;            // starts with a comment line naming the source file
  std::string folder;                  // absolute: relative paths of the deck are taken from it
  std::vector<SourceFile> files;       // every file read for it, by the parser and the set-up
};

Deck parseDeckFile(const std::string& path, const DeckOptions& opts);

// Same on in-memory text; `name` is used in locations, `baseDir` resolves relative
// include/read_particles paths ("" = the current directory).
Deck parseDeckString(const std::string& text, const std::string& name,
                     const std::string& baseDir, const DeckOptions& opts);

}  // namespace meltdem::io
