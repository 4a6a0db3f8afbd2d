#include "parallel/load_balance.hpp"

#include <algorithm>
#include <cmath>

namespace meltdem {

double imbalanceFactor(MPI_Comm comm, double localWeight) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  double maxW = 0, sumW = 0;
  MPI_Allreduce(&localWeight, &maxW, 1, MPI_DOUBLE, MPI_MAX, comm);
  MPI_Allreduce(&localWeight, &sumW, 1, MPI_DOUBLE, MPI_SUM, comm);
  return sumW > 0 ? maxW / (sumW / size) : 1.0;
}

std::vector<double> balancedCuts(MPI_Comm comm, const Decomposition& d, int axis,
                                 const std::vector<double>& coord,
                                 const std::vector<double>& weight, double minWidth) {
  const int p = d.grid(axis);
  std::vector<double> cuts = d.cuts(axis);
  if (p <= 1) return cuts;
  const double lo = d.lo()[axis], hi = d.hi()[axis], len = hi - lo;
  if (len < p * minWidth * (1 + 1e-9)) return cuts;

  // A fine global histogram; the cut inside a bin is interpolated linearly.
  const int bins = 2048 * p;
  std::vector<double> h(static_cast<std::size_t>(bins), 0.0), g(static_cast<std::size_t>(bins));
  for (std::size_t i = 0; i < coord.size(); ++i) {
    const int b = std::clamp(static_cast<int>(std::floor((coord[i] - lo) / len * bins)), 0, bins - 1);
    h[static_cast<std::size_t>(b)] += weight[i];
  }
  MPI_Allreduce(h.data(), g.data(), bins, MPI_DOUBLE, MPI_SUM, comm);
  double total = 0;
  for (double w : g) total += w;
  if (total <= 0) return cuts;

  double acc = 0;
  int b = 0;
  for (int k = 1; k < p; ++k) {
    const double target = total * k / p;
    while (b < bins && acc + g[static_cast<std::size_t>(b)] < target) acc += g[static_cast<std::size_t>(b++)];
    const double inBin = b < bins && g[static_cast<std::size_t>(b)] > 0 ? (target - acc) / g[static_cast<std::size_t>(b)] : 0.0;
    cuts[static_cast<std::size_t>(k)] = lo + len * (std::min(b, bins - 1) + std::clamp(inBin, 0.0, 1.0)) / bins;
  }
  // Keep every slab at least minWidth: push forward, then pull back from the top.
  cuts.front() = lo;
  cuts.back() = hi;
  for (int k = 1; k < p; ++k)
    cuts[static_cast<std::size_t>(k)] = std::max(cuts[static_cast<std::size_t>(k)], cuts[static_cast<std::size_t>(k) - 1] + minWidth);
  for (int k = p - 1; k >= 1; --k)
    cuts[static_cast<std::size_t>(k)] = std::min(cuts[static_cast<std::size_t>(k)], cuts[static_cast<std::size_t>(k) + 1] - minWidth);
  return cuts;
}

}  // namespace meltdem
