#include "thermal/heat_module.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "config/thermo_columns.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "parallel/fail_everywhere.hpp"
#include "thermal/convection.hpp"
#include "thermal/radiation_interval.hpp"
#include "thermal/uniform_model.hpp"

namespace meltdem::thermal {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxSubSteps = 100000;

// Explicit sub-steps of dt at half the thermal limit, as a double (it may exceed any int; a
// NaN limit gives NaN, which no bound accepts).
double subStepsNeeded(double dt, double limit) {
  const double safe = 0.5 * limit;
  return safe < dt ? std::ceil(dt / safe) : (std::isnan(safe) ? safe : 1.0);
}

// A material property the module needs but the deck did not give: one diagnostic at the
// module's command, pointing at the material's line.
void requireProperty(std::vector<Diagnostic>& missing, const SourceLoc& at, const cmd::MaterialProperties& m,
                     const std::optional<double>& value, const std::string& keyword, const std::string& unit) {
  if (value) return;
  missing.push_back({at, "material '" + m.name + "' has no " + keyword + ", which heat transfer needs",
                     "add " + keyword + " " + unit + " to material_properties " + m.name + " at " + m.loc.str()});
}

const std::vector<cmd::MaterialProperties>& checked(const cmd::EnableHeatTransfer& cfg,
                                                     const std::vector<cmd::MaterialProperties>& materials) {
  std::vector<Diagnostic> missing;
  for (const auto& m : materials) {
    requireProperty(missing, cfg.loc, m, m.thermalConductivity, "thermalConductivity", "K (W/(m K))");
    requireProperty(missing, cfg.loc, m, m.thermalCapacity, "thermalCapacity", "C (J/(kg K))");
    if (cfg.areaCorrection && !m.youngsModulusOriginal)
      missing.push_back({cfg.loc, "material '" + m.name + "' has no youngsModulusOriginal, which area_correction yes needs",
                         "add youngsModulusOriginal E (the real modulus, Pa) to material_properties " + m.name + " at " + m.loc.str()});
  }
  if (!missing.empty()) throw InputError(missing);
  return materials;
}
}  // namespace

HeatModule::HeatModule(const cmd::EnableHeatTransfer& cfg, const std::vector<cmd::MaterialProperties>& materials,
                       ParticleStore& store, const ContactModule& contacts)
    : cfg_(cfg), contacts_(contacts), network_(cfg, checked(cfg, materials)) {
  for (const auto& m : materials) {
    c_.push_back(m.thermalCapacity.value_or(0));
    rho_.push_back(m.density);
  }
  constexpr std::uint32_t kState = kMigrate | kCheckpoint;
  // Contacts on other ranks read the (surface) temperature: it is forwarded to ghosts.
  fT_ = store.addField({"temperature", FieldType::Double, 1, kState | kForward | kBorder});
  fSource_ = store.addField({"heat_source", FieldType::Double, 1, kState});
  if (shell()) fShell_ = store.addField({"shell_temperature", FieldType::Double, cfg_.numberOfShells, kState});
  if (shell()) work_.resize(static_cast<std::size_t>(3 * cfg_.numberOfShells + 2));
  for (int i = 0; i < store.nOwned(); ++i) particleAdded(store, i);
}

double HeatModule::capacity(const ParticleStore& s, int i) const {
  return s.mass()[i] * c_[static_cast<std::size_t>(s.material()[i])];
}

ShellParams HeatModule::shellParams(const ParticleStore& s, int i) const {
  const auto m = static_cast<std::size_t>(s.material()[i]);
  // The shell grid lives on the initial radius, enlarged only when solidification grows the
  // particle beyond it (the phase change keeps both).
  // A melting particle's solid ends at its radius, inside the outer active cell.
  const double R0 = phase_ ? phase_->gridRadius(s, i) : s.radius()[i];
  ShellParams p{cfg_.numberOfShells, R0, network_.conductivity(m), rho_[m], c_[m], phase_ ? s.radius()[i] : 0.0};
  // The sub-cell surface layer for the implicit solver (its cut cells are implicit too; the
  // explicit step keeps the half cell its stability limit is computed with).
  p.surfaceLayer = cfg_.shellSolver == cmd::ShellSolver::Implicit;
  return p;
}

int HeatModule::activeCells(const ParticleStore& s, int i) const {
  return phase_ ? phase_->activeCells(s, i, cfg_.numberOfShells) : cfg_.numberOfShells;
}

double HeatModule::outerCapacity(const ParticleStore& s, int i) const {
  if (!shell()) return capacity(s, i);
  const ShellParams p = shellParams(s, i);
  return p.rho * p.c * shellCellVolume(p, p.n - 1);
}

double HeatModule::particleEnergy(const ParticleStore& s, int i) const {
  if (!shell()) return capacity(s, i) * s.col<double>(fT_)[i];
  const ShellParams p = shellParams(s, i);
  return shellThermalEnergy(p, s.col<double>(fShell_) + static_cast<std::size_t>(i) * p.n, activeCells(s, i));
}

