#include "sim/run_guards.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "contact/timestep_limits.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "parallel/fail_everywhere.hpp"

namespace meltdem {

namespace {
std::string pct(double ratio) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", 100 * ratio);
  return b;
}
// The partner of an overlap: a particle id, or -1 - the wall's index, named by its deck id.
std::string partnerName(std::int64_t idB, const WallList& walls) {
  if (idB >= 0) return "particle " + std::to_string(idB);
  const auto k = static_cast<std::size_t>(-1 - idB);
  return k < walls.size() ? "wall " + walls[k]->name() : "wall " + std::to_string(k);
}
}  // namespace

void RunGuards::checkTimestep() {
  const SceneSettings& set = sc_.settings;
  const ParticleStore& s = sc_.store;
  const double dt = sc_.dt;
  // Smallest Rayleigh time over the particles present, and the Hertz contact time at the
  // highest speed we can foresee (twice the fastest particle, or a fall through the domain).
  double vmax = 0;
  for (int i = 0; i < s.nOwned(); ++i) vmax = std::max(vmax, s.v()[i].stableNorm());
  double gv = 0;
  MPI_Allreduce(&vmax, &gv, 1, MPI_DOUBLE, MPI_MAX, sc_.mpi);
  double fall = 0;
  const double g = set.gravity.stableNorm();  // norm() overflows (and hides the fall) above 1e154
  if (g > 0) {
    const Vec3 ext = set.domain->high - set.domain->low;
    fall = std::sqrt(2 * g * std::abs(ext.dot(set.gravity / g)));
  }
  // Particles still to be charged enter at their own speed, and count as if present.
  for (const auto& mod : sc_.modules)
    for (const Module::ParticleToCome& p : mod->particlesToCome()) gv = std::max(gv, p.speed);
  const double vImpact = std::max(2 * gv, fall);
  const ContactTimes times = contactTimes(vImpact, vImpact);
  const double tRay = times.rayleigh, tHertz = times.hertz;
  if (tRay >= 1e300) return;  // no particles, now or to come
  std::ostringstream m;
  m << "time step " << fmtG(dt) << " s = " << fmtG(dt / tRay, 3) << " x Rayleigh time (" << fmtG(tRay) << " s)";
  if (tHertz < 1e300) m << ", " << fmtG(dt / tHertz, 3) << " x Hertz contact time (" << fmtG(tHertz) << " s at " << fmtG(vImpact, 3) << " m/s)";
  sc_.log.info(m.str());
  const SourceLoc& where = set.timestep->loc;
  const cmd::CheckTimestep& ck = set.checkTs;
  if (dt > tRay)
    throw InputError(where, "simulation_timestep " + fmtG(dt) + " s exceeds the Rayleigh time " + fmtG(tRay) + " s: the run would blow up",
                     "use a time step below " + fmtG(ck.rayleighFraction * tRay) + " s (rayleigh_fraction " +
                         fmtG(ck.rayleighFraction) + "), or soften youngsModulus");
  if (dt > tHertz)
    throw InputError(where, "simulation_timestep " + fmtG(dt) + " s exceeds the Hertz contact time " + fmtG(tHertz) + " s at an impact speed of " +
                                fmtG(vImpact, 3) + " m/s: contacts would be missed",
                     "use a time step below " + fmtG(ck.hertzFraction * tHertz) + " s (hertz_fraction " + fmtG(ck.hertzFraction) +
                         "), lower the particle velocities, or soften youngsModulus (the contact time grows as E^-2/5)");
  if (dt > ck.rayleighFraction * tRay)
    sc_.log.warnOnce(where.str() + ":rayleigh", where.str() + ": time step is " + fmtG(dt / tRay, 3) + " of the Rayleigh time, above rayleigh_fraction " + fmtG(ck.rayleighFraction));
  if (dt > ck.hertzFraction * tHertz)
    sc_.log.warnOnce(where.str() + ":hertz", where.str() + ": time step is " + fmtG(dt / tHertz, 3) + " of the Hertz contact time, above hertz_fraction " + fmtG(ck.hertzFraction));
  checkMeltingRemnants(tRay);
}

