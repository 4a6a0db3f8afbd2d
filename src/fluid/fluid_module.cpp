#include "fluid/fluid_module.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "fluid/fluid_forces.hpp"
#include "fluid/fluid_reduce.hpp"
#include "fluid/liquid_level.hpp"

namespace meltdem::fluid {

void FluidModule::prepareRun(StepContext& ctx) {
  const ParticleStore& s = ctx.store;
  MPI_Comm comm = ctx.comm.mpi();
  if (!cells_) {
    const Decomposition& d = ctx.comm.decomposition();
    const Vec3 lo = d.lo(), hi = d.hi();
    double dx = cfg_.cellSize.value_or(0);
    if (dx <= 0) {
      double rmax = radiusToCome_, g = 0;
      for (int i = 0; i < s.nOwned(); ++i) rmax = std::max(rmax, s.radius()[i]);
      MPI_Allreduce(&rmax, &g, 1, MPI_DOUBLE, MPI_MAX, comm);
      // Four largest diameters, of the particles present or to come; with neither one cell spans the domain.
      dx = g > 0 ? 8 * g : (hi - lo).maxCoeff();
    }
    checkGridSize(ctx, lo, hi, dx);
    cells_ = makeCells(makeGrid(lo, hi, dx, d.periodicFlags()), cfg_.initialLiquidMass, cfg_.fluidTemperature,
                       cfg_.cellHeatCapacity.value_or(0));
    // Under a free surface the deck's liquid fills the cells up to the level only: a cell
    // above it holds none, a cell it cuts the share below it.
    const double g = gravity_.norm();
    if (cfg_.liquidLevel && g > 0)
      for (int k = 0; k < cells_->grid.count(); ++k)
        cells_->liquid[static_cast<std::size_t>(k)] *= shareBelowLevel(cells_->grid, k, -gravity_ / g, *cfg_.liquidLevel);
    startLiquid_ = totalLiquid(*cells_);
    refreshPool();
    if (cfg_.liquidLevel && !pooled_)
      ctx.log.warn(cfg_.loc.str() + ": liquid_level " + fmtG(*cfg_.liquidLevel) +
                   " m stands over an empty pool (the cells hold no liquid): nothing below it meets the liquid until melt "
                   "arrives" + std::string(cfg_.gas ? " (it meets the gas)" : "") +
                   "; give initial_liquid_mass (kg per cell below the level) for a filled pool");
    if (ctx.comm.rank() == 0) heat_.localBooks().reference += fluid::fluidHeat(*cells_);
    // The particles already submerged lift the level from the first step on.
    updateLevel(s, comm);
  }
  bookInitialLiquid(comm);
}

void FluidModule::checkGridSize(StepContext& ctx, const Vec3& lo, const Vec3& hi, double dx) const {
  // Every rank computes the same numbers from the same deck: all refuse together.
  const std::array<double, 3> n = cellsPerAxis(lo, hi, dx);
  const double cells = n[0] * n[1] * n[2], bytes = cells * bytesPerCell();
  char shape[160];
  std::snprintf(shape, sizeof shape, "%.4g cells (%.4g x %.4g x %.4g of %.4g m), %.4g MB on every rank", cells, n[0], n[1], n[2], dx,
                bytes / 1e6);
  if (!(cells <= kMaxCells))
    throw InputError(cfg_.loc, std::string("the builtin fluid grid over the domain would have ") + shape +
                                   ", beyond the bound of 1e7 cells",
                     "raise cell_size to at least " + fmtG(dx * std::cbrt(cells / kMaxCells) * 1.0001, 3) +
                         " m, or shrink simulation_domain to where the particles and the liquid are");
  ctx.log.info(std::string("builtin fluid: ") + shape);
  double local = ctx.store.nOwned(), particles = 0;
  MPI_Allreduce(&local, &particles, 1, MPI_DOUBLE, MPI_SUM, ctx.comm.mpi());
  // Each step sums every cell over the ranks, so a grid far larger than the particles
  // costs more than they do.
  if (cells > 1e5 && cells > 1000 * std::max(1.0, particles))
    ctx.log.warn(cfg_.loc.str() + ": the builtin fluid grid has " + fmtG(cells, 3) + " cells for " + fmtG(particles, 3) +
                 " particles; every step sums all of them, which dominates the step time: raise cell_size or shrink "
                 "simulation_domain to where the particles and the liquid are");
}

void FluidModule::bookInitialLiquid(MPI_Comm comm) {
  if (!cells_ || !phase_ || liquidBooked_) return;
  liquidBooked_ = true;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank != 0) return;
  // The deck's liquid is of the first material that melts, at its melting point (c Tmelt + L per kg).
  const double m = totalLiquid(*cells_);
  const double e = m * phase_->liquidSpecificEnergy();
  thermal::LocalBooks& b = heat_.localBooks();
  b.massReference += m;
  b.liquidEnergy += e;
  b.reference += e;
}