void HeatModule::particleAdded(ParticleStore& s, int i) {
  s.col<double>(fT_)[i] = cfg_.initialParticleTemperature;
  if (phase_) phase_->initParticle(s, i);
  if (shell())
    std::fill_n(s.col<double>(fShell_) + static_cast<std::size_t>(i) * cfg_.numberOfShells, cfg_.numberOfShells,
                cfg_.initialParticleTemperature);
  books_.reference += particleEnergy(s, i);
}

void HeatModule::setTemperature(ParticleStore& s, int i, double T) {
  const double before = particleEnergy(s, i);
  s.col<double>(fT_)[i] = T;
  if (shell()) std::fill_n(s.col<double>(fShell_) + static_cast<std::size_t>(i) * cfg_.numberOfShells, cfg_.numberOfShells, T);
  books_.reference += particleEnergy(s, i) - before;
}

void HeatModule::setHeatSource(ParticleStore& s, int i, double watts) { s.col<double>(fSource_)[i] = watts; }

void HeatModule::flushRadiationBooks(ParticleStore& s) {
  double* booked = s.col<double>(fRadBooked_);
  for (int i = 0; i < s.nOwned(); ++i) {
    double* b = booked + 3 * static_cast<std::size_t>(i);
    books_.radiated += b[0];
    books_.radiatedEnv += b[1];
    books_.radiatedPairs += b[2];
    b[0] = b[1] = b[2] = 0;
  }
}

void HeatModule::particleLeaving(const ParticleStore& s, int i) {
  // A particle that leaves through a fixed boundary takes its heat and mass out of the run,
  // and leaves its pending radiation books behind.
  books_.reference -= particleEnergy(s, i);
  if (radiation_) {
    const double* b = s.col<double>(fRadBooked_) + 3 * static_cast<std::size_t>(i);
    books_.radiated += b[0];
    books_.radiatedEnv += b[1];
    books_.radiatedPairs += b[2];
  }
  if (phase_) phase_->bookLeaving(s, i);
  gone_ = true;
}

namespace {
// h of a surface in one medium, liquid or gas: the deck's constant, or Ranz-Marshall from
// the medium's properties and the particle's slip through it.
double mediumHtc(cmd::HeatTransferCoefficientModel model, double constant, double k, double mu, double rho, double c,
                 const Vec3& flow, const Vec3& v, double d) {
  if (model == cmd::HeatTransferCoefficientModel::Constant) return constant;
  return htcRanzMarshall(k, mu, rho, c, (flow - v).norm(), d);
}
}  // namespace

ConvectionShares HeatModule::convectionAt(const ParticleStore& s, int i) const {
  ConvectionShares c;
  if (!fluid_) return c;
  const double r = s.radius()[i], area = 4 * M_PI * r * r;
  const double wet = surroundings_ ? surroundings_->wettedFraction(s, i) : 1.0;
  c.tLiquid = surroundings_ ? surroundings_->temperatureAt(i) : 0.0;
  if (wet > 0) {
    const auto& f = *fluid_;
    c.hALiquid = mediumHtc(f.htcModel, f.heatTransferCoefficient, f.fluidConductivity, f.fluidViscosity, f.fluidDensity,
                           f.fluidHeatCapacity, f.fluidVelocity, s.v()[i], 2 * r) * (area * wet);
  }
  if (const auto& g = fluid_->gas; g && wet < 1) {
    c.tGas = g->temperature;
    c.hAGas = mediumHtc(g->htcModel, g->heatTransferCoefficient, g->conductivity, g->viscosity, g->density,
                        g->heatCapacity, g->velocity, s.v()[i], 2 * r) * (area * (1.0 - wet));
  }
  return c;
}

double HeatModule::convectionHA(const ParticleStore& s, int i) const { return combinedHA(convectionAt(s, i)); }

void HeatModule::bookConvection(int i, double joules, const ConvectionShares& c, double dt) {
  // The gas is held at its temperature: what it gives is heat in, like a wall's.
  const double gas = gasShare(c, joules, dt);
  const double liquid = c.hALiquid > 0 ? joules - gas : 0.0;
  books_.gasHeat += gas;
  books_.heatIn += gas;
  books_.convected += liquid;
  if (surroundings_) surroundings_->bookConvection(i, liquid);
  else books_.heatIn += liquid;
}

void HeatModule::prepareRun(StepContext& ctx) {
  dt_ = ctx.dt;
  checkExplicitShells(ctx.store, ctx.comm.mpi(), ctx.dt);
  if (radiation_) {
    checkRadiatingSurfaces();
    checkRadiationStep(ctx.store, ctx.comm.mpi(), ctx.dt);
  }
}

void HeatModule::checkRadiatingSurfaces() const {
  // Each particle keeps one far-field share per surface its rays can end on, in a particle
  // field of fixed width: a scene with more is refused before step 1 (also by check).
  std::string names;
  std::size_t n = 0;
  for (const auto& w : contacts_.forces().walls())
    if (radiation_->seesWall(*w)) names += (n++ ? ", " : "") + w->name();
  if (surroundings_ && surroundings_->radiatingSurface()) names += (n++ ? ", " : "") + std::string("the liquid's surface");
  const std::size_t most = RadiationNetwork::kFarSlots - 1;
  if (n <= most) return;
  throw InputError(cfg_.loc,
                   "radiation sees " + std::to_string(n) + " surfaces (" + names + "), more than the " + std::to_string(most) +
                       " a far field can hold",
                   "join some walls into one mesh (a mesh is one surface however many triangles it has), or drop the "
                   "temperature of walls that need not radiate" +
                       std::string(radiation_->settings().refractoryWalls ? ", or set refractory_walls no" : ""));
}

