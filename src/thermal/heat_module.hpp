#pragma once
// The heat-transfer module (enable_heat_transfer): registers the thermal fields, and after
// each step's contacts conducts heat through them (ConductionNetwork) and through walls held
// at a temperature, adds heat sources and convection to the surroundings, and advances each
// particle's internal model (uniform or shell; the physics is in uniform_model / shell_model).
// Melting and the builtin liquid join through the interfaces of heat_coupling.hpp. It keeps
// the energy books (energy_books.hpp) that melting and the liquid write into too.
//
// Sub-cycling: conduction between particles and radiation are explicit. When the step
// exceeds half the network's stability limit (min C / sum H over particles, C the lumped or
// outer-shell capacity, H the contact and wall conductances plus radiation's linearised
// 4 G T^3), the heat update runs in n equal sub-steps with fixed conductances, ghost
// temperatures refreshed between them; n is a global decision.
#include <optional>
#include <string>
#include <vector>

#include "config/fluid.hpp"
#include "config/heat.hpp"
#include "config/materials.hpp"
#include "contact/contact_module.hpp"
#include "pipeline/module.hpp"
#include "thermal/conduction_network.hpp"
#include "thermal/convection.hpp"
#include "thermal/energy_books.hpp"
#include "thermal/heat_coupling.hpp"
#include "thermal/radiation_network.hpp"
#include "thermal/shell_model.hpp"

namespace meltdem::thermal {

class HeatModule final : public Module {
 public:
  // Throws InputError (at the enable_heat_transfer line) when a material lacks a thermal
  // property the model needs. Initialises the particles already there.
  HeatModule(const cmd::EnableHeatTransfer& cfg, const std::vector<cmd::MaterialProperties>& materials,
             ParticleStore& store, const ContactModule& contacts);

  std::string name() const override { return "heat transfer '" + cfg_.id + "'"; }
  const std::string& id() const { return cfg_.id; }
  const cmd::EnableHeatTransfer& config() const { return cfg_; }
  bool shell() const { return cfg_.internalModel == cmd::InternalTemperatureModel::Shell; }

  // The modules that join the heat update (each set once, at set-up).
  void setPhaseChange(PhaseChange* p) { phase_ = p; }
  void setSurroundings(Surroundings* s) { surroundings_ = s; }
  // Radiation (enable_radiation yes): its network joins the heat rates, every (sub-)step or
  // held over the radiation interval (radiation_interval.hpp) in held, a per-particle field
  // of 3 doubles (the rate into the particle, what it sends to walls and surroundings, and
  // the surroundings' part, W) that migrates and is checkpointed. booked: 3 doubles per
  // particle, the radiation books' part not yet added to them (J: radiated, to the
  // surroundings, from other particles), migrated and checkpointed like held: each particle
  // adds its own in plain doubles, and they join the exact books every kFlushSteps steps,
  // when a particle leaves and at every sample, so the books stay exact sums on any rank
  // count and a step pays three additions per particle, not three exact ones.
  void setRadiation(RadiationNetwork* r, FieldId held, FieldId booked) {
    radiation_ = r;
    fRadHeld_ = held;
    fRadBooked_ = booked;
  }
  static constexpr std::int64_t kFlushSteps = 64;
  // Steps over which the radiative rates are held (1: every step), and whether they are now.
  int radiationInterval() const { return radInterval_; }
  bool radiationHeld() const { return holding_; }
  // Convection to the builtin fluid (enable_cfd_coupling): h A per particle, A the wetted
  // surface (Surroundings::wettedFraction of 4 pi r^2); with a gas, the rest of the surface
  // meets the gas (thermal/convection.hpp: ConvectionShares).
  void setConvection(const cmd::EnableCfdCoupling& fluid) { fluid_ = fluid; }
  bool hasPhaseChange() const { return phase_ != nullptr; }
  void disableParticleConduction() { network_.disableParticleConduction(); }

  // `set particle_property temperature|heat_source` on owned particle i.
  void setTemperature(ParticleStore& s, int i, double T);
  void setHeatSource(ParticleStore& s, int i, double watts);

  // Module hooks.
  void prepareRun(StepContext& ctx) override;
  void initialForces(StepContext& ctx) override;
  void afterContacts(StepContext& ctx) override;
  void particleAdded(ParticleStore& s, int i) override;
  void particleLeaving(const ParticleStore& s, int i) override;
  std::vector<std::string> columns() const override;
  void sample(const ParticleStore& s, MPI_Comm comm, ModuleSample& out) const override;
  void save(const ParticleStore& s, MPI_Comm comm, SavedState& st) const override;
  void load(const SavedState& st, int rank, const SourceLoc& loc) override;

