// The lanes of hertz_batch.hpp. Compiled with -ffp-contract=off -fno-math-errno
// -fno-trapping-math -fopenmp-simd (CMakeLists.txt): no FMA contraction, so SIMD lanes and
// the scalar law agree to the bit; sqrt without the errno call and selects over values
// computed unconditionally, so the loop vectorises.
#include "contact/hertz_batch.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#define MELTDEM_X86_SIMD 1
#else
#define MELTDEM_X86_SIMD 0
#endif

namespace meltdem::contact {
namespace {

// Lane i: pairGeometry (Wall: wallGeometry), then law<Hertz, T, R>, on the lane's components.
template <bool Wall, cmd::TangentialModel T, cmd::RollingModel R>
[[gnu::always_inline]] inline void lane(HertzBatch& b, int i, double dt) {
  const double ra = b.ra[i], rb = Wall ? 0.0 : b.rb[i];
  const Geometry g = Wall ? wallGeometry(b.overlap[i], {b.dx[i], b.dy[i], b.dz[i]}, ra, b.ma[i])
                          : pairGeometry({b.dx[i], b.dy[i], b.dz[i]}, ra, rb, b.ma[i], b.mb[i],
                                         b.fixedA[i] != 0, b.fixedB[i] != 0);
  const LawParams p{b.Estar[i], b.Gstar[i], b.damp[i], b.dampRatio[i], b.mu[i], b.muRoll[i], 0.0};
  D3 xi{0, 0, 0};
  if constexpr (T == cmd::TangentialModel::History) xi = {b.hx[i], b.hy[i], b.hz[i]};
  const LawResult r = law<cmd::NormalModel::Hertz, T, R>(
      p, g, {b.vax[i], b.vay[i], b.vaz[i]}, {b.vbx[i], b.vby[i], b.vbz[i]},
      {b.wax[i], b.way[i], b.waz[i]}, {b.wbx[i], b.wby[i], b.wbz[i]}, xi, dt);
  if constexpr (T == cmd::TangentialModel::History) {
    b.hx[i] = xi.x;
    b.hy[i] = xi.y;
    b.hz[i] = xi.z;
  }
  b.fx[i] = r.force.x;
  b.fy[i] = r.force.y;
  b.fz[i] = r.force.z;
  b.tax[i] = r.torqueA.x;
  b.tay[i] = r.torqueA.y;
  b.taz[i] = r.torqueA.z;
  b.tbx[i] = r.torqueB.x;
  b.tby[i] = r.torqueB.y;
  b.tbz[i] = r.torqueB.z;
  b.overlap[i] = g.overlap;
  b.ratio[i] = Wall ? g.overlap / ra : g.overlap / (ra < rb ? ra : rb);
  b.contactRadius[i] = r.contactRadius;
  b.energy[i] = r.energy;
}

// The lane is a function of its own, not the loop body: with the lane's aggregates (passed
// by reference) declared in the body of the `omp simd` loop itself, GCC 12 does not
// vectorise it ("no vectype" for the loads; OpenMP lowering, which runs before inlining,
// privatises such variables per lane); declared in the inlined callee they become scalars.
template <bool Wall, cmd::TangentialModel T, cmd::RollingModel R>
[[gnu::always_inline]] inline void lanes(HertzBatch& b, int n, double dt) {
#pragma omp simd
  for (int i = 0; i < n; ++i) lane<Wall, T, R>(b, i, dt);
}

// One entry point per contact kind, sub-model combination and instruction set; hertzBatch
// and hertzWallBatch pick the one asked for (the widest the CPU has by default; tests call
// each in turn).
template <bool Wall, cmd::TangentialModel T, cmd::RollingModel R>
void sse2(HertzBatch& b, int n, double dt) { lanes<Wall, T, R>(b, n, dt); }
#if MELTDEM_X86_SIMD
template <bool Wall, cmd::TangentialModel T, cmd::RollingModel R>
[[gnu::target("avx2")]] void avx2(HertzBatch& b, int n, double dt) { lanes<Wall, T, R>(b, n, dt); }
template <bool Wall, cmd::TangentialModel T, cmd::RollingModel R>
[[gnu::target("avx512f")]] void avx512(HertzBatch& b, int n, double dt) { lanes<Wall, T, R>(b, n, dt); }
#endif

template <bool Wall, cmd::TangentialModel T, cmd::RollingModel R>
void run(HertzBatch& b, int n, double dt, SimdIsa isa) {
#if MELTDEM_X86_SIMD
  if (isa == SimdIsa::Avx512) return avx512<Wall, T, R>(b, n, dt);
  if (isa == SimdIsa::Avx2) return avx2<Wall, T, R>(b, n, dt);
#endif
  (void)isa;
  sse2<Wall, T, R>(b, n, dt);
}

}  // namespace

bool isaAvailable(SimdIsa isa) {
#if MELTDEM_X86_SIMD
  if (isa == SimdIsa::Avx512) return __builtin_cpu_supports("avx512f");
  if (isa == SimdIsa::Avx2) return __builtin_cpu_supports("avx2");
#endif
  return isa == SimdIsa::Baseline;
}

SimdIsa bestIsa() {
  static const SimdIsa best = isaAvailable(SimdIsa::Avx512) ? SimdIsa::Avx512
                              : isaAvailable(SimdIsa::Avx2) ? SimdIsa::Avx2
                                                            : SimdIsa::Baseline;
  return best;
}

const char* isaName(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::Avx512: return "AVX-512";
    case SimdIsa::Avx2: return "AVX2";
    case SimdIsa::Baseline: break;
  }
  return "baseline";
}

template <cmd::TangentialModel T, cmd::RollingModel R>
void hertzBatch(HertzBatch& b, int n, double dt, SimdIsa isa) {
  run<false, T, R>(b, n, dt, isa);
}

template <cmd::TangentialModel T, cmd::RollingModel R>
void hertzWallBatch(HertzBatch& b, int n, double dt, SimdIsa isa) {
  run<true, T, R>(b, n, dt, isa);
}

// Compiled here, with this file's flags, for each model the Hertz contact loops instantiate.
#define MELTDEM_HERTZ_BATCH(T, R)                                                  \
  template void hertzBatch<cmd::TangentialModel::T, cmd::RollingModel::R>(HertzBatch&, int, double, SimdIsa); \
  template void hertzWallBatch<cmd::TangentialModel::T, cmd::RollingModel::R>(HertzBatch&, int, double, SimdIsa);
MELTDEM_HERTZ_BATCH(History, Off)
MELTDEM_HERTZ_BATCH(History, Cdt)
MELTDEM_HERTZ_BATCH(NoHistory, Off)
MELTDEM_HERTZ_BATCH(NoHistory, Cdt)
#undef MELTDEM_HERTZ_BATCH

}  // namespace meltdem::contact
