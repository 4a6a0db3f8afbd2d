#include "deck/deck.hpp"

#include <filesystem>

#include "core/content_hash.hpp"
#include "deck/deck_diagnostics.hpp"
#include "deck/deck_files.hpp"
#include "deck/deck_reader.hpp"

namespace meltdem::io {

namespace {

Deck run(std::string_view text, const std::string& name, const std::string& dir,
         const DeckOptions& opts) {
  Deck deck;
  deck.path = name;
  deck.folder = absoluteFolder(dir);
  // The file's name, not its path: the text travels in checkpoints to other machines.
  deck.resolvedText = "# meltdem resolved deck of " + escapeLineText(std::filesystem::path(name).filename().string()) + "\n";
  DiagSink diags;
  try {
    DeckReader reader(diags, deck);
    reader.defineCommandLineVars(opts);
    reader.readText(text, name, dir);
    reader.finish(name);
  } catch (const TooManyErrors&) {
    // The sink already holds the final "too many errors" diagnostic.
  }
  if (!diags.empty()) throw InputError(diags.take());
  return deck;
}

}  // namespace

Deck parseDeckFile(const std::string& path, const DeckOptions& opts) {
  std::string text, why;
  if (!readWholeFile(path, text, why))
    throw InputError(SourceLoc{path, 0, 0}, "cannot read deck file " + path + ": " + why,
                     "check the path given on the command line");
  Deck deck = run(text, path, folderOf(path), opts);
  std::vector<SourceFile> files;  // the deck first, then what it read, in order
  noteSourceFile(files, path, contentHash(text));
  files.insert(files.end(), deck.files.begin(), deck.files.end());
  deck.files = std::move(files);
  return deck;
}

Deck parseDeckString(const std::string& text, const std::string& name,
                     const std::string& baseDir, const DeckOptions& opts) {
  return run(text, name, baseDir, opts);
}

}  // namespace meltdem::io
