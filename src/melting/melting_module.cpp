#include "melting/melting_module.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.hpp"
#include "melting/phase_change.hpp"
#include "melting/solidification.hpp"

namespace meltdem::melting {

MeltingModule::MeltingModule(const cmd::EnableParticleMelting& cfg, const std::vector<cmd::MaterialProperties>& materials,
                             ParticleStore& s, thermal::HeatModule& heat)
    : cfg_(cfg), heat_(heat) {
  // A material melts when it has both latentHeat and Tmelt; one with neither does not melt
  // (a wall, steel balls among ice); one with only one of them is a mistake.
  std::vector<Diagnostic> wrong;
  for (const auto& m : materials) {
    if (m.latentHeat.has_value() != m.Tmelt.has_value()) {
      const std::string has = m.latentHeat ? "latentHeat" : "Tmelt", lacks = m.latentHeat ? "Tmelt T (K)" : "latentHeat L (J/kg)";
      wrong.push_back({cfg.loc, "material '" + m.name + "' has " + has + " but no " + (m.latentHeat ? "Tmelt" : "latentHeat") +
                                    ": a material melts with both or not at all",
                       "add " + lacks + " to material_properties " + m.name + " at " + m.loc.str() + ", or remove " + has});
    }
    melts_.push_back(m.latentHeat && m.Tmelt ? 1 : 0);
    L_.push_back(m.latentHeat.value_or(1));
    Tmelt_.push_back(m.Tmelt.value_or(std::numeric_limits<double>::infinity()));
    if (melts_.back() && firstMelting_ < 0) firstMelting_ = static_cast<int>(melts_.size()) - 1;
  }
  if (wrong.empty() && firstMelting_ < 0)
    wrong.push_back({cfg.loc, "enable_particle_melting, but no material has latentHeat and Tmelt",
                     "add latentHeat L (J/kg) and Tmelt T (K) to the material_properties of the material that melts"});
  if (!wrong.empty()) throw InputError(wrong);
  fR0_ = s.addField({"initial_radius", FieldType::Double, 1, kMigrate | kCheckpoint});
  // Radii and masses change every step: contacts on other ranks must see them
  // (forwardFields()).
  fRadius_ = s.fieldRadius();
  fMass_ = s.fieldMass();
  // Solidification may grow a shell particle past its initial radius: its grid follows.
  if (heat.shell() && cfg.enableLiquidSolidification)
    fRg_ = s.addField({"shell_grid_radius", FieldType::Double, 1, kMigrate | kCheckpoint});
  thermal::LocalBooks& b = heat.localBooks();
  for (int i = 0; i < s.nOwned(); ++i) {
    s.col<double>(fR0_)[i] = s.radius()[i];
    if (fRg_ >= 0) s.col<double>(fRg_)[i] = s.radius()[i];
    b.massReference += s.mass()[i];
  }
}

double MeltingModule::deletionRadius() const {
  if (cfg_.minimumRadius) return *cfg_.minimumRadius;
  return std::cbrt(3.0 * cfg_.minimumVolume.value_or(0.0) / (4.0 * M_PI));
}

bool MeltingModule::belowMinimum(double r) const {
  if (cfg_.minimumRadius) return r < *cfg_.minimumRadius;
  return 4.0 / 3.0 * M_PI * r * r * r < cfg_.minimumVolume.value_or(0.0);
}

void MeltingModule::prepareRun(StepContext& ctx) {
  const ParticleStore& s = ctx.store;
  int small = 0;
  // Remnants (melted below it) continue; a particle that starts below it is a mistake.
  for (int i = 0; i < s.nOwned(); ++i)
    small += melts(s, i) && belowMinimum(s.radius()[i]) && s.radius()[i] == s.col<double>(fR0_)[i] ? 1 : 0;
  int g = 0;
  MPI_Allreduce(&small, &g, 1, MPI_INT, MPI_SUM, ctx.comm.mpi());
  if (g > 0)
    throw InputError(cfg_.loc, std::to_string(g) + " particle(s) are already below the deletion threshold (" +
                                   std::string(cfg_.minimumRadius ? "minimum_radius" : "minimum_volume") + ") before melting",
                     "lower the threshold below the smallest particle's size");
  if (cfg_.enableLiquidSolidification && !surroundings_)
    throw InputError(cfg_.loc, "enable_liquid_solidification yes needs an enable_cfd_coupling command",
                     "the liquid that solidifies comes from the builtin fluid's cells");
}

double MeltingModule::gridRadius(const ParticleStore& s, int i) const {
  if (fRg_ >= 0) return s.col<double>(fRg_)[i];
  return s.col<double>(fR0_)[i];
}

int MeltingModule::activeCells(const ParticleStore& s, int i, int shells) const {
  return melting::activeCells(s.radius()[i], gridRadius(s, i), shells);
}

void MeltingModule::initParticle(ParticleStore& s, int i) {
  s.col<double>(fR0_)[i] = s.radius()[i];
  if (fRg_ >= 0) s.col<double>(fRg_)[i] = s.radius()[i];
  heat_.localBooks().massReference += s.mass()[i];
}

void MeltingModule::bookLeaving(const ParticleStore& s, int i) { heat_.localBooks().massReference -= s.mass()[i]; }

void MeltingModule::meltUniform(ParticleStore& s, int i) {
  if (!melts(s, i)) return;
  const auto mat = static_cast<std::size_t>(s.material()[i]);
  double* T = s.col<double>(heat_.temperatureField());
  const melting::UniformMelt u =
      melting::uniformMelt(s.mass()[i], heat_.specificHeat(static_cast<int>(mat)), L_[mat], Tmelt_[mat], T[i]);
  if (u.melted <= 0) return;
  T[i] = u.T;
  s.mass()[i] -= u.melted;
  s.radius()[i] = melting::radiusFromMass(s.mass()[i], heat_.density(static_cast<int>(mat)));
  thermal::LocalBooks& b = heat_.localBooks();
  b.molten += u.melted;
  liquidIn(i, u.melted);
  b.liquidEnergy += u.liquidHeat;
}

double MeltingModule::meltingSurface(const ParticleStore& s, int i, const thermal::ShellParams& p, const double* cells,
                                     int a, double q, double hA, double Tf) const {
  const double Tm = Tmelt_[static_cast<std::size_t>(s.material()[i])];
  if (thermal::shellSurfaceTemperature(p, cells, a, q, hA, Tf) >= Tm) return Tm;
  // A cold particle in its hotter melt: the liquid freezes on it, so its surface is at Tm
  // from the start and the same front balance decides growth or melting. Only a particle
  // wholly below the liquid's level: the surface of one above it, or partly out, touches
  // gas and is not held at Tm (the 1-D shell grid has one surface temperature). Only where
  // the cell holds liquid: with none to freeze the surface heats as without solidification.
  if (Tf > Tm && melts(s, i) && !belowMinimum(s.radius()[i]) && freezesAt(s, i) && surroundings_->wettedFraction(s, i) >= 1.0)
    return Tm;
  return std::numeric_limits<double>::quiet_NaN();
}

void MeltingModule::frontMelt(ParticleStore& s, int i, const thermal::ShellParams& p, double* cells, int a, double latent) {
  if (!melts(s, i)) return;
  const auto mat = static_cast<std::size_t>(s.material()[i]);
  if (latent < 0) {
    // The interior draws more than arrives: -latent / L kg of liquid freeze (the solve has
    // already put their latent heat into the cells; settleFreezing returns what the liquid
    // could not supply).
    const auto n = static_cast<std::size_t>(s.nOwned());
    if (freezeDemand_.size() < n) freezeDemand_.resize(n, 0.0), freezeGranted_.resize(n, 0.0);
    freezeDemand_[static_cast<std::size_t>(i)] += -latent / L_[mat];
    latent = 0;
  }
  const melting::FrontMelt f = melting::shellFrontMelt(p, cells, a, s.mass()[i], L_[mat], Tmelt_[mat], latent);
  if (!(f.melted > 0)) return;
  thermal::LocalBooks& b = heat_.localBooks();
  s.mass()[i] -= f.melted;
  s.radius()[i] = melting::radiusFromMass(s.mass()[i], p.rho);
  b.molten += f.melted;
  liquidIn(i, f.melted);
  b.liquidEnergy += f.liquidHeat;
}

int MeltingModule::selectRemovals(const ParticleStore& s) {
  doomed_.clear();
  thermal::LocalBooks& b = heat_.localBooks();
  for (int i = 0; i < s.nOwned(); ++i) {
    if (!melts(s, i)) continue;
    const double m = s.mass()[i], r0 = s.col<double>(fR0_)[i];
    // Gone: melted to nothing, or to round-off of what it was. A remnant so small that the
    // heat of one step brings it to the fluid's temperature melts the fraction
    // c (Tf - Tmelt) / L of itself per step, which never reaches zero, and its radius
    // underflows long before its mass does.
    if (m > 0 && !(belowMinimum(s.radius()[i]) && m <= kGoneFraction * heat_.density(static_cast<int>(s.material()[i])) * 4.0 / 3.0 * M_PI * r0 * r0 * r0))
      continue;
    doomed_.push_back(i);
    // What is left (at most 1e-12 of the piece) and its heat join the liquid as melt; its
    // latent heat is that round-off of the piece's.
    const double E = heat_.particleEnergy(s, i);
    b.molten += m;
    liquidIn(i, m);
    b.liquidEnergy += E;
  }
  return static_cast<int>(doomed_.size());
}

const std::vector<char>& MeltingModule::inertMask(const ParticleStore& s) {
  inert_.assign(static_cast<std::size_t>(s.size()), 0);
  for (int i = 0; i < s.size(); ++i) inert_[static_cast<std::size_t>(i)] = melts(s, i) && belowMinimum(s.radius()[i]) ? 1 : 0;
  return inert_;
}

void MeltingModule::endOfStep(StepContext& ctx) {
  // A particle that crossed the threshold this step becomes a remnant: held still, so it
  // neither moves nor needs a step that resolves it (the list drops it at the removals).
  ParticleStore& s = ctx.store;
  newRemnants_ = 0;
  for (int i = 0; i < s.nOwned(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (melts(s, i) && s.mass()[i] > 0 && belowMinimum(s.radius()[i]) && !(k < inert_.size() && inert_[k])) {
      s.fixedFlag()[i] = 1;
      s.v()[i] = Vec3::Zero();
      s.omega()[i] = Vec3::Zero();
      ++newRemnants_;
    }
  }
  // One small reduction per step: whether this step's removals leave no particle that melts.
  std::int64_t local[2] = {static_cast<std::int64_t>(doomed_.size()), 0}, global[2] = {0, 0};
  for (int i = 0; i < s.nOwned(); ++i) local[1] += melts(s, i) ? 1 : 0;
  local[1] -= local[0];
  MPI_Allreduce(local, global, 2, MPI_INT64_T, MPI_SUM, ctx.comm.mpi());
  if (global[1] > 0) meltOut_ = -1;
  else if (global[0] > 0) meltOut_ = ctx.time;
}

void MeltingModule::save(const ParticleStore&, MPI_Comm, SavedState& st) const { st.reals["melting_melt_out"] = {meltOut_}; }

void MeltingModule::load(const SavedState& st, int, const SourceLoc&) { meltOut_ = st.real("melting_melt_out", -1); }

double MeltingModule::solidificationDemand(const ParticleStore& s, int i, double convectionJ, double Tf) const {
  if (!melts(s, i) || belowMinimum(s.radius()[i])) return 0.0;  // no growth on a remnant being deleted
  if (heat_.shell()) {
    const auto k = static_cast<std::size_t>(i);
    return k < freezeDemand_.size() ? cfg_.attenuateSolidification * freezeDemand_[k] : 0.0;
  }
  const auto mat = static_cast<std::size_t>(s.material()[i]);
  const double T = s.col<double>(heat_.temperatureField())[i];
  return melting::solidificationDemand(convectionJ, cfg_.attenuateSolidification, L_[mat], T, Tf, Tmelt_[mat]);
}

double MeltingModule::grow(ParticleStore& s, int i, double g, double Tf) {
  (void)Tf;  // the shell's surface is held at Tm while it freezes
  return heat_.shell() ? growShell(s, i, g) : growUniform(s, i, g);
}

double MeltingModule::growUniform(ParticleStore& s, int i, double g) {
  const auto mat = static_cast<std::size_t>(s.material()[i]);
  const double c = heat_.specificHeat(static_cast<int>(mat));
  double* T = s.col<double>(heat_.temperatureField());
  T[i] = melting::uniformGrowthTemperature(s.mass()[i], c, T[i], g, Tmelt_[mat], L_[mat]);
  s.mass()[i] += g;
  s.radius()[i] = melting::radiusFromMass(s.mass()[i], heat_.density(static_cast<int>(mat)));
  return g * (c * Tmelt_[mat] + L_[mat]);
}

double MeltingModule::growShell(ParticleStore& s, int i, double g) {
  const auto mat = static_cast<std::size_t>(s.material()[i]);
  const thermal::ShellParams p = heat_.shellParams(s, i);
  double* cells = s.col<double>(heat_.shellField()) + static_cast<std::size_t>(i) * p.n;
  const int a = activeCells(s, i, p.n);
  s.mass()[i] += g;
  const double r = melting::radiusFromMass(s.mass()[i], p.rho);
  s.radius()[i] = r;
  const double Rg = melting::grownGridRadius(r, p.R0, p.n);
  const int a2 = melting::activeCells(r, Rg, p.n);
  // The front's solve has already credited the latent heat of g to the cells.
  const double sensible = melting::shellGrow(p, cells, a, Rg, a2, r, 0.0, Tmelt_[mat], heat_.work());
  if (static_cast<std::size_t>(i) < freezeGranted_.size()) freezeGranted_[static_cast<std::size_t>(i)] += g;
  if (Rg != p.R0) s.col<double>(fRg_)[i] = Rg;
  s.col<double>(heat_.temperatureField())[i] = Tmelt_[mat];  // a freezing surface is at Tm
  return g * L_[mat] + sensible;
}

void MeltingModule::settleFreezing(ParticleStore& s) {
  for (std::size_t k = 0; k < freezeDemand_.size(); ++k) {
    const double missing = freezeDemand_[k] - freezeGranted_[k];
    const int i = static_cast<int>(k);
    if (missing != 0 && i < s.nOwned() && s.mass()[i] > 0) {
      const auto mat = static_cast<std::size_t>(s.material()[i]);
      const thermal::ShellParams p = heat_.shellParams(s, i);
      double* cells = s.col<double>(heat_.shellField()) + k * static_cast<std::size_t>(p.n);
      const int a = activeCells(s, i, p.n);
      // Less granted than asked (a scarce liquid, attenuate_solidification < 1): the cells
      // give the latent heat back; more (attenuate_solidification > 1): they receive it.
      if (missing > 0) melting::shellWithdraw(p, cells, a, missing * L_[mat]);
      else cells[a - 1] += -missing * L_[mat] / (p.rho * p.c * thermal::shellSolidVolume(p, a - 1, a));
    }
    freezeDemand_[k] = freezeGranted_[k] = 0;
  }
}

double MeltingModule::liquidSpecificEnergy() const {
  const auto m = static_cast<std::size_t>(firstMelting_);
  return heat_.specificHeat(firstMelting_) * Tmelt_[m] + L_[m];
}

}  // namespace meltdem::melting
