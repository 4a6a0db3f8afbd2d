// Simulation: the step loop (velocity Verlet, DESIGN.md §3), rebuilds and live output.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "contact/timestep_limits.hpp"
#include "core/errors.hpp"
#include "core/features.hpp"
#include "core/interrupt.hpp"
#include "parallel/load_balance.hpp"
#include "sim/schedule.hpp"
#include "sim/simulation.hpp"

namespace meltdem {

namespace {
std::string fmt(double v, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}
}  // namespace

double Simulation::globalSum(double local) const {
  double g = 0;
  MPI_Allreduce(&local, &g, 1, MPI_DOUBLE, MPI_SUM, mpi_);
  return g;
}

std::int64_t Simulation::globalCount() const {
  std::int64_t n = store_.nOwned(), g = 0;
  MPI_Allreduce(&n, &g, 1, MPI_INT64_T, MPI_SUM, mpi_);
  return g;
}

Vec3 Simulation::wallForce(int k) const {
  Vec3 local = Vec3::Zero(), global;
  if (contacts_ && k < static_cast<int>(contacts_->stats().wallForce.size()))
    local = contacts_->stats().wallForce[static_cast<std::size_t>(k)];
  MPI_Allreduce(local.data(), global.data(), 3, MPI_DOUBLE, MPI_SUM, mpi_);
  return global;
}

void Simulation::failEverywhere(bool localFailed, const std::string& localMessage) {
  // Collective: the lowest failing rank's message reaches every rank, which all throw.
  int mine = localFailed ? rank_ : nranks_, first = nranks_;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, mpi_);
  if (first == nranks_) return;
  std::vector<char> buf(4096, 0);
  if (rank_ == first) std::strncpy(buf.data(), localMessage.c_str(), buf.size() - 1);
  MPI_Bcast(buf.data(), static_cast<int>(buf.size()), MPI_CHAR, first, mpi_);
  throw RuntimeFailure(std::string(buf.data()));
}

void Simulation::simulate(const cmd::Simulate& c) {
  ensureDomain(c.loc);
  prepareRun(c.loc);
  std::int64_t n = 0;
  if (c.timeSteps) {
    n = *c.timeSteps;
  } else {
    // The parser bounds time_steps; a time bounds the count only together with the step.
    const double steps = std::round(*c.time / dt_);
    if (!(steps <= 1e12))
      throw InputError(c.loc, "simulate time " + fmt(*c.time) + " s needs " + fmt(steps, 3) + " steps of " + fmt(dt_) +
                                  " s, more than the 1e12 a run can take",
                       "shorten the time, or raise simulation_timestep within the limits printed at start");
    n = std::max<std::int64_t>(1, static_cast<std::int64_t>(steps));
  }
  runSteps(n);
}

void Simulation::advance(std::int64_t n) {
  cmd::Simulate c;
  c.timeSteps = n;
  simulate(c);
}

