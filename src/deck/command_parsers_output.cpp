// write_restart, restart, read_restart, output_settings: checkpoints and dumps.
#include <filesystem>
#include <system_error>
#include <unordered_set>

#include "deck/command_parsers.hpp"
#include "deck/command_parsers_common.hpp"
#include "deck/deck_files.hpp"
#include "deck/expr.hpp"
#include "deck/suggest.hpp"

namespace meltdem::io {

namespace {

constexpr std::int64_t kMaxKeep = 1'000'000;

bool endsWithH5(const std::string& s) { return s.size() > 3 && s.compare(s.size() - 3, 3, ".h5") == 0; }

// Relative output names are inside --out: a '..' that climbs out of it would write beside
// (or over) another run's files. An absolute name is the user's explicit choice.
bool staysInOut(ParseContext& c, Args& a, const Token& t, const std::string& name, std::string_view what) {
  const std::filesystem::path p(name);
  if (p.is_absolute()) return true;
  for (const auto& part : p)
    if (part == "..") {
      c.error(a.at(t), std::string(what) + " " + shown(name) + " climbs out of the output folder (--out) with '..'",
              "write a name inside --out (sub-folders are fine), or an absolute path if the file belongs elsewhere");
      return false;
    }
  return true;
}

// A checkpoint file name: a name ending in .h5 (reported at `t` otherwise).
std::optional<std::string> h5Name(ParseContext& c, Args& a, const Token& t, std::string_view what,
                                  std::string_view example) {
  auto n = a.nameOf(t, what);
  if (!n) return std::nullopt;
  if (!endsWithH5(*n)) {
    c.error(a.at(t), std::string(what) + " " + shown(*n) + " must end in .h5",
            "checkpoints are HDF5 files, e.g. '" + std::string(example) + "'");
    return std::nullopt;
  }
  if (!staysInOut(c, a, t, *n, what)) return std::nullopt;
  return n;
}

}  // namespace

void parseWriteRestart(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 1, {}, {"the file name FILE.h5"});
  cmd::WriteRestart w;
  w.loc = a.cmdLoc();
  if (const Token* t = a.pos(0))
    if (auto n = h5Name(c, a, *t, "write_restart file", "final.h5")) w.file = *n;  // --out resolves it
  c.out.emplace_back(std::move(w));
}

void parseRestart(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0,
         {{"every_time", 1, "a time > 0"},
          {"file", 1, "a name pattern with one %s, ending in .h5"},
          {"keep", 1, "an integer >= 1"}});
  cmd::Restart r;
  r.loc = a.cmdLoc();
  if (c.restart)
    c.error(r.loc, "restart given twice", "periodic checkpoints are set once; first at " + c.restart->str());
  a.require("every_time");
  a.require("file");
  if (auto t = a.number("every_time", positive())) r.everyTime = *t;
  if (const Token* t = a.value("file"))
    if (auto n = a.nameOf(*t, "file")) {
      std::size_t count = 0, stray = std::string::npos;
      for (std::size_t i = 0; i < n->size(); ++i) {
        if ((*n)[i] != '%') continue;
        if (i + 1 < n->size() && (*n)[i + 1] == 's') {
          ++count;
          ++i;
        } else if (stray == std::string::npos) {
          stray = i;
        }
      }
      const SourceLoc at = a.at(*t);
      if (stray != std::string::npos)
        c.error(cl.line.loc(t->off + stray),
                "restart 'file' " + shown(*n) + " has a '%' that is not %s",
                "the only placeholder is %s (replaced by the step), e.g. 'restart_%s.h5'");
      else if (count != 1)
        c.error(at, "restart 'file' " + shown(*n) + " must contain %s exactly once, found " +
                        std::to_string(count),
                "%s is replaced by the step so checkpoints do not overwrite each other, e.g. 'restart_%s.h5'");
      else if (!endsWithH5(*n))
        c.error(at, "restart 'file' " + shown(*n) + " must end in .h5",
                "checkpoints are HDF5 files, e.g. 'restart_%s.h5'");
      else if (staysInOut(c, a, *t, *n, "restart 'file'"))
        r.filePattern = *n;
    }
  if (auto k = a.integer("keep", 1, kMaxKeep)) r.keep = static_cast<int>(*k);
  if (!c.restart) c.restart = r.loc;
  c.out.emplace_back(std::move(r));
}

void parseReadRestart(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 1, {}, {"the file name FILE.h5"});
  cmd::ReadRestart r;
  r.loc = a.cmdLoc();
  if (c.readRestart)
    c.error(r.loc, "read_restart given twice", "a run starts from one checkpoint; first at " + c.readRestart->str());
  else if (c.firstSimulate)
    c.error(r.loc, "read_restart must come before the first simulate",
            "move it above the first simulate (" + c.firstSimulate->str() + ")");
  else if (c.firstParticles)
    c.error(r.loc, "read_restart cannot follow " + c.firstParticles->command + " (" +
                       c.firstParticles->loc.str() + ")",
            "read_restart replaces insertion: the particles come from the checkpoint, so remove "
            "the insertion/create_particle/read_particles lines before it");
  if (const Token* t = a.pos(0))
    if (auto n = h5Name(c, a, *t, "read_restart file", "restart_1000.h5")) {
      r.file = resolvePath(a.baseDir(), *n);
      std::error_code ec;
      const auto st = std::filesystem::status(r.file, ec);
      const bool exists = !ec && std::filesystem::exists(st);
      if (!exists || std::filesystem::is_directory(st))
        c.error(a.at(*t), "cannot read restart file " + shown(r.file) + ": " +
                              (exists ? "is a directory, not a file" : "no such file"),
                "paths are relative to the folder of the deck file");
    }
  if (!c.readRestart) c.readRestart = r.loc;
  noteGridFixed(c, a);
  c.out.emplace_back(std::move(r));
}

void parseOutputSettings(ParseContext& c, const CommandLine& cl) {
  Args a(c, cl, 0,
         {{"folder", 1, "a folder name"},
          {"write_particles", 1, "yes|no"},
          {"particle_properties", 1, "a list {a,b,...}"},
          {"every_time", 1, "a time > 0"}});
  cmd::OutputSettings o;
  o.loc = a.cmdLoc();
  a.require("folder");
  if (auto n = a.name("folder")) {
    o.folder = *n;
    if (const Token* t = a.value("folder")) staysInOut(c, a, *t, *n, "output_settings folder");
  }
  if (auto y = a.yesNo("write_particles")) o.writeParticles = *y;
  if (const Token* t = a.value("particle_properties"))
    if (const auto* items = a.listOf(*t, "particle_properties")) {
      std::unordered_set<std::string> seen;
      for (const auto& it : *items) {
        if (!isIdentifier(it.text)) {
          c.error(a.at(it), "particle property " + shown(it.text) + " is not a valid name",
                  "property names are letters, digits and _, e.g. temperature");
          continue;
        }
        if (!seen.insert(it.text).second) {
          c.error(a.at(it), "particle property " + shown(it.text) + " is listed twice", "list each property once");
          continue;
        }
        o.particleProperties.push_back(it.text);
      }
    }
  o.everyTime = a.number("every_time", positive());
  c.out.emplace_back(std::move(o));
}

}  // namespace meltdem::io
