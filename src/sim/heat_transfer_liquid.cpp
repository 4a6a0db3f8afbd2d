// HeatTransfer and the builtin fluid's liquid cells (src/fluid): molten mass enters the cell
// where it melted, solidification draws from it (melting/solidification.hpp for the physics
// and its sign convention), an evolving fluid exchanges the convective heat with its cells.
//
// Order within a step (all collective where noted):
//   beginFluidStep   each owned particle's cell; zero the step's contributions
//   (thermal update) convection and melt booked per particle into fixed-point cell deltas
//   endFluidStep     solidification demands -> exact global sum per cell (collective) ->
//                    every demand scaled by min(1, liquid at the step's start / demand) ->
//                    growth; then the step's deltas are summed exactly over ranks
//                    (collective) and applied, so every rank holds the same cells.
#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "fluid/fluid_reduce.hpp"
#include "melting/phase_change.hpp"
#include "melting/solidification.hpp"
#include "sim/heat_transfer.hpp"

namespace meltdem {

double HeatTransfer::gridRadius(const ParticleStore& s, int i) const {
  if (fRg_ >= 0) return s.col<double>(fRg_)[i];
  if (fR0_ >= 0) return s.col<double>(fR0_)[i];
  return s.radius()[i];
}

void HeatTransfer::prepareFluid(const ParticleStore& s, MPI_Comm comm, const Vec3& lo, const Vec3& hi,
                                const std::array<bool, 3>& periodic) {
  if (solidification() && !fluid_)
    throw InputError(melt_->loc, "enable_liquid_solidification yes needs an enable_cfd_coupling command",
                     "the liquid that solidifies comes from the builtin fluid's cells");
  if (!fluid_) return;
  if (!cells_) {
    double dx = fluid_->cellSize.value_or(0);
    if (dx <= 0) {
      double rmax = 0, g = 0;
      for (int i = 0; i < s.nOwned(); ++i) rmax = std::max(rmax, s.radius()[i]);
      MPI_Allreduce(&rmax, &g, 1, MPI_DOUBLE, MPI_MAX, comm);
      // Four largest diameters; without particles one cell spans the domain.
      dx = g > 0 ? 8 * g : (hi - lo).maxCoeff();
    }
    cells_ = fluid::makeCells(fluid::makeGrid(lo, hi, dx, periodic), fluid_->initialLiquidMass, fluid_->fluidTemperature,
                              fluid_->cellHeatCapacity.value_or(0));
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    if (rank == 0) referenceLocal_ += fluid::fluidHeat(*cells_);
  }
  bookInitialLiquid(comm);
}

void HeatTransfer::bookInitialLiquid(MPI_Comm comm) {
  if (!cells_ || !melt_ || liquidBooked_) return;
  liquidBooked_ = true;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank != 0) return;
  // The deck's liquid is of the first material, at its melting point (c Tmelt + L per kg).
  const double m = fluid::totalLiquid(*cells_);
  const double e = m * (c_[0] * Tmelt_[0] + L_[0]);
  massRefLocal_ += m;
  liquidEnergyLocal_ += e;
  referenceLocal_ += e;
}

void HeatTransfer::beginFluidStep(const ParticleStore& s) {
  const int n = s.nOwned();
  cellOf_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) cellOf_[static_cast<std::size_t>(i)] = cells_->grid.cellOf(s.x()[i]);
  convStep_.assign(static_cast<std::size_t>(n), 0.0);
  deltas_.reset(cells_->grid.count(), cells_->evolving(), solidification());
  maxGrowth_ = 0;
}

double HeatTransfer::fluidTemperatureAt(int i) const {
  if (!fluid_) return 0.0;
  if (!cells_ || !cells_->evolving()) return fluid_->fluidTemperature;
  return cells_->temperature[static_cast<std::size_t>(cellOf_[static_cast<std::size_t>(i)])];
}

void HeatTransfer::bookConvection(int i, double joules) {
  if (!cells_) {
    heatInLocal_ += joules;
    return;
  }
  convStep_[static_cast<std::size_t>(i)] += joules;
  if (cells_->evolving()) deltas_.addHeat(cellOf_[static_cast<std::size_t>(i)], -joules);
  else heatInLocal_ += joules;
}