void Simulation::prepareRun(const SourceLoc& loc) {
  if (!timestep_) throw InputError(loc, "simulate before simulation_timestep", "add simulation_timestep DT before simulate");
  for (std::size_t m = 0; m < materialProps_.size(); ++m)
    if (materialProps_[m].index < 0)
      throw InputError(loc, "material '" + materialNames_[m] + "' has no material_properties",
                       "add material_properties " + materialNames_[m] + " density ... before simulate");
  dt_ = timestep_->dt;
  if (!materials_) {
    for (std::size_t m = 0; m < materialProps_.size(); ++m) materialProps_[m].index = static_cast<int>(m);
    particleModel_.wall = false;
    wallModel_.wall = true;
    materials_ = std::make_unique<MaterialTable>(
        MaterialTable::build(materialProps_, interactions_, particleModel_, wallModel_));
  }
  if (!contacts_ || wallsChanged_) {
    // Keep the live histories across the change: they go to the store, then come back.
    invalidateList();
    contacts_ = std::make_unique<ContactForces>(*materials_, walls_, periodic_[0] || periodic_[1] || periodic_[2]);
    wallsChanged_ = false;
  }
  // Radii bound the cutoff; the skin default is half the largest radius.
  double rmax = 0;
  for (int i = 0; i < store_.nOwned(); ++i) rmax = std::max(rmax, store_.radius()[i]);
  double g = 0;
  MPI_Allreduce(&rmax, &g, 1, MPI_DOUBLE, MPI_MAX, mpi_);
  rmax = g;
  // The skin is fixed once (it decides when rebuilds happen, and so when periodic
  // coordinates wrap): melting radii must not change it between simulate commands.
  if (skin_) skinUsed_ = *skin_;
  else if (skinUsed_ <= 0) skinUsed_ = rmax > 0 ? 0.5 * rmax : 1e-3;
  if constexpr (kThermal) {
    if (heat_) heat_->checkExplicitShells(store_, mpi_, dt_);
    if (heat_) heat_->checkMinimumSize(store_, mpi_);
    if (heat_) heat_->prepareFluid(store_, mpi_, domain_->low, domain_->high, periodic_);
  }
  if (!started_) {
    checkTimestep(loc);
  } else {
    checkTimestep(loc);
  }
  // The columns may change between simulate commands (a later status_style or
  // enable_heat_transfer): each set of columns gets its own CSV with its own header,
  // thermo.csv first, then thermo_STEP.csv.
  validateStatusColumns();
  if (opts_.writeFiles && rank_ == 0 && statusColumns_ != csvColumns_) {
    const std::string name = csvColumns_.empty() ? "thermo.csv" : "thermo_" + std::to_string(step_) + ".csv";
    thermoCsv_ = std::make_unique<std::ofstream>(std::filesystem::path(opts_.outDir) / name);
    std::string header;
    for (const auto& col : statusColumns_) header += (header.empty() ? "" : ",") + col;
    *thermoCsv_ << header << "\n";
    if (!csvColumns_.empty()) log_.info("the log columns changed: " + name + " continues thermo.csv from step " + std::to_string(step_));
    csvColumns_ = statusColumns_;
  }
  started_ = true;
  rebuild(false);
  // Particles added by other ranks' commands count too: agree globally.
  int valid = forcesValid_ ? 1 : 0, all = 0;
  MPI_Allreduce(&valid, &all, 1, MPI_INT, MPI_MIN, mpi_);
  const bool evaluated = !all;
  if (!all) computeForces();
  forcesValid_ = true;
  if constexpr (kThermal) if (heat_ && evaluated) {
    heat_->updateConductances(store_, *comm_, list_, *contacts_, *materials_);
    const double lim = heat_->stabilityLimit();
    if (lim < 1e300)
      log_.info("thermal time-step limit " + fmt(lim) + " s (min C / sum H over the contacts now): the time step is " +
                fmt(dt_ / lim, 3) + " of it" + (dt_ > 0.5 * lim ? "; heat transfer sub-cycles " + std::to_string(static_cast<long long>(std::ceil(dt_ / (0.5 * lim)))) + " times per step" : ""));
    else
      log_.info("thermal time-step limit: none yet (no conducting contacts)");
  }
  if (balance_) balanceLoad();
}