void RunGuards::checkMeltingRemnants(double tRayInserted) {
#if MELTDEM_THERMAL
  // A melting particle shrinks down to the deletion radius, and its Rayleigh time shrinks
  // with it (t_R is proportional to r): the remnant just above the threshold is the
  // stiffest body of the run. Only a warning: remnants spend a short time near the
  // threshold and are seldom loaded; if one is squeezed while unresolved, the overlap guard
  // stops the run naming it.
  if (!sc_.melting || tRayInserted >= 1e300) return;
  const ParticleStore& s = sc_.store;
  const MaterialTable& mats = sc_.contact->materials();
  const cmd::CheckTimestep& ck = sc_.settings.checkTs;
  const double dt = sc_.dt;
  const double rDel = sc_.melting->deletionRadius();
  double tRay = 1e300;
  for (int i = 0; i < s.nOwned(); ++i) {
    if (s.fixedFlag()[i]) continue;
    const auto& m = mats.materials[static_cast<std::size_t>(s.material()[i])];
    tRay = std::min(tRay, contact::rayleighTime(std::min(rDel, s.radius()[i]), m.density, m.youngsModulus, m.poissonsRatio));
  }
  for (const auto& mod : sc_.modules)
    for (const Module::ParticleToCome& p : mod->particlesToCome()) {
      const auto& m = mats.materials[static_cast<std::size_t>(p.material)];
      tRay = std::min(tRay, contact::rayleighTime(std::min(rDel, p.radius), m.density, m.youngsModulus, m.poissonsRatio));
    }
  double g = 1e300;
  MPI_Allreduce(&tRay, &g, 1, MPI_DOUBLE, MPI_MIN, sc_.mpi);
  if (g >= 1e300) return;
  const double rOk = rDel * dt / (ck.rayleighFraction * g);  // t_R scales with r
  const SourceLoc& where = sc_.melting->config().loc;
  const std::string what = "melting particles collide down to the threshold radius " + fmtG(rDel) + " m, where the Rayleigh time is " + fmtG(g) +
                           " s, and the time step is " + fmtG(dt / g, 3) + " of it";
  const std::string fix = "raise minimum_radius to " + fmtG(rOk, 3) + " m (or minimum_volume to " +
                          fmtG(4.0 / 3.0 * M_PI * rOk * rOk * rOk, 3) + " m^3), or use a time step below " +
                          fmtG(ck.rayleighFraction * g) + " s";
  if (dt > ck.rayleighFraction * g)
    sc_.log.warnOnce(where.str() + ":remnant", where.str() + ": " + what + (dt > g ? " (above 1: a loaded remnant would be unstable)" : "") +
                 ", above rayleigh_fraction " + fmtG(ck.rayleighFraction) + "; " + fix);
#else
  (void)tRayInserted;
#endif
}

RunGuards::ContactTimes RunGuards::contactTimes(double vPair, double vWall) const {
  ContactTimes t;
  const ParticleStore& s = sc_.store;
  const MaterialTable& mats = sc_.contact->materials();
  for (int i = 0; i < s.nOwned(); ++i) {
    if (s.fixedFlag()[i]) continue;  // a fixed particle neither vibrates nor impacts
    const int mi = static_cast<int>(s.material()[i]);
    const auto& m = mats.materials[static_cast<std::size_t>(mi)];
    const double r = s.radius()[i], mass = s.mass()[i];
    t.rayleigh = std::min(t.rayleigh, contact::rayleighTime(r, m.density, m.youngsModulus, m.poissonsRatio));
    // Two equal spheres of this kind: the shortest contact it can have with its own kind.
    if (vPair > 0) t.hertz = std::min(t.hertz, contact::hertzContactTime(0.5 * mass, 0.5 * r, mats.particlePair(mi, mi).Estar, vPair));
    if (vWall > 0)
      for (const auto& w : sc_.settings.walls)
        t.hertz = std::min(t.hertz, contact::hertzContactTime(mass, r, mats.wallPair(mi, w->material()).Estar, vWall));
  }
  // The kinds still to be charged, on every rank alike (each rank runs the same modules).
  for (const auto& mod : sc_.modules)
    for (const Module::ParticleToCome& p : mod->particlesToCome()) {
      const auto& m = mats.materials[static_cast<std::size_t>(p.material)];
      const double mass = 4.0 / 3.0 * M_PI * p.radius * p.radius * p.radius * m.density;
      t.rayleigh = std::min(t.rayleigh, contact::rayleighTime(p.radius, m.density, m.youngsModulus, m.poissonsRatio));
      if (vPair > 0) t.hertz = std::min(t.hertz, contact::hertzContactTime(0.5 * mass, 0.5 * p.radius, mats.particlePair(p.material, p.material).Estar, vPair));
      if (vWall > 0)
        for (const auto& w : sc_.settings.walls)
          t.hertz = std::min(t.hertz, contact::hertzContactTime(mass, p.radius, mats.wallPair(p.material, w->material()).Estar, vWall));
    }
  double buf[2] = {t.rayleigh, t.hertz}, g[2];
  MPI_Allreduce(buf, g, 2, MPI_DOUBLE, MPI_MIN, sc_.mpi);
  return {g[0], g[1]};
}

