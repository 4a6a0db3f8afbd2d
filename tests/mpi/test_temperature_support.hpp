#pragma once
// Shared by the MPI heat tests: the temperatures of a run by particle id, gathered from every
// rank, and the check that a run on several ranks ends with the bits of the same deck on one.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "files/checkpoint.hpp"
#include "support/deck_runner.hpp"
#include "support/mpi_gather.hpp"

namespace meltdem::heattest {

// Temperatures by id, gathered on every rank of comm.
inline std::map<std::int64_t, double> temperatures(MPI_Comm comm, const Simulation& sim) {
  const auto& p = sim.particles();
  const double* T = p.col<double>(p.registry().find("temperature"));
  std::vector<double> local;
  for (int i = 0; i < p.nOwned(); ++i) {
    local.push_back(static_cast<double>(p.id()[i]));
    local.push_back(T[i]);
  }
  const std::vector<double> all = testsupport::gatherAll(comm, local);
  std::map<std::int64_t, double> out;
  for (std::size_t k = 0; k + 1 < all.size(); k += 2) out[static_cast<std::int64_t>(all[k])] = all[k + 1];
  return out;
}

// `meltdem resume cp --steps n --out outDir` in this process, on every rank of comm: the
// checkpoint's own deck, run to the stop.
inline std::unique_ptr<Simulation> resumeFor(MPI_Comm comm, const std::string& cp, std::int64_t n, const std::string& outDir) {
  const io::CheckpointInfo info = io::inspectCheckpoint(cp);
  RunOptions opts;
  opts.quiet = true;
  opts.writeFiles = true;
  opts.outDir = outDir;
  opts.resumeFrom = cp;
  opts.resumeSteps = n;
  auto resumed = std::make_unique<Simulation>(comm, io::parseDeckString(info.deck, cp + ":deck", "", {}), opts);
  resumed->run();
  return resumed;
}

// The same ids with the same temperatures, bit for bit.
inline bool sameBits(const std::map<std::int64_t, double>& a, const std::map<std::int64_t, double>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const auto& x, const auto& y) {
           return x.first == y.first && std::memcmp(&x.second, &y.second, sizeof(double)) == 0;
         });
}

// `sim` ran `deck` on MPI_COMM_WORLD: rank 0 runs it again alone, and the checksums and
// every temperature must agree to the bit (collective).
inline void expectTemperaturesOfOneRank(const Simulation& sim, const std::string& deck) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const auto parallel = temperatures(MPI_COMM_WORLD, sim);
  int same = 1;
  if (rank == 0) {
    auto serial = testsupport::runDeck(deck, {}, MPI_COMM_SELF);
    same = sameBits(temperatures(MPI_COMM_SELF, *serial), parallel);
    EXPECT_EQ(sim.summary().checksum, serial->summary().checksum);
  }
  MPI_Bcast(&same, 1, MPI_INT, 0, MPI_COMM_WORLD);
  EXPECT_TRUE(same) << "temperatures differ from the one-rank run";
}

}  // namespace meltdem::heattest