void HeatTransfer::endFluidStep(ParticleStore& s, Comm& comm) {
  if (!melt_ && !cells_->evolving()) return;  // held fluid, no liquid: the cells never change
  if (solidification()) {
    const int n = s.nOwned();
    const double* T = s.col<double>(fT_);
    demand_.assign(static_cast<std::size_t>(n), 0.0);
    std::vector<fluid::Fixed> cellDemand(static_cast<std::size_t>(cells_->grid.count()), 0);
    for (int i = 0; i < n; ++i) {
      if (s.mass()[i] <= 0) continue;
      const auto mat = static_cast<std::size_t>(s.material()[i]);
      const double D = melting::solidificationDemand(convStep_[static_cast<std::size_t>(i)], melt_->attenuateSolidification,
                                                     L_[mat], T[i], fluidTemperatureAt(i), Tmelt_[mat]);
      if (D <= 0) continue;
      demand_[static_cast<std::size_t>(i)] = D;
      cellDemand[static_cast<std::size_t>(cellOf_[static_cast<std::size_t>(i)])] += fluid::toFixed(D, fluid::kMassExponent);
    }
    fluid::allSum(comm.mpi(), cellDemand);
    const std::vector<double> granted = fluid::grantFractions(*cells_, cellDemand);
    for (int i = 0; i < n; ++i) {
      const double D = demand_[static_cast<std::size_t>(i)];
      if (D <= 0) continue;
      const int c = cellOf_[static_cast<std::size_t>(i)];
      const double g = D * granted[static_cast<std::size_t>(c)];
      if (!(g > 0)) continue;
      const double r0 = s.radius()[i];
      // The liquid loses exactly the energy the particle gains.
      liquidEnergyLocal_ -= shell() ? growShell(s, i, g) : growUniform(s, i, g);
      maxGrowth_ = std::max(maxGrowth_, s.radius()[i] - r0);
      deltas_.addSolid(c, g);
    }
  }
  fluid::allSum(comm.mpi(), deltas_);
  fluid::applyDeltas(*cells_, deltas_);
  // The exchange with an evolving cell is explicit in the cell temperature: a capacity far
  // below the step's sum of h A dt overshoots. The cells are equal everywhere, so every
  // rank stops here together.
  if (cells_->evolving())
    for (std::size_t k = 0; k < cells_->temperature.size(); ++k)
      if (!(cells_->temperature[k] > 0 && cells_->temperature[k] <= plausibleMaximum()))
        throw RuntimeFailure("fluid cell " + std::to_string(k) + " reached temperature " + std::to_string(cells_->temperature[k]) +
                             " K: its heat capacity (" + std::to_string(cells_->heatCapacity) +
                             " J/K) is too small for the convection of its particles over one step; raise the per-cell heat "
                             "capacity (fluid_heat_capacity / cell_heat_capacity) or lower simulation_timestep");
}

double HeatTransfer::growUniform(ParticleStore& s, int i, double g) {
  const auto mat = static_cast<std::size_t>(s.material()[i]);
  double* T = s.col<double>(fT_);
  T[i] = melting::uniformGrowthTemperature(s.mass()[i], c_[mat], T[i], g, Tmelt_[mat], L_[mat]);
  s.mass()[i] += g;
  s.radius()[i] = melting::radiusFromMass(s.mass()[i], rho_[mat]);
  return g * (c_[mat] * Tmelt_[mat] + L_[mat]);
}

double HeatTransfer::growShell(ParticleStore& s, int i, double g) {
  const auto mat = static_cast<std::size_t>(s.material()[i]);
  const thermal::ShellParams p = shellParams(s, i);
  double* cells = s.col<double>(fShell_) + static_cast<std::size_t>(i) * p.n;
  const int a = activeCellsOf(s, i);
  s.mass()[i] += g;
  const double r = melting::radiusFromMass(s.mass()[i], p.rho);
  s.radius()[i] = r;
  const double Rg = melting::grownGridRadius(r, p.R0, p.n);
  const int a2 = melting::activeCells(r, Rg, p.n);
  const double sensible = melting::shellGrow(p, cells, a, Rg, a2, g * L_[mat], Tmelt_[mat], work_.data());
  if (Rg != p.R0) s.col<double>(fRg_)[i] = Rg;
  thermal::ShellParams q = p;
  q.R0 = Rg;
  s.col<double>(fT_)[i] = thermal::shellSurfaceTemperature(q, cells, a2, 0.0, convectionHA(s, i), fluidTemperatureAt(i));
  return g * L_[mat] + sensible;
}

}  // namespace meltdem
