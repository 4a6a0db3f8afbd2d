// Compiled with -ffp-contract=off -fno-math-errno -fno-trapping-math (CMakeLists.txt): no
// FMA contraction, so SIMD lanes and the scalar law agree to the bit; sqrt without the
// errno call and selects over values computed unconditionally, so the loop vectorises.
#include "contact/hertz_batch.hpp"

#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#define MELTDEM_X86_SIMD 1
#else
#define MELTDEM_X86_SIMD 0
#endif

namespace meltdem::contact {
namespace {

// One lane is evaluateT<Hertz, T, R> written on components, operation for operation (Eigen
// sums a 3-vector's dot product as (x0 + x1) + x2, and a cross product as below).
template <bool kHistory, bool kRolling>
[[gnu::always_inline]] inline void lanes(HertzBatch& b, int n, double dt) {
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    const double dx = b.dx[i], dy = b.dy[i], dz = b.dz[i];
    const double ra = b.ra[i], rb = b.rb[i];
    const double rsum = ra + rb;
    const double dist = std::sqrt((dx * dx + dy * dy) + dz * dz);
    const double overlap = rsum - dist;
    const bool apartCentres = dist > 0;
    const double inv = 1.0 / dist;
    const double qx = dx * inv, qy = dy * inv, qz = dz * inv;
    const double nx = apartCentres ? qx : 0.0, ny = apartCentres ? qy : 0.0, nz = apartCentres ? qz : 1.0;
    const double Reff = ra * rb / rsum;
    const double harmonic = b.ma[i] * b.mb[i] / (b.ma[i] + b.mb[i]);
    const double m = b.mOverride[i] > 0 ? b.mOverride[i] : harmonic;
    const double armA = ra - 0.5 * overlap, armB = rb - 0.5 * overlap;

    // vc = (va + wa x (-armA n)) - (vb + wb x (armB n))
    const double pax = -armA * nx, pay = -armA * ny, paz = -armA * nz;
    const double pbx = armB * nx, pby = armB * ny, pbz = armB * nz;
    const double wax = b.wax[i], way = b.way[i], waz = b.waz[i];
    const double wbx = b.wbx[i], wby = b.wby[i], wbz = b.wbz[i];
    const double vcx = (b.vax[i] + (way * paz - waz * pay)) - (b.vbx[i] + (wby * pbz - wbz * pby));
    const double vcy = (b.vay[i] + (waz * pax - wax * paz)) - (b.vby[i] + (wbz * pbx - wbx * pbz));
    const double vcz = (b.vaz[i] + (wax * pay - way * pax)) - (b.vbz[i] + (wbx * pby - wby * pbx));
    const double vn = (vcx * nx + vcy * ny) + vcz * nz;
    const double vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;

    const double a = std::sqrt(Reff * overlap);
    const double Sn = 2.0 * b.Estar[i] * a;
    const double damp = b.damp[i];
    const double fel = (2.0 / 3.0) * Sn * overlap;
    double energy = 0.4 * fel * overlap;
    const double gn = damp * std::sqrt(Sn * m);
    const double kt = 8.0 * b.Gstar[i] * a;
    const double gt = gn * b.dampRatio[i];
    const double fn = fel - gn * vn;
    const double fnCap = b.mu[i] * std::abs(fn);

    double ftx, fty, ftz;
    if constexpr (kHistory) {
      double xix = b.hx[i], xiy = b.hy[i], xiz = b.hz[i];
      const double xiN = (xix * nx + xiy * ny) + xiz * nz;
      const double old2 = (xix * xix + xiy * xiy) + xiz * xiz;
      xix = xix - xiN * nx;
      xiy = xiy - xiN * ny;
      xiz = xiz - xiN * nz;
      const double new2 = (xix * xix + xiy * xiy) + xiz * xiz;
      const double keep = std::sqrt(old2 / new2);
      const double s = new2 > 1e-24 * old2 ? keep : 0.0;
      xix = xix * s + vtx * dt;
      xiy = xiy * s + vty * dt;
      xiz = xiz * s + vtz * dt;
      ftx = -kt * xix - gt * vtx;
      fty = -kt * xiy - gt * vty;
      ftz = -kt * xiz - gt * vtz;
      const double ft2 = (ftx * ftx + fty * fty) + ftz * ftz;
      const bool slide = ft2 > fnCap * fnCap;
      const double c = fnCap / std::sqrt(ft2);
      const double cx = ftx * c, cy = fty * c, cz = ftz * c;
      // Sliding: the spring keeps the elastic share of the capped force (kt > 0 here
      // unless the overlap is 0, when the spring is dropped).
      const double ik = 1.0 / kt;
      const double sxx = -(cx + gt * vtx) * ik, sxy = -(cy + gt * vty) * ik, sxz = -(cz + gt * vtz) * ik;
      const bool stiff = kt > 0;
      ftx = slide ? cx : ftx;
      fty = slide ? cy : fty;
      ftz = slide ? cz : ftz;
      xix = slide ? (stiff ? sxx : 0.0) : xix;
      xiy = slide ? (stiff ? sxy : 0.0) : xiy;
      xiz = slide ? (stiff ? sxz : 0.0) : xiz;
      b.hx[i] = xix;
      b.hy[i] = xiy;
      b.hz[i] = xiz;
      energy += 0.5 * kt * ((xix * xix + xiy * xiy) + xiz * xiz);
    } else {
      ftx = -gt * vtx;
      fty = -gt * vty;
      ftz = -gt * vtz;
      const double ft2 = (ftx * ftx + fty * fty) + ftz * ftz;
      const bool slide = ft2 > fnCap * fnCap;
      const double c = fnCap / std::sqrt(ft2);
      ftx = slide ? ftx * c : ftx;
      fty = slide ? fty * c : fty;
      ftz = slide ? ftz * c : ftz;
    }

    b.fx[i] = fn * nx + ftx;
    b.fy[i] = fn * ny + fty;
    b.fz[i] = fn * nz + ftz;
    const double ux = ny * ftz - nz * fty, uy = nz * ftx - nx * ftz, uz = nx * fty - ny * ftx;
    double tax = -armA * ux, tay = -armA * uy, taz = -armA * uz;
    double tbx = -armB * ux, tby = -armB * uy, tbz = -armB * uz;
    if constexpr (kRolling) {
      const double rx = wax - wbx, ry = way - wby, rz = waz - wbz;
      const double wr2 = (rx * rx + ry * ry) + rz * rz;
      const double k = -b.muRoll[i] * Reff * std::abs(fn) / std::sqrt(wr2);
      const bool turning = wr2 > 1e-24;
      const double trx = k * rx, try_ = k * ry, trz = k * rz;
      tax = turning ? tax + trx : tax;
      tay = turning ? tay + try_ : tay;
      taz = turning ? taz + trz : taz;
      tbx = turning ? tbx - trx : tbx;
      tby = turning ? tby - try_ : tby;
      tbz = turning ? tbz - trz : tbz;
    }
    b.tax[i] = tax;
    b.tay[i] = tay;
    b.taz[i] = taz;
    b.tbx[i] = tbx;
    b.tby[i] = tby;
    b.tbz[i] = tbz;
    b.overlap[i] = overlap;
    b.ratio[i] = overlap / (ra < rb ? ra : rb);
    b.contactRadius[i] = a;
    b.energy[i] = energy;
  }
}

// One entry point per sub-model combination and instruction set; hertzBatch picks the
// widest the CPU has (tests call each in turn).
template <bool kHistory, bool kRolling>
void sse2(HertzBatch& b, int n, double dt) { lanes<kHistory, kRolling>(b, n, dt); }
#if MELTDEM_X86_SIMD
template <bool kHistory, bool kRolling>
[[gnu::target("avx2")]] void avx2(HertzBatch& b, int n, double dt) { lanes<kHistory, kRolling>(b, n, dt); }
template <bool kHistory, bool kRolling>
[[gnu::target("avx512f")]] void avx512(HertzBatch& b, int n, double dt) { lanes<kHistory, kRolling>(b, n, dt); }
#endif

template <bool kHistory, bool kRolling>
void run(HertzBatch& b, int n, double dt, SimdIsa isa) {
#if MELTDEM_X86_SIMD
  if (isa == SimdIsa::Avx512) return avx512<kHistory, kRolling>(b, n, dt);
  if (isa == SimdIsa::Avx2) return avx2<kHistory, kRolling>(b, n, dt);
#endif
  (void)isa;
  sse2<kHistory, kRolling>(b, n, dt);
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

void hertzBatch(HertzBatch& b, int n, double dt, cmd::TangentialModel t, cmd::RollingModel r, SimdIsa isa) {
  const bool history = t == cmd::TangentialModel::History;
  const bool rolling = r == cmd::RollingModel::Cdt;
  if (history) rolling ? run<true, true>(b, n, dt, isa) : run<true, false>(b, n, dt, isa);
  else rolling ? run<false, true>(b, n, dt, isa) : run<false, false>(b, n, dt, isa);
}

}  // namespace meltdem::contact