void FluidModule::beginStep(const ParticleStore& s) {
  if (!cells_) return;
  const int n = s.nOwned();
  cellOf_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) cellOf_[static_cast<std::size_t>(i)] = cells_->grid.cellOf(s.x()[i]);
  convStep_.assign(static_cast<std::size_t>(n), 0.0);
  deltas_.reset(cells_->grid.count(), cells_->evolving(), phase_ && phase_->solidifies());
  maxGrowth_ = 0;
}

double FluidModule::liquidOnlyLevel() const {
  return *cfg_.liquidLevel + (totalLiquid(*cells_) - startLiquid_) / (cfg_.fluidDensity * *cfg_.levelCrossSection);
}

void FluidModule::updateLevel(const ParticleStore& s, MPI_Comm comm) {
  if (!cfg_.liquidLevel || !cfg_.levelCrossSection || !cells_) return;
  const double g = gravity_.norm();
  if (!(g > 0)) {
    level_ = liquidOnlyLevel();  // refused at prepareRun by the forces; the level needs gravity
    return;
  }
  // The volume and section below the last level, summed exactly: the same bits on any rank count.
  const Vec3 up = -gravity_ / g;
  std::vector<Fixed> sums(2, 0);
  for (int i = 0; i < s.nOwned(); ++i) {
    const Submerged sub = submergedAt(s.radius()[i], s.x()[i].dot(up), *level_);
    sums[0] += toFixed(sub.volume, kVolumeExponent);
    sums[1] += toFixed(sub.section, kVolumeExponent);
  }
  allSum(comm, sums);
  level_ = displacedLevel(liquidOnlyLevel(), *cfg_.levelCrossSection, *level_, toDouble(sums[0], kVolumeExponent),
                          toDouble(sums[1], kVolumeExponent));
}

std::vector<std::string> FluidModule::columns() const {
  if (!cfg_.liquidLevel) return {};
  return {"liquid_level"};
}

void FluidModule::sample(const ParticleStore&, MPI_Comm, ModuleSample& out) const {
  if (level_) out.columns.emplace_back("liquid_level", *level_);
}

std::optional<thermal::FreeSurface> FluidModule::radiatingSurface() const {
  const double g = gravity_.norm();
  if (!cfg_.liquidEmissivity || !level_ || !(g > 0) || !pooled_) return std::nullopt;  // an empty pool is dark
  return thermal::FreeSurface{-gravity_ / g, *level_, cfg_.fluidTemperature, *cfg_.liquidEmissivity};
}

double FluidModule::wettedFraction(const ParticleStore& s, int i) const {
  if (!level_) return 1.0;
  if (!pooled_) return 0.0;  // a level over an empty pool: nothing below it is liquid
  const double g = gravity_.norm();
  if (!(g > 0)) return 1.0;  // refused at prepareRun by the forces; the level needs gravity
  return fluid::wettedFraction(s.radius()[i], s.x()[i].dot(-gravity_ / g), *level_);
}