void HeatModule::checkRadiationStep(const ParticleStore& s, MPI_Comm comm, double dt) {
  // The stiffest radiative exchange the run can meet: a particle whose whole view is at the
  // hottest temperature in the scene, 4 sigma eps A T^3 against its (outer) capacity. The
  // sub-cycling follows the actual limit step by step; a step beyond the sub-step cap is
  // refused here, before step 1.
  double tmax = radiation_->settings().surroundings, limit = kInf;
  const double* T = s.col<double>(fT_);
  for (int i = 0; i < s.nOwned(); ++i) tmax = std::max(tmax, T[i]);
  for (const auto& w : contacts_.forces().walls())
    if (w->temperature()) tmax = std::max(tmax, *w->temperature());
  double gT = 0;
  MPI_Allreduce(&tmax, &gT, 1, MPI_DOUBLE, MPI_MAX, comm);
  for (int i = 0; i < s.nOwned(); ++i) {
    const double r = s.radius()[i];
    const double eps = radiation_->settings().emissivity[static_cast<std::size_t>(s.material()[i])];
    const double g = 4 * kStefanBoltzmann * eps * 4 * M_PI * r * r * gT * gT * gT;
    if (g > 0) limit = std::min(limit, outerCapacity(s, i) / g);
  }
  double g = kInf;
  MPI_Allreduce(&limit, &g, 1, MPI_DOUBLE, MPI_MIN, comm);
  if (g < kInf && dt > kMaxSubSteps * 0.5 * g)
    throw InputError(cfg_.loc,
                     "radiation at " + fmtG(gT) + " K is stable only for heat sub-steps below " + fmtG(0.5 * g) +
                         " s, so the time step " + fmtG(dt) + " s would need more than " + std::to_string(kMaxSubSteps) +
                         " sub-steps",
                     "reduce simulation_timestep below " + fmtG(kMaxSubSteps * 0.5 * g) +
                         " s, use fewer shells (the outer cell holds the radiated heat), or lower the emissivity");
  // The interval: the deck's, refused when holding would be unstable at that temperature;
  // else chosen once, at the first run (a resumed run keeps the saved one), from g = the
  // shortest radiative time scale.
  if (cfg_.radiationInterval) {
    radInterval_ = *cfg_.radiationInterval;
    if (g < kInf && !radiationIntervalStable(radInterval_, dt, g))
      throw InputError(cfg_.radiationIntervalLoc,
                       "radiation_interval " + std::to_string(radInterval_) + " holds the radiative rates for " +
                           fmtG(radInterval_ * dt) + " s, more than half the radiative time scale " + fmtG(g) +
                           " s at " + fmtG(gT) + " K, where holding them is unstable",
                       "use radiation_interval " + std::to_string(std::max(1, static_cast<int>(0.5 * g / dt))) +
                           " or less, or leave it out (the default follows the time scale)");
  } else if (!intervalChosen_) {
    radInterval_ = g < kInf ? defaultRadiationInterval(dt, g) : 1;
  }
  intervalChosen_ = true;
}

void HeatModule::initialForces(StepContext& ctx) {
  updateConductances(ctx.store, ctx.comm, ctx.list, ctx.step, ctx.time, ctx.dt, true);
  const double lim = lastLimit_, dt = ctx.dt;
  // The count is a double until it is known to fit: ceil(dt / (lim/2)) of a conductivity of
  // 1e17 W/(m K) is beyond any int. lastLimit_ is global, so every rank refuses together.
  if (subStepsNeeded(dt, lim) > kMaxSubSteps)
    throw InputError(cfg_.loc,
                     "heat conduction between the particles now in contact is stable only for heat sub-steps below " +
                         fmtG(0.5 * lim) + " s, so the time step " + fmtG(dt) + " s would need " +
                         fmtG(subStepsNeeded(dt, lim), 12) + " sub-steps, more than the limit of " +
                         std::to_string(kMaxSubSteps),
                     "lower thermalConductivity (or raise thermalCapacity) of the materials, or reduce simulation_timestep below " +
                         fmtG(kMaxSubSteps * 0.5 * lim) + " s");
  if (lim < 1e300)
    ctx.log.info("thermal time-step limit " + fmtG(lim) + " s (min C / sum H over the contacts now" +
                 std::string(radiation_ ? " and radiation" : "") + "): the time step is " +
                 fmtG(dt / lim, 3) + " of it" +
                 (dt > 0.5 * lim ? "; heat transfer sub-cycles " +
                                       fmtG(subStepsNeeded(dt, lim), 12) + " times per step"
                                 : ""));
  else
    ctx.log.info("thermal time-step limit: none yet (no conducting contacts)");
  if (radiation_ && radInterval_ > 1)
    ctx.log.info("radiation: rates held over " + std::to_string(radInterval_) + " steps (radiation_interval)");
  if (radiation_ && !holding_) {
    // Inside a bed the neighbours should fill the view; a large share left to walls and
    // the surroundings there means the cutoff is too short (max_relative_radius).
    const ParticleStore& s = ctx.store;
    double local[4] = {0, 0, 0, static_cast<double>(s.nOwned())}, g[4];
    double mx = 0, gmx = 0;
    for (int i = 0; i < s.nOwned(); ++i) {
      const ViewShares v = radiation_->viewShares(i);
      local[0] += v.particles;
      local[1] += v.walls;
      local[2] += v.surroundings;
      mx = std::max(mx, v.surroundings);
    }
    MPI_Allreduce(local, g, 4, MPI_DOUBLE, MPI_SUM, ctx.comm.mpi());
    MPI_Allreduce(&mx, &gmx, 1, MPI_DOUBLE, MPI_MAX, ctx.comm.mpi());
    if (g[3] > 0)
      ctx.log.info("radiation: on average the particles' view is " + fmtG(g[0] / g[3], 3) + " neighbours, " +
                   fmtG(g[1] / g[3], 3) + " walls (absorbed there), " + fmtG(g[2] / g[3], 3) +
                   " surroundings (up to " + fmtG(gmx, 3) + "), " + fmtG(std::max(0.0, 1 - (g[0] + g[1] + g[2]) / g[3]), 3) +
                   " returned (reflected back or stopped by the particles beyond the neighbours); particles inside a bed should see almost no surroundings: if they do, raise max_relative_radius");
  }
}

