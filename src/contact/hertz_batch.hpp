#pragma once
// The Hertz-Mindlin law of contact_law_impl.hpp evaluated for a batch of touching
// particle-particle pairs at once, in structure-of-arrays lanes that the compiler turns
// into SIMD (AVX-512, AVX2 or the baseline SSE2, chosen at run time on x86-64). Same operations in the
// same order as evaluateT<Hertz, T, R>, branches turned into selects and compiled without
// contraction into FMA, so every lane gives the scalar law's bits on any ISA: results do
// not depend on the machine, the lane a pair lands in, or the rank count.
//
// The caller fills the inputs of lanes [0, n), calls hertzBatch, reads the outputs. One
// batch is a plain struct (no particles, no lists), testable alone
// (tests/unit/test_hertz_batch.cpp compares it with evaluateT bit for bit).
#include "contact/contact_law.hpp"

namespace meltdem::contact {

struct HertzBatch {
  static constexpr int kLanes = 64;  // 64 lanes x 42 arrays x 8 B = 21 KiB: stays in L1
  // Inputs. d = x_a - x_b (periodic shift included); radii; masses; mOverride > 0 replaces
  // m* (a pair with one fixed particle takes the free one's mass).
  alignas(64) double dx[kLanes], dy[kLanes], dz[kLanes];
  alignas(64) double ra[kLanes], rb[kLanes], ma[kLanes], mb[kLanes], mOverride[kLanes];
  alignas(64) double vax[kLanes], vay[kLanes], vaz[kLanes], vbx[kLanes], vby[kLanes], vbz[kLanes];
  alignas(64) double wax[kLanes], way[kLanes], waz[kLanes], wbx[kLanes], wby[kLanes], wbz[kLanes];
  // Pair parameters: E*, G*, damp = -2 sqrt(5/6) beta dampingScale, dampRatio = gt / gn,
  // mu, rolling friction.
  alignas(64) double Estar[kLanes], Gstar[kLanes], damp[kLanes], dampRatio[kLanes], mu[kLanes], muRoll[kLanes];
  // Tangential spring: read and written (history model only).
  alignas(64) double hx[kLanes], hy[kLanes], hz[kLanes];
  // Outputs: force on a, torques on a and b, overlap, overlap / smaller radius, contact
  // radius, elastic energy.
  alignas(64) double fx[kLanes], fy[kLanes], fz[kLanes];
  alignas(64) double tax[kLanes], tay[kLanes], taz[kLanes], tbx[kLanes], tby[kLanes], tbz[kLanes];
  alignas(64) double overlap[kLanes], ratio[kLanes], contactRadius[kLanes], energy[kLanes];
};

// damp of a pair's parameters, computed as evaluateT does.
inline double hertzDamp(const PairParams& p) {
  return -detail::kTwoSqrtFiveSixths * p.beta * p.dampingScale;
}

// Instruction sets the batch is compiled for (x86-64; elsewhere only Baseline).
enum class SimdIsa { Baseline, Avx2, Avx512 };
bool isaAvailable(SimdIsa isa);  // this CPU can run it
SimdIsa bestIsa();               // the widest available (checked once)
const char* isaName(SimdIsa isa);

// Evaluates lanes [0, n) (n <= kLanes; every lane must touch: |d| < ra + rb).
void hertzBatch(HertzBatch& b, int n, double dt, cmd::TangentialModel t, cmd::RollingModel r,
                SimdIsa isa = bestIsa());

}  // namespace meltdem::contact