void Simulation::checkTimestep(const SourceLoc& loc) {
  // Smallest Rayleigh time over the particles present, and the Hertz contact time at the
  // highest speed we can foresee (twice the fastest particle, or a fall through the domain).
  double vmax = 0;
  for (int i = 0; i < store_.nOwned(); ++i) vmax = std::max(vmax, store_.v()[i].stableNorm());
  double gv = 0;
  MPI_Allreduce(&vmax, &gv, 1, MPI_DOUBLE, MPI_MAX, mpi_);
  double fall = 0;
  const double g = gravity_.stableNorm();  // norm() overflows (and hides the fall) above 1e154
  if (g > 0) {
    const Vec3 ext = domain_->high - domain_->low;
    fall = std::sqrt(2 * g * std::abs(ext.dot(gravity_ / g)));
  }
  const double vImpact = std::max(2 * gv, fall);
  const ContactTimes times = contactTimes(vImpact, vImpact);
  const double tRay = times.rayleigh, tHertz = times.hertz;
  if (tRay >= 1e300) return;  // no particles yet
  std::ostringstream s;
  s << "time step " << fmt(dt_) << " s = " << fmt(dt_ / tRay, 3) << " x Rayleigh time (" << fmt(tRay) << " s)";
  if (tHertz < 1e300) s << ", " << fmt(dt_ / tHertz, 3) << " x Hertz contact time (" << fmt(tHertz) << " s at " << fmt(vImpact, 3) << " m/s)";
  log_.info(s.str());
  const SourceLoc& where = timestep_->loc;
  if (dt_ > tRay)
    throw InputError(where, "simulation_timestep " + fmt(dt_) + " s exceeds the Rayleigh time " + fmt(tRay) + " s: the run would blow up",
                     "use a time step below " + fmt(checkTs_.rayleighFraction * tRay) + " s (rayleigh_fraction " +
                         fmt(checkTs_.rayleighFraction) + "), or soften youngsModulus");
  if (dt_ > tHertz)
    throw InputError(where, "simulation_timestep " + fmt(dt_) + " s exceeds the Hertz contact time " + fmt(tHertz) + " s at an impact speed of " +
                                fmt(vImpact, 3) + " m/s: contacts would be missed",
                     "use a time step below " + fmt(checkTs_.hertzFraction * tHertz) + " s (hertz_fraction " +
                         fmt(checkTs_.hertzFraction) + "), lower the particle velocities, or soften youngsModulus (the contact time grows as E^-2/5)");
  if (dt_ > checkTs_.rayleighFraction * tRay)
    log_.warn(where.str() + ": time step is " + fmt(dt_ / tRay, 3) + " of the Rayleigh time, above rayleigh_fraction " + fmt(checkTs_.rayleighFraction));
  if (dt_ > checkTs_.hertzFraction * tHertz)
    log_.warn(where.str() + ": time step is " + fmt(dt_ / tHertz, 3) + " of the Hertz contact time, above hertz_fraction " + fmt(checkTs_.hertzFraction));
  (void)loc;
  checkMeltingRemnants(tRay);
}

void Simulation::checkMeltingRemnants(double tRayInserted) {
  if constexpr (kThermal) {  // deletionRadius() lives in the thermal module
    // A melting particle shrinks down to the deletion radius, and its Rayleigh time shrinks
    // with it (t_R is proportional to r): the remnant just above the threshold is the
    // stiffest body of the run. Only a warning: remnants spend a short time near the
    // threshold and are seldom loaded, so decks like the seed's example run; if one is
    // squeezed while unresolved, the overlap guard stops the run naming it.
    if (!heat_ || !heat_->melting() || tRayInserted >= 1e300) return;
    const double rDel = heat_->deletionRadius();
    double tRay = 1e300;
    for (int i = 0; i < store_.nOwned(); ++i) {
      if (store_.fixedFlag()[i]) continue;
      const auto& m = materials_->materials[static_cast<std::size_t>(store_.material()[i])];
      tRay = std::min(tRay, contact::rayleighTime(std::min(rDel, store_.radius()[i]), m.density, m.youngsModulus, m.poissonsRatio));
    }
    double g = 1e300;
    MPI_Allreduce(&tRay, &g, 1, MPI_DOUBLE, MPI_MIN, mpi_);
    if (g >= 1e300) return;
    const double rOk = rDel * dt_ / (checkTs_.rayleighFraction * g);  // t_R scales with r
    const SourceLoc& where = heat_->meltingLoc();
    const std::string what = "melting particles shrink to the deletion radius " + fmt(rDel) + " m, where the Rayleigh time is " + fmt(g) +
                             " s, and the time step is " + fmt(dt_ / g, 3) + " of it";
    const std::string fix = "raise minimum_radius to " + fmt(rOk, 3) + " m (or minimum_volume to " + fmt(4.0 / 3.0 * M_PI * rOk * rOk * rOk, 3) +
                            " m^3), or use a time step below " + fmt(checkTs_.rayleighFraction * g) + " s";
    if (dt_ > checkTs_.rayleighFraction * g)
      log_.warn(where.str() + ": " + what + (dt_ > g ? " (above 1: a loaded remnant would be unstable)" : "") +
                ", above rayleigh_fraction " + fmt(checkTs_.rayleighFraction) + "; " + fix);
  }
}