void HeatModule::afterContacts(StepContext& ctx) {
  const int subBefore = lastSubSteps_;
  updateConductances(ctx.store, ctx.comm, ctx.list, ctx.step, ctx.time, ctx.dt, false);
  integrate(ctx.store, ctx.comm, ctx.dt);
  if (radiation_ && ctx.step % kFlushSteps == 0) flushRadiationBooks(ctx.store);
  const ParticleStore& s = ctx.store;
  std::string msg;
  if (bad_ >= 0) {
    std::ostringstream os;
    os << "particle " << s.id()[bad_] << " at (" << s.x()[bad_].transpose() << ") reached temperature "
       << s.col<double>(fT_)[bad_] << " K at step " << ctx.step << " (plausible range 0 - " << plausibleMaximum()
       << " K): the heat update became unstable or a heat source is far too strong";
    msg = os.str();
  }
  failEverywhere(ctx.comm.mpi(), bad_ >= 0, msg);
  if (lastSubSteps_ != subBefore && lastSubSteps_ > 1)
    ctx.log.info("step " + std::to_string(ctx.step) + ": heat transfer sub-cycles " + std::to_string(lastSubSteps_) +
                 " times per step (thermal limit " + fmtG(lastLimit_) + " s)");
}

void HeatModule::updateConductances(ParticleStore& s, Comm& comm, const NeighborList& list, std::int64_t step,
                                    double time, double dt, bool runStart) {
  network_.build(s, contacts_.forces());
  bool evaluate = radiation_ && (runStart ? !holding_ : evaluatesRadiation(step, radInterval_, holding_));
  // A held step asks, in the reduction of its limits, whether a particle went since the
  // rates were held (it left the box or melted away): its partners' held share of their
  // exchange would be unbalanced, so the rates are evaluated again in this step.
  const bool askGone = radiation_ && holding_ && !runStart && !evaluate;
  double local[4] = {}, global[4] = {};
  if (!evaluate) {
    localLimits(s, nullptr, local);
    local[3] = askGone && gone_ ? 0.0 : 1.0;  // any rank's 0 wins the minimum
    MPI_Allreduce(local, global, 4, MPI_DOUBLE, MPI_MIN, comm.mpi());
    if (askGone && global[3] == 0.0) {
      holding_ = false;
      evaluate = true;
    }
  }
  if (evaluate) {
    evaluateRadiation(s, comm, list, time);
    localLimits(s, radG_.data(), local);
    MPI_Allreduce(local, global, 3, MPI_DOUBLE, MPI_MIN, comm.mpi());
  }
  lastLimit_ = global[0];
  if (evaluate && !runStart) {
    // Held over the interval while that is stable; else evaluated every (sub-)step.
    holding_ = radInterval_ > 1 && radiationIntervalStable(radInterval_, dt, global[2]);
    gone_ = false;
    if (holding_) {
      const int n = s.nOwned();
      double* held = s.col<double>(fRadHeld_);
      for (int i = 0; i < n; ++i) {
        held[kHeld * static_cast<std::size_t>(i)] = radQ_[static_cast<std::size_t>(i)];
        held[kHeld * static_cast<std::size_t>(i) + 1] = radLost_[static_cast<std::size_t>(i)];
        held[kHeld * static_cast<std::size_t>(i) + 2] = radEnv_[static_cast<std::size_t>(i)];
      }
    }
  }
  // Held rates are a fixed source of the sub-steps: only conduction limits them.
  if (holding_) lastLimit_ = global[1];
}

