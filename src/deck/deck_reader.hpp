#pragma once
// The deck driver behind parseDeck*: walks the logical lines of a deck and its includes,
// keeps the variables, substitutes ${NAME}, and hands every command line to its parser.
// Contract: it only reports (into the DiagSink), never throws except TooManyErrors; the
// public functions in deck.cpp turn the collected diagnostics into one InputError.
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "deck/command_parsers_context.hpp"
#include "deck/deck.hpp"
#include "deck/deck_diagnostics.hpp"
#include "deck/expr.hpp"
#include "deck/lexer.hpp"

namespace meltdem::io {

inline constexpr int kMaxIncludeDepth = 32;
// The logical lines a deck may expand to with its includes: a fan-out of includes (a file
// naming another twice, n levels deep: 2^n lines) is refused before it is expanded.
inline constexpr double kMaxDeckLines = 1e6;

class DeckReader {
 public:
  DeckReader(DiagSink& diags, Deck& deck);

  // --var definitions, evaluated in order before the deck is read.
  void defineCommandLineVars(const DeckOptions& opts);
  // Reads one file's text; `display` names it in locations, `dir` resolves its paths.
  void readText(std::string_view text, const std::string& display, const std::string& dir);
  // End-of-deck checks (an empty deck).
  void finish(const std::string& topName);

 private:
  struct Substituted {
    LogicalLine line;
    bool ok = true;  // false: a ${} failed (reported, or silently for a failed variable)
  };
  Substituted substitute(const LogicalLine& in);
  void handleLine(const LogicalLine& raw, const std::string& dir);
  void handleVariable(const LogicalLine& line, bool ok);
  void handleInclude(const LogicalLine& line, const std::string& dir);
  void handleCommand(const LogicalLine& line, const std::string& dir, bool ok);
  // Every identifier of `text` counts as a use (expressions name variables bare).
  void noteNamesIn(std::string_view text);
  // The text of `path`, read once however often it is included (nullptr and `why` when it
  // cannot be read).
  const std::string* fileText(const std::string& path, std::string& why);
  // The logical lines `path` expands to with the includes it names literally (one named
  // through ${} counts as one line), counted without expanding; a cycle counts once.
  double expansionOf(const std::string& path, int depth);


  DiagSink& diags_;
  Deck& deck_;
  ParseContext ctx_;
  VarTable vars_;
  std::set<std::string, std::less<>> fromCommandLine_;
  std::vector<std::pair<std::string, int>> commandLineOrder_;  // name, position on the command line
  // Names the deck uses or defines: a --var outside them is a typo or a stale script.
  std::set<std::string, std::less<>> deckNames_;
  std::vector<std::string> includeStack_;  // canonical paths of the files being read
  std::size_t commandLines_ = 0;
  double linesRead_ = 0;  // logical lines handled so far, includes expanded
  std::map<std::string, std::string> texts_;  // canonical path -> the file's text
  std::map<std::string, double> expansion_;   // canonical path -> expansionOf
};

}  // namespace meltdem::io
