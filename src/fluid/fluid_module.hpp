#pragma once
// The builtin liquid (enable_cfd_coupling model builtin) as a module: its cells (fluid_cells.hpp),
// built before the first step (cell_size, or 4 largest particle diameters of the particles
// present or still to come from rate insertions, over the domain),
// and the thermal::Surroundings the heat update sees: the liquid's temperature at each
// particle, the convective heat exchanged with it, the melt it receives and the liquid that
// solidifies on cold particles. Molten mass enters the cell where it melted; with an
// evolving fluid temperature the convective heat is an exchange with the cell.
//
// The liquid level (liquid_level H, a height along -g): the wetted part of each surface,
// h / 2r of the cap below the level, is all that exchanges heat with the liquid; the rest
// meets the gas when the deck gives one (gas_temperature ...). While the cells hold no
// liquid at all the level stands over an empty pool: no surface is wetted (a global value,
// the same on every rank, refreshed whenever the cells change). With
// liquid_cross_section A it rises as the cells gain liquid, H + (liquid in the cells - liquid
// at the start) / (fluid_density A) (melt in minus solidification out), and by the volume of
// the particles below it over A (liquid_level.hpp). It follows the cells and an exact sum
// over the particles, equal on every rank, and is checkpointed; it changes at endStep, so
// the step's forces and the next step's heat see the new level.
//
// Order within a step (collective where noted):
//   beginStep  each owned particle's cell; zero the step's contributions
//   (the heat update) convection and melt booked per particle into fixed-point cell deltas
//   endStep    solidification demands -> exact global sum per cell (collective) -> every
//              demand scaled by min(1, liquid at the step's start / demand) -> growth; then
//              the step's deltas are summed exactly over ranks (collective) and applied, so
//              every rank holds the same cells.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "config/fluid.hpp"
#include "fluid/fluid_cells.hpp"
#include "pipeline/module.hpp"
#include "thermal/heat_coupling.hpp"
#include "thermal/heat_module.hpp"

namespace meltdem::fluid {

class FluidModule final : public Module, public thermal::Surroundings {
 public:
  // `gravity` is the scene's, read at each use (a deck may set it after this command).
  FluidModule(const cmd::EnableCfdCoupling& cfg, thermal::HeatModule& heat, const std::array<bool, 3>& periodic,
              const Vec3& gravity)
      : cfg_(cfg), heat_(heat), periodic_(periodic), gravity_(gravity), level_(cfg.liquidLevel),
        pooled_(cfg.initialLiquidMass > 0) {}
  std::string name() const override { return "builtin fluid"; }
  // Melting joins with its liquid books and solidification (set once, at set-up).
  void setPhaseChange(thermal::PhaseChange* p) { phase_ = p; }
  const FluidCells* cells() const { return cells_ ? &*cells_ : nullptr; }
  // The free surface's height along -g now; unset: liquid everywhere.
  std::optional<double> level() const { return level_; }
  // False while a level stands over an empty pool (the cells hold no liquid at all): then
  // nothing below it is liquid, for the heat and the forces alike.
  bool pooled() const { return pooled_; }
  // The largest radius of the particles rate insertions will still charge (the step loop
  // sets it before each run): the default cell size counts them.
  void setRadiusToCome(double r) { radiusToCome_ = r; }

  // Module hooks.
  void prepareRun(StepContext& ctx) override;
  double radiusGrowth() const override { return maxGrowth_; }
  std::vector<std::string> columns() const override;
  void sample(const ParticleStore& s, MPI_Comm comm, ModuleSample& out) const override;
  void save(const ParticleStore& s, MPI_Comm comm, SavedState& st) const override;
  void load(const SavedState& st, int rank, const SourceLoc& loc) override;

  // thermal::Surroundings.
  bool active() const override { return cells_.has_value(); }
  void beginStep(const ParticleStore& s) override;
  double temperatureAt(int i) const override;
  double wettedFraction(const ParticleStore& s, int i) const override;
  double dryFraction(const ParticleStore& s, int i) const override;
  double liquidAt(int i) const override {
    return cells_ ? cells_->liquid[static_cast<std::size_t>(cellOf_[static_cast<std::size_t>(i)])] : 0.0;
  }
  void bookConvection(int i, double joules) override;
  void liquidIn(int i, double kg) override {
    if (cells_) deltas_.addMass(cellOf_[static_cast<std::size_t>(i)], kg);
  }
  void endStep(ParticleStore& s, Comm& comm) override;
  double liquidMass() const override { return totalLiquid(*cells_); }
  double solidifiedMass() const override { return totalSolidified(*cells_); }
  double fluidHeat() const override { return fluid::fluidHeat(*cells_); }
  std::optional<thermal::FreeSurface> radiatingSurface() const override;
  double maxGrowth() const override { return maxGrowth_; }

 private:
  void bookInitialLiquid(MPI_Comm comm);
  // The liquid's level without the particles; then one Newton step of the level with what
  // they submerge (liquid_level.hpp; collective).
  double liquidOnlyLevel() const;
  void updateLevel(const ParticleStore& s, MPI_Comm comm);
  void refreshPool();

  // Refuses (InputError at enable_cfd_coupling) a grid beyond kMaxCells, before it exists,
  // and reports its size; warns when it dwarfs the particles.
  void checkGridSize(StepContext& ctx, const Vec3& lo, const Vec3& hi, double dx) const;
  cmd::EnableCfdCoupling cfg_;
  thermal::HeatModule& heat_;
  std::array<bool, 3> periodic_;
  const Vec3& gravity_;
  std::optional<double> level_;
  double startLiquid_ = 0;  // kg in the cells when they were built
  thermal::PhaseChange* phase_ = nullptr;
  std::optional<FluidCells> cells_;
  CellDeltas deltas_;
  std::vector<int> cellOf_;       // per owned particle, this step
  std::vector<double> convStep_;  // per owned particle: J from the fluid this step
  std::vector<double> demand_;    // per owned particle: kg asked for solidification
  bool liquidBooked_ = false;
  bool pooled_ = false;  // the cells hold liquid (before they exist: the deck gives some)
  double radiusToCome_ = 0;
  double maxGrowth_ = 0;
};

}  // namespace meltdem::fluid
