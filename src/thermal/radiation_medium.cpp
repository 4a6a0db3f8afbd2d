#include "thermal/radiation_medium.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace meltdem::thermal {

namespace {
constexpr double kFixed = 4294967296.0;  // 2^32: a cell's face (volume) is this many units

int cellOf(const MediumGrid& g, double v, int k) {
  const double c = std::floor((v - g.lo[k]) / g.h);
  return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(g.n[static_cast<std::size_t>(k)] - 1)));
}
}  // namespace

MediumGrid mediumShape(const Vec3& lo, const Vec3& hi, double rmax) {
  MediumGrid g;
  g.lo = lo;
  const Vec3 L = (hi - lo).cwiseMax(Vec3::Constant(1e-300));
  g.h = std::max(4 * rmax, std::cbrt(L[0] * L[1] * L[2] / static_cast<double>(kMaxMediumCells)));
  // The cube root can leave a few more cells than the bound once each axis rounds up.
  for (;;) {
    for (int k = 0; k < 3; ++k) g.n[static_cast<std::size_t>(k)] = std::max(1, static_cast<int>(std::ceil(L[k] / g.h)));
    if (g.cells() <= kMaxMediumCells) break;
    g.h *= 1.05;
  }
  return g;
}

std::size_t mediumCell(const MediumGrid& g, const Vec3& x) {
  return static_cast<std::size_t>(cellOf(g, x[0], 0)) +
         static_cast<std::size_t>(g.n[0]) * (static_cast<std::size_t>(cellOf(g, x[1], 1)) +
                                             static_cast<std::size_t>(g.n[1]) * static_cast<std::size_t>(cellOf(g, x[2], 2)));
}

void binParticles(const MediumGrid& g, std::span<const Vec3> x, std::span<const double> r,
                  std::span<std::int64_t> sums) {
  const double h2 = g.h * g.h, h3 = h2 * g.h;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::size_t c = mediumCell(g, x[i]);
    const double a = std::numbers::pi * r[i] * r[i];
    sums[2 * c] += std::llround(a / h2 * kFixed);
    sums[2 * c + 1] += std::llround(a * r[i] * (4.0 / 3.0) / h3 * kFixed);
  }
}

void setExtinction(MediumGrid& g, std::span<const std::int64_t> sums) {
  const std::size_t nc = g.cells();
  g.beta.assign(nc, 0.0);
  g.perArea.assign(nc, 0.0);
  bool any = false;
  for (std::size_t c = 0; c < nc; ++c) {
    const double area = static_cast<double>(sums[2 * c]) / kFixed * g.h * g.h;
    const double fraction = static_cast<double>(sums[2 * c + 1]) / kFixed;
    if (fraction < kPackedFraction) continue;
    g.perArea[c] = 1 / (std::max(kMinPorosity, 1 - fraction) * g.h * g.h * g.h);
    g.beta[c] = area * g.perArea[c];
    any = true;
  }
  if (!any) g.beta.clear(), g.perArea.clear();
}

MediumHole mediumHole(const MediumGrid& g, const Vec3& x, double r) {
  if (g.clear()) return {0, 0.0};
  const std::size_t c = mediumCell(g, x);
  return {c, std::numbers::pi * r * r * g.perArea[c]};
}

double opticalDepth(const MediumGrid& g, const Vec3& o, const Vec3& d, double t0, double t1,
                    std::span<const MediumHole> holes) {
  if (g.clear() || !(t1 > t0)) return 0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Vec3 p = o + t0 * d;
  std::array<int, 3> c{cellOf(g, p[0], 0), cellOf(g, p[1], 1), cellOf(g, p[2], 2)};
  std::array<double, 3> tNext{}, tStep{};
  std::array<int, 3> step{};
  for (std::size_t k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      tNext[k] = kInf, tStep[k] = kInf, step[k] = 0;
      continue;
    }
    step[k] = d[k] > 0 ? 1 : -1;
    const double bound = g.lo[k] + (c[k] + (d[k] > 0 ? 1 : 0)) * g.h;
    tNext[k] = t0 + std::max(0.0, (bound - p[k]) / d[k]);
    tStep[k] = g.h / std::abs(d[k]);
  }
  double tau = 0, t = t0;
  const int maxSteps = g.n[0] + g.n[1] + g.n[2] + 3;
  for (int s = 0; s < maxSteps && t < t1; ++s) {
    const std::size_t k = tNext[0] <= tNext[1] ? (tNext[0] <= tNext[2] ? 0 : 2) : (tNext[1] <= tNext[2] ? 1 : 2);
    const double tEnd = std::min(tNext[k], t1);
    const std::size_t cell = static_cast<std::size_t>(c[0]) +
                             static_cast<std::size_t>(g.n[0]) * (static_cast<std::size_t>(c[1]) +
                                                                 static_cast<std::size_t>(g.n[1]) * static_cast<std::size_t>(c[2]));
    double beta = g.beta[cell];
    for (const MediumHole& hole : holes)
      if (hole.cell == cell) beta -= hole.beta;
    tau += std::max(0.0, beta) * (tEnd - t);
    t = tEnd;
    c[k] += step[k];
    if (c[k] < 0 || c[k] >= g.n[k]) break;  // out of the grid: nothing beyond
    tNext[k] += tStep[k];
  }
  return tau;
}

}  // namespace meltdem::thermal
