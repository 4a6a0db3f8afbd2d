#include "deck/deck_reader.hpp"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/content_hash.hpp"
#include "deck/command_parsers.hpp"
#include "deck/deck_files.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

namespace {

struct Word {
  std::string_view text;
  std::size_t off;
};

// The next whitespace-separated word at or after `pos` (empty text at the end).
Word nextWord(const std::string& t, std::size_t& pos) {
  while (pos < t.size() && isBlank(t[pos])) ++pos;
  const std::size_t b = pos;
  while (pos < t.size() && !isBlank(t[pos])) ++pos;
  return {std::string_view(t).substr(b, pos - b), b};
}

std::string canonicalKey(const std::string& path) {
  std::error_code ec;
  auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return ec ? std::filesystem::path(path).lexically_normal().string() : p.string();
}

std::vector<std::string> namesOf(const VarTable& vars) {
  std::vector<std::string> v;
  for (const auto& kv : vars) v.push_back(kv.first);
  return v;
}

}  // namespace

DeckReader::DeckReader(DiagSink& diags, Deck& deck)
    : diags_(diags), deck_(deck), ctx_(diags, deck.commands) {
  ctx_.files = &deck.files;
}

void DeckReader::defineCommandLineVars(const DeckOptions& opts) {
  ctx_.readParticleFiles = opts.readParticleFiles;
  std::string header;
  for (std::size_t i = 0; i < opts.vars.size(); ++i) {
    const auto& [name, value] = opts.vars[i];
    const std::string shownArg = "--var " + name + "=" + value;
    const int line = static_cast<int>(i) + 1;
    const int valueCol = static_cast<int>(name.size()) + 2;  // columns within NAME=VALUE
    const SourceLoc nameLoc{"<command line>", line, 1};
    if (!isIdentifier(name) || isReservedName(name)) {
      diags_.error(nameLoc, "invalid variable name " + shown(name) + " in --var",
                   isReservedName(name) ? "'" + name + "' is a reserved name (a function or pi)"
                                        : "names are letters, digits and _, not starting with a digit");
      continue;
    }
    if (fromCommandLine_.count(name)) {
      diags_.error(nameLoc, "--var " + name + " given twice", "give each variable once");
      continue;
    }
    fromCommandLine_.insert(name);
    commandLineOrder_.emplace_back(name, line);
    noteNamesIn(value);
    auto r = evaluateExpr(value, vars_);
    if (auto* e = std::get_if<ExprError>(&r)) {
      if (!e->silent)
        diags_.error(SourceLoc{"<command line>", line, valueCol + static_cast<int>(e->off)},
                     e->message + " in " + shown(shownArg), e->hint);
      vars_[name] = std::nullopt;
      continue;
    }
    const double v = std::get<double>(r);
    vars_[name] = v;
    header += "variable " + name + " equal " + formatNumber(v) + "\n";
  }
  if (!header.empty()) deck_.resolvedText += "# from --var on the command line\n" + header;
}

void DeckReader::readText(std::string_view text, const std::string& display,
                          const std::string& dir) {
  includeStack_.push_back(canonicalKey(resolvePath(dir, std::filesystem::path(display).filename().string())));
  for (const LogicalLine& line : splitLogicalLines(text, display)) handleLine(line, dir);
  if (const auto [line, col] = danglingContinuation(text); line > 0)
    diags_.error(SourceLoc{display, line, col}, "the file ends with a '&' that continues nothing",
                 "remove the '&', or add the rest of the command on the next line");
  includeStack_.pop_back();
}

DeckReader::Substituted DeckReader::substitute(const LogicalLine& in) {
  Substituted s{LogicalLine{}, true};
  const std::string& t = in.text;
  if (t.find("${") == std::string::npos) {
    s.line = in;
    return s;
  }
  LineBuilder b(in.file);
  std::size_t copied = 0, pos = 0;
  while ((pos = t.find("${", pos)) != std::string::npos) {
    const std::size_t close = t.find('}', pos + 2);
    const SourceLoc at = in.loc(pos);
    if (close == std::string::npos) {
      diags_.error(at, "unterminated '${' (missing '}')", "write ${NAME}");
      s.ok = false;
      break;
    }
    const std::string_view name = std::string_view(t).substr(pos + 2, close - pos - 2);
    deckNames_.emplace(name);
    auto it = vars_.find(name);
    b.appendRange(in, copied, pos);
    if (it == vars_.end()) {
      std::string hint = didYouMean(name, namesOf(vars_));
      if (hint.empty()) hint = "define it first with 'variable NAME equal EXPR' or --var NAME=VALUE";
      diags_.error(at, (isIdentifier(name) ? "undefined variable " : "invalid variable name ") +
                           shown(name) + " in ${...}", hint);
      s.ok = false;
      b.appendRange(in, pos, close + 1);
    } else if (!it->second) {
      s.ok = false;  // its definition failed and was reported there
      b.appendRange(in, pos, close + 1);
    } else {
      b.appendFixed(formatNumber(*it->second), at);
    }
    copied = pos = close + 1;
  }
  b.appendRange(in, copied, t.size());
  s.line = b.take();
  return s;
}

