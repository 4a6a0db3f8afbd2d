#pragma once
// The step loop: velocity Verlet (integrate/) around the modules' hooks, in the order of
// pipeline/module.hpp, with the rebuilds of the neighbour list the skin schedules, the
// removal of particles the modules retire, load balancing, and the per-step guards. Every
// collective decision (rebuild, failure, interrupt) is taken from globally reduced values,
// so all ranks take it together.
#include <cstdint>
#include <functional>

#include "sim/checkpoint_coordinator.hpp"
#include "sim/run_guards.hpp"
#include "sim/scene.hpp"
#include "sim/thermo_log.hpp"

namespace meltdem {

class Simulation;

class StepLoop {
 public:
  StepLoop(Scene& scene, RunGuards& guards, ThermoLog& thermo, CheckpointCoordinator& checkpoints)
      : sc_(scene), guards_(guards), thermo_(thermo), checkpoints_(checkpoints) {}

  // Before the steps of a simulate command (collective): the contact loops, the skin, the
  // modules' checks, the time-step limits, the log columns, a rebuild and, when the state's
  // forces are not known, one force evaluation.
  void prepareRun(const SourceLoc& loc);
  // Refuses (InputError at neighbor_skin, or the domain) a cutoff the periodic box cannot hold.
  void checkSkinFits(double rmax) const;
  // Refuses (InputError at the module's command, else at `at`) a cutoff with the modules'
  // reach that a subdomain or the periodic box cannot hold.
  void checkCutoffFits(double rmax, const SourceLoc& at) const;
  // n steps; stopAtStep bounds them (meltdem resume --steps / --until-time).
  void runSteps(std::int64_t n, const std::function<void()>& afterStep);
  // The list is about to become invalid: the modules move per-pair state to the history store.
  void invalidateList();
  // scheduled: triggered by the skin (wraps periodic coordinates, restarts the displacement
  // clock). Otherwise a silent rebuild that leaves every particle's bits and the rebuild
  // schedule untouched, so runs split by simulate commands or restarts stay bitwise equal.
  void rebuild(bool scheduled);
  // Beyond the contact (2 x radius), how far the list reaches: the skin, or more for a
  // module whose pairs interact apart.
  double listReach(double rmax) const;

  std::optional<std::int64_t> stopAtStep;
  // A resume's own rebuild (one the uninterrupted run does not do) keeps the particles past
  // a fixed boundary, which that run removes at its next rebuild.
  bool keepLostAtNextRebuild = false;
  std::int64_t stepsLeftInCommand = 0;  // of the simulate being executed
  bool inSimulate = false;
  bool interrupted = false;  // the run stopped at a signal (a checkpoint was written)

 private:
  void evaluateForces(StepContext& ctx);
  void removeRetired();
  bool addNewParticles();  // true when some module created particles (collective)
  void balanceLoad();

  Scene& sc_;
  RunGuards& guards_;
  ThermoLog& thermo_;
  CheckpointCoordinator& checkpoints_;
  std::int64_t lostThisRun_ = 0;  // particles lost through fixed boundaries in this simulate
  bool lostReported_ = false;
};

}  // namespace meltdem
