#include "sim/run_errors.hpp"

#include <algorithm>
#include <cmath>

namespace meltdem {

namespace {
// Worst absolute value so far; a NaN is the worst possible value and stays.
void keepWorst(double& w, double v) {
  if (std::isnan(w)) return;
  w = std::isnan(v) ? v : std::max(w, std::abs(v));
}
}  // namespace

MechanicsSums particleMechanics(const ParticleStore& store, const Vec3& gravity) {
  MechanicsSums s;
  const int n = store.nOwned();
  const Vec3* x = store.x();
  const Vec3* v = store.v();
  const Vec3* w = store.omega();
  const double* m = store.mass();
  const double* r = store.radius();
  for (int i = 0; i < n; ++i) {
    s.kinetic += 0.5 * m[i] * v[i].squaredNorm();
    s.rotational += 0.2 * m[i] * r[i] * r[i] * w[i].squaredNorm();
    s.potential -= m[i] * gravity.dot(x[i]);
    s.momentum += m[i] * v[i];
    s.momentumScale += m[i] * v[i].norm();
  }
  return s;
}

void ErrorTracker::reference(const MechanicsSums& s, std::int64_t particles) {
  hasReference = true;
  energyRef = s.mechanical();
  energyScale = s.kinetic + s.rotational + s.elastic;
  peakKinetic = s.kinetic + s.rotational;
  momentumRef = s.momentum;
  momentumScale = s.momentumScale;
  referenceCount = particles;
}

ErrorTracker::Drifts ErrorTracker::sample(const MechanicsSums& s) {
  peakKinetic = std::max(peakKinetic, s.kinetic + s.rotational);
  momentumScale = std::max(momentumScale, s.momentumScale);
  const double eScale = std::max(energyScale, peakKinetic);
  Drifts d;
  if (eScale > 0) d.mechEnergy = (s.mechanical() - energyRef) / eScale;
  if (momentumScale > 0) d.momentum = (s.momentum - momentumRef).norm() / momentumScale;
  keepWorst(worstMechDrift, d.mechEnergy);
  keepWorst(worstMomentumDrift, d.momentum);
  return d;
}

void ErrorTracker::noteDtFractions(double rayleigh, double hertz, double thermal) {
  keepWorst(worstDtRayleigh, rayleigh);
  keepWorst(worstDtHertz, hertz);
  keepWorst(worstDtThermal, thermal);
}

void ErrorTracker::noteBooks(double energyError, double massError) {
  keepWorst(worstEnergyError, energyError);
  keepWorst(worstMassError, massError);
}

std::vector<double> ErrorTracker::pack() const {
  return {hasReference ? 1.0 : 0.0, energyRef, energyScale, peakKinetic, momentumRef.x(), momentumRef.y(), momentumRef.z(),
          momentumScale, static_cast<double>(referenceCount), worstMechDrift, worstMomentumDrift, worstEnergyError,
          worstMassError, worstDtRayleigh, worstDtHertz, worstDtThermal};
}

void ErrorTracker::unpack(const std::vector<double>& v) {
  if (v.size() != pack().size()) return;  // older checkpoint: start the books afresh
  hasReference = v[0] != 0;
  energyRef = v[1];
  energyScale = v[2];
  peakKinetic = v[3];
  momentumRef = Vec3(v[4], v[5], v[6]);
  momentumScale = v[7];
  referenceCount = static_cast<std::int64_t>(v[8]);
  worstMechDrift = v[9];
  worstMomentumDrift = v[10];
  worstEnergyError = v[11];
  worstMassError = v[12];
  worstDtRayleigh = v[13];
  worstDtHertz = v[14];
  worstDtThermal = v[15];
}

}  // namespace meltdem