void HeatModule::evaluateRadiation(ParticleStore& s, Comm& comm, const NeighborList& list, double time) {
  // Under a liquid's level a surface does not radiate: the liquid around it is opaque.
  const bool immersed = surroundings_ && surroundings_->active();
  if (immersed) {
    dry_.resize(static_cast<std::size_t>(s.size()));
    for (int i = 0; i < s.size(); ++i) dry_[static_cast<std::size_t>(i)] = surroundings_->dryFraction(s, i);
  }
  radiation_->setDryShares(immersed ? dry_.data() : nullptr);
  radiation_->setFreeSurface(surroundings_ ? surroundings_->radiatingSurface() : std::nullopt);
  radiation_->build(s, comm, list, contacts_.forces(), time);
  // The rates of the first heat sub-step come with the conductances (same temperatures).
  const std::size_t nl = static_cast<std::size_t>(s.size());
  radQ_.assign(nl, 0.0);
  radLost_.resize(static_cast<std::size_t>(s.nOwned()));
  radEnv_.resize(static_cast<std::size_t>(s.nOwned()));
  radG_.resize(nl);
  radiation_->heatRates(s, s.col<double>(fT_), radQ_.data(), radLost_.data(), radG_.data(), radEnv_.data());
  radFresh_ = true;
}

void HeatModule::localLimits(const ParticleStore& s, const double* radG, double limit[3]) const {
  // Half of a limit keeps the decay monotone.
  const std::vector<double>& sumH = network_.sumH();
  limit[0] = limit[1] = limit[2] = kInf;
  for (int i = 0; i < s.nOwned(); ++i) {
    const double c = outerCapacity(s, i), hc = sumH[static_cast<std::size_t>(i)];
    const double hr = radG ? radG[static_cast<std::size_t>(i)] : 0.0;
    if (hc + hr > 0) limit[0] = std::min(limit[0], c / (hc + hr));
    if (hc > 0) limit[1] = std::min(limit[1], c / hc);
    if (hr > 0) limit[2] = std::min(limit[2], c / hr);
  }
}

void HeatModule::integrate(ParticleStore& s, Comm& comm, double dt) {
  const int n = s.nOwned();
  const double need = subStepsNeeded(dt, lastLimit_);
  if (!(need <= kMaxSubSteps))
    throw RuntimeFailure("heat transfer would need " + fmtG(need, 3) + " sub-steps per time step (thermal limit " +
                         fmtG(lastLimit_) + " s): reduce simulation_timestep, use the implicit shell solver, or soften the contacts");
  const int nsub = static_cast<int>(need);
  lastSubSteps_ = nsub;
  const double h = dt / nsub;
  const std::vector<FieldId> tField{fT_};
  double* T = s.col<double>(fT_);
  if (surroundings_) surroundings_->beginStep(s);
  for (int sub = 0; sub < nsub; ++sub) {
    if (sub > 0) comm.updateGhosts(s, tField);
    network_.heatRates(s, s.col<double>(fT_), s.col<double>(fSource_));
    const std::vector<double>& qAll = network_.q();
    const std::vector<double>& ext = network_.external();
    T = s.col<double>(fT_);
    if (radiation_ && !holding_ && !radFresh_) {
      radQ_.assign(static_cast<std::size_t>(s.size()), 0.0);
      radLost_.resize(static_cast<std::size_t>(n));
      radEnv_.resize(static_cast<std::size_t>(n));
      radiation_->heatRates(s, T, radQ_.data(), radLost_.data(), nullptr, radEnv_.data());
    }
    radFresh_ = false;
    // Particle i's radiative rates, in, lost and lost to the surroundings, at radIn[k i],
    // radLost[k i] and radEnv[k i]: the held ones straight from the particles' field (the
    // three side by side), else this sub-step's.
    const double* radIn = nullptr;
    const double* radLost = nullptr;
    const double* radEnv = nullptr;
    std::size_t k = 1;
    if (radiation_ && holding_) {
      radIn = s.col<double>(fRadHeld_);
      radLost = radIn + 1;
      radEnv = radIn + 2;
      k = kHeld;
    } else if (radiation_) {
      radIn = radQ_.data();
      radLost = radLost_.data();
      radEnv = radEnv_.data();
    }
    for (int i = 0; i < n; ++i) {
      if (s.mass()[i] <= 0) continue;  // melted away in an earlier sub-step; removed below
      const double q = qAll[static_cast<std::size_t>(i)] + (radIn ? radIn[k * static_cast<std::size_t>(i)] : 0.0);
      const ConvectionShares cs = convectionAt(s, i);
      const double hA = combinedHA(cs);
      const double Tf = combinedTemperature(cs);
      double conv = 0;
      if (!shell()) {
        const UniformStep u = uniformStep(capacity(s, i), T[i], q, hA, Tf, h);
        T[i] = u.T;
        conv = u.convectiveHeat;
        if (phase_) phase_->meltUniform(s, i);
      } else {
        const ShellParams p = shellParams(s, i);
        double* cells = s.col<double>(fShell_) + static_cast<std::size_t>(i) * p.n;
        const int a = activeCells(s, i);
        double* backup = work_.data() + 2 * p.n;
        const double Tm = phase_ ? phase_->meltingSurface(s, i, p, cells, a, q, hA, Tf) : std::nan("");
        double latent = 0;
        bool front = false;
        if (std::isfinite(Tm)) {
          // The surface is at the melting point: held there through the step; what reaches it
          // and is not conducted inward melts. When the interior draws more than arrives, the
          // surface falls below Tm: the step is redone as a heating step.
          std::copy_n(cells, a, backup);
          latent = h * (q + hA * (Tf - Tm)) - shellStepMelting(p, cells, a, Tm, h, work_.data());
          front = latent >= 0 || phase_->freezesAt(s, i);
          if (front) conv = h * hA * (Tf - Tm);
          else std::copy_n(backup, a, cells);
        }
        if (!front) {
          latent = 0;
          // A cut outer cell can be arbitrarily thin: its step is always implicit.
          const bool whole = !(p.Rs > 0 && p.Rs < p.R0);
          if (cfg_.shellSolver == cmd::ShellSolver::Implicit || !whole)
            shellStepImplicit(p, cells, a, q, hA, Tf, h, work_.data(), &conv);
          else shellStepExplicit(p, cells, a, q, hA, Tf, h, work_.data(), &conv);
        }
        if (phase_) phase_->frontMelt(s, i, p, cells, a, latent);
        if (front && s.mass()[i] > 0) T[i] = Tm;
        else if (s.mass()[i] > 0) {
          const ShellParams p2 = shellParams(s, i);
          T[i] = shellSurfaceTemperature(p2, cells, activeCells(s, i), q, hA, Tf);
          if (phase_) T[i] = std::min(T[i], phase_->meltingPoint(s, i));
        }
      }
      books_.heatIn += h * ext[static_cast<std::size_t>(i)];
      books_.wallHeat += h * network_.wallHeat()[static_cast<std::size_t>(i)];
      if (radLost) {
        const std::size_t ki = k * static_cast<std::size_t>(i);
        double* booked = s.col<double>(fRadBooked_) + 3 * static_cast<std::size_t>(i);
        booked[0] += h * radLost[ki];
        booked[1] += h * radEnv[ki];
        // What the other particles gave it, net (radIn is its whole gain: theirs less what it lost).
        booked[2] += h * std::max(0.0, radIn[ki] + radLost[ki]);
      }
      bookConvection(i, conv, cs, h);
    }
  }
  // Remnants below the threshold join the liquid of their cells (before the cells' exchange).
  // A remnant selected ends the held rates, and takes its pending radiation books with it.
  if (phase_ && phase_->selectRemovals(s) > 0) {
    gone_ = true;
    if (radiation_) flushRadiationBooks(s);
  }
  // Solidification from the cells and the exact exchange of this step's cell contributions.
  if (surroundings_) surroundings_->endStep(s, comm);
  if (phase_ && shell() && phase_->solidifies()) phase_->settleFreezing(s);
  T = s.col<double>(fT_);
  // Plausibility: a temperature that is not finite, negative or absurd stops the run. A
  // particle melted away this step is exempt: its heat is booked, and the surface value
  // extrapolated through its last cell means nothing.
  bad_ = -1;
  const double tmax = plausibleMaximum();
  for (int i = 0; i < n && bad_ < 0; ++i)
    if (!(T[i] >= 0 && T[i] <= tmax) && !(std::isfinite(T[i]) && phase_ && phase_->exemptFromPlausibility(s, i))) bad_ = i;
}

