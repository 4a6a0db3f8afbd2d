#include "sim/heat_transfer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/errors.hpp"
#include "thermal/conductance.hpp"
#include "thermal/convection.hpp"
#include "melting/phase_change.hpp"
#include "thermal/uniform_model.hpp"

namespace meltdem {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// A material property a module needs but the deck did not give: one diagnostic at the
// module's command, pointing at the material's line.
void requireProperty(std::vector<Diagnostic>& missing, const SourceLoc& at, const cmd::MaterialProperties& m,
                     const std::optional<double>& value, const std::string& keyword, const std::string& unit,
                     const std::string& module) {
  if (value) return;
  missing.push_back({at, "material '" + m.name + "' has no " + keyword + ", which " + module + " needs",
                     "add " + keyword + " " + unit + " to material_properties " + m.name + " at " + m.loc.str()});
}

double effectiveModulus(double Ea, double va, double Eb, double vb) {
  return 1.0 / ((1 - va * va) / Ea + (1 - vb * vb) / Eb);
}
}  // namespace

HeatTransfer::HeatTransfer(const cmd::EnableHeatTransfer& cfg,
                           const std::vector<cmd::MaterialProperties>& materials, ParticleStore& store)
    : cfg_(cfg) {
  std::vector<Diagnostic> missing;
  const std::size_t n = materials.size();
  for (const auto& m : materials) {
    requireProperty(missing, cfg.loc, m, m.thermalConductivity, "thermalConductivity", "K (W/(m K))", "heat transfer");
    requireProperty(missing, cfg.loc, m, m.thermalCapacity, "thermalCapacity", "C (J/(kg K))", "heat transfer");
    if (cfg.areaCorrection)
      requireProperty(missing, cfg.loc, m, m.youngsModulusOriginal, "youngsModulusOriginal", "E (the real modulus, Pa)",
                      "area_correction yes");
    k_.push_back(m.thermalConductivity.value_or(0));
    c_.push_back(m.thermalCapacity.value_or(0));
    rho_.push_back(m.density);
  }
  if (!missing.empty()) throw InputError(missing);
  // 2 x the harmonic mean of the conductivities, per material pair: H = that x sqrt(A)
  // (LIGGGHTS) or x the contact radius (Batchelor), as thermal/conductance.hpp computes it.
  twoMeanK_.resize(n * n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) twoMeanK_[a * n + b] = 2 * thermal::harmonicMean2(k_[a], k_[b]);
  areaFactor_.assign(n * n, 1.0);
  if (cfg.areaCorrection)
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        const auto& A = materials[a];
        const auto& B = materials[b];
        const double sim = effectiveModulus(A.youngsModulus, A.poissonsRatio, B.youngsModulus, B.poissonsRatio);
        const double real = effectiveModulus(*A.youngsModulusOriginal, A.poissonsRatio, *B.youngsModulusOriginal, B.poissonsRatio);
        areaFactor_[a * n + b] = std::cbrt(sim / real);
      }
  constexpr std::uint32_t kState = kMigrate | kCheckpoint;
  // Contacts on other ranks read the (surface) temperature: it is forwarded to ghosts.
  fT_ = store.addField({"temperature", FieldType::Double, 1, kState | kForward | kBorder});
  fSource_ = store.addField({"heat_source", FieldType::Double, 1, kState});
  if (shell()) fShell_ = store.addField({"shell_temperature", FieldType::Double, cfg_.numberOfShells, kState});
  for (int i = 0; i < store.nOwned(); ++i) initParticle(store, i);
}

double HeatTransfer::capacity(const ParticleStore& s, int i) const {
  return s.mass()[i] * c_[static_cast<std::size_t>(s.material()[i])];
}

thermal::ShellParams HeatTransfer::shellParams(const ParticleStore& s, int i) const {
  const auto m = static_cast<std::size_t>(s.material()[i]);
  // The shell grid lives on the initial radius (the seed), enlarged only when
  // solidification grows the particle beyond it (gridRadius).
  const double R0 = gridRadius(s, i);
  return {cfg_.numberOfShells, R0, k_[m], rho_[m], c_[m]};
}

int HeatTransfer::activeCellsOf(const ParticleStore& s, int i) const {
  if (!melt_) return cfg_.numberOfShells;
  return melting::activeCells(s.radius()[i], gridRadius(s, i), cfg_.numberOfShells);
}

