#pragma once
// Rate insertion (insertion mode rate_in_region | stream): a module that charges particles
// into the running scene, a pulse every insert_every_time from start_time until end_time or
// disable_command. Each pulse owes rate * insert_every_time (kg or particles) plus what
// earlier pulses could not place; what does not fit stays owed (said once in the log). The
// last pulse before end_time rounds to the nearest whole piece; what a full region still owes
// then is placed by further pulses on the same grid of times once the region frees up, and
// account() reports what is still owed (the summary's insertions). All
// ranks gather the particles near the insertion box and run the same pulse (rate_pulse.hpp)
// with the same generator, so the new particles are the same bits on any rank count; the
// step loop gives them ids and keeps each on its owner. Its state (pulse count, totals, the
// generator, the template drawn next) goes into checkpoints, so a restart continues the
// charge exactly.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "config/particles.hpp"
#include "core/rng.hpp"
#include "insertion/rate_pulse.hpp"
#include "pipeline/module.hpp"

namespace meltdem {

class RateInsertionModule final : public Module {
 public:
  // `initialise` sets the command's own properties of a new owned particle (e.g. its
  // temperature) after every module's particleAdded; empty: none. `walls` is the scene's
  // list, which outlives the module: a pulse avoids the walls of the deck's later lines too.
  RateInsertionModule(const cmd::RateInsertion& c, Region region, std::vector<InsertTemplate> templates,
                      const cmd::ParticleDistribution& dist, const WallList& walls, const Vec3& domainLo, const Vec3& domainHi,
                      std::array<bool, 3> periodic, std::function<void(ParticleStore&, int)> initialise);

  std::string name() const override { return "insertion " + cfg_.id; }
  const std::string& id() const { return cfg_.id; }
  void disable() { disabled_ = true; }

  void prepareRun(StepContext& ctx) override;
  bool addsParticles() const override { return true; }
  std::vector<ParticleToCome> particlesToCome() const override;
  void additions(StepContext& ctx, std::vector<NewParticle>& out) override;
  void initialiseAdded(ParticleStore& s, int i) override {
    if (initialise_) initialise_(s, i);
  }

  std::vector<std::string> columns() const override;
  void sample(const ParticleStore&, MPI_Comm, ModuleSample& out) const override;
  void save(const ParticleStore&, MPI_Comm, SavedState& st) const override;
  void load(const SavedState& st, int rank, const SourceLoc& loc) override;

  std::int64_t inserted() const { return inserted_; }
  double insertedMass() const { return insertedMass_; }
  double wallSeconds() const { return wallSeconds_; }  // spent in pulses on this rank (not checkpointed)

  // The charge so far, in kg (or particles with particle_rate): what the pulses that ran owe
  // by the schedule, what they placed, and what is still owed beyond the rounding to whole
  // pieces (a region that stayed full). `dt`: the run's step (the schedule's tolerance).
  struct Account {
    bool massRate = true;
    double scheduled = 0, delivered = 0, shortfall = 0;
    std::int64_t count = 0;
  };
  Account account(double dt) const;

  // Melt-out. The step loop reports the ids its pieces received (consecutive, the same on
  // every rank) and, on every rank together, the owned particles a module retires (melted
  // away). meltOutTime(): the time its last piece melted, once the charge is complete (no
  // pulse to come, nothing owed) and none of its pieces is left; -1 before. A piece lost
  // through a fixed boundary never melts, so its insertion never melts out.
  void idsAssigned(std::int64_t first, std::int64_t count);
  void retiring(const ParticleStore& s, const std::vector<int>& owned, MPI_Comm comm, double time, double dt);
  std::int64_t melted() const { return melted_; }
  double meltOutTime() const { return meltOut_; }

 private:
  double pulseTime(std::int64_t k) const { return cfg_.startTime + static_cast<double>(k) * every_; }
  // Pulses in the schedule (start_time <= t < end_time); -1 without end_time.
  std::int64_t scheduledPulses(double tol) const;
  double scheduledAmount(std::int64_t pulses) const;
  double delivered() const;
  // Whether `owed` is more than the rounding to the next piece (the one drawn) allows: a
  // whole piece within the schedule, half of one on its final pulse and after it.
  bool stillOwes(double owed, bool final) const;
  bool chargeComplete(double dt) const;
  bool ownsId(std::int64_t id) const;
  std::vector<Sphere> gatherNear(const ParticleStore& s, MPI_Comm comm, const Vec3& lo, const Vec3& hi) const;

  cmd::RateInsertion cfg_;
  PulseRequest req_;
  const WallList& walls_;
  Vec3 domainLo_, domainHi_;
  std::array<bool, 3> periodic_;
  std::function<void(ParticleStore&, int)> initialise_;
  double every_ = 0;  // s; the default (1000 steps) is known at the first simulate
  double wallSeconds_ = 0;

  // Checkpointed.
  Rng rng_;
  std::int64_t pulses_ = 0, inserted_ = 0;
  double insertedMass_ = 0;
  int pending_ = -1;
  bool disabled_ = false, reportedFull_ = false;
  bool reportedLate_ = false;  // not checkpointed: a resumed run may say it once more
  std::vector<std::int64_t> idRanges_;  // (first id, count) per run of consecutive ids, increasing
  std::int64_t melted_ = 0;
  double meltOut_ = -1;
};

}  // namespace meltdem