const std::string* DeckReader::fileText(const std::string& path, std::string& why) {
  const std::string key = canonicalKey(path);
  if (const auto it = texts_.find(key); it != texts_.end()) return &it->second;
  std::string text;
  if (!readWholeFile(path, text, why)) return nullptr;
  return &texts_.emplace(key, std::move(text)).first->second;
}

double DeckReader::expansionOf(const std::string& path, int depth) {
  const std::string key = canonicalKey(path);
  if (const auto it = expansion_.find(key); it != expansion_.end()) return it->second;
  std::string why;
  const std::string* text = fileText(path, why);
  if (!text || depth > kMaxIncludeDepth) return 1;  // reported where it is included
  expansion_[key] = 1;                              // a cycle: reported where it closes
  double lines = 0;
  for (const LogicalLine& l : splitLogicalLines(*text, path)) {
    lines += 1;
    std::size_t pos = 0;
    if (nextWord(l.text, pos).text != "include") continue;
    const Word file = nextWord(l.text, pos);
    if (!file.text.empty() && file.text.find("${") == std::string_view::npos)
      lines += expansionOf(resolvePath(folderOf(path), std::string(file.text)), depth + 1);
  }
  return expansion_[key] = lines;
}

void DeckReader::handleLine(const LogicalLine& raw, const std::string& dir) {
  linesRead_ += 1;
  Substituted sub = substitute(raw);
  const LogicalLine& line = sub.line;
  std::size_t pos = 0;
  const Word first = nextWord(line.text, pos);
  if (first.text == "variable") return handleVariable(line, sub.ok);
  if (first.text == "include") {
    if (sub.ok) handleInclude(line, dir);
    return;
  }
  ++commandLines_;
  deck_.resolvedText.append(line.text).push_back('\n');
  handleCommand(line, dir, sub.ok);
}

void DeckReader::handleVariable(const LogicalLine& line, bool ok) {
  std::size_t pos = 0;
  const Word kw = nextWord(line.text, pos);
  const Word name = nextWord(line.text, pos);
  const Word style = nextWord(line.text, pos);
  while (pos < line.text.size() && isBlank(line.text[pos])) ++pos;
  const std::size_t exprOff = pos;
  if (name.text.empty()) {
    diags_.error(line.loc(kw.off), "missing variable name after 'variable'", "write 'variable NAME equal EXPR'");
    return;
  }
  const std::string key(name.text);
  deckNames_.insert(key);
  if (exprOff < line.text.size()) noteNamesIn(std::string_view(line.text).substr(exprOff));
  if (fromCommandLine_.count(key)) {  // --var wins, silently
    deck_.resolvedText += "# variable " + key + " set by --var\n";
    return;
  }
  if (!isIdentifier(name.text) || isReservedName(name.text)) {
    diags_.error(line.loc(name.off), "invalid variable name " + shown(name.text),
                 isReservedName(name.text) ? "'" + key + "' is a reserved name (a function or pi)"
                                           : "names are letters, digits and _, not starting with a digit");
    return;
  }
  // Every failure below is reported (or follows one already reported), then poisons the
  // name so its later uses fail silently instead of repeating "undefined variable".
  auto poison = [this, &key] { vars_[key] = std::nullopt; };
  if (style.text != "equal") {
    poison();
    if (style.text.empty())
      diags_.error(line.loc(name.off), "missing 'equal' after the variable name " + shown(name.text),
                   "write 'variable " + key + " equal EXPR'");
    else
      diags_.error(line.loc(style.off), "unsupported variable style " + shown(style.text),
                   "only 'variable NAME equal EXPR' is supported");
    return;
  }
  if (exprOff >= line.text.size()) {
    poison();
    diags_.error(line.loc(style.off), "missing expression after 'equal'", "write 'variable " + key + " equal EXPR'");
    return;
  }
  if (!ok) return poison();
  auto r = evaluateExpr(std::string_view(line.text).substr(exprOff), vars_);
  if (auto* e = std::get_if<ExprError>(&r)) {
    poison();
    if (!e->silent)
      diags_.error(line.loc(exprOff + e->off), e->message + " in the definition of " + shown(name.text), e->hint);
    return;
  }
  const double v = std::get<double>(r);
  vars_[key] = v;
  deck_.resolvedText += "variable " + key + " equal " + formatNumber(v) + "\n";
}