void HeatTransfer::enableMelting(const cmd::EnableParticleMelting& cfg, const std::vector<cmd::MaterialProperties>& materials,
                                 ParticleStore& s) {
  std::vector<Diagnostic> missing;
  for (const auto& m : materials) {
    requireProperty(missing, cfg.loc, m, m.latentHeat, "latentHeat", "L (J/kg)", "melting");
    requireProperty(missing, cfg.loc, m, m.Tmelt, "Tmelt", "T (K)", "melting");
    L_.push_back(m.latentHeat.value_or(1));
    Tmelt_.push_back(m.Tmelt.value_or(1e300));
  }
  if (!missing.empty()) throw InputError(missing);
  melt_ = cfg;
  fR0_ = s.addField({"initial_radius", FieldType::Double, 1, kMigrate | kCheckpoint});
  // Radii and masses change every step: contacts on other ranks must see them.
  s.addField({"radius", FieldType::Double, 1, kForward});
  s.addField({"mass", FieldType::Double, 1, kForward});
  // Solidification may grow a shell particle past its initial radius: its grid follows.
  if (shell() && cfg.enableLiquidSolidification)
    fRg_ = s.addField({"shell_grid_radius", FieldType::Double, 1, kMigrate | kCheckpoint});
  for (int i = 0; i < s.nOwned(); ++i) {
    s.col<double>(fR0_)[i] = s.radius()[i];
    if (fRg_ >= 0) s.col<double>(fRg_)[i] = s.radius()[i];
    massRefLocal_ += s.mass()[i];
  }
}

double HeatTransfer::deletionRadius() const {
  if (!melt_) return 0;
  if (melt_->minimumRadius) return *melt_->minimumRadius;
  return std::cbrt(3.0 * melt_->minimumVolume.value_or(0.0) / (4.0 * M_PI));
}

bool HeatTransfer::belowMinimum(double r) const {
  if (melt_->minimumRadius) return r < *melt_->minimumRadius;
  return 4.0 / 3.0 * M_PI * r * r * r < melt_->minimumVolume.value_or(0.0);
}

void HeatTransfer::checkMinimumSize(const ParticleStore& s, MPI_Comm comm) const {
  if (!melt_) return;
  int small = 0;
  for (int i = 0; i < s.nOwned(); ++i) small += belowMinimum(s.radius()[i]) ? 1 : 0;
  int g = 0;
  MPI_Allreduce(&small, &g, 1, MPI_INT, MPI_SUM, comm);
  if (g > 0)
    throw InputError(melt_->loc, std::to_string(g) + " particle(s) are already below the deletion threshold (" +
                                     std::string(melt_->minimumRadius ? "minimum_radius" : "minimum_volume") + ") before melting",
                     "lower the threshold below the smallest particle's size");
}

double HeatTransfer::outerCapacity(const ParticleStore& s, int i) const {
  if (!shell()) return capacity(s, i);
  const thermal::ShellParams p = shellParams(s, i);
  return p.rho * p.c * thermal::shellCellVolume(p, p.n - 1);
}

double HeatTransfer::particleEnergy(const ParticleStore& s, int i) const {
  if (!shell()) return capacity(s, i) * s.col<double>(fT_)[i];
  const thermal::ShellParams p = shellParams(s, i);
  return thermal::shellThermalEnergy(p, s.col<double>(fShell_) + static_cast<std::size_t>(i) * p.n, activeCellsOf(s, i));
}

void HeatTransfer::initParticle(ParticleStore& s, int i) {
  s.col<double>(fT_)[i] = cfg_.initialParticleTemperature;
  if (melt_) {
    s.col<double>(fR0_)[i] = s.radius()[i];
    if (fRg_ >= 0) s.col<double>(fRg_)[i] = s.radius()[i];
    massRefLocal_ += s.mass()[i];
  }
  if (shell())
    std::fill_n(s.col<double>(fShell_) + static_cast<std::size_t>(i) * cfg_.numberOfShells, cfg_.numberOfShells,
                cfg_.initialParticleTemperature);
  referenceLocal_ += particleEnergy(s, i);
}