void Simulation::invalidateList() {
  // Live histories go to the store before the particle arrays change under the list.
  if (listValid_ && contacts_) contacts_->save(store_, list_, history_);
  listValid_ = false;
}

void Simulation::rebuild(bool scheduled) {
  invalidateList();
  const MigrateResult lost = comm_->migrate(store_, &history_, scheduled, [&](int i) {
    if constexpr (kThermal) if (heat_) heat_->bookRemoval(store_, i);
  });
  // Lost particles are reported by id; NaN positions are failures, not losses.
  bool nanLost = false;
  std::string msg;
  for (std::size_t k = 0; k < lost.lostIds.size(); ++k)
    if (!std::isfinite(lost.lostPositions[k].squaredNorm())) {
      nanLost = true;
      msg = "particle " + std::to_string(lost.lostIds[k]) + " has a non-finite position at step " +
            std::to_string(step_) + ": the run became unstable; reduce the time step";
    }
  failEverywhere(nanLost, msg);
  std::int64_t nl = static_cast<std::int64_t>(lost.lostIds.size()), gl = 0;
  MPI_Allreduce(&nl, &gl, 1, MPI_INT64_T, MPI_SUM, mpi_);
  if (gl > 0) {
    lostParticles_ += gl;
    std::string ids;
    for (std::size_t k = 0; k < lost.lostIds.size() && k < 5; ++k) ids += " " + std::to_string(lost.lostIds[k]);
    log_.info("step " + std::to_string(step_) + ": " + std::to_string(gl) +
              " particle(s) left through a fixed boundary and were removed" + (rank_ == 0 && !ids.empty() ? " (ids" + ids + ")" : ""));
  }
  double rmax = 0;
  for (int i = 0; i < store_.nOwned(); ++i) rmax = std::max(rmax, store_.radius()[i]);
  double g = 0;
  MPI_Allreduce(&rmax, &g, 1, MPI_DOUBLE, MPI_MAX, mpi_);
  cutoff_ = 2 * g + skinUsed_;
  comm_->checkCutoff(cutoff_);
  const Decomposition& d = comm_->decomposition();
  const Vec3 lo = d.subLo() - Vec3::Constant(cutoff_), hi = d.subHi() + Vec3::Constant(cutoff_);
  // The canonical order's grid: the global box and the global cutoff, so the order (and the
  // summation order of every particle's contacts) is the same on any rank count.
  const CanonicalGrid order{d.lo(), 1.0 / cutoff_};
  store_.permuteOwned(NeighborList::spatialOrder(store_, order));
  comm_->exchangeGhosts(store_, cutoff_);
  list_.build(store_, skinUsed_, lo, hi, cutoff_, order);
  contacts_->load(store_, list_, history_, skinUsed_);
  listValid_ = true;
  if (scheduled) {
    Vec3* xref = store_.col<Vec3>(fXRef_);
    for (int i = 0; i < store_.nOwned(); ++i) xref[i] = store_.x()[i];
    radiusGrowth_ = 0;
  }
  ++rebuilds_;
}

HeatBooks Simulation::heatBooks() const {
  if constexpr (kThermal) if (heat_) return heat_->books(mpi_, store_);
  return HeatBooks{};
}

