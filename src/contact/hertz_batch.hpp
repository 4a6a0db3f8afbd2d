#pragma once
// The Hertz-Mindlin law (contact::law<Hertz, T, R> of contact_law_impl.hpp, from the centre
// offset through pairGeometry, or from a wall's overlap and normal through wallGeometry)
// over a batch of touching particle-particle pairs or particle-wall contacts, in
// structure-of-arrays lanes that the compiler turns into SIMD (AVX-512, AVX2 or the baseline
// SSE2, chosen at run time on x86-64). hertz_batch.cpp is compiled without FMA contraction,
// so every lane gives the scalar law's bits on any ISA: results do not depend on the
// machine, the lane a pair lands in, or the rank count.
//
// The caller fills the inputs of lanes [0, n), calls hertzBatch, reads the outputs. One
// batch is a plain struct (no particles, no lists), testable alone
// (tests/unit/test_hertz_batch.cpp compares it with evaluateT bit for bit).
#include "contact/contact_law.hpp"

namespace meltdem::contact {

struct HertzBatch {
  static constexpr int kLanes = 64;  // 64 lanes x 43 arrays x 8 B = 21.5 KiB: stays in L1
  // Inputs. d = x_a - x_b (periodic shift included); radii; masses; fixed flags (1 or 0).
  alignas(64) double dx[kLanes], dy[kLanes], dz[kLanes];
  alignas(64) double ra[kLanes], rb[kLanes], ma[kLanes], mb[kLanes], fixedA[kLanes], fixedB[kLanes];
  alignas(64) double vax[kLanes], vay[kLanes], vaz[kLanes], vbx[kLanes], vby[kLanes], vbz[kLanes];
  alignas(64) double wax[kLanes], way[kLanes], waz[kLanes], wbx[kLanes], wby[kLanes], wbz[kLanes];
  // Pair parameters, the fields of LawParams (lawParams<Hertz>).
  alignas(64) double Estar[kLanes], Gstar[kLanes], damp[kLanes], dampRatio[kLanes], mu[kLanes], muRoll[kLanes];
  // Tangential spring: read and written (history model only).
  alignas(64) double hx[kLanes], hy[kLanes], hz[kLanes];
  // Outputs: force on a, torques on a and b, overlap, overlap / smaller radius, contact
  // radius, elastic energy.
  alignas(64) double fx[kLanes], fy[kLanes], fz[kLanes];
  alignas(64) double tax[kLanes], tay[kLanes], taz[kLanes], tbx[kLanes], tby[kLanes], tbz[kLanes];
  alignas(64) double overlap[kLanes], ratio[kLanes], contactRadius[kLanes], energy[kLanes];

  // Lane k's (or every lane's) pair parameters.
  void setParams(int k, const LawParams& p) {
    Estar[k] = p.Estar;
    Gstar[k] = p.Gstar;
    damp[k] = p.damp;
    dampRatio[k] = p.dampRatio;
    mu[k] = p.mu;
    muRoll[k] = p.muRoll;
  }
  void setParamsAll(const LawParams& p) {
    for (int k = 0; k < kLanes; ++k) setParams(k, p);
  }
  // Lane k's velocities (linear and angular, of a and of b) and tangential spring.
  void setMotion(int k, const Vec3& va, const Vec3& vb, const Vec3& wa, const Vec3& wb) {
    vax[k] = va.x();
    vay[k] = va.y();
    vaz[k] = va.z();
    vbx[k] = vb.x();
    vby[k] = vb.y();
    vbz[k] = vb.z();
    wax[k] = wa.x();
    way[k] = wa.y();
    waz[k] = wa.z();
    wbx[k] = wb.x();
    wby[k] = wb.y();
    wbz[k] = wb.z();
  }
  void setSpring(int k, const Vec3& h) {
    hx[k] = h.x();
    hy[k] = h.y();
    hz[k] = h.z();
  }
};

// Instruction sets the batch is compiled for (x86-64; elsewhere only Baseline).
enum class SimdIsa { Baseline, Avx2, Avx512 };
bool isaAvailable(SimdIsa isa);  // this CPU can run it
SimdIsa bestIsa();               // the widest available (checked once)
const char* isaName(SimdIsa isa);

// Evaluates lanes [0, n) (n <= kLanes; every lane must touch: |d| < ra + rb). Defined in
// hertz_batch.cpp for every tangential x rolling model.
template <cmd::TangentialModel T, cmd::RollingModel R>
void hertzBatch(HertzBatch& b, int n, double dt, SimdIsa isa = bestIsa());

// The same law for particle-wall contacts (wallGeometry: the wall of infinite radius and
// mass). Per lane the caller fills overlap (> 0, an input here), d = the unit normal from
// the wall to the particle, the particle's ra, ma, va, wa, the wall's surface velocity at the
// contact in vb and its angular velocity in wb, the parameters and the spring; rb, mb and
// the fixed flags are not read. Outputs as for pairs (torque b is the law's torque on the
// wall), with ratio = overlap / ra.
template <cmd::TangentialModel T, cmd::RollingModel R>
void hertzWallBatch(HertzBatch& b, int n, double dt, SimdIsa isa = bestIsa());

}  // namespace meltdem::contact
