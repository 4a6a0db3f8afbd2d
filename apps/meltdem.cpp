// meltdem command line: run, check, version. Exit codes: 0 ok, 1 input error, 2 runtime
// failure. Every rank parses the deck (decks are small) so all ranks agree on errors
// without communication; only rank 0 prints.
#include <hdf5.h>
#include <mpi.h>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "build_info.hpp"
#include "deck_reference.hpp"
#include "core/errors.hpp"
#include "core/allocator_policy.hpp"
#include "core/interrupt.hpp"
#include "files/checkpoint.hpp"
#include "deck/deck.hpp"
#include "deck/deck_files.hpp"
#include "deck/reference.hpp"
#include "deck/suggest.hpp"
#include "parallel/shared_read.hpp"
#include "sim/simulation.hpp"

namespace {

int rankOf() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

void printError(const std::string& what) {
  if (rankOf() != 0) return;
  std::fprintf(stderr, "%s\n", what.c_str());
  meltdem::Transcript::line(what);
}

meltdem::io::DeckOptions deckOptions(const std::vector<std::string>& vars) {
  meltdem::io::DeckOptions o;
  for (const auto& v : vars) {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0)
      throw meltdem::InputError(meltdem::SourceLoc{"--var", 0, 0}, "--var '" + v + "' is not NAME=VALUE",
                                "write for example --var radius=0.001");
    o.vars.emplace_back(v.substr(0, eq), v.substr(eq + 1));
  }
  return o;
}

int runDeck(const std::string& deck, const std::string& out, const std::vector<std::string>& vars, bool quiet) {
  meltdem::io::Deck parsed = meltdem::io::parseDeckFile(deck, deckOptions(vars));
  meltdem::RunOptions opts;
  opts.outDir = out;
  opts.quiet = quiet;
  // mpirun hands every rank a pseudo-terminal even when its output goes to a file, so a
  // rewritten progress line is used only for runs started without mpirun on a terminal.
  opts.progressLine = isatty(fileno(stdout)) && !std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_RANK");
  meltdem::Simulation sim(MPI_COMM_WORLD, std::move(parsed), opts);
  sim.run();
  if (rankOf() == 0 && !quiet) {
    const auto& s = sim.summary();
    std::printf("done: %lld steps, %lld particles, %.3f s wall, %.3g particle-steps/s, checksum %s\n",
                static_cast<long long>(s.step), static_cast<long long>(s.particles), s.wallSeconds,
                s.particleStepsPerSecond, s.checksum.c_str());
  }
  return 0;
}

// `meltdem help [COMMAND]`: one command's section of the reference (docs/deck.md, built in),
// or the list of commands.
int help(const std::string& word) {
  if (rankOf() != 0) return 0;
  if (word.empty()) {
    std::string line = " ";
    std::printf("deck commands (meltdem help COMMAND prints one; the whole reference is docs/deck.md):\n");
    for (const std::string& w : meltdem::io::referenceWords(kDeckReference)) {
      if (line.size() + w.size() + 1 > 78) std::printf("%s\n", line.c_str()), line = " ";
      line += " " + w;
    }
    std::printf("%s\n", line.c_str());
    return 0;
  }
  const auto section = meltdem::io::referenceSection(kDeckReference, word);
  if (!section) {
    const std::string close = meltdem::io::didYouMean(word, meltdem::io::referenceWords(kDeckReference));
    throw meltdem::InputError(meltdem::SourceLoc{"help", 0, 0},
                              "no deck command " + meltdem::io::shown(word) + (close.empty() ? "" : "; " + close),
                              "meltdem help (without a command) lists them");
  }
  std::fwrite(section->data(), 1, section->size(), stdout);
  return 0;
}

// The command-line stop is checked before anything is read: a count or a time that cannot
// be run is an error, not a run of 0 steps reported as done.
void checkResumeStop(std::optional<std::int64_t> steps, std::optional<double> untilTime) {
  if (steps && !(*steps >= 1 && *steps <= meltdem::kMaxResumeSteps))
    throw meltdem::InputError(meltdem::SourceLoc{"--steps", 0, 0},
                              "--steps " + std::to_string(*steps) + " is not a number of steps a resume can run",
                              "give a whole number from 1 to 1e12");
  if (untilTime && !std::isfinite(*untilTime))
    throw meltdem::InputError(meltdem::SourceLoc{"--until-time", 0, 0}, "--until-time is not a finite time",
                              "give the simulated time in seconds at which to stop, later than the checkpoint's");
}