void HeatTransfer::setTemperature(ParticleStore& s, int i, double T) {
  const double before = particleEnergy(s, i);
  s.col<double>(fT_)[i] = T;
  if (shell()) std::fill_n(s.col<double>(fShell_) + static_cast<std::size_t>(i) * cfg_.numberOfShells, cfg_.numberOfShells, T);
  referenceLocal_ += particleEnergy(s, i) - before;
}

void HeatTransfer::setHeatSource(ParticleStore& s, int i, double watts) { s.col<double>(fSource_)[i] = watts; }

void HeatTransfer::bookRemoval(const ParticleStore& s, int i) {
  // A particle that leaves through a fixed boundary takes its heat and mass out of the run.
  referenceLocal_ -= particleEnergy(s, i);
  if (melt_) massRefLocal_ -= s.mass()[i];
}

double HeatTransfer::convectionHA(const ParticleStore& s, int i) const {
  if (!fluid_) return 0;
  const double r = s.radius()[i];
  const double area = 4 * M_PI * r * r;
  if (fluid_->htcModel == cmd::HeatTransferCoefficientModel::Constant) return fluid_->heatTransferCoefficient * area;
  const double slip = (fluid_->fluidVelocity - s.v()[i]).norm();
  return thermal::htcRanzMarshall(fluid_->fluidConductivity, fluid_->fluidViscosity, fluid_->fluidDensity,
                                  fluid_->fluidHeatCapacity, slip, 2 * r) * area;
}

void HeatTransfer::conductances(const ParticleStore& s, const NeighborList& list, const ContactForces& contacts,
                                const MaterialTable& mats) {
  // Only the pairs that touch this step (the force loop listed them, in list order). Each
  // conducting one becomes a link, and its H joins both ends' sum of H in list order, which
  // is each particle's canonical partner order (NeighborList): rank-count independent.
  // Ghost entries of the sums are written too and never read.
  const auto touching = contacts.touching();
  const std::size_t nt = touching.size(), nm = k_.size();
  (void)list;
  const std::int64_t* mat = s.material();
  const double* r = s.radius();
  const bool liggghts = cfg_.conductionModel == cmd::ConductionModel::Liggghts;
  links_.resize(nt);
  Link* link = links_.data();
  std::size_t nl = 0;
  sumH_.assign(static_cast<std::size_t>(s.size()), 0.0);
  double* sumH = sumH_.data();
  // H = twoMeanK x sqrt(lens area) (LIGGGHTS) or x the real contact radius (Batchelor:
  // areaFactor_ = (E*_sim / E*_real)^(1/3)); conductanceLiggghts/Batchelor to the bit.
  auto linkUp = [&](auto conductance) {
    for (std::size_t k = 0; k < nt; ++k) {
      const ContactForces::TouchingPair& c = touching[k];
      const std::size_t pm = static_cast<std::size_t>(mat[c.a]) * nm + static_cast<std::size_t>(mat[c.b]);
      const double H = conductance(c, pm);
      if (H == 0) continue;  // no conduction (adding +0 to the sums changes nothing)
      link[nl++] = {c.a, c.b, H};
      sumH[c.a] += H;
      sumH[c.b] += H;
    }
  };
  if (particleConduction_ && liggghts)
    linkUp([&](const ContactForces::TouchingPair& c, std::size_t pm) {
      return twoMeanK_[pm] * std::sqrt(thermal::overlapLensArea(r[c.a], r[c.b], c.overlap));
    });
  else if (particleConduction_)
    linkUp([&](const ContactForces::TouchingPair& c, std::size_t pm) {
      return twoMeanK_[pm] * (c.contactRadius * areaFactor_[pm]);
    });
  links_.resize(nl);
  const auto& walls = contacts.walls();
  const std::size_t nw = walls.size();
  wallT_.assign(nw, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t w = 0; w < nw; ++w)
    if (walls[w].temperature) wallT_[w] = *walls[w].temperature;
  // Wall by wall, only the walls held at a temperature (the others are adiabatic), and only
  // their candidates (no other particle can touch them): one link per touching pair.
  wallLinks_.clear();
  for (std::size_t w = 0; w < nw; ++w) {
    if (std::isnan(wallT_[w])) continue;
    const auto mw = static_cast<std::size_t>(walls[w].material);
    const auto cand = contacts.wallCandidates(static_cast<int>(w));
    const auto overlap = contacts.wallOverlaps(static_cast<int>(w));
    for (std::size_t c = 0; c < cand.size(); ++c) {
      const int i = cand[c];
      const double d = overlap[c];
      if (d <= 0) continue;
      const auto m = static_cast<std::size_t>(mat[i]);
      // The wall is a half space of the particle's own conductivity (DESIGN.md §4).
      const double Hw = liggghts ? thermal::conductanceLiggghts(k_[m], k_[m], thermal::overlapLensAreaWall(r[i], d))
                                 : thermal::conductanceBatchelor(k_[m], k_[m], std::sqrt(r[i] * d) * areaFactor_[m * nm + mw]);
      if (Hw > 0) wallLinks_.push_back({i, static_cast<int>(w), Hw});
    }
  }
  (void)mats;
}