double FluidModule::dryFraction(const ParticleStore& s, int i) const {
  return level_ ? 1.0 - wettedFraction(s, i) : 1.0;
}

void FluidModule::refreshPool() { pooled_ = cells_ ? totalLiquid(*cells_) > 0 : cfg_.initialLiquidMass > 0; }

double FluidModule::temperatureAt(int i) const {
  if (!cells_ || !cells_->evolving()) return cfg_.fluidTemperature;
  return cells_->temperature[static_cast<std::size_t>(cellOf_[static_cast<std::size_t>(i)])];
}

void FluidModule::bookConvection(int i, double joules) {
  thermal::LocalBooks& b = heat_.localBooks();
  if (!cells_) {
    b.heatIn += joules;
    return;
  }
  convStep_[static_cast<std::size_t>(i)] += joules;
  if (cells_->evolving()) deltas_.addHeat(cellOf_[static_cast<std::size_t>(i)], -joules);
  else b.heatIn += joules;
}

void FluidModule::endStep(ParticleStore& s, Comm& comm) {
  if (!cells_) return;
  if (!phase_ && !cells_->evolving()) {
    updateLevel(s, comm.mpi());  // held fluid, no liquid: the cells never change, the particles move
    return;
  }
  if (phase_ && phase_->solidifies()) {
    const int n = s.nOwned();
    demand_.assign(static_cast<std::size_t>(n), 0.0);
    std::vector<Fixed> cellDemand(static_cast<std::size_t>(cells_->grid.count()), 0);
    for (int i = 0; i < n; ++i) {
      if (s.mass()[i] <= 0) continue;
      const double D = phase_->solidificationDemand(s, i, convStep_[static_cast<std::size_t>(i)], temperatureAt(i));
      if (D <= 0) continue;
      demand_[static_cast<std::size_t>(i)] = D;
      cellDemand[static_cast<std::size_t>(cellOf_[static_cast<std::size_t>(i)])] += toFixed(D, kMassExponent);
    }
    allSum(comm.mpi(), cellDemand);
    const std::vector<double> granted = grantFractions(*cells_, cellDemand);
    thermal::LocalBooks& b = heat_.localBooks();
    for (int i = 0; i < n; ++i) {
      const double D = demand_[static_cast<std::size_t>(i)];
      if (D <= 0) continue;
      const int c = cellOf_[static_cast<std::size_t>(i)];
      const double g = D * granted[static_cast<std::size_t>(c)];
      if (!(g > 0)) continue;
      const double r0 = s.radius()[i];
      // The liquid loses exactly the energy the particle gains.
      b.liquidEnergy -= phase_->grow(s, i, g, temperatureAt(i));
      maxGrowth_ = std::max(maxGrowth_, s.radius()[i] - r0);
      deltas_.addSolid(c, g);
    }
  }
  allSum(comm.mpi(), deltas_);
  applyDeltas(*cells_, deltas_);
  refreshPool();
  updateLevel(s, comm.mpi());
  // The exchange with an evolving cell is explicit in the cell temperature: a capacity far
  // below the step's sum of h A dt overshoots. The cells are equal everywhere, so every
  // rank stops here together.
  if (cells_->evolving())
    for (std::size_t k = 0; k < cells_->temperature.size(); ++k)
      if (!(cells_->temperature[k] > 0 && cells_->temperature[k] <= heat_.plausibleMaximum()))
        throw RuntimeFailure("fluid cell " + std::to_string(k) + " reached temperature " + std::to_string(cells_->temperature[k]) +
                             " K: its heat capacity (" + std::to_string(cells_->heatCapacity) +
                             " J/K) is too small for the convection of its particles over one step; raise the per-cell heat "
                             "capacity (fluid_heat_capacity / cell_heat_capacity) or lower simulation_timestep");
}