void DeckReader::handleInclude(const LogicalLine& line, const std::string& dir) {
  std::size_t pos = 0;
  const Word kw = nextWord(line.text, pos);
  const Word file = nextWord(line.text, pos);
  const Word extra = nextWord(line.text, pos);
  if (file.text.empty()) {
    diags_.error(line.loc(kw.off), "missing file name after 'include'", "write 'include FILE'");
    return;
  }
  if (!extra.text.empty()) {
    diags_.error(line.loc(extra.off), "unexpected " + shown(extra.text) + " after the include file name",
                 "include takes exactly one file name");
    return;
  }
  const SourceLoc at = line.loc(file.off);
  const std::string path = resolvePath(dir, std::string(file.text));
  if (static_cast<int>(includeStack_.size()) > kMaxIncludeDepth) {
    diags_.error(at, "include nesting deeper than " + std::to_string(kMaxIncludeDepth) + " files",
                 "an include chain this deep is almost certainly a mistake");
    return;
  }
  const std::string key = canonicalKey(path);
  for (const auto& open : includeStack_)
    if (open == key) {
      diags_.error(at, "include cycle: " + shown(path) + " is already being read",
                   "a deck may not include itself, directly or through other files");
      return;
    }
  std::string why;
  const std::string* read = fileText(path, why);
  if (!read) {
    diags_.error(at, "cannot include " + shown(path) + ": " + why,
                 "include paths are relative to the folder of the including file");
    return;
  }
  const std::string& text = *read;
  if (const double lines = expansionOf(path, static_cast<int>(includeStack_.size())); linesRead_ + lines > kMaxDeckLines) {
    char b[256];
    std::snprintf(b, sizeof b, "%.3g lines with its includes; the deck would expand to about %.3g lines, more than the %.0e a deck may have",
                  lines, linesRead_ + lines, kMaxDeckLines);
    diags_.error(at, "include " + shown(path) + " expands to " + b,
                 "an include named many times over, level after level, multiplies: include each file once and repeat commands in it");
    return;
  }
  noteSourceFile(deck_.files, path, contentHash(text));
  deck_.resolvedText += "# include " + escapeLineText(path) + "\n";
  includeStack_.push_back(key);
  const std::string subDir = folderOf(path);
  for (const LogicalLine& l : splitLogicalLines(text, path)) handleLine(l, subDir);
  includeStack_.pop_back();
}

void DeckReader::handleCommand(const LogicalLine& line, const std::string& dir, bool ok) {
  std::size_t pos = 0;
  const Word first = nextWord(line.text, pos);
  std::string_view word = first.text;
  if (auto cut = word.find_first_of("(){}"); cut != std::string_view::npos) word = word.substr(0, cut);
  const CommandParser parser = findCommandParser(word);
  if (!parser) {
    if (!ok) return;
    std::vector<std::string> names = commandNames();
    names.emplace_back("variable");
    names.emplace_back("include");
    diags_.error(line.loc(first.off), "unknown command " + shown(word.empty() ? first.text : word),
                 didYouMean(word, names));
    return;
  }
  std::vector<LexProblem> problems;
  const std::vector<Token> tokens = tokenize(line, problems);
  if (ok)
    for (const auto& p : problems) diags_.error(line.loc(p.off), p.message, p.hint);
  // A line that failed to substitute or lex is still parsed so its ids register, but
  // quietly: its other complaints would be consequences of the first one.
  DiagSink::Mute mute(diags_, !ok || !problems.empty());
  parser(ctx_, CommandLine{line, tokens, dir});
}

void DeckReader::noteNamesIn(std::string_view text) {
  auto word = [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; };
  for (std::size_t i = 0; i < text.size();) {
    if (!word(text[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && word(text[j])) ++j;
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) deckNames_.emplace(text.substr(i, j - i));
    i = j;
  }
}

void DeckReader::finish(const std::string& topName) {
  finishDeck(ctx_);
  std::vector<std::string> known;
  for (const auto& n : deckNames_)
    if (!fromCommandLine_.count(n)) known.push_back(n);
  for (const auto& [name, position] : commandLineOrder_) {
    if (deckNames_.count(name)) continue;
    if (const auto it = vars_.find(name); it != vars_.end() && !it->second) continue;  // its failure was reported
    std::string hint = didYouMean(name, known);
    if (hint.empty())
      hint = known.empty() ? "the deck uses no variables: remove --var " + name
                           : "the deck's variables are " + joinNames(known) + "; remove --var " + name + " or correct its name";
    diags_.error(SourceLoc{"<command line>", position, 1},
                 "--var " + name + " is not used by the deck " + shown(topName), hint);
  }
  if (commandLines_ == 0 && diags_.empty())
    diags_.error(SourceLoc{topName, 1, 1}, "the deck " + shown(topName) + " is empty: it contains no commands",
                 "a deck needs at least simulation_domain, materials, ... and simulate");
}

}  // namespace meltdem::io
