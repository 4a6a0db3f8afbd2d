#include "sim/step_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/interrupt.hpp"
#include "core/timer.hpp"
#include "integrate/velocity_verlet.hpp"
#include "parallel/fail_everywhere.hpp"
#include "parallel/load_balance.hpp"
#include "sim/add_particle.hpp"

namespace meltdem {

void StepLoop::prepareRun(const SourceLoc& loc) {
  SceneSettings& set = sc_.settings;
  if (!set.timestep) throw InputError(loc, "simulate before simulation_timestep", "add simulation_timestep DT before simulate");
  for (std::size_t m = 0; m < set.materialProps.size(); ++m)
    if (set.materialProps[m].index < 0)
      throw InputError(loc, "material '" + set.materialNames[m] + "' has no material_properties",
                       "add material_properties " + set.materialNames[m] + " density ... before simulate");
  sc_.clock.setTimestep(set.timestep->dt, sc_.step);
  sc_.dt = sc_.clock.dt;
  if (!sc_.contact->hasMaterials()) {
    for (std::size_t m = 0; m < set.materialProps.size(); ++m) set.materialProps[m].index = static_cast<int>(m);
    set.particleModel.wall = false;
    set.wallModel.wall = true;
    sc_.contact->setMaterials(MaterialTable::build(set.materialProps, set.interactions, set.particleModel, set.wallModel));
  }
  if (!sc_.contact->configured() || sc_.wallsChanged) {
    // Keep the live histories across the change: they go to the store, then come back.
    invalidateList();
    sc_.contact->configure(set.walls, set.periodic[0] || set.periodic[1] || set.periodic[2], &sc_.time);
    sc_.wallsChanged = false;
  }
  // The skin is fixed once (it decides when rebuilds happen, and so when periodic
  // coordinates wrap): melting radii must not change it between simulate commands. Its
  // default is half the largest radius, of the particles present or still to be charged.
  double toCome = 0;
  for (const auto& m : sc_.modules)
    for (const Module::ParticleToCome& p : m->particlesToCome()) toCome = std::max(toCome, p.radius);
  const double rmax = std::max(sc_.maxRadius(), toCome);
#if MELTDEM_THERMAL
  if (sc_.fluid) sc_.fluid->setRadiusToCome(toCome);
#endif
  if (set.skin) sc_.skinUsed = *set.skin;
  else if (sc_.skinUsed <= 0) sc_.skinUsed = rmax > 0 ? 0.5 * rmax : 1e-3;
  checkSkinFits(rmax);
  StepContext ctx = sc_.context();
  for (auto& m : sc_.modules) m->prepareRun(ctx);
  checkCutoffFits(rmax, loc);
  guards_.checkTimestep();
  thermo_.openColumns();
  checkpoints_.checkOutputs();
  checkpoints_.checkFolders();
  sc_.started = true;
  rebuild(false);
  // Particles added by other ranks' commands count too: agree globally.
  int valid = sc_.forcesValid ? 1 : 0, all = 0;
  MPI_Allreduce(&valid, &all, 1, MPI_INT, MPI_MIN, sc_.mpi);
  if (!all) {
    StepContext c2 = sc_.context();
    evaluateForces(c2);
    for (auto& m : sc_.modules) m->initialForces(c2);
  }
  sc_.forcesValid = true;
  guards_.checkStart(loc, sc_.skinUsed);
  if (set.balance) balanceLoad();
}

void StepLoop::checkSkinFits(double rmax) const {
  // The same bound the ghost exchange needs (a periodic box of at least two cutoffs), found
  // here with the deck line that set it rather than as a runtime failure of the first rebuild.
  const SceneSettings& set = sc_.settings;
  if (!set.domain) return;
  const double cutoff = 2 * rmax + sc_.skinUsed;
  const double largest = (set.domain->high - set.domain->low).maxCoeff();
  if (set.skin && *set.skin > largest)
    throw InputError(set.skinLoc,
                     "neighbor_skin " + fmtG(*set.skin) + " m is larger than the whole domain (" + fmtG(largest) +
                         " m at its widest): every particle would be a neighbour of every other",
                     "the skin is the extra distance a neighbour list covers, typically 0.1 - 1 particle radius: use a "
                     "neighbor_skin near " + fmtG(0.5 * rmax) + " m");
  for (int a = 0; a < 3; ++a) {
    const double len = set.domain->high[a] - set.domain->low[a];
    if (!set.periodic[a] || len >= 2 * cutoff) continue;
    const std::string axis(1, static_cast<char>('x' + a));
    const std::string what = "the periodic box is " + fmtG(len) + " m long in " + axis + ", less than twice the interaction cutoff " +
                             fmtG(cutoff) + " m (2 x largest radius " + fmtG(rmax) + " m + neighbor skin " + fmtG(sc_.skinUsed) + " m)";
    if (set.skin && len > 4 * rmax)
      throw InputError(set.skinLoc, what, "use a neighbor_skin below " + fmtG(0.5 * len - 2 * rmax) + " m (half the largest radius, " +
                                              fmtG(0.5 * rmax) + " m, is the default)");
    throw InputError(set.domain->loc, what, "enlarge the domain in " + axis + " or use smaller particles");
  }
}

void StepLoop::checkCutoffFits(double rmax, const SourceLoc& at) const {
  // The ghost cutoff with the modules' reach (radiation's pairs, R mean radii) against the
  // decomposition, before step 1 and at the line that set the reach; the first rebuild
  // would find it too, as a runtime failure without a location.
  const Module* widest = nullptr;
  double reach = sc_.skinUsed;
  for (const auto& m : sc_.modules)
    if (sc_.skinUsed + m->listReach(rmax) > reach) {
      reach = sc_.skinUsed + m->listReach(rmax);
      widest = m.get();
    }
  const auto misfit = sc_.comm->cutoffMisfit(2 * rmax + reach);
  if (!misfit) return;
  const std::string& what = misfit->what;
  const std::string& fit = misfit->remedy;
  const std::string parts = ": 2 x the largest radius " + fmtG(rmax) + " m + the neighbor skin " + fmtG(sc_.skinUsed) + " m";
  if (!widest) throw InputError(at, what + parts, fit);
  const Module::ReachAdvice adv = widest->listReachAdvice(sc_.comm->cutoffRoom(), rmax, sc_.skinUsed);
  throw InputError(adv.at.valid() ? adv.at : at, what + parts + " + " + (adv.what.empty() ? widest->name() + "'s reach" : adv.what),
                   adv.remedy.empty() ? fit : adv.remedy + "; or " + fit);
}

void StepLoop::evaluateForces(StepContext& ctx) {
  for (auto& m : sc_.modules) m->contactForces(ctx);
  for (auto& m : sc_.modules) m->bodyForces(ctx);
}

void StepLoop::invalidateList() {
  // Live histories go to the store before the particle arrays change under the list.
  if (sc_.listValid)
    for (auto& m : sc_.modules) m->beforeListChange(sc_.store, sc_.list, sc_.history);
  sc_.listValid = false;
}

void StepLoop::rebuild(bool scheduled) {
  ParticleStore& s = sc_.store;
  // A rebuild outside the schedule (a simulate's start, an insertion, a removal, a balance)
  // keeps x_rebuild, so the next scheduled rebuild comes only once a particle is half a skin
  // from its place at the last scheduled one: up to half a skin plus its displacement d so
  // far from where it is now. Two particles may thus close in by skin + 2 d before it, so
  // this list takes its contact pairs within skin + 2 d (d the largest displacement of any
  // particle), which changes which far pairs it holds, never the forces or their order.
  // When a cutoff that large does not fit the decomposition (a thin subdomain or periodic
  // box), the rebuild is taken as a scheduled one instead.
  double extra = 0;
  if (!scheduled) {
    const Vec3* x = s.x();
    const Vec3* xref = s.col<Vec3>(sc_.fXRef);
    double local = 0, global = 0;
    for (int i = 0; i < s.nOwned(); ++i) local = std::max(local, (x[i] - xref[i]).squaredNorm());
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, sc_.mpi);
    extra = 2 * (std::sqrt(global) + sc_.radiusGrowth);
    const double rmax = sc_.maxRadius();
    if (extra > 0 && !sc_.comm->fitsCutoff(2 * rmax + std::max(listReach(rmax), sc_.skinUsed + extra))) {
      scheduled = true;
      extra = 0;
    }
  }
  invalidateList();
  const MigrateResult lost = sc_.comm->migrate(
      s, &sc_.history, scheduled, [&](int i) { for (auto& m : sc_.modules) m->particleLeaving(s, i); },
      scheduled || !keepLostAtNextRebuild);
  keepLostAtNextRebuild = false;
  // Lost particles are reported by id; NaN positions are failures, not losses.
  bool nanLost = false;
  std::string msg;
  for (std::size_t k = 0; k < lost.lostIds.size(); ++k)
    if (!std::isfinite(lost.lostPositions[k].squaredNorm())) {
      nanLost = true;
      msg = "particle " + std::to_string(lost.lostIds[k]) + " has a non-finite position at step " + std::to_string(sc_.step) +
            ": the run became unstable; reduce the time step";
    }
  failEverywhere(sc_.mpi, nanLost, msg);
  std::int64_t nl = static_cast<std::int64_t>(lost.lostIds.size()), gl = 0;
  MPI_Allreduce(&nl, &gl, 1, MPI_INT64_T, MPI_SUM, sc_.mpi);
  if (gl > 0) {
    sc_.lostParticles += gl;
    lostThisRun_ += gl;
    // The first loss of a simulate is named; a discharging hopper loses particles at every
    // rebuild, so the rest are summed once at the simulate's end.
    if (!lostReported_) {
      std::string ids;
      for (std::size_t k = 0; k < lost.lostIds.size() && k < 5; ++k) ids += " " + std::to_string(lost.lostIds[k]);
      sc_.log.info("step " + std::to_string(sc_.step) + ": " + std::to_string(gl) +
                   " particle(s) left through a fixed boundary and were removed" +
                   (sc_.rank == 0 && !ids.empty() ? " (ids" + ids + ")" : "") +
                   "; later losses of this simulate are summed at its end");
      lostReported_ = true;
    }
  }
  const double rmax = sc_.maxRadius();
  const double reach = listReach(rmax);
  sc_.cutoff = 2 * rmax + reach;
  sc_.comm->checkCutoff(sc_.cutoff);
  // The contact pairs' skin, and the ghosts and bins that reach it (the order's grid below
  // keeps the schedule's cutoff).
  const double contactSkin = sc_.skinUsed + extra;
  const double listCut = 2 * rmax + std::max(reach, contactSkin);
  const Decomposition& d = sc_.comm->decomposition();
  const Vec3 lo = d.subLo() - Vec3::Constant(listCut), hi = d.subHi() + Vec3::Constant(listCut);
  // The canonical order's grid: the global box and the global cutoff, so the order (and the
  // summation order of every particle's contacts) is the same on any rank count.
  // Taken from x_rebuild, which only a scheduled rebuild moves: the order then depends on
  // the skin's schedule alone, not on when a simulate, a resume or a balance rebuilt.
  const CanonicalGrid order{d.lo(), 1.0 / sc_.cutoff};
  if (scheduled) {
    Vec3* xref = s.col<Vec3>(sc_.fXRef);
    for (int i = 0; i < s.nOwned(); ++i) xref[i] = s.x()[i];
    sc_.radiusGrowth = 0;
  }
  s.permuteOwned(NeighborList::spatialOrder(s, order, s.col<Vec3>(sc_.fXRef)));
  sc_.comm->exchangeGhosts(s, listCut);
  const char* inert = nullptr;
#if MELTDEM_THERMAL
  // Melting remnants below the threshold take part in no contact (melting/melting_module.hpp).
  if (sc_.melting) {
    const std::vector<char>& mask = sc_.melting->inertMask(s);
    inert = mask.data();
    sc_.contact->setInert(&mask);
  }
#endif
  sc_.list.build(s, contactSkin, lo, hi, listCut, order, s.col<Vec3>(sc_.fXRef), std::max(reach, contactSkin), inert);
  for (auto& m : sc_.modules) m->afterListBuilt(s, sc_.list, sc_.history, sc_.skinUsed);
  sc_.listValid = true;
  ++sc_.rebuilds;
}

