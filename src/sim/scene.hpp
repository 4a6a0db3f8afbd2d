#pragma once
// Scene: what a run holds, as plain data shared by the parts of src/sim that act on it —
// the settings gathered from the deck's commands, the particles and their communication,
// the neighbour list and contact histories, the clock, and the modules the deck asked for
// (in hook order). Behaviour lives elsewhere: scene set-up (the commands), the step loop,
// the run guards, the thermo log and the checkpoint coordinator.
#include <mpi.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/commands.hpp"
#include "contact/contact_module.hpp"
#include "core/features.hpp"
#include "core/log.hpp"
#include "files/output_manifest.hpp"
#include "insertion/rate_insertion_module.hpp"
#include "insertion/region.hpp"
#include "integrate/gravity.hpp"
#include "sim/schedule.hpp"
#include "neighbor/contact_history.hpp"
#include "neighbor/neighbor_list.hpp"
#include "parallel/comm.hpp"
#include "particles/particle_store.hpp"
#include "pipeline/module.hpp"
#include "walls/primitive_wall.hpp"
#if MELTDEM_THERMAL
#include "fluid/fluid_module.hpp"
#include "melting/melting_module.hpp"
#include "thermal/heat_module.hpp"
#endif

namespace meltdem {

#if !MELTDEM_THERMAL
namespace thermal {
class HeatModule;
}
namespace melting {
class MeltingModule;
}
namespace fluid {
class FluidModule;
}
#endif

struct SceneSettings {
  std::optional<cmd::SimulationDomain> domain;
  std::array<bool, 3> periodic{false, false, false};
  std::vector<std::string> materialNames;
  std::vector<cmd::MaterialProperties> materialProps;
  std::vector<cmd::MaterialInteractionProperties> interactions;
  cmd::ContactModel particleModel, wallModel;
  std::optional<cmd::SimulationTimestep> timestep;
  cmd::CheckTimestep checkTs;
  std::optional<double> skin;
  SourceLoc skinLoc;  // of neighbor_skin, when given
  std::vector<Region> regions;
  WallList walls;  // deck order
  std::vector<cmd::ParticleTemplate> templates;
  std::vector<cmd::ParticleDistribution> distributions;
  std::optional<cmd::Processors> processors;
  std::optional<cmd::Balance> balance;
  Vec3 gravity{0, 0, 0};
  double logInterval = 0;
  std::vector<std::string> statusColumns;
  SourceLoc statusLoc;
  std::optional<cmd::Restart> restart;
  std::optional<cmd::OutputSettings> output;
};

struct Scene {
  Scene(MPI_Comm c, bool quiet);

  MPI_Comm mpi;
  int rank = 0, nranks = 1;
  Log log;
  SceneSettings settings;
  io::OutputManifest outputs;  // rank 0 writing files: what this run writes into --out

  // Particles and their neighbourhood.
  ParticleStore store;
  std::unique_ptr<Comm> comm;
  NeighborList list;
  bool listValid = false;
  ContactHistoryStore history;
  FieldId fXRef = -1;  // positions at the last scheduled rebuild (decide the next one)
  double cutoff = 0, skinUsed = 0;
  double radiusGrowth = 0;  // sum of the steps' largest radius growth since the last scheduled rebuild

  // The clock: dt and time are clock.dt and clock.timeAt(step), kept as plain values for readers.
  RunClock clock;
  double dt = 0, time = 0;
  std::int64_t step = 0;

  // Counters of the run.
  std::int64_t maxIdSeen = 0, lostParticles = 0, meltedAway = 0, rebuilds = 0;
  bool started = false;       // a simulate command has run
  bool wallsChanged = false;  // the contact loops are rebuilt at the next simulate
  bool forcesValid = false;   // force and torque belong to the current state

  // Modules, in hook order; the typed pointers name the ones other parts talk to.
  std::vector<std::unique_ptr<Module>> modules;
  ContactModule* contact = nullptr;
  GravityModule* gravity = nullptr;
  thermal::HeatModule* heat = nullptr;
  melting::MeltingModule* melting = nullptr;
  fluid::FluidModule* fluid = nullptr;
  std::vector<RateInsertionModule*> insertions;  // deck order; disable_command finds them by id

  template <class M>
  M* add(std::unique_ptr<M> m) {
    M* raw = m.get();
    modules.push_back(std::move(m));
    return raw;
  }
  StepContext context() { return StepContext{store, *comm, list, log, dt, step, time}; }
  // The id of enable_heat_transfer (its log columns are id_ID.NAME); empty without heat.
  std::string heatId() const;
  std::int64_t globalCount() const;
  double maxRadius() const;  // over all ranks (collective)
};

}  // namespace meltdem
