#pragma once
// Module: one capability of a scene (contact forces, gravity, heat transfer, melting, the
// builtin liquid, ...). The scene set-up creates only the modules its deck asks for, so a
// scene without heat has no thermal module and pays nothing for it. The step loop calls
// every module's hooks in the order of the list below (docs/ARCHITECTURE.md), each module in
// the order it was added; a hook a module does not override does nothing.
//
// One step (velocity Verlet):
//   half kick + drift (integrate/)       -> guards (non-finite, skin)
//   additions       particles modules create (rate insertion), then a rebuild
//   rebuild (beforeListChange, afterListBuilt) or forward ghost update
//   contactForces   forces and torques of the contacts (overwrites them)
//   afterContacts   what uses this step's contacts: heat, melting, liquid exchange; may
//                   change masses and radii
//   bodyForces      forces from the current mass (gravity): after any mass change, so the
//                   second half kick sees m a = F of the mass it divides by
//   half kick (integrate/)               -> endOfStep, removals, outputs
// Before each simulate: prepareRun (collective checks that refuse a run before step 1),
// then, when the state's forces are not known, contactForces + bodyForces and initialForces.
//
// Fields: a module registers the per-particle fields it needs in its constructor, each with
// the flags that say where it travels (particles/field_registry.hpp); fields it changes every
// step that other modules read on ghosts go in forwardFields(). Non-particle state goes into
// the checkpoint through save()/load(), as global values (equal on every rank).
#include <string>
#include <utility>
#include <vector>

#include "core/log.hpp"
#include "core/saved_state.hpp"
#include "core/source_loc.hpp"
#include "neighbor/contact_history.hpp"
#include "neighbor/neighbor_list.hpp"
#include "parallel/comm.hpp"
#include "particles/particle_store.hpp"

namespace meltdem {

// What every hook sees.
struct StepContext {
  ParticleStore& store;
  Comm& comm;
  const NeighborList& list;
  const Log& log;
  double dt = 0;
  std::int64_t step = 0;  // the step being completed (the set-up's evaluation: the last one done)
  double time = 0;        // simulated time at the end of that step
};

// A particle a module creates (insertion): the same list on every rank.
struct NewParticle {
  Vec3 x{0, 0, 0}, v{0, 0, 0};
  double radius = 0;
  int material = 0;
};

// Numbers a module offers to the log line, the error measures and summary.json.
struct ModuleSample {
  std::vector<std::pair<std::string, double>> columns;  // thermo column -> value
  bool books = false;                                    // the module keeps energy/mass books
  double energyError = 0, massError = 0;
  double dtFraction = 0;                                 // dt / the module's own stability limit
};

class Module {
 public:
  virtual ~Module() = default;
  virtual std::string name() const = 0;

  virtual void prepareRun(StepContext&) {}
  virtual void initialForces(StepContext&) {}
  virtual void contactForces(StepContext&) {}
  virtual void afterContacts(StepContext&) {}
  virtual void bodyForces(StepContext&) {}
  virtual void endOfStep(StepContext&) {}

  // The neighbour list is about to change (particles move, arrive or leave): move live
  // per-pair state to the history store; afterListBuilt takes it back.
  virtual void beforeListChange(const ParticleStore&, const NeighborList&, ContactHistoryStore&) {}
  virtual void afterListBuilt(const ParticleStore&, const NeighborList&, const ContactHistoryStore&, double /*skin*/) {}
  // Fields this module changes during a step that ghosts must see in the same step.
  virtual std::vector<FieldId> forwardFields() const { return {}; }
  // Implicit drag: a module that names fields here writes, at bodyForces, a drag
  // coefficient per owned particle (beta, kg/s, for the force beta (u - v); gamma, N m s,
  // for the torque -gamma w) and adds only the explicit part beta u to the force. Both half
  // kicks then solve for the new velocity with the drag at that velocity (integrate/), so a
  // relaxation time m/beta far below dt stays stable. -1: none. At most one module names them.
  virtual FieldId implicitDragField() const { return -1; }
  virtual FieldId implicitSpinDragField() const { return -1; }
  // Largest radius increase of an owned particle in the step just done (eats into the skin).
  virtual double radiusGrowth() const { return 0; }
  // How far beyond contact + skin the neighbour list must reach for this module's pairs
  // (m, a global value from the largest radius): pairs that interact without touching.
  virtual double listReach(double /*rmax*/) const { return 0; }
  // For the message when the cutoff with this module's reach does not fit the decomposition:
  // the deck command that set the reach, and what would make the cutoff at most `room` (m).
  struct ReachAdvice {
    SourceLoc at;
    std::string what, remedy;  // what sets the reach; how to fit (empty: nothing would)
  };
  virtual ReachAdvice listReachAdvice(double /*room*/, double /*rmax*/, double /*skin*/) const { return {}; }
  // The kinds of particle this module will add later (none: empty): the default neighbour
  // skin and the time-step checks before step 1 count them, so a run that starts empty and
  // is charged while it goes on gets the skin and the step its particles need.
  struct ParticleToCome {
    double radius = 0;  // m
    int material = 0;   // index into the material table
    double speed = 0;   // m/s, the fastest it can enter with
  };
  virtual std::vector<ParticleToCome> particlesToCome() const { return {}; }

  // Particle life: a particle created on this rank (the module sets its fields), one that
  // leaves through a fixed boundary, and the owned particles this module retires at the end
  // of the step (booked here, removed by the step loop).
  virtual void particleAdded(ParticleStore&, int /*i*/) {}
  virtual void particleLeaving(const ParticleStore&, int /*i*/) {}
  virtual bool retiresParticles() const { return false; }
  virtual void removals(std::vector<int>& /*owned*/) const {}
  // Particles this module creates at the end of the step, after removals (collective): the
  // same list on every rank. The step loop numbers them in list order after the largest id
  // so far, keeps on each rank those it owns (every module's particleAdded, then this
  // module's initialiseAdded for its own settings, e.g. a temperature), and rebuilds.
  virtual bool addsParticles() const { return false; }
  virtual void additions(StepContext&, std::vector<NewParticle>& /*out*/) {}
  virtual void initialiseAdded(ParticleStore&, int /*i*/) {}

  // The thermo columns this module offers (always logged when the module exists), and a
  // collective sample of them.
  virtual std::vector<std::string> columns() const { return {}; }
  virtual void sample(const ParticleStore&, MPI_Comm, ModuleSample&) const {}

  // Checkpoint (collective): global values in; a restart hands the totals to rank 0.
  virtual void save(const ParticleStore&, MPI_Comm, SavedState&) const {}
  virtual void load(const SavedState&, int /*rank*/, const SourceLoc&) {}
};

}  // namespace meltdem
