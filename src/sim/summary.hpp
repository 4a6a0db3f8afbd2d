#pragma once
// Run summary: summary.json at the end of a run, and the checksum that identifies a final
// state bit for bit (positions and velocities hashed in global-id order).
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "particles/particle_store.hpp"

namespace meltdem {

struct RunRecord {
  std::int64_t steps = 0;
  double wallSeconds = 0;
  double particleStepsPerSecond = 0;
  double contactsPerParticle = 0;  // particle-particle contacts per particle at the run's end
};

// A rate insertion's charge (kg, or particles with particle_rate): what its pulses owed by
// the schedule, what they placed, what a region that stayed full still owes.
struct InsertionRecord {
  std::string id;
  bool massRate = true;
  double scheduled = 0, delivered = 0, shortfall = 0;
  std::int64_t particles = 0, melted = 0;
  double meltOutTime = -1;  // its last piece melted (-1: not yet)
};

struct Summary {
  std::int64_t step = 0;
  double time = 0;
  std::string status = "done";  // or "interrupted" (a signal; a checkpoint was written)
  std::int64_t particles = 0;
  std::int64_t lostParticles = 0;    // left through fixed boundaries
  std::int64_t meltedParticles = 0;  // deleted below the melting threshold
  double wallSeconds = 0;
  double particleStepsPerSecond = 0;
  std::string checksum;
  double maxOverlapRatio = 0;
  // Worst live error measures over the run (sim/run_errors.hpp; absolute values).
  double maxEnergyError = 0, maxMassError = 0, maxMechEnergyDrift = 0, maxMomentumDrift = 0;
  double maxDtRayleighFraction = 0, maxDtHertzFraction = 0, maxDtThermalFraction = 0;
  std::vector<RunRecord> runs;
  std::vector<InsertionRecord> insertions;
  double meltOutTime = -1;  // the last particle that melts has melted (-1: not yet, or no melting)
  std::string toJson() const;
};

// FNV-1a over (id, x, v) of every owned particle, gathered and sorted by id. Collective;
// the result is valid on every rank.
std::string stateChecksum(MPI_Comm comm, const ParticleStore& store);

}  // namespace meltdem