void HeatTransfer::heatRates(ParticleStore& s, const NeighborList& list) {
  (void)list;  // the conducting contacts of this step are the links of conductances()
  const int n = s.nOwned();
  const double* T = s.col<double>(fT_);
  const double* src = s.col<double>(fSource_);
  // Link by link in list order, into both ends (ghosts too, never read): each particle's
  // sum runs over its partners in canonical order. b receives -(H (T_b - T_a)), which is
  // H (T_a - T_b) to the bit.
  q_.assign(static_cast<std::size_t>(s.size()), 0.0);
  double* q = q_.data();
  for (const Link& l : links_) {
    const double flow = l.H * (T[l.b] - T[l.a]);
    q[l.a] += flow;
    q[l.b] -= flow;
  }
  // The wall links run wall by wall, so each particle adds its walls in deck order.
  ext_.resize(static_cast<std::size_t>(n));
  wallQ_.assign(static_cast<std::size_t>(n), 0.0);
  double* wallQ = wallQ_.data();
  for (const WallLink& l : wallLinks_) wallQ[l.particle] += l.H * (wallT_[static_cast<std::size_t>(l.wall)] - T[l.particle]);
  for (int i = 0; i < n; ++i) {
    ext_[static_cast<std::size_t>(i)] = wallQ[i] + src[i];
    q[i] += ext_[static_cast<std::size_t>(i)];
  }
}

void HeatTransfer::step(ParticleStore& s, Comm& comm, const NeighborList& list, const ContactForces& contacts,
                        const MaterialTable& mats, double dt) {
  updateConductances(s, comm, list, contacts, mats);
  integrate(s, comm, list, dt);
}

void HeatTransfer::updateConductances(const ParticleStore& s, Comm& comm, const NeighborList& list,
                                      const ContactForces& contacts, const MaterialTable& mats) {
  conductances(s, list, contacts, mats);
  const int n = s.nOwned();
  // Explicit limit of this step's conductance network; half of it keeps the decay monotone.
  // Walls after the contacts, in deck order (the links run wall by wall).
  for (const WallLink& l : wallLinks_) sumH_[static_cast<std::size_t>(l.particle)] += l.H;
  double limit = kInf;
  for (int i = 0; i < n; ++i) {
    const double h = sumH_[static_cast<std::size_t>(i)];
    if (h > 0) limit = std::min(limit, outerCapacity(s, i) / h);
  }
  double glimit = kInf;
  MPI_Allreduce(&limit, &glimit, 1, MPI_DOUBLE, MPI_MIN, comm.mpi());
  lastLimit_ = glimit;
}