void HeatModule::checkExplicitShells(const ParticleStore& s, MPI_Comm comm, double dt) const {
  if (!shell() || cfg_.shellSolver != cmd::ShellSolver::Explicit) return;
  double limit = kInf;
  for (int i = 0; i < s.nOwned(); ++i) {
    const ShellParams p = shellParams(s, i);
    limit = std::min(limit, shellExplicitStabilityLimit(p, convectionHA(s, i), p.n));
  }
  double g = kInf;
  MPI_Allreduce(&limit, &g, 1, MPI_DOUBLE, MPI_MIN, comm);
  if (dt > g) {
    char b[512];
    std::snprintf(b, sizeof b,
                  "shell_solver explicit with %d shells is stable only for time steps below %.3g s, but the time step is %.3g s",
                  cfg_.numberOfShells, g, dt);
    throw InputError(cfg_.loc, b,
                     "use shell_solver implicit (backward Euler, unconditionally stable), fewer shells, or a time step below " +
                         std::to_string(g) + " s");
  }
}

double HeatModule::plausibleMaximum() const {
  return cfg_.maximumParticleTemperature ? 10 * *cfg_.maximumParticleTemperature : 1e5;
}

namespace {

// The global values of exact books: their fixed-point sums over the ranks (one reduction of
// 42-bit limbs, the same bits on any rank count), read as doubles.
std::vector<double> globalValues(MPI_Comm comm, const std::vector<ExactBook>& books) {
  const std::size_t k = books.size();
  std::vector<std::int64_t> local(kLimbs * k + k, 0), global(local.size());
  for (std::size_t j = 0; j < k; ++j) {
    toLimbs(books[j].fixed(), &local[kLimbs * j]);
    local[kLimbs * k + j] = books[j].bad() ? 1 : 0;
  }
  MPI_Allreduce(local.data(), global.data(), static_cast<int>(global.size()), MPI_INT64_T, MPI_SUM, comm);
  std::vector<double> out(k);
  for (std::size_t j = 0; j < k; ++j) {
    ExactBook b(books[j].exponent());
    b.set(fromLimbs(&global[kLimbs * j]), global[kLimbs * k + j] != 0);
    out[j] = b.value();
  }
  return out;
}

// Temperatures summed for the mean: 2^-60 K steps, room for 2^66 K.
constexpr int kTemperatureExponent = -60;

}  // namespace

