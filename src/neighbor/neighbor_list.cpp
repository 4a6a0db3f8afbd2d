#include "neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace meltdem {

namespace {
struct BinGrid {
  Vec3 lo;
  double inv = 1;
  std::array<int, 3> n{1, 1, 1};
  BinGrid(const Vec3& l, const Vec3& h, double size) : lo(l) {
    const double s = std::max(size, 1e-300);
    inv = 1.0 / s;
    for (int a = 0; a < 3; ++a)
      n[static_cast<std::size_t>(a)] =
          std::clamp(static_cast<int>(std::floor((h[a] - l[a]) * inv)), 1, 1 << 20);
    // Keep the bin count bounded in memory (very small particles in a huge box).
    while (static_cast<double>(n[0]) * n[1] * n[2] > 2.0e7)
      for (auto& k : n) k = std::max(1, k / 2);
    for (int a = 0; a < 3; ++a) {
      const double binLen = (h[a] - l[a]) / n[static_cast<std::size_t>(a)];
      cellInv[static_cast<std::size_t>(a)] = binLen > 0 ? 1.0 / binLen : 0.0;
    }
  }
  std::array<double, 3> cellInv{1, 1, 1};
  int coord(int a, double x) const {
    const int c = static_cast<int>(std::floor((x - lo[a]) * cellInv[static_cast<std::size_t>(a)]));
    return std::clamp(c, 0, n[static_cast<std::size_t>(a)] - 1);
  }
  int index(int cx, int cy, int cz) const { return cx + n[0] * (cy + n[1] * cz); }
  int total() const { return n[0] * n[1] * n[2]; }
};
}  // namespace

std::vector<int> NeighborList::spatialOrder(const ParticleStore& store, const Vec3& lo,
                                            const Vec3& hi, double binSize) {
  const BinGrid g(lo, hi, binSize);
  const int n = store.nOwned();
  std::vector<int> bin(static_cast<std::size_t>(n));
  const Vec3* x = store.x();
  for (int i = 0; i < n; ++i) bin[static_cast<std::size_t>(i)] = g.index(g.coord(0, x[i].x()), g.coord(1, x[i].y()), g.coord(2, x[i].z()));
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int p, int q) { return bin[static_cast<std::size_t>(p)] < bin[static_cast<std::size_t>(q)]; });
  return order;
}

void NeighborList::build(const ParticleStore& store, double skin, const Vec3& lo, const Vec3& hi,
                         double binSize) {
  const BinGrid g(lo, hi, binSize);
  const int nOwned = store.nOwned();
  const int nAll = store.size();
  const Vec3* x = store.x();
  const Vec3* sh = store.shift();
  const double* r = store.radius();
  const std::int64_t* id = store.id();

  std::vector<Vec3> pos(static_cast<std::size_t>(nAll));
  binHead_.assign(static_cast<std::size_t>(g.total()), -1);
  next_.assign(static_cast<std::size_t>(nAll), -1);
  std::vector<std::array<int, 3>> cell(static_cast<std::size_t>(nAll));
  // Insert in reverse so each bin's chain runs in increasing index order.
  for (int i = nAll - 1; i >= 0; --i) {
    pos[static_cast<std::size_t>(i)] = x[i] + sh[i];
    const auto& p = pos[static_cast<std::size_t>(i)];
    auto& c = cell[static_cast<std::size_t>(i)];
    c = {g.coord(0, p.x()), g.coord(1, p.y()), g.coord(2, p.z())};
    const int b = g.index(c[0], c[1], c[2]);
    next_[static_cast<std::size_t>(i)] = binHead_[static_cast<std::size_t>(b)];
    binHead_[static_cast<std::size_t>(b)] = i;
  }

  pairs_.clear();
  for (int i = 0; i < nOwned; ++i) {
    const auto& c = cell[static_cast<std::size_t>(i)];
    const Vec3& pi = pos[static_cast<std::size_t>(i)];
    for (int dz = -1; dz <= 1; ++dz) {
      const int cz = c[2] + dz;
      if (cz < 0 || cz >= g.n[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int cy = c[1] + dy;
        if (cy < 0 || cy >= g.n[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int cx = c[0] + dx;
          if (cx < 0 || cx >= g.n[0]) continue;
          for (int j = binHead_[static_cast<std::size_t>(g.index(cx, cy, cz))]; j >= 0; j = next_[static_cast<std::size_t>(j)]) {
            if (j < nOwned && j <= i) continue;  // owned-owned pairs once
            const double cut = r[i] + r[j] + skin;
            if ((pi - pos[static_cast<std::size_t>(j)]).squaredNorm() >= cut * cut) continue;
            if (id[i] < id[j]) pairs_.push_back({i, j});
            else pairs_.push_back({j, i});
          }
        }
      }
    }
  }

  // Slots of each owned particle, in increasing partner id.
  slotStart_.assign(static_cast<std::size_t>(nOwned) + 1, 0);
  for (const Pair& p : pairs_) {
    if (p.a < nOwned) ++slotStart_[static_cast<std::size_t>(p.a) + 1];
    if (p.b < nOwned) ++slotStart_[static_cast<std::size_t>(p.b) + 1];
  }
  for (int i = 0; i < nOwned; ++i) slotStart_[static_cast<std::size_t>(i) + 1] += slotStart_[static_cast<std::size_t>(i)];
  slots_.assign(static_cast<std::size_t>(slotStart_.back()), {0, 0});
  std::vector<int> fill(slotStart_.begin(), slotStart_.end() - 1);
  for (int k = 0; k < static_cast<int>(pairs_.size()); ++k) {
    const Pair& p = pairs_[static_cast<std::size_t>(k)];
    if (p.a < nOwned) slots_[static_cast<std::size_t>(fill[static_cast<std::size_t>(p.a)]++)] = {k, +1};
    if (p.b < nOwned) slots_[static_cast<std::size_t>(fill[static_cast<std::size_t>(p.b)]++)] = {k, -1};
  }
  for (int i = 0; i < nOwned; ++i) {
    auto partner = [&](const PairSlot& s) {
      const Pair& p = pairs_[static_cast<std::size_t>(s.pair)];
      return id[s.sign > 0 ? p.b : p.a];
    };
    std::sort(slots_.begin() + slotStart_[static_cast<std::size_t>(i)], slots_.begin() + slotStart_[static_cast<std::size_t>(i) + 1],
              [&](const PairSlot& s, const PairSlot& t) { return partner(s) < partner(t); });
  }
}

std::size_t NeighborList::memoryBytes() const {
  return pairs_.capacity() * sizeof(Pair) + slots_.capacity() * sizeof(PairSlot) +
         slotStart_.capacity() * sizeof(int) + binHead_.capacity() * sizeof(int) +
         next_.capacity() * sizeof(int);
}

}  // namespace meltdem