void Simulation::validateStatusColumns() {
  static const char* kHeat[] = {"thermal_energy", "mean_temperature", "min_temperature", "max_temperature", "heat_in", "energy_error"};
  static const char* kMelt[] = {"molten_mass", "removed_mass", "liquid_mass", "solidified_mass", "mass_error"};
  for (const auto& col : statusColumns_) {
    if (col == "dt_thermal_fraction" && !heat_)
      throw InputError(statusLoc_, "status_style column 'dt_thermal_fraction' needs enable_heat_transfer",
                       "remove the column, or add enable_heat_transfer before simulate");
    if (col.rfind("id_", 0) != 0) continue;
    const auto dot = col.find('.');
    const std::string id = col.substr(3, dot == std::string::npos ? std::string::npos : dot - 3);
    const std::string member = dot == std::string::npos ? "" : col.substr(dot + 1);
    if (!heat_ || id != heat_->id())
      throw InputError(statusLoc_, "status_style column '" + col + "' names no enable_heat_transfer id",
                       heat_ ? "the heat transfer id is '" + heat_->id() + "'" : "add enable_heat_transfer ... id " + id);
    bool known = false;
    for (const char* m : kHeat) known = known || member == m;
    for (const char* m : kMelt) known = known || (member == m && heat_->melting());
    if (!known)
      throw InputError(statusLoc_, "status_style column '" + col + "' needs enable_particle_melting",
                       "add enable_particle_melting minimum_volume V after enable_heat_transfer");
  }
  // The CSV log carries the heat books whenever heat transfer is on.
  if (heat_)
    for (const char* m : kHeat) {
      const std::string col = "id_" + heat_->id() + "." + m;
      if (std::find(statusColumns_.begin(), statusColumns_.end(), col) == statusColumns_.end()) statusColumns_.push_back(col);
    }
  if (heat_ && heat_->melting())
    for (const char* m : kMelt) {
      const std::string col = "id_" + heat_->id() + "." + m;
      if (std::find(statusColumns_.begin(), statusColumns_.end(), col) == statusColumns_.end()) statusColumns_.push_back(col);
    }
}

void Simulation::removeMelted() {
  // Deletion is a per-particle rule on the owner; ghosts elsewhere go with the rebuild.
  const std::vector<int>& doomed = heat_->doomed();
  int local = static_cast<int>(doomed.size()), global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_SUM, mpi_);
  if (global == 0) return;
  invalidateList();
  std::vector<char> remove(static_cast<std::size_t>(store_.nOwned()), 0);
  for (int i : doomed) remove[static_cast<std::size_t>(i)] = 1;
  for (int i : doomed) history_.drop(store_.id()[i]);
  store_.removeOwned(remove);
  meltedAway_ += global;
  rebuild(false);
}

double Simulation::imbalance() const { return imbalanceFactor(mpi_, store_.nOwned()); }

void Simulation::balanceLoad() {
  const int n = store_.nOwned();
  std::vector<double> weight(static_cast<std::size_t>(n), 1.0);
  if (balance_->weightContacts && listValid_)
    for (int i = 0; i < n; ++i) weight[static_cast<std::size_t>(i)] = 1.0 + list_.partnerCount(i);
  double local = 0;
  for (double w : weight) local += w;
  const double before = imbalanceFactor(mpi_, local);
  if (before <= balance_->threshold) return;
  Decomposition& d = comm_->decomposition();
  for (int a = 0; a < 3; ++a) {
    std::vector<double> coord(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) coord[static_cast<std::size_t>(i)] = store_.x()[i][a];
    d.setCuts(a, balancedCuts(mpi_, d, a, coord, weight, cutoff_ * (1 + 1e-9)));
  }
  rebuild(false);
  const int n2 = store_.nOwned();
  double local2 = 0;
  for (int i = 0; i < n2; ++i)
    local2 += balance_->weightContacts ? 1.0 + list_.partnerCount(i) : 1.0;
  const double after = imbalanceFactor(mpi_, local2);
  log_.info("step " + std::to_string(step_) + ": load balance " + fmt(before, 4) + " -> " + fmt(after, 4) + " (max/mean " +
            (balance_->weightContacts ? "contacts+1" : "particles") + " per rank)");
}