int resume(const std::string& checkpoint, const std::string& out, std::optional<std::int64_t> steps,
           std::optional<double> untilTime, bool allowChangedFiles, bool quiet) {
  checkResumeStop(steps, untilTime);
  const meltdem::io::CheckpointInfo info = meltdem::io::inspectCheckpoint(checkpoint);
  const meltdem::io::StoredSources sources = meltdem::io::readSourcesHeader(info.deck, checkpoint);
  if (!allowChangedFiles) {
    const auto changed = meltdem::io::changedSourceFiles(sources.files);
    if (!changed.empty()) {
      std::vector<meltdem::Diagnostic> diags;
      for (const auto& c : changed)
        diags.push_back({meltdem::SourceLoc{checkpoint, 0, 0},
                         "the run this checkpoint continues read " + c.path + ", which has changed since: " + c.why,
                         "restore the file, or resume with --allow-changed-files to go on with the files as they are now"});
      throw meltdem::InputError(std::move(diags));
    }
  }
  // The checkpoint holds the particles: read_particles files before it are not needed.
  meltdem::io::DeckOptions deckOpts;
  deckOpts.readParticleFiles = false;
  meltdem::io::Deck parsed = meltdem::io::parseDeckString(info.deck, checkpoint + ":deck", sources.folder, deckOpts);
  parsed.path = checkpoint;
  // Carried on: a checkpoint of this resume names the same deck folder and files.
  if (!sources.folder.empty()) parsed.folder = sources.folder;
  parsed.files = sources.files;
  meltdem::RunOptions opts;
  opts.outDir = out;
  opts.quiet = quiet;
  opts.progressLine = isatty(fileno(stdout)) && !std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_RANK");
  opts.resumeFrom = checkpoint;
  opts.resumeSteps = steps;
  opts.resumeUntilTime = untilTime;
  meltdem::Simulation sim(MPI_COMM_WORLD, std::move(parsed), opts);
  sim.run();
  if (rankOf() == 0 && !quiet) {
    const auto& s = sim.summary();
    std::printf("done: step %lld, time %.9g, %lld particles, checksum %s\n", static_cast<long long>(s.step), s.time,
                static_cast<long long>(s.particles), s.checksum.c_str());
  }
  return 0;
}

int info(const std::string& checkpoint, bool deckOnly) {
  const meltdem::io::CheckpointInfo i = meltdem::io::inspectCheckpoint(checkpoint);
  if (rankOf() != 0) return 0;
  if (deckOnly) {
    std::fputs(i.deck.c_str(), stdout);
    if (!i.deck.empty() && i.deck.back() != '\n') std::fputc('\n', stdout);
    return 0;
  }
  auto real = [&](const char* k) { const auto it = i.reals.find(k); return it == i.reals.end() || it->second.empty() ? 0.0 : it->second[0]; };
  auto integer = [&](const char* k) { const auto it = i.ints.find(k); return it == i.ints.end() || it->second.empty() ? 0LL : static_cast<long long>(it->second[0]); };
  std::printf("%s\n  format version %d, written by meltdem %s (git %s) on %d rank(s) at %s, units %s\n", checkpoint.c_str(),
              i.formatVersion, i.meltdemVersion.c_str(), i.gitCommit.c_str(), i.ranks, i.created.c_str(), i.units.c_str());
  std::printf("  step %lld, time %.9g s, %lld particles, %lld contact histories\n", integer("step"), real("time"),
              static_cast<long long>(i.particles), static_cast<long long>(i.contacts));
  std::string modules = "mechanics";
  for (const auto& f : i.fields)
    if (f.rfind("temperature", 0) == 0) modules += ", heat transfer";
  for (const auto& f : i.fields)
    if (f.rfind("initial_radius", 0) == 0) modules += ", melting";
  std::printf("  modules: %s\n  fields:", modules.c_str());
  for (const auto& f : i.fields) std::printf(" %s;", f.c_str());
  std::printf("\n");
  if (i.reals.count("heat_in")) std::printf("  heat in %.9g J\n", real("heat_in"));
  if (i.reals.count("molten_mass")) std::printf("  molten mass %.9g kg\n", real("molten_mass"));
  return 0;
}

int checkDeck(const std::string& deck, const std::vector<std::string>& vars) {
  meltdem::io::Deck parsed = meltdem::io::parseDeckFile(deck, deckOptions(vars));
  const std::size_t commands = parsed.commands.size();
  // The deck's set-up is carried out as a run would, up to the first step of each simulate.
  meltdem::RunOptions opts;
  opts.quiet = true;
  opts.writeFiles = false;
  opts.checkOnly = true;
  meltdem::Simulation sim(MPI_COMM_WORLD, std::move(parsed), opts);
  sim.run();
  if (rankOf() == 0)
    std::printf("%s: ok (%zu commands, %lld particles at the end of set-up)\n", deck.c_str(), commands,
                static_cast<long long>(sim.summary().particles));
  return 0;
}