void RunGuards::checkOverlap(double globalMaxRatio, std::int64_t step) {
  if (!(globalMaxRatio <= maxOverlapRatio)) maxOverlapRatio = globalMaxRatio;
  const double warnAt = sc_.settings.checkTs.maximumOverlap, stopAt = 0.5;
  const bool stop = globalMaxRatio > stopAt;
  if (!stop && (overlapWarned_ || !(globalMaxRatio > warnAt))) return;
  // Rare (once per run, or the end of it): find the rank holding the worst pair.
  const ContactStats& st = sc_.contact->forces().stats();
  struct {
    double ratio;
    int rank;
  } mine{st.maxOverlapRatio, sc_.rank}, worst{};
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE_INT, MPI_MAXLOC, sc_.mpi);
  std::int64_t ids[2] = {st.maxOverlapIdA, st.maxOverlapIdB};
  MPI_Bcast(ids, 2, MPI_INT64_T, worst.rank, sc_.mpi);
  std::ostringstream m;
  m << "overlap of " << pct(worst.ratio) << " % of the radius between particle " << ids[0] << " and "
    << partnerName(ids[1], sc_.contact->forces().walls())
    << " at step " << step;
  if (stop) {
    m << " (the limit is " << pct(stopAt) << " %): the contacts are far too soft for this impact; "
      << "reduce simulation_timestep, raise youngsModulus or lower the velocities"
      << (sc_.melting ? " (a melting remnant: raise minimum_radius)" : "");
    failEverywhere(sc_.mpi, sc_.rank == worst.rank, m.str());
  }
  overlapWarned_ = true;
  sc_.log.warn(m.str() + " exceeds check_timestep maximum_overlap " + pct(warnAt) +
               " %; results lose accuracy (Hertz holds for small overlaps): raise youngsModulus or lower the velocities" +
               " (warned once per run)");
}

void RunGuards::checkStart(const SourceLoc& loc, double skin) {
  const ContactStats& st = sc_.contact->forces().stats();
  struct {
    double value;
    int rank;
  } mine{st.maxOverlapRatio, sc_.rank}, worst{};
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE_INT, MPI_MAXLOC, sc_.mpi);
  const double stopAt = 0.5;
  if (worst.value > stopAt) {
    std::int64_t ids[2] = {st.maxOverlapIdA, st.maxOverlapIdB};
    MPI_Bcast(ids, 2, MPI_INT64_T, worst.rank, sc_.mpi);
    std::ostringstream m;
    m << "particle " << ids[0] << " and " << partnerName(ids[1], sc_.contact->forces().walls()) << " overlap by "
      << pct(worst.value)
      << " % of the radius before the first step (the limit is " << pct(stopAt) << " %)";
    throw InputError(loc, m.str(),
                     "two particles were created in one place or a particle inside a wall: move them apart "
                     "(create_particle position, read_particles, the insertion region against the walls)");
  }
  // The drift of the first step, x += dt (v + dt/2 F/m), against the skin.
  ParticleStore& s = sc_.store;
  const double dt = sc_.dt;
  mine = {0, sc_.rank};
  std::int64_t fastest = -1;
  for (int i = 0; i < s.nOwned(); ++i) {
    if (s.fixedFlag()[i]) continue;
    const double d = dt * (s.v()[i] + (0.5 * dt / s.mass()[i]) * s.force()[i]).norm();
    if (!(d <= mine.value)) mine.value = d, fastest = s.id()[i];
  }
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE_INT, MPI_MAXLOC, sc_.mpi);
  if (worst.value <= skin) return;
  MPI_Bcast(&fastest, 1, MPI_INT64_T, worst.rank, sc_.mpi);
  std::ostringstream m;
  m << "particle " << fastest << " would move " << fmtG(worst.value) << " m in its first step, "
    << fmtG(worst.value / skin) << " times the neighbour skin of " << fmtG(skin) << " m";
  throw InputError(loc, m.str(),
                   "lower its velocity, reduce simulation_timestep below " + fmtG(dt * skin / worst.value) +
                       " s, or raise neighbor_skin");
}