void Simulation::computeForces() {
  contacts_->compute(store_, list_, dt_);
  const int n = store_.nOwned();
  Vec3* f = store_.force();
  const double* m = store_.mass();
  if (gravity_.squaredNorm() > 0)
    for (int i = 0; i < n; ++i) f[i] += m[i] * gravity_;
}

void Simulation::runSteps(std::int64_t nSteps) {
  if (stopAtStep_) nSteps = std::max<std::int64_t>(0, std::min(nSteps, *stopAtStep_ - step_));
  inSimulate_ = true;
  stepsLeftInCommand_ = nSteps;
  const WallTimer runTimer;
  const std::int64_t firstStep = step_;
  runStartStep_ = step_;
  runEndStep_ = step_ + nSteps;
  runStartWall_ = wall_.seconds();
  lastLogWall_ = runStartWall_;
  lastLogStep_ = step_;
  if (nextLogTime_ <= time_) writeThermo(true);
  const double halfDt = 0.5 * dt_;
  const std::vector<FieldId> forward = store_.registry().withFlag(kForward);
  for (std::int64_t k = 0; k < nSteps; ++k) {
    stepsLeftInCommand_ = nSteps - k - 1;
    const int n = store_.nOwned();
    Vec3* x = store_.x();
    Vec3* v = store_.v();
    Vec3* w = store_.omega();
    const Vec3* f = store_.force();
    const Vec3* t = store_.torque();
    const double* m = store_.mass();
    const double* r = store_.radius();
    const std::int64_t* fixed = store_.fixedFlag();
    const Vec3* xref = store_.col<Vec3>(fXRef_);
    double maxDisp2 = 0;
    int bad = -1;
    for (int i = 0; i < n; ++i) {
      if (fixed[i]) continue;
      v[i] += (halfDt / m[i]) * f[i];
      x[i] += dt_ * v[i];
      w[i] += (halfDt / (0.4 * m[i] * r[i] * r[i])) * t[i];
      const double d2 = (x[i] - xref[i]).squaredNorm();
      if (!(d2 <= 1e300)) bad = i;
      maxDisp2 = std::max(maxDisp2, d2);
    }
    // The overlap of the last force evaluation rides on this reduction (no extra collective);
    // so does solidification's radius growth, which eats into the skin like displacement.
    double local[5] = {maxDisp2, bad >= 0 ? 1.0 : 0.0, interruptRequested() ? 1.0 : 0.0, contacts_->stats().maxOverlapRatio,
                       kThermal && heat_ ? heat_->maxGrowth() : 0.0},
           global[5];
    MPI_Allreduce(local, global, 5, MPI_DOUBLE, MPI_MAX, mpi_);
    checkOverlap(global[3], step_);
    radiusGrowth_ += global[4];
    ++step_;
    time_ += dt_;
    if (global[1] > 0) {
      std::string msg;
      if (bad >= 0) {
        std::ostringstream s;
        s << "particle " << store_.id()[bad] << " at (" << x[bad].transpose() << ") has a non-finite position or velocity at step "
          << step_ << ": the run became unstable; reduce simulation_timestep or soften youngsModulus";
        msg = s.str();
      }
      failEverywhere(bad >= 0, msg);
    }
    if (std::sqrt(global[0]) > skinUsed_) {
      // A particle outran the skin within one rebuild interval: contacts may have been missed.
      int who = -1;
      for (int i = 0; i < n; ++i)
        if ((x[i] - xref[i]).squaredNorm() > skinUsed_ * skinUsed_) who = i;
      std::string msg;
      if (who >= 0) {
        std::ostringstream s;
        s << "particle " << store_.id()[who] << " at (" << x[who].transpose() << ") moved "
          << (x[who] - xref[who]).norm() << " m in one step at step " << step_
          << ", more than the neighbor skin (" << skinUsed_ << " m); reduce simulation_timestep or enlarge neighbor_skin";
        msg = s.str();
      }
      if (listValid_) failEverywhere(who >= 0, msg);
    }
    if (std::sqrt(global[0]) + radiusGrowth_ > 0.5 * skinUsed_) rebuild(true);
    else comm_->updateGhosts(store_, forward);
    computeForces();
    if constexpr (kThermal) if (heat_) {
      const int subBefore = heat_->subSteps();
      heat_->step(store_, *comm_, list_, *contacts_, *materials_, dt_);
      const int hot = heat_->badParticle();
      std::string msg;
      if (hot >= 0) {
        std::ostringstream os;
        os << "particle " << store_.id()[hot] << " at (" << store_.x()[hot].transpose() << ") reached temperature "
           << store_.col<double>(heat_->temperatureField())[hot] << " K at step " << step_ << " (plausible range 0 - "
           << heat_->plausibleMaximum() << " K): the heat update became unstable or a heat source is far too strong";
        msg = os.str();
      }
      failEverywhere(hot >= 0, msg);
      if (heat_->subSteps() != subBefore && heat_->subSteps() > 1)
        log_.info("step " + std::to_string(step_) + ": heat transfer sub-cycles " + std::to_string(heat_->subSteps()) +
                  " times per step (thermal limit " + fmt(heat_->stabilityLimit()) + " s)");
    }
    {
      const int n2 = store_.nOwned();
      Vec3* v2 = store_.v();
      Vec3* w2 = store_.omega();
      const Vec3* f2 = store_.force();
      const Vec3* t2 = store_.torque();
      const double* m2 = store_.mass();
      const double* r2 = store_.radius();
      const std::int64_t* fx2 = store_.fixedFlag();
      for (int i = 0; i < n2; ++i) {
        if (fx2[i]) continue;
        v2[i] += (halfDt / m2[i]) * f2[i];
        w2[i] += (halfDt / (0.4 * m2[i] * r2[i] * r2[i])) * t2[i];
      }
    }
    if (heat_ && heat_->melting()) removeMelted();
    if (balance_ && balance_->every > 0 && step_ % balance_->every == 0) balanceLoad();
    periodicOutputs();
    if (time_ + 1e-12 * dt_ >= nextLogTime_ || k + 1 == nSteps) writeThermo(k + 1 == nSteps);
    if (opts_.onStep) opts_.onStep(*this);
    if (global[2] > 0) {
      // A signal arrived (on some rank) during this step: keep the state, then stop.
      const std::string path = outPath("interrupted_" + std::to_string(step_) + ".h5");
      writeRestart(path);
      inSimulate_ = false;
      throw RuntimeFailure("interrupted by a signal at step " + std::to_string(step_) + "; checkpoint written to " + path +
                           "; continue with: meltdem resume " + path);
    }
  }
  inSimulate_ = false;
  {
    // The last force evaluation of the run has not been checked yet.
    const double ov = contacts_->stats().maxOverlapRatio;
    double gov = 0;
    MPI_Allreduce(&ov, &gov, 1, MPI_DOUBLE, MPI_MAX, mpi_);
    checkOverlap(gov, step_);
  }
  RunRecord rec;
  rec.steps = step_ - firstStep;
  rec.wallSeconds = runTimer.seconds();
  // Touching pairs seen from owned particles, both ends counted (LIGGGHTS's contact/atom).
  double local[2] = {static_cast<double>(store_.nOwned()), contacts_ ? static_cast<double>(contacts_->stats().contacts) : 0.0}, all[2];
  MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_SUM, mpi_);
  const double np = all[0];
  rec.particleStepsPerSecond = rec.wallSeconds > 0 ? np * static_cast<double>(rec.steps) / rec.wallSeconds : 0;
  rec.contactsPerParticle = np > 0 ? all[1] / np : 0;
  summary_.runs.push_back(rec);
  if (log_.rank0() && !opts_.quiet && opts_.progressLine) std::printf("\n");
}

