// Simulation: the live error measures of the log and summary.json (sim/run_errors.hpp), the
// contact time scales behind the dt fractions, and the overlap warning and stop. All of it
// runs on log lines or once per step on numbers the step already reduced, so the hot loop
// pays nothing for it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "contact/timestep_limits.hpp"
#include "core/errors.hpp"
#include "core/features.hpp"
#include "sim/simulation.hpp"

namespace meltdem {

namespace {
std::string pct(double ratio) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", 100 * ratio);
  return b;
}
std::string partnerName(std::int64_t idB) {
  return idB < 0 ? "wall " + std::to_string(-1 - idB) : "particle " + std::to_string(idB);
}
}  // namespace

MechanicsSums Simulation::mechanics() const {
  MechanicsSums s = particleMechanics(store_, gravity_);
  s.elastic = contacts_ ? contacts_->stats().elasticEnergy : 0;
  double local[8] = {s.kinetic, s.rotational, s.elastic, s.potential, s.momentum.x(), s.momentum.y(), s.momentum.z(),
                     s.momentumScale};
  double global[8];
  MPI_Allreduce(local, global, 8, MPI_DOUBLE, MPI_SUM, mpi_);
  MechanicsSums g;
  g.kinetic = global[0];
  g.rotational = global[1];
  g.elastic = global[2];
  g.potential = global[3];
  g.momentum = Vec3(global[4], global[5], global[6]);
  g.momentumScale = global[7];
  return g;
}

Simulation::ContactTimes Simulation::contactTimes(double vPair, double vWall) const {
  ContactTimes t;
  for (int i = 0; i < store_.nOwned(); ++i) {
    if (store_.fixedFlag()[i]) continue;  // a fixed particle neither vibrates nor impacts
    const int mi = static_cast<int>(store_.material()[i]);
    const auto& m = materials_->materials[static_cast<std::size_t>(mi)];
    const double r = store_.radius()[i], mass = store_.mass()[i];
    t.rayleigh = std::min(t.rayleigh, contact::rayleighTime(r, m.density, m.youngsModulus, m.poissonsRatio));
    // Two equal spheres of this kind: the shortest contact it can have with its own kind.
    if (vPair > 0) t.hertz = std::min(t.hertz, contact::hertzContactTime(0.5 * mass, 0.5 * r, materials_->particlePair(mi, mi).Estar, vPair));
    if (vWall > 0)
      for (const auto& w : walls_) t.hertz = std::min(t.hertz, contact::hertzContactTime(mass, r, materials_->wallPair(mi, w.material).Estar, vWall));
  }
  double buf[2] = {t.rayleigh, t.hertz}, g[2];
  MPI_Allreduce(buf, g, 2, MPI_DOUBLE, MPI_MIN, mpi_);
  return {g[0], g[1]};
}

Simulation::LiveSample Simulation::liveSample() {
  LiveSample s;
  s.mech = mechanics();
  double vmax = 0;
  for (int i = 0; i < store_.nOwned(); ++i)
    if (!store_.fixedFlag()[i]) vmax = std::max(vmax, store_.v()[i].norm());
  double local[3] = {vmax, contacts_ ? contacts_->stats().maxOverlapRatio : 0.0, static_cast<double>(store_.nOwned())};
  double gmax[2], gn = 0;
  MPI_Allreduce(local, gmax, 2, MPI_DOUBLE, MPI_MAX, mpi_);
  MPI_Allreduce(&local[2], &gn, 1, MPI_DOUBLE, MPI_SUM, mpi_);
  s.particles = gn;
  s.maxOverlapRatio = gmax[1];
  const auto count = static_cast<std::int64_t>(gn);
  if (!errors_.hasReference || errors_.referenceCount != count) errors_.reference(s.mech, count);
  s.drift = errors_.sample(s.mech);
  // The fastest particle meets an equal one head on at twice its speed, a wall at its speed.
  if (materials_) {
    const ContactTimes t = contactTimes(2 * gmax[0], gmax[0]);
    s.dtRayleigh = t.rayleigh < 1e300 ? dt_ / t.rayleigh : 0;
    s.dtHertz = t.hertz < 1e300 ? dt_ / t.hertz : 0;
  }
  if constexpr (kThermal) if (heat_) {  // books() lives in the thermal module
    const double lim = heat_->stabilityLimit();
    s.dtThermal = lim > 0 && lim < 1e300 ? dt_ / lim : 0;
    s.books = heat_->books(mpi_, store_);
    errors_.noteBooks(s.books.energyError(), heat_->melting() ? s.books.massError() : 0.0);
  }
  errors_.noteDtFractions(s.dtRayleigh, s.dtHertz, s.dtThermal);
  return s;
}

void Simulation::checkOverlap(double globalMaxRatio, std::int64_t step) {
  if (!(globalMaxRatio <= maxOverlapRatio_)) maxOverlapRatio_ = globalMaxRatio;
  const double warnAt = checkTs_.maximumOverlap, stopAt = 0.5;
  const bool stop = globalMaxRatio > stopAt;
  if (!stop && (overlapWarned_ || !(globalMaxRatio > warnAt))) return;
  // Rare (once per run, or the end of it): find the rank holding the worst pair.
  struct {
    double ratio;
    int rank;
  } mine{contacts_->stats().maxOverlapRatio, rank_}, worst{};
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE_INT, MPI_MAXLOC, mpi_);
  std::int64_t ids[2] = {contacts_->stats().maxOverlapIdA, contacts_->stats().maxOverlapIdB};
  MPI_Bcast(ids, 2, MPI_INT64_T, worst.rank, mpi_);
  std::ostringstream s;
  s << "overlap of " << pct(worst.ratio) << " % of the radius between particle " << ids[0] << " and " << partnerName(ids[1])
    << " at step " << step;
  if (stop) {
    s << " (the limit is " << pct(stopAt) << " %): the contacts are far too soft for this impact; "
      << "reduce simulation_timestep, raise youngsModulus or lower the velocities"
      << (heat_ && heat_->melting() ? " (a melting remnant: raise minimum_radius)" : "");
    failEverywhere(rank_ == worst.rank, s.str());
  }
  overlapWarned_ = true;
  log_.warn(s.str() + " exceeds check_timestep maximum_overlap " + pct(warnAt) +
            " %; results lose accuracy (Hertz holds for small overlaps): raise youngsModulus or lower the velocities" +
            " (warned once per run)");
}

}  // namespace meltdem