double StepLoop::listReach(double rmax) const {
  // The list holds every pair within contact + skin, and in its far pairs those farther
  // when a module's pairs interact apart (radiation): the rebuild rule stays the skin's.
  double reach = sc_.skinUsed;
  for (const auto& m : sc_.modules) reach = std::max(reach, sc_.skinUsed + m->listReach(rmax));
  return reach;
}

void StepLoop::removeRetired() {
  // Deletion is a per-particle rule on the owner; ghosts elsewhere go with the rebuild.
  std::vector<int> retired;
  for (auto& m : sc_.modules) m->removals(retired);
  int local[2] = {static_cast<int>(retired.size()), 0}, all[2] = {0, 0};
#if MELTDEM_THERMAL
  // A new melting remnant leaves the contacts: the list is rebuilt without it.
  if (sc_.melting) local[1] = sc_.melting->newRemnants();
#endif
  MPI_Allreduce(local, all, 2, MPI_INT, MPI_SUM, sc_.mpi);
  const int global = all[0];
  if (global == 0 && all[1] == 0) return;
  invalidateList();
  ParticleStore& s = sc_.store;
  // Each insertion counts its pieces among them (its melt-out time).
  for (RateInsertionModule* ins : sc_.insertions) ins->retiring(s, retired, sc_.mpi, sc_.time, sc_.dt);
  std::vector<char> remove(static_cast<std::size_t>(s.nOwned()), 0);
  for (int i : retired) remove[static_cast<std::size_t>(i)] = 1;
  for (int i : retired) sc_.history.drop(s.id()[i]);
  s.removeOwned(remove);
  sc_.meltedAway += global;
  rebuild(false);
}

