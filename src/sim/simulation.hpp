#pragma once
// Simulation: runs a deck. It executes the commands in deck order (scene set-up, in
// simulation_setup.cpp, creates the modules the deck asks for) and hands `simulate` to the
// step loop; it is the only place that knows every part of src/sim. Input problems found
// here (a particle outside the domain, a time step the contact law cannot resolve) throw
// InputError with the deck location; failures while stepping throw RuntimeFailure on every
// rank at once.
#include <mpi.h>

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "deck/deck.hpp"
#include "files/folder_lock.hpp"
#include "sim/checkpoint_coordinator.hpp"
#include "sim/run_guards.hpp"
#include "sim/scene.hpp"
#include "sim/step_loop.hpp"
#include "sim/summary.hpp"
#include "sim/thermo_log.hpp"

namespace meltdem {

#if MELTDEM_THERMAL
using thermal::HeatBooks;
#endif

// The most steps a resume's --steps (or --until-time) may ask for, as for simulate.
inline constexpr std::int64_t kMaxResumeSteps = 1'000'000'000'000;

struct RunOptions {
  std::string outDir = ".";
  bool quiet = false;
  bool writeFiles = true;     // thermo.csv, summary.json, deck.resolved
  bool progressLine = false;  // rewrite one terminal line (\r) instead of printing lines
  // Called on every rank after every completed step (tests and probes observe the run).
  std::function<void(const class Simulation&)> onStep;
  // meltdem resume: continue from this checkpoint (the deck is the one stored in it).
  std::string resumeFrom;
  std::optional<std::int64_t> resumeSteps;  // run this many steps, then stop
  std::optional<double> resumeUntilTime;    // or run until this time, then stop
  // meltdem check: every command is carried out up to the first step of each simulate
  // (the same checks as a run), no step is taken and no checkpoint written (set writeFiles
  // false as well).
  bool checkOnly = false;
};

class Simulation {
 public:
  Simulation(MPI_Comm comm, io::Deck deck, RunOptions opts);
  ~Simulation();
  // Executes every command of the deck.
  void run();
  const Summary& summary() const { return summary_; }
  // Runs n more steps after the deck's commands, as a `simulate time_steps n` would.
  void advance(std::int64_t n);

  // Introspection for tests and drivers.
  const ParticleStore& particles() const { return sc_.store; }
  ParticleStore& particles() { return sc_.store; }
  const Comm* comm() const { return sc_.comm.get(); }
  double time() const { return sc_.time; }
  std::int64_t step() const { return sc_.step; }
  double globalSum(double local) const;
  const ContactForces* contacts() const { return sc_.contact->forcesIfAny(); }
  const thermal::HeatModule* heat() const { return sc_.heat; }
  const fluid::FluidModule* fluid() const { return sc_.fluid; }
#if MELTDEM_THERMAL
  // Heat books over all ranks (collective; zeros without heat transfer).
  thermal::HeatBooks heatBooks() const;
#endif
  const NeighborList& neighborList() const { return sc_.list; }
  const std::vector<RateInsertionModule*>& insertions() const { return sc_.insertions; }  // deck order
  std::int64_t rebuildCount() const { return sc_.rebuilds; }
  double imbalance() const;  // max / mean of the particles per rank (collective)
  std::int64_t globalCount() const { return sc_.globalCount(); }
  // Force wall `k` exerts on the particles at the last force evaluation, summed over ranks.
  Vec3 wallForce(int k) const;
  MechanicsSums mechanics() const { return guards_.mechanics(); }
  const ErrorTracker& errors() const { return guards_.errors; }

 private:
  // The deck's commands in order; resuming, it replays the set-up before resumeAt, loads the
  // checkpoint there (load) and finishes that command.
  void runCommands(bool resuming, std::size_t resumeAt, bool resumeInSimulate, std::int64_t resumeLeft,
                   const std::function<void()>& load);
  // Scene set-up (simulation_setup.cpp): the command handlers.
  void apply(const cmd::Command& c);
  static bool isSetupCommand(const cmd::Command& c);
  void ensureDomain(const SourceLoc& loc);
  void addParticle(const Vec3& x, const Vec3& v, const Vec3& w, double r, int material, bool fixed, std::int64_t id);
  std::int64_t nextId() { return ++sc_.maxIdSeen; }
  void insert(const cmd::Insertion& c);
  void insertByRate(const cmd::RateInsertion& c);
  void disableCommand(const cmd::DisableCommand& c);
  void createParticle(const cmd::CreateParticle& c);
  void readParticles(const cmd::ReadParticles& c);
  void simulate(const cmd::Simulate& c);
  void setGravity(const Vec3& g);
  void enableHeat(const cmd::EnableHeatTransfer& c);
  void enableMelting(const cmd::EnableParticleMelting& c);
  void enableFluid(const cmd::EnableCfdCoupling& c);
  void setProperty(const cmd::SetParticleProperty& c);
  void writeSummary();
  // Absolute or as given: the deck's files and read_restart checkpoints (a new run's clean-up keeps them).
  std::vector<std::string> filesTheDeckReads() const;
  // Rate insertions' explicit insert_every_time against the step, and the particles one pulse
  // without an overlap check places (InputError at the command).
  void checkPulseIntervals() const;

  io::Deck deck_;
  io::FolderLock outLock_;  // rank 0 writing files: --out is this run's until it ends
  int removedOutputs_ = 0;   // files of the folder's earlier run removed at the start
  std::vector<std::pair<SourceLoc, double>> pulseIntervals_;  // rate insertions: where, insert_every_time
  struct PulseSize {
    SourceLoc loc;
    double every = 0;            // insert_every_time (0: 1000 steps)
    double piecesPerSecond = 0;  // particles per second at the rate (by the lightest template for a mass rate)
  };
  std::vector<PulseSize> uncheckedPulses_;  // rate insertions with check_overlap no
  RunOptions opts_;
  Scene sc_;
  RunGuards guards_;
  ThermoLog thermo_;
  CheckpointCoordinator checkpoints_;
  StepLoop loop_;
  Summary summary_;
};

}  // namespace meltdem