std::vector<std::pair<std::string, double>> Simulation::thermoValues(const LiveSample& ls) const {
  const HeatBooks& hb = ls.books;
  const double wall = wall_.seconds();
  const double sps = wall > lastLogWall_ ? static_cast<double>(step_ - lastLogStep_) / (wall - lastLogWall_) : 0;
  std::vector<std::pair<std::string, double>> out;
  for (const auto& col : statusColumns_) {
    double val = 0;
    if (col == "time") val = time_;
    else if (col == "step") val = static_cast<double>(step_);
    else if (col == "particles") val = ls.particles;
    else if (col == "ke") val = ls.mech.kinetic + ls.mech.rotational;
    else if (col == "max_overlap_ratio") val = ls.maxOverlapRatio;
    else if (col == "mech_energy") val = ls.mech.mechanical();
    else if (col == "mech_energy_drift") val = ls.drift.mechEnergy;
    else if (col == "momentum_drift") val = ls.drift.momentum;
    else if (col == "dt_rayleigh_fraction") val = ls.dtRayleigh;
    else if (col == "dt_hertz_fraction") val = ls.dtHertz;
    else if (col == "dt_thermal_fraction") val = ls.dtThermal;
    else if (col == "wall_s") val = wall;
    else if (col == "steps_per_s") val = sps;
    else if (heat_ && col == "id_" + heat_->id() + ".thermal_energy") val = hb.thermalEnergy;
    else if (heat_ && col == "id_" + heat_->id() + ".mean_temperature") val = hb.meanT;
    else if (heat_ && col == "id_" + heat_->id() + ".min_temperature") val = hb.minT;
    else if (heat_ && col == "id_" + heat_->id() + ".max_temperature") val = hb.maxT;
    else if (heat_ && col == "id_" + heat_->id() + ".heat_in") val = hb.heatIn;
    else if (heat_ && col == "id_" + heat_->id() + ".energy_error") val = hb.energyError();
    else if (heat_ && col == "id_" + heat_->id() + ".molten_mass") val = hb.moltenMass;
    else if (heat_ && col == "id_" + heat_->id() + ".removed_mass") val = hb.removedMass;
    else if (heat_ && col == "id_" + heat_->id() + ".liquid_mass") val = hb.liquidMass;
    else if (heat_ && col == "id_" + heat_->id() + ".solidified_mass") val = hb.solidifiedMass;
    else if (heat_ && col == "id_" + heat_->id() + ".mass_error") val = hb.massError();
    out.emplace_back(col, val);
  }
  return out;
}