bool StepLoop::addNewParticles() {
  // Every rank holds the same lists (pipeline/module.hpp), so the ids agree without talking.
  bool any = false;
  StepContext ctx = sc_.context();
  for (auto& m : sc_.modules) {
    if (!m->addsParticles()) continue;
    std::vector<NewParticle> fresh;
    m->additions(ctx, fresh);
    if (fresh.empty()) continue;
    if (!any) {
      invalidateList();
      std::int64_t mine = sc_.maxIdSeen;
      MPI_Allreduce(&mine, &sc_.maxIdSeen, 1, MPI_INT64_T, MPI_MAX, sc_.mpi);
    }
    any = true;
    const std::int64_t first = sc_.maxIdSeen + 1;
    for (const NewParticle& p : fresh) {
      const int i = addParticleIfOwned(sc_, p.x, p.v, Vec3::Zero(), p.radius, p.material, false, sc_.maxIdSeen + 1);
      if (i >= 0) m->initialiseAdded(sc_.store, i);
    }
    for (RateInsertionModule* ins : sc_.insertions)
      if (static_cast<Module*>(ins) == m.get()) ins->idsAssigned(first, static_cast<std::int64_t>(fresh.size()));
  }
  return any;
}

void StepLoop::balanceLoad() {
  const cmd::Balance& bal = *sc_.settings.balance;
  ParticleStore& s = sc_.store;
  const int n = s.nOwned();
  std::vector<double> weight(static_cast<std::size_t>(n), 1.0);
  if (bal.weightContacts && sc_.listValid)
    for (int i = 0; i < n; ++i) weight[static_cast<std::size_t>(i)] = 1.0 + sc_.list.partnerCount(i);
  double local = 0;
  for (double w : weight) local += w;
  const double before = imbalanceFactor(sc_.mpi, local);
  if (before <= bal.threshold) return;
  Decomposition& d = sc_.comm->decomposition();
  for (int a = 0; a < 3; ++a) {
    std::vector<double> coord(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) coord[static_cast<std::size_t>(i)] = s.x()[i][a];
    d.setCuts(a, balancedCuts(sc_.mpi, d, a, coord, weight, sc_.cutoff * (1 + 1e-9)));
  }
  rebuild(false);
  const int n2 = s.nOwned();
  double local2 = 0;
  for (int i = 0; i < n2; ++i) local2 += bal.weightContacts ? 1.0 + sc_.list.partnerCount(i) : 1.0;
  const double after = imbalanceFactor(sc_.mpi, local2);
  char b[160];
  std::snprintf(b, sizeof b, "step %lld: load balance %.4g -> %.4g (max/mean %s per rank)", static_cast<long long>(sc_.step),
                before, after, bal.weightContacts ? "contacts+1" : "particles");
  sc_.log.info(b);
}