void HeatTransfer::integrate(ParticleStore& s, Comm& comm, const NeighborList& list, double dt) {
  const int n = s.nOwned();
  const double safe = 0.5 * lastLimit_;
  const int nsub = safe < dt ? static_cast<int>(std::ceil(dt / safe)) : 1;
  if (nsub > 100000)
    throw RuntimeFailure("heat transfer would need " + std::to_string(nsub) + " sub-steps per time step (thermal limit " +
                         std::to_string(lastLimit_) + " s): reduce simulation_timestep, use the implicit shell solver, or soften the contacts");
  lastSubSteps_ = nsub;
  const double h = dt / nsub;
  const std::vector<FieldId> tField{fT_};
  double* T = s.col<double>(fT_);
  if (cells_) beginFluidStep(s);
  if (shell()) work_.resize(static_cast<std::size_t>(3 * cfg_.numberOfShells + 2));
  for (int sub = 0; sub < nsub; ++sub) {
    if (sub > 0) comm.updateGhosts(s, tField);
    heatRates(s, list);
    T = s.col<double>(fT_);
    for (int i = 0; i < n; ++i) {
      if (s.mass()[i] <= 0) continue;  // melted away in an earlier sub-step; removed below
      const double q = q_[static_cast<std::size_t>(i)];
      const double hA = convectionHA(s, i);
      const double Tf = fluidTemperatureAt(i);
      double conv = 0;
      if (!shell()) {
        const thermal::UniformStep u = thermal::uniformStep(capacity(s, i), T[i], q, hA, Tf, h);
        T[i] = u.T;
        conv = u.convectiveHeat;
        if (melt_) meltUniform(s, i);
      } else {
        const thermal::ShellParams p = shellParams(s, i);
        double* cells = s.col<double>(fShell_) + static_cast<std::size_t>(i) * p.n;
        const int a = activeCellsOf(s, i);
        double qSolve = q, hASolve = hA, melted = 0;
        const auto mat = static_cast<std::size_t>(s.material()[i]);
        if (melt_ && cells[a - 1] >= Tmelt_[mat]) {
          // The surface is at the melting point: the seed's rate, mdot = 4 pi r^2 / L
          // (-k dT/dr + qdot), with the fluid's heat at Ts = Tmelt; what melting uses
          // leaves the heat rate of the shell solve (energy conservation's sign).
          const double qConv = hA * (Tf - Tmelt_[mat]);
          const double P = melting::meltingPower(s.radius()[i], p.k, thermal::shellSurfaceGradient(p, cells, a), q + qConv);
          if (P > 0) {
            melted = std::min(s.mass()[i], P * h / L_[mat]);
            qSolve = q + qConv - melted * L_[mat] / h;
            hASolve = 0;
            conv = h * qConv;
          }
        }
        double convSolve = 0;
        if (cfg_.shellSolver == cmd::ShellSolver::Implicit) thermal::shellStepImplicit(p, cells, a, qSolve, hASolve, Tf, h, work_.data(), &convSolve);
        else thermal::shellStepExplicit(p, cells, a, qSolve, hASolve, Tf, h, work_.data(), &convSolve);
        conv += convSolve;
        if (melt_) {
          // Superheat of the front cell melts too (seed eq. 2 in the shell model).
          const double Vf = thermal::shellCellVolume(p, a - 1);
          if (cells[a - 1] > Tmelt_[mat]) {
            const double more = std::min(s.mass()[i] - melted, p.rho * p.c * Vf * (cells[a - 1] - Tmelt_[mat]) / L_[mat]);
            cells[a - 1] -= more * L_[mat] / (p.rho * p.c * Vf);
            melted += more;
          }
          if (melted > 0) {
            s.mass()[i] -= melted;
            s.radius()[i] = melting::radiusFromMass(s.mass()[i], p.rho);
            moltenLocal_ += melted;
            liquidIn(i, melted);
            liquidEnergyLocal_ += melted * L_[mat];
            // Cells left outside the shrunken radius hand their heat to the liquid and
            // are overwritten by the melting temperature (the seed). A particle melted
            // completely hands over every cell, the centre one too (it has no radius left
            // to count it in the particle's energy).
            const int a2 = s.mass()[i] > 0 ? std::max(1, activeCellsOf(s, i)) : 0;
            for (int k = a2; k < a; ++k) {
              liquidEnergyLocal_ += p.rho * p.c * thermal::shellCellVolume(p, k) * cells[k];
              cells[k] = Tmelt_[mat];
            }
          }
        }
        T[i] = thermal::shellSurfaceTemperature(p, cells, std::max(1, activeCellsOf(s, i)), qSolve, hASolve, Tf);
      }
      heatInLocal_ += h * ext_[static_cast<std::size_t>(i)];
      bookConvection(i, conv);
    }
  }
  // Solidification from the cells and the exact exchange of this step's cell contributions.
  if (cells_) endFluidStep(s, comm);
  T = s.col<double>(fT_);
  // Remnants below the threshold leave the run with their mass and heat booked.
  doomed_.clear();
  if (melt_)
    for (int i = 0; i < n; ++i)
      if (belowMinimum(s.radius()[i])) {
        doomed_.push_back(i);
        removedMassLocal_ += s.mass()[i];
        removedEnergyLocal_ += particleEnergy(s, i);
      }
  // Plausibility: a temperature that is not finite, negative or absurd stops the run. A
  // particle melted away this step is exempt: its heat is booked, and the surface value
  // extrapolated through its last cell means nothing.
  bad_ = -1;
  const double tmax = plausibleMaximum();
  for (int i = 0; i < n && bad_ < 0; ++i)
    if (!(T[i] >= 0 && T[i] <= tmax) && !(std::isfinite(T[i]) && melt_ && belowMinimum(s.radius()[i]))) bad_ = i;
}