void Simulation::writeThermo(bool force) {
  if (!force && time_ + 1e-12 * dt_ < nextLogTime_) return;
  const auto vals = thermoValues(liveSample());
  nextLogTime_ = advanceSchedule(nextLogTime_, logInterval_, time_ + 1e-12 * dt_);
  if (rank_ == 0) {
    if (thermoCsv_) {
      std::string line;
      char b[64];
      for (const auto& [name, v] : vals) {
        if (name == "step" || name == "particles") std::snprintf(b, sizeof b, "%lld", static_cast<long long>(v));
        else std::snprintf(b, sizeof b, "%.17g", v);
        line += (line.empty() ? "" : ",") + std::string(b);
      }
      *thermoCsv_ << line << "\n";
      thermoCsv_->flush();
    }
    if (!opts_.quiet) {
      const double done = runEndStep_ > runStartStep_ ? static_cast<double>(step_ - runStartStep_) / static_cast<double>(runEndStep_ - runStartStep_) : 1;
      const double elapsed = wall_.seconds() - runStartWall_;
      const double eta = done > 0 ? elapsed * (1 - done) / done : 0;
      std::string line;
      for (const auto& [name, v] : vals) line += name + " " + fmt(v, 6) + "  ";
      char head[64];
      std::snprintf(head, sizeof head, "[%5.1f%%] ", 100 * done);
      const std::string tail = "ETA " + fmt(eta, 3) + " s";
      if (opts_.progressLine) std::printf("\r%s%s%s   ", head, line.c_str(), tail.c_str());
      else std::printf("%s%s%s\n", head, line.c_str(), tail.c_str());
      std::fflush(stdout);
    }
  }
  lastLogStep_ = step_;
  lastLogWall_ = wall_.seconds();
}

}  // namespace meltdem
