// meltdem command line: run, check, version. Exit codes: 0 ok, 1 input error, 2 runtime
// failure. Every rank parses the deck (decks are small) so all ranks agree on errors
// without communication; only rank 0 prints.
#include <hdf5.h>
#include <mpi.h>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "build_info.hpp"
#include "core/errors.hpp"
#include "io/deck.hpp"
#include "sim/simulation.hpp"

namespace {

int rankOf() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

void printError(const std::string& what) {
  if (rankOf() == 0) std::fprintf(stderr, "%s\n", what.c_str());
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

int checkDeck(const std::string& deck, const std::vector<std::string>& vars) {
  const meltdem::io::Deck parsed = meltdem::io::parseDeckFile(deck, deckOptions(vars));
  if (rankOf() == 0) std::printf("%s: ok (%zu commands)\n", deck.c_str(), parsed.commands.size());
  return 0;
}

int version() {
  if (rankOf() != 0) return 0;
  char mpiVersion[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(mpiVersion, &len);
  std::string mpi(mpiVersion, static_cast<std::size_t>(len));
  if (const auto nl = mpi.find('\n'); nl != std::string::npos) mpi.resize(nl);
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  std::printf("meltdem %s (git %s)\nMPI: %s\nHDF5: %u.%u.%u (parallel)\n", meltdem::build::kVersion,
              meltdem::build::kGitCommit, mpi.c_str(), maj, min, rel);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  CLI::App app{"meltdem: MPI-parallel soft-sphere DEM with heat transfer and particle melting"};
  app.require_subcommand(1);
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

  int rc = 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (rankOf() == 0) rc = app.exit(e);
    else rc = e.get_exit_code();
    MPI_Finalize();
    return rc == 0 ? 0 : 1;
  }
  try {
    if (*run) rc = runDeck(deck, out, vars, quiet);
    else if (*check) rc = checkDeck(deck, vars);
    else if (*ver) rc = version();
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
