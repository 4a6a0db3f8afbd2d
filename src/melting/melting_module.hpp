#pragma once
// The melting module (enable_particle_melting): the phase change inside the heat update
// (thermal::PhaseChange), and the remnants. A particle below minimum_volume / minimum_radius
// is a remnant: held where it is (fixed) and out of every contact (inertMask(); the list is
// rebuilt without it the step it becomes one), so the time step need not resolve it, it
// keeps melting with the same internal model and the heat it still receives (the liquid's
// convection, sources), and it is removed once its mass is gone: all of it reaches the
// liquid as melt, its latent heat drawn. Only a material with latentHeat and Tmelt melts (at least one
// must; one with only one of the two is an InputError at the command); particles of other
// materials keep their mass and are never deleted. Registers the initial radius (checkpointed; the shell grid lives on
// it) and declares radius and mass as fields that change every step, so ghosts receive
// them with the forward update. The physics of one particle is in phase_change.hpp and
// solidification.hpp; the energy and mass it moves go into the heat module's books.
#include <string>
#include <vector>

#include "config/materials.hpp"
#include "config/melting.hpp"
#include "pipeline/module.hpp"
#include "thermal/heat_coupling.hpp"
#include "thermal/heat_module.hpp"

namespace meltdem::melting {

class MeltingModule final : public Module, public thermal::PhaseChange {
 public:
  MeltingModule(const cmd::EnableParticleMelting& cfg, const std::vector<cmd::MaterialProperties>& materials,
                ParticleStore& store, thermal::HeatModule& heat);

  std::string name() const override { return "particle melting"; }
  const cmd::EnableParticleMelting& config() const { return cfg_; }
  // The radius below which a melting particle stops colliding (minimum_radius, or that of
  // minimum_volume); colliding pieces pass through every radius down to it.
  double deletionRadius() const;
  // The liquid around the particles, when there is one (solidification draws from it).
  void setSurroundings(thermal::Surroundings* s) { surroundings_ = s; }

  // Module hooks.
  void prepareRun(StepContext& ctx) override;
  std::vector<FieldId> forwardFields() const override { return {fRadius_, fMass_}; }
  bool retiresParticles() const override { return true; }
  void removals(std::vector<int>& owned) const override { owned.insert(owned.end(), doomed_.begin(), doomed_.end()); }
  void endOfStep(StepContext& ctx) override;
  // Per local particle (owned, then ghosts), refreshed at each call (before a list build):
  // 1 for a remnant, a melting particle below the threshold. It takes part in no contact.
  const std::vector<char>& inertMask(const ParticleStore& s);
  // Remnants this rank's particles became in this step (the list must drop them).
  int newRemnants() const { return newRemnants_; }
  void save(const ParticleStore& s, MPI_Comm comm, SavedState& st) const override;
  void load(const SavedState& st, int rank, const SourceLoc& loc) override;
  // The scene's melt-out: the time of the step whose removals left no particle that melts;
  // -1 while one is left (a later charge resets it).
  double meltOutTime() const { return meltOut_; }

  // thermal::PhaseChange.
  double gridRadius(const ParticleStore& s, int i) const override;
  int activeCells(const ParticleStore& s, int i, int shells) const override;
  void initParticle(ParticleStore& s, int i) override;
  void bookLeaving(const ParticleStore& s, int i) override;
  void meltUniform(ParticleStore& s, int i) override;
  double meltingSurface(const ParticleStore& s, int i, const thermal::ShellParams& p, const double* cells, int active,
                        double q, double hA, double Tf) const override;
  void frontMelt(ParticleStore& s, int i, const thermal::ShellParams& p, double* cells, int active, double latent) override;
  double meltingPoint(const ParticleStore& s, int i) const override { return Tmelt_[static_cast<std::size_t>(s.material()[i])]; }
  int selectRemovals(const ParticleStore& s) override;
  bool exemptFromPlausibility(const ParticleStore& s, int i) const override { return melts(s, i) && belowMinimum(s.radius()[i]); }
  bool solidifies() const override { return cfg_.enableLiquidSolidification; }
  bool freezesAt(const ParticleStore&, int i) const override {
    return cfg_.enableLiquidSolidification && surroundings_ && surroundings_->liquidAt(i) > 0;
  }
  double solidificationDemand(const ParticleStore& s, int i, double convectionJ, double Tf) const override;
  double grow(ParticleStore& s, int i, double kg, double Tf) override;
  void settleFreezing(ParticleStore& s) override;
  double liquidSpecificEnergy() const override;

 private:
  bool belowMinimum(double r) const;
  // A remnant whose mass is below this fraction of its initial mass has melted.
  static constexpr double kGoneFraction = 1e-12;
  bool melts(const ParticleStore& s, int i) const { return melts_[static_cast<std::size_t>(s.material()[i])] != 0; }
  double growUniform(ParticleStore& s, int i, double g);
  double growShell(ParticleStore& s, int i, double g);
  void liquidIn(int i, double kg) {
    if (surroundings_) surroundings_->liquidIn(i, kg);
  }

  cmd::EnableParticleMelting cfg_;
  thermal::HeatModule& heat_;
  thermal::Surroundings* surroundings_ = nullptr;
  std::vector<double> L_, Tmelt_;  // per material
  std::vector<char> melts_;        // per material: has latentHeat and Tmelt
  int firstMelting_ = -1;          // the material of the liquid the deck starts with
  FieldId fR0_ = -1, fRg_ = -1, fRadius_ = -1, fMass_ = -1;
  std::vector<int> doomed_;
  std::vector<char> inert_;  // inertMask()
  int newRemnants_ = 0;
  double meltOut_ = -1;  // checkpointed
  // Shell model with solidification, over one step: kg the front asked to freeze, kg granted.
  std::vector<double> freezeDemand_, freezeGranted_;
};

}  // namespace meltdem::melting