HeatBooks HeatModule::books(MPI_Comm comm, const ParticleStore& s) const {
  const int n = s.nOwned();
  const double* T = s.col<double>(fT_);
  ExactBook thermal(kEnergyExponent), sumT(kTemperatureExponent), mass(kMassExponent);
  double mn = kInf, mx = -kInf;
  for (int i = 0; i < n; ++i) {
    thermal += particleEnergy(s, i);
    sumT += T[i];
    mass += s.mass()[i];
    mn = std::min(mn, T[i]);
    mx = std::max(mx, T[i]);
  }
  // The radiation books with what the particles hold of them.
  ExactBook radiated = books_.radiated, radiatedEnv = books_.radiatedEnv, radiatedPairs = books_.radiatedPairs;
  if (radiation_) {
    const double* booked = s.col<double>(fRadBooked_);
    for (int i = 0; i < n; ++i) {
      radiated += booked[3 * static_cast<std::size_t>(i)];
      radiatedEnv += booked[3 * static_cast<std::size_t>(i) + 1];
      radiatedPairs += booked[3 * static_cast<std::size_t>(i) + 2];
    }
  }
  const std::vector<double> v = globalValues(
      comm, {thermal, books_.heatIn, books_.reference, sumT, mass, books_.molten, books_.removedMass, books_.massReference,
             books_.liquidEnergy, books_.removedEnergy, radiated, books_.wallHeat, books_.convected, radiatedEnv,
             radiatedPairs, books_.gasHeat});
  const double g[5] = {v[0], v[1], v[2], v[3], v[10]};
  const double meltG[6] = {v[4], v[5], v[6], v[7], v[8], v[9]};
  double gmn = kInf, gmx = -kInf;
  MPI_Allreduce(&mn, &gmn, 1, MPI_DOUBLE, MPI_MIN, comm);
  MPI_Allreduce(&mx, &gmx, 1, MPI_DOUBLE, MPI_MAX, comm);
  int cnt = n, gcnt = 0;
  MPI_Allreduce(&cnt, &gcnt, 1, MPI_INT, MPI_SUM, comm);
  HeatBooks b;
  b.thermalEnergy = g[0];
  b.heatIn = g[1];
  b.reference = g[2];
  b.radiated = g[4];
  b.wallHeat = v[11];
  b.convected = v[12];
  b.radiatedSurroundings = v[13];
  b.radiatedPairs = v[14];
  b.gasHeat = v[15];
  // No particle, no temperature: NaN, written as an empty field in thermo.csv.
  const double none = std::numeric_limits<double>::quiet_NaN();
  b.meanT = gcnt > 0 ? g[3] / gcnt : none;
  b.minT = gcnt > 0 ? gmn : none;
  b.maxT = gcnt > 0 ? gmx : none;
  const bool cells = surroundings_ && surroundings_->active();
  if (phase_) {
    b.particleMass = meltG[0];
    b.moltenMass = meltG[1];
    b.removedMass = meltG[2];
    b.massReference = meltG[3];
    b.liquidEnergy = meltG[4];
    b.removedEnergy = meltG[5];
    b.liquidMass = cells ? surroundings_->liquidMass() : b.moltenMass + b.removedMass;
    b.solidifiedMass = cells ? surroundings_->solidifiedMass() : 0.0;
  }
  if (cells) b.fluidHeat = surroundings_->fluidHeat();
  return b;
}

std::vector<std::string> HeatModule::columns() const {
  std::vector<std::string> out;
  for (const cmd::ThermoColumnInfo& c : cmd::kHeatColumns)
    if (c.needs == cmd::ColumnNeeds::Heat || (c.needs == cmd::ColumnNeeds::Melting && phase_) ||
        (c.needs == cmd::ColumnNeeds::Radiation && radiation_) || (c.needs == cmd::ColumnNeeds::Fluid && fluid_))
      out.push_back("id_" + cfg_.id + "." + c.name);
  return out;
}

void HeatModule::sample(const ParticleStore& s, MPI_Comm comm, ModuleSample& out) const {
  const HeatBooks b = books(comm, s);
  const std::string pre = "id_" + cfg_.id + ".";
  auto put = [&](const char* name, double v) { out.columns.emplace_back(pre + name, v); };
  put("thermal_energy", b.thermalEnergy);
  put("mean_temperature", b.meanT);
  put("min_temperature", b.minT);
  put("max_temperature", b.maxT);
  put("heat_in", b.heatIn);
  put("energy_error", b.energyError());
  if (phase_) {
    put("molten_mass", b.moltenMass);
    put("removed_mass", b.removedMass);
    put("liquid_mass", b.liquidMass);
    put("solidified_mass", b.solidifiedMass);
    put("mass_error", b.massError());
  }
  if (radiation_) {
    put("radiated", b.radiated);
    put("radiated_walls", b.radiated - b.radiatedSurroundings);
    put("radiated_surroundings", b.radiatedSurroundings);
    put("radiated_between_particles", b.radiatedPairs);
  }
  put("wall_heat", b.wallHeat);
  if (fluid_) put("convected", b.convected);
  if (fluid_) put("gas_heat", b.gasHeat);
  const double lim = lastLimit_;
  out.dtFraction = lim > 0 && lim < 1e300 ? dt_ / lim : 0;
  out.columns.emplace_back("dt_thermal_fraction", out.dtFraction);
  out.books = true;
  out.energyError = b.energyError();
  out.massError = phase_ ? b.massError() : 0.0;
}

