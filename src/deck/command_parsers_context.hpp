#pragma once
// What the command parsers share while reading one deck. Contract: every parser reads its
// line, records what it defines here (even when the line had errors, so later uses do not
// cascade into "undefined" errors), appends its typed command to `out`, and reports through
// `diags`. Cross-command rules (order, ids, materials) are answered from this state only.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "config/commands.hpp"
#include "deck/deck_sources.hpp"
#include "deck/deck_diagnostics.hpp"
#include "deck/lexer.hpp"

namespace meltdem::io {

// One command line: tokens[0] is the command word.
struct CommandLine {
  const LogicalLine& line;
  const std::vector<Token>& tokens;
  std::string baseDir;  // folder of the deck file the line came from
};

// Ids of one kind (regions, walls, ...) in definition order.
struct IdTable {
  std::vector<std::string> names;
  std::map<std::string, std::pair<int, SourceLoc>, std::less<>> byName;  // index, where

  int find(std::string_view name) const {
    auto it = byName.find(name);
    return it == byName.end() ? -1 : it->second.first;
  }
};

struct ParseContext {
  ParseContext(DiagSink& d, std::vector<cmd::Command>& o) : diags(d), out(o) {}
  DiagSink& diags;
  std::vector<cmd::Command>& out;

  std::optional<SourceLoc> domain, materials, firstSimulate, heat, melting;
  std::optional<SourceLoc> processors, cfd, restart, readRestart;
  // enable_liquid_solidification yes (at its keyword): needs enable_cfd_coupling anywhere.
  std::optional<SourceLoc> liquidSolidification;
  struct Seen {
    std::string command;
    SourceLoc loc;
  };
  std::optional<Seen> firstParticles;  // first insertion / create_particle / read_particles
  std::optional<Seen> gridFixed;  // first of those, read_restart or simulate: no processors after
  bool timestepSeen = false;
  bool readParticleFiles = true;  // DeckOptions::readParticleFiles
  std::vector<SourceFile>* files = nullptr;  // Deck::files: the particle files read
  std::vector<std::string> materialNames;
  std::map<std::string, int, std::less<>> materialIndex;  // name -> position in materialNames
  std::vector<std::optional<SourceLoc>> materialProps;  // per material: where given
  std::map<std::pair<int, int>, SourceLoc> interactions;
  IdTable regions, walls, templates, distributions, heatIds;
  IdTable insertions;  // ids of rate insertions (disable_command, id_ID.inserted)
  std::set<std::string, std::less<>> reportedOnce;  // order errors are reported once

  void error(const SourceLoc& loc, std::string message, std::string hint = {}) {
    diags.error(loc, std::move(message), std::move(hint));
  }
  // True the first time `key` is seen: used so one missing prerequisite is one error.
  bool once(std::string key) { return reportedOnce.insert(std::move(key)).second; }
};

}  // namespace meltdem::io