void RunGuards::failNonFinite(int bad) {
  std::string msg;
  if (bad >= 0) {
    std::ostringstream m;
    m << "particle " << sc_.store.id()[bad] << " at (" << sc_.store.x()[bad].transpose()
      << ") has a non-finite position or velocity at step " << sc_.step
      << ": the run became unstable; reduce simulation_timestep or soften youngsModulus";
    msg = m.str();
  }
  failEverywhere(sc_.mpi, bad >= 0, msg);
}

void RunGuards::failOutranSkin() {
  // A particle outran the skin within one rebuild interval: contacts may have been missed.
  const ParticleStore& s = sc_.store;
  const Vec3* x = s.x();
  const Vec3* xref = s.col<Vec3>(sc_.fXRef);
  const double skin = sc_.skinUsed;
  int who = -1;
  for (int i = 0; i < s.nOwned(); ++i)
    if ((x[i] - xref[i]).squaredNorm() > skin * skin) who = i;
  std::string msg;
  if (who >= 0) {
    std::ostringstream m;
    m << "particle " << s.id()[who] << " at (" << x[who].transpose() << ") moved " << (x[who] - xref[who]).norm()
      << " m in one step at step " << sc_.step << ", more than the neighbor skin (" << skin
      << " m); reduce simulation_timestep or enlarge neighbor_skin";
    msg = m.str();
  }
  failEverywhere(sc_.mpi, who >= 0, msg);
}

MechanicsSums RunGuards::mechanics() const {
  MechanicsSums s = particleMechanics(sc_.store, sc_.settings.gravity);
  const ContactForces* cf = sc_.contact->forcesIfAny();
  s.elastic = cf ? cf->stats().elasticEnergy : 0;
  double local[8] = {s.kinetic, s.rotational, s.elastic, s.potential, s.momentum.x(), s.momentum.y(), s.momentum.z(),
                     s.momentumScale};
  double global[8];
  MPI_Allreduce(local, global, 8, MPI_DOUBLE, MPI_SUM, sc_.mpi);
  MechanicsSums g;
  g.kinetic = global[0];
  g.rotational = global[1];
  g.elastic = global[2];
  g.potential = global[3];
  g.momentum = Vec3(global[4], global[5], global[6]);
  g.momentumScale = global[7];
  return g;
}

RunGuards::LiveSample RunGuards::liveSample() {
  LiveSample ls;
  const ParticleStore& s = sc_.store;
  ls.mech = mechanics();
  double vmax = 0;
  for (int i = 0; i < s.nOwned(); ++i)
    if (!s.fixedFlag()[i]) vmax = std::max(vmax, s.v()[i].norm());
  const ContactForces* cf = sc_.contact->forcesIfAny();
  double local[3] = {vmax, cf ? cf->stats().maxOverlapRatio : 0.0, static_cast<double>(s.nOwned())};
  double gmax[2], gn = 0;
  MPI_Allreduce(local, gmax, 2, MPI_DOUBLE, MPI_MAX, sc_.mpi);
  MPI_Allreduce(&local[2], &gn, 1, MPI_DOUBLE, MPI_SUM, sc_.mpi);
  ls.particles = gn;
  ls.maxOverlapRatio = gmax[1];
  const auto count = static_cast<std::int64_t>(gn);
  if (!errors.hasReference || errors.referenceCount != count) errors.reference(ls.mech, count);
  ls.drift = errors.sample(ls.mech);
  // The fastest particle meets an equal one head on at twice its speed, a wall at its speed.
  if (sc_.contact->hasMaterials()) {
    const ContactTimes t = contactTimes(2 * gmax[0], gmax[0]);
    ls.dtRayleigh = t.rayleigh < 1e300 ? sc_.dt / t.rayleigh : 0;
    ls.dtHertz = t.hertz < 1e300 ? sc_.dt / t.hertz : 0;
  }
  double dtModules = 0;
  for (auto& m : sc_.modules) {
    ModuleSample ms;
    m->sample(s, sc_.mpi, ms);
    if (ms.books) errors.noteBooks(ms.energyError, ms.massError);
    dtModules = std::max(dtModules, ms.dtFraction);
    ls.modules.push_back(std::move(ms));
  }
  errors.noteDtFractions(ls.dtRayleigh, ls.dtHertz, dtModules);
  return ls;
}

}  // namespace meltdem