void FluidModule::save(const ParticleStore&, MPI_Comm, SavedState& st) const {
  if (!cells_) return;
  const FluidGrid& g = cells_->grid;
  st.fluid["grid"] = {g.lo.x(), g.lo.y(), g.lo.z(), g.dx, static_cast<double>(g.n[0]), static_cast<double>(g.n[1]),
                      static_cast<double>(g.n[2]), cells_->heatCapacity};
  st.fluid["liquid_mass"] = cells_->liquid;
  st.fluid["temperature"] = cells_->temperature;
  st.fluid["solidified_mass"] = cells_->solidified;
  st.fluid["start_liquid_mass"] = {startLiquid_};
  // The next step's Newton step starts from it: a resume continues bit for bit.
  if (level_) st.fluid["liquid_level"] = {*level_};
}

void FluidModule::load(const SavedState& st, int, const SourceLoc& loc) {
  const auto it = st.fluid.find("grid");
  if (it == st.fluid.end()) return;
  // Shapes checked: a foreign or damaged /fluid group is an input error, not a crash.
  const std::vector<double>& g = it->second;
  if (g.size() != 8) throw InputError(loc, "checkpoint /fluid/grid has " + std::to_string(g.size()) + " values, expected 8");
  // Sizes first, as doubles: a damaged count must not reach an int or an allocation.
  double cells = 1;
  bool whole = std::isfinite(g[3]) && g[3] > 0 && std::isfinite(g[7]) && g[7] >= 0;
  for (int a = 0; a < 3; ++a) {
    const double na = g[static_cast<std::size_t>(4 + a)];
    whole = whole && na >= 1 && na <= kMaxCells && na == std::floor(na);
    cells *= whole ? na : 1;
  }
  const auto liquid = st.fluid.find("liquid_mass");
  if (!whole || !(cells <= kMaxCells) || liquid == st.fluid.end() || static_cast<double>(liquid->second.size()) != cells)
    throw InputError(loc, "checkpoint /fluid/grid (" + fmtG(g[4]) + " x " + fmtG(g[5]) + " x " + fmtG(g[6]) + " cells of " + fmtG(g[3]) +
                              " m) is not a grid of its " + std::to_string(liquid == st.fluid.end() ? 0 : liquid->second.size()) +
                              " liquid cells within the bound of 1e7",
                     "the file is damaged: resume an earlier checkpoint");
  FluidGrid grid;
  grid.lo = Vec3(g[0], g[1], g[2]);
  grid.dx = g[3];
  for (int a = 0; a < 3; ++a) grid.n[static_cast<std::size_t>(a)] = static_cast<int>(g[static_cast<std::size_t>(4 + a)]);
  grid.periodic = periodic_;
  FluidCells c = makeCells(grid, 0, 0, g[7]);
  for (const char* k : {"liquid_mass", "temperature", "solidified_mass"}) {
    const auto f = st.fluid.find(k);
    if (f == st.fluid.end() || f->second.size() != c.liquid.size())
      throw InputError(loc, std::string("checkpoint /fluid/") + k + " is missing or does not match the grid of " +
                                std::to_string(c.liquid.size()) + " cells");
  }
  c.liquid = st.fluid.at("liquid_mass");
  c.temperature = st.fluid.at("temperature");
  c.solidified = st.fluid.at("solidified_mass");
  cells_ = std::move(c);
  // Older checkpoints lack it: their cells started with the deck's initial liquid.
  const auto start = st.fluid.find("start_liquid_mass");
  startLiquid_ = start != st.fluid.end() && start->second.size() == 1
                     ? start->second[0]
                     : cfg_.initialLiquidMass * static_cast<double>(cells_->grid.count());
  // Older checkpoints lack it: the liquid's own level, which the next steps lift by what is submerged.
  const auto lv = st.fluid.find("liquid_level");
  if (lv != st.fluid.end() && lv->second.size() == 1) level_ = lv->second[0];
  else if (cfg_.liquidLevel && cfg_.levelCrossSection) level_ = liquidOnlyLevel();
  refreshPool();
  liquidBooked_ = true;  // the restored books hold the initial liquid already
}

}  // namespace meltdem::fluid