void StepLoop::runSteps(std::int64_t commandSteps, const std::function<void()>& afterStep) {
  // A resume's --steps / --until-time stops the loop early, but the command keeps its own
  // count: a checkpoint written on the way stores the steps the deck has left, so resuming
  // it runs the deck to its end.
  std::int64_t nSteps = commandSteps;
  if (stopAtStep) nSteps = std::max<std::int64_t>(0, std::min(nSteps, *stopAtStep - sc_.step));
  inSimulate = true;
  stepsLeftInCommand = commandSteps;
  lostThisRun_ = 0;
  lostReported_ = false;
  const WallTimer runTimer;
  const std::int64_t firstStep = sc_.step;
  thermo_.beginRun(nSteps);
  checkpoints_.startOfRun();
  ParticleStore& s = sc_.store;
  // Fields other ranks' contacts read, refreshed on ghosts every step without a rebuild.
  std::vector<FieldId> forward = s.registry().withFlag(kForward);
  for (auto& m : sc_.modules)
    for (FieldId f : m->forwardFields())
      if (std::find(forward.begin(), forward.end(), f) == forward.end()) forward.push_back(f);
  const double skin = sc_.skinUsed;
  // A module's implicit drag (pipeline/module.hpp); the columns are re-read each step
  // because removals and migration may reallocate them.
  FieldId dragField = -1, spinDragField = -1;
  for (auto& m : sc_.modules) {
    if (m->implicitDragField() >= 0) dragField = m->implicitDragField();
    if (m->implicitSpinDragField() >= 0) spinDragField = m->implicitSpinDragField();
  }
  auto implicitDrag = [&] {
    ImplicitDrag d;
    if (dragField >= 0) d.linear = s.col<double>(dragField);
    if (spinDragField >= 0) d.spin = s.col<double>(spinDragField);
    return d;
  };
  double particleSteps = 0;  // owned particles summed over the steps (the rate's numerator)
  bool retiring = false;
  for (auto& m : sc_.modules) retiring = retiring || m->retiresParticles();
  bool adding = false;
  for (auto& m : sc_.modules) adding = adding || m->addsParticles();
  for (std::int64_t k = 0; k < nSteps; ++k) {
    stepsLeftInCommand = commandSteps - k - 1;
    particleSteps += s.nOwned();
    const DriftResult drift = kickAndDrift(s, sc_.dt, s.col<Vec3>(sc_.fXRef), implicitDrag());
    // The overlap of the last force evaluation rides on this reduction (no extra collective);
    // so does the modules' radius growth, which eats into the skin like displacement.
    double growth = 0;
    for (auto& m : sc_.modules) growth = std::max(growth, m->radiusGrowth());
    double local[5] = {drift.maxDisplacement2, drift.nonFinite >= 0 ? 1.0 : 0.0, interruptRequested() ? 1.0 : 0.0,
                       sc_.contact->forces().stats().maxOverlapRatio, growth},
           global[5];
    MPI_Allreduce(local, global, 5, MPI_DOUBLE, MPI_MAX, sc_.mpi);
    if (global[2] > 0) interruptTaken();  // this step ends with the checkpoint: no deadline
    guards_.checkOverlap(global[3], sc_.step);
    sc_.radiusGrowth += global[4];
    ++sc_.step;
    sc_.time = sc_.clock.timeAt(sc_.step);
    if (global[1] > 0) guards_.failNonFinite(drift.nonFinite);
    if (std::sqrt(global[0]) > skin && sc_.listValid) guards_.failOutranSkin();
    // Particles the modules create join before this step's forces (their first half kick
    // then sees them), and a rebuild takes them into the list.
    const bool added = adding && addNewParticles();
    if (std::sqrt(global[0]) + sc_.radiusGrowth > 0.5 * skin) rebuild(true);
    else if (added) rebuild(false);
    else sc_.comm->updateGhosts(s, forward);
    StepContext ctx = sc_.context();
    for (auto& m : sc_.modules) m->contactForces(ctx);
    for (auto& m : sc_.modules) m->afterContacts(ctx);
    for (auto& m : sc_.modules) m->bodyForces(ctx);
    kick(s, sc_.dt, implicitDrag());
    for (auto& m : sc_.modules) m->endOfStep(ctx);
    if (retiring) removeRetired();
    if (sc_.settings.balance && sc_.settings.balance->every > 0 && sc_.step % sc_.settings.balance->every == 0) balanceLoad();
    checkpoints_.periodicOutputs();
    thermo_.maybeWrite(k + 1 == nSteps);
    if (afterStep) afterStep();
    if (global[2] > 0) {
      // A signal arrived (on some rank) during this step: keep the state, then stop.
      const std::string path = checkpoints_.outPath("interrupted_" + std::to_string(sc_.step) + ".h5");
      checkpoints_.writeRestart(path);
      inSimulate = false;
      interrupted = true;
      throw RuntimeFailure("interrupted by a signal at step " + std::to_string(sc_.step) + "; checkpoint written to " + path +
                           "; continue with: meltdem resume " + path);
    }
  }
  inSimulate = false;
  {
    // The last force evaluation of the run has not been checked yet.
    const double ov = sc_.contact->forces().stats().maxOverlapRatio;
    double gov = 0;
    MPI_Allreduce(&ov, &gov, 1, MPI_DOUBLE, MPI_MAX, sc_.mpi);
    guards_.checkOverlap(gov, sc_.step);
  }
  if (lostThisRun_ > 0)
    sc_.log.info("step " + std::to_string(sc_.step) + ": " + std::to_string(lostThisRun_) +
                 " particle(s) left through fixed boundaries during this simulate (" + std::to_string(sc_.lostParticles) +
                 " in the run so far)");
  checkpoints_.endOfRun();
  thermo_.endRun(sc_.step - firstStep, runTimer.seconds(), particleSteps);
}

}  // namespace meltdem