  // This step's conductances (from the contacts just computed) and the global stability
  // limit (collective), then the internal update (sub-cycled when dt exceeds half the limit).
  // runStart: before the first step of a run, which evaluates radiation only if not held.
  void updateConductances(ParticleStore& s, Comm& comm, const NeighborList& list, std::int64_t step, double time,
                          double dt, bool runStart);
  void integrate(ParticleStore& s, Comm& comm, double dt);
  // Explicit conduction limit of the current contacts (global min, s; 1e300 without contacts).
  double stabilityLimit() const { return lastLimit_; }
  int subSteps() const { return lastSubSteps_; }
  // Books and temperature statistics over all ranks (collective).
  HeatBooks books(MPI_Comm comm, const ParticleStore& s) const;
  // The first non-finite, negative or implausible temperature on this rank (-1: none).
  int badParticle() const { return bad_; }
  double plausibleMaximum() const;
  FieldId temperatureField() const { return fT_; }
  FieldId shellField() const { return fShell_; }

  // For the modules that join the update (melting, the liquid).
  LocalBooks& localBooks() { return books_; }
  double capacity(const ParticleStore& s, int i) const;  // m c
  double specificHeat(int material) const { return c_[static_cast<std::size_t>(material)]; }
  double density(int material) const { return rho_[static_cast<std::size_t>(material)]; }
  ShellParams shellParams(const ParticleStore& s, int i) const;
  int activeCells(const ParticleStore& s, int i) const;
  double particleEnergy(const ParticleStore& s, int i) const;
  ConvectionShares convectionAt(const ParticleStore& s, int i) const;
  double convectionHA(const ParticleStore& s, int i) const;  // liquid and gas together
  double* work() { return work_.data(); }

 private:
  double outerCapacity(const ParticleStore& s, int i) const;  // of the cell contacts heat
  void checkRadiationStep(const ParticleStore& s, MPI_Comm comm, double dt);
  void checkRadiatingSurfaces() const;
  // The radiative rates and conductances at the current temperatures (collective: the
  // network's build exchanges with the other ranks).
  void evaluateRadiation(ParticleStore& s, Comm& comm, const NeighborList& list, double time);
  // Adds every particle's pending radiation books to the exact ones and clears them.
  void flushRadiationBooks(ParticleStore& s);
  // This rank's explicit limits of the network (min C / sum H, s): [0] with the radiative
  // conductances radG (nullptr: none), [1] without them, [2] of radiation alone.
  void localLimits(const ParticleStore& s, const double* radG, double limit[3]) const;
  void checkExplicitShells(const ParticleStore& s, MPI_Comm comm, double dt) const;
  // `joules` from the fluid in a (sub-)step dt, split between the gas and the liquid.
  void bookConvection(int i, double joules, const ConvectionShares& c, double dt);

  cmd::EnableHeatTransfer cfg_;
  const ContactModule& contacts_;
  ConductionNetwork network_;
  PhaseChange* phase_ = nullptr;
  Surroundings* surroundings_ = nullptr;
  RadiationNetwork* radiation_ = nullptr;
  std::vector<double> dry_;  // per local particle: the share of its surface above the liquid
  std::vector<double> radQ_, radLost_, radEnv_, radG_;
  bool radFresh_ = false;  // radQ_ and radLost_ hold the rates at the current temperatures
  FieldId fRadHeld_ = -1, fRadBooked_ = -1;
  static constexpr std::size_t kHeld = 3;  // values per particle in fRadHeld_: in, lost, lost to the surroundings
  int radInterval_ = 1;
  bool intervalChosen_ = false;  // the default interval is chosen once, at the first run
  bool holding_ = false;         // the held rates apply until the next K-th step
  bool gone_ = false;            // a particle left or melted away since the last evaluation
  std::optional<cmd::EnableCfdCoupling> fluid_;
  std::vector<double> c_, rho_;  // per material
  FieldId fT_ = -1, fSource_ = -1, fShell_ = -1;
  std::vector<double> work_;
  LocalBooks books_;
  // The books saved exactly in a checkpoint, in their stored order.
  std::vector<const ExactBook*> exactBooks() const;
  std::vector<ExactBook*> exactBooks();
  double dt_ = 0;  // of the run being prepared (for dt_thermal_fraction)
  double lastLimit_ = 1e300;
  int lastSubSteps_ = 1;
  int bad_ = -1;
};

}  // namespace meltdem::thermal