void HeatTransfer::checkExplicitShells(const ParticleStore& s, MPI_Comm comm, double dt) const {
  if (!shell() || cfg_.shellSolver != cmd::ShellSolver::Explicit) return;
  double limit = kInf;
  for (int i = 0; i < s.nOwned(); ++i) {
    const thermal::ShellParams p = shellParams(s, i);
    limit = std::min(limit, thermal::shellExplicitStabilityLimit(p, convectionHA(s, i), p.n));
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

void HeatTransfer::meltUniform(ParticleStore& s, int i) {
  const auto mat = static_cast<std::size_t>(s.material()[i]);
  double* T = s.col<double>(fT_);
  const melting::UniformMelt u = melting::uniformMelt(s.mass()[i], c_[mat], L_[mat], Tmelt_[mat], T[i]);
  if (u.melted <= 0) return;
  T[i] = u.T;
  s.mass()[i] -= u.melted;
  s.radius()[i] = melting::radiusFromMass(s.mass()[i], rho_[mat]);
  moltenLocal_ += u.melted;
  liquidIn(i, u.melted);
  liquidEnergyLocal_ += u.liquidHeat;
}

double HeatTransfer::plausibleMaximum() const {
  return cfg_.maximumParticleTemperature ? 10 * *cfg_.maximumParticleTemperature : 1e5;
}

HeatBooks HeatTransfer::books(MPI_Comm comm, const ParticleStore& s) const {
  const int n = s.nOwned();
  const double* T = s.col<double>(fT_);
  double local[4] = {0, heatInLocal_, referenceLocal_, 0};
  double meltLocal[6] = {0, moltenLocal_, removedMassLocal_, massRefLocal_, liquidEnergyLocal_, removedEnergyLocal_};
  for (int i = 0; i < n; ++i) meltLocal[0] += s.mass()[i];
  double meltG[6];
  MPI_Allreduce(meltLocal, meltG, 6, MPI_DOUBLE, MPI_SUM, comm);
  double mn = kInf, mx = -kInf;
  for (int i = 0; i < n; ++i) {
    local[0] += particleEnergy(s, i);
    local[3] += T[i];
    mn = std::min(mn, T[i]);
    mx = std::max(mx, T[i]);
  }
  double g[4];
  MPI_Allreduce(local, g, 4, MPI_DOUBLE, MPI_SUM, comm);
  double gmn = kInf, gmx = -kInf;
  MPI_Allreduce(&mn, &gmn, 1, MPI_DOUBLE, MPI_MIN, comm);
  MPI_Allreduce(&mx, &gmx, 1, MPI_DOUBLE, MPI_MAX, comm);
  int cnt = n, gcnt = 0;
  MPI_Allreduce(&cnt, &gcnt, 1, MPI_INT, MPI_SUM, comm);
  HeatBooks b;
  b.thermalEnergy = g[0];
  b.heatIn = g[1];
  b.reference = g[2];
  b.meanT = gcnt > 0 ? g[3] / gcnt : 0;
  b.minT = gcnt > 0 ? gmn : 0;
  b.maxT = gcnt > 0 ? gmx : 0;
  if (melt_) {
    b.particleMass = meltG[0];
    b.moltenMass = meltG[1];
    b.removedMass = meltG[2];
    b.massReference = meltG[3];
    b.liquidEnergy = meltG[4];
    b.removedEnergy = meltG[5];
    b.liquidMass = cells_ ? fluid::totalLiquid(*cells_) : b.moltenMass;
    b.solidifiedMass = cells_ ? fluid::totalSolidified(*cells_) : 0.0;
  }
  if (cells_) b.fluidHeat = fluid::fluidHeat(*cells_);
  return b;
}

}  // namespace meltdem