std::string versionText() {
  char mpiVersion[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(mpiVersion, &len);
  std::string mpi(mpiVersion, static_cast<std::size_t>(len));
  if (const auto nl = mpi.find('\n'); nl != std::string::npos) mpi.resize(nl);
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  char b[1024];
  std::snprintf(b, sizeof b, "meltdem %s (git %s)\nMPI: %s\nHDF5: %u.%u.%u (parallel)", meltdem::build::kVersion,
                meltdem::build::kGitCommit, mpi.c_str(), maj, min, rel);
  return b;
}

int version() {
  if (rankOf() == 0) std::printf("%s\n", versionText().c_str());
  return 0;
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// Open MPI keeps allocations alive until exit; they are not ours to report.
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
#endif

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  meltdem::setAllocatorPolicy();  // after MPI_Init (which may set its own), before any particle array
  meltdem::installInterruptHandler();
  CLI::App app{"meltdem: MPI-parallel soft-sphere DEM with heat transfer and particle melting"};
  app.require_subcommand(1);
  app.set_version_flag("--version", versionText, "print version, git commit, MPI and HDF5 versions");
  std::string deck, out = ".";
  std::vector<std::string> vars;
  bool quiet = false;

  auto* run = app.add_subcommand("run", "run an input deck");
  run->add_option("deck", deck, "the input deck")->required();
  run->add_option("--out", out, "folder for logs, dumps and checkpoints (default: current folder)");
  run->add_option("--var", vars, "override a deck variable: NAME=VALUE (repeatable)");
  run->add_flag("--quiet", quiet, "print only warnings and errors");

  auto* check = app.add_subcommand("check", "parse and validate a deck, run nothing");
  check->add_option("deck", deck, "the input deck")->required();
  check->add_option("--var", vars, "override a deck variable: NAME=VALUE (repeatable)");

  auto* ver = app.add_subcommand("version", "print version, git commit, MPI and HDF5 versions");

  std::string checkpoint;
  std::optional<std::int64_t> resumeSteps;
  std::optional<double> untilTime;
  auto* res = app.add_subcommand("resume", "continue a run from a checkpoint, with the deck stored in it");
  res->add_option("checkpoint", checkpoint, "the checkpoint file (.h5)")->required();
  auto* optSteps = res->add_option("--steps", resumeSteps, "run this many more steps (1 to 1e12), then stop");
  res->add_option("--until-time", untilTime, "run until this simulated time (s), then stop")->excludes(optSteps);
  res->add_option("--out", out, "folder for logs, dumps and checkpoints (default: current folder)");
  res->add_flag("--quiet", quiet, "print only warnings and errors");
  bool allowChanged = false;
  res->add_flag("--allow-changed-files", allowChanged,
                "resume even when a file the run read (deck, include, STL, CSV) has changed since");

  auto* inf = app.add_subcommand("info", "print what a checkpoint holds, run nothing");
  inf->add_option("checkpoint", checkpoint, "the checkpoint file (.h5)")->required();
  bool deckOnly = false;
  inf->add_flag("--deck", deckOnly, "print the deck stored in the checkpoint");

  std::string helpWord;
  auto* hlp = app.add_subcommand("help", "print a deck command's reference (without one: the list of commands)");
  hlp->add_option("command", helpWord, "a deck command, for example mesh");

  int rc = 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (rankOf() == 0) rc = app.exit(e);
    else rc = e.get_exit_code();
    MPI_Finalize();
    return rc == 0 ? 0 : 1;
  }
  // Rank 0 reads every file a deck names (the deck, includes, meshes, particle CSVs) and
  // every rank parses its bytes, so the ranks cannot see different inputs.
  const meltdem::io::ScopedFileSource shared([](const std::string& path, std::string& bytes, std::string& why) {
    return meltdem::readOnRankZero(
        MPI_COMM_WORLD, [&](std::string& b, std::string& w) { return meltdem::io::readLocalFile(path, b, w); }, bytes, why);
  });
  try {
    // Before anything is read or written: an empty --out would put the outputs in the
    // current folder under no name the user gave.
    if ((*run || *res) && out.empty())
      throw meltdem::InputError(meltdem::SourceLoc{"--out", 0, 0}, "--out is empty",
                                "give the output folder, or leave --out out to write into the current folder");
    if (*run) rc = runDeck(deck, out, vars, quiet);
    else if (*check) rc = checkDeck(deck, vars);
    else if (*ver) rc = version();
    else if (*res) rc = resume(checkpoint, out, resumeSteps, untilTime, allowChanged, quiet);
    else if (*inf) rc = info(checkpoint, deckOnly);
    else if (*hlp) rc = help(helpWord);
  } catch (const meltdem::InputError& e) {
    printError(e.what());
    rc = 1;
  } catch (const meltdem::RuntimeFailure& e) {
    printError(std::string("error: ") + e.what());
    rc = 2;
  } catch (const std::exception& e) {
    // Not collective: this rank alone failed, so end every rank rather than hang.
    std::fprintf(stderr, "rank %d: internal error: %s\n", rankOf(), e.what());
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  MPI_Finalize();
  return rc;
}