void HeatModule::save(const ParticleStore& s, MPI_Comm comm, SavedState& st) const {
  const HeatBooks b = books(comm, s);
  // The exact sums too, so a resume on any rank count continues the same bits.
  {
    const std::vector<const ExactBook*> own = exactBooks();
    std::vector<std::int64_t> local(kLimbs * own.size() + own.size(), 0), global(local.size());
    for (std::size_t j = 0; j < own.size(); ++j) {
      toLimbs(own[j]->fixed(), &local[kLimbs * j]);
      local[kLimbs * own.size() + j] = own[j]->bad() ? 1 : 0;
    }
    MPI_Allreduce(local.data(), global.data(), static_cast<int>(global.size()), MPI_INT64_T, MPI_SUM, comm);
    st.ints["books_exact"] = global;
  }
  st.reals["heat_in"] = {b.heatIn};
  st.reals["heat_reference"] = {b.reference};
  if (radiation_) {
    st.reals["radiated"] = {b.radiated};
    // The interval and whether its rates are held (they are, in the particles' field),
    // unless a particle went since they were evaluated.
    const int mine = gone_ ? 1 : 0;
    int any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm);
    st.ints["radiation_interval"] = {radInterval_, holding_ && !any ? 1 : 0};
  }
  if (phase_) {
    st.reals["molten_mass"] = {b.moltenMass};
    st.reals["removed_mass"] = {b.removedMass};
    st.reals["removed_energy"] = {b.removedEnergy};
    st.reals["liquid_energy"] = {b.liquidEnergy};
    st.reals["mass_reference"] = {b.massReference};
  }
}

std::vector<const ExactBook*> HeatModule::exactBooks() const {
  return {&books_.heatIn, &books_.reference, &books_.molten,       &books_.removedMass,
          &books_.removedEnergy, &books_.liquidEnergy, &books_.massReference, &books_.radiated,
          &books_.wallHeat,      &books_.convected,       &books_.radiatedEnv, &books_.radiatedPairs,
          &books_.gasHeat};
}

std::vector<ExactBook*> HeatModule::exactBooks() {
  return {&books_.heatIn, &books_.reference, &books_.molten,       &books_.removedMass,
          &books_.removedEnergy, &books_.liquidEnergy, &books_.massReference, &books_.radiated,
          &books_.wallHeat,      &books_.convected,       &books_.radiatedEnv, &books_.radiatedPairs,
          &books_.gasHeat};
}

void HeatModule::load(const SavedState& st, int rank, const SourceLoc&) {
  if (const auto ri = st.ints.find("radiation_interval"); radiation_ && ri != st.ints.end() && ri->second.size() == 2) {
    radInterval_ = static_cast<int>(std::max<std::int64_t>(1, ri->second[0]));
    holding_ = ri->second[1] != 0;
    intervalChosen_ = true;
  }
  const auto exact = st.ints.find("books_exact");
  const std::vector<ExactBook*> own = exactBooks();
  // A file from before the report books (wall_heat and convected; the radiation's split;
  // gas_heat) holds the first 8, 10 or 12: the others then restart from zero (they are
  // reports, not part of the balance).
  const std::size_t held = exact == st.ints.end() ? 0 : exact->second.size() / (kLimbs + 1);
  if (exact != st.ints.end() && exact->second.size() == (kLimbs + 1) * held &&
      (held == own.size() || held == 12 || held == 10 || held == 8)) {
    // The exact totals go to rank 0, zero elsewhere.
    for (std::size_t j = 0; j < own.size(); ++j) {
      if (rank == 0 && j < held) own[j]->set(fromLimbs(&exact->second[kLimbs * j]), exact->second[kLimbs * held + j] != 0);
      else own[j]->set(0, false);
    }
    return;
  }
  const double own0 = rank == 0 ? 1.0 : 0.0;  // files without the exact sums: the totals go to rank 0
  books_.heatIn = own0 * st.real("heat_in");
  books_.reference = own0 * st.real("heat_reference");
  if (radiation_) books_.radiated = own0 * st.real("radiated", 0.0);
  if (phase_) {
    books_.molten = own0 * st.real("molten_mass");
    books_.removedMass = own0 * st.real("removed_mass");
    books_.removedEnergy = own0 * st.real("removed_energy");
    books_.liquidEnergy = own0 * st.real("liquid_energy");
    books_.massReference = own0 * st.real("mass_reference");
  }
}

}  // namespace meltdem::thermal
