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

std::uint64_t CanonicalGrid::key(const Vec3& x) const {
  constexpr double kMax = (1 << 21) - 1;  // 21 bits per axis
  std::uint64_t k = 0;
  for (int a = 2; a >= 0; --a) {
    const double c = std::floor((x[a] - lo[a]) * inv);
    // !(c > 0) also takes NaN (a blown-up particle is reported elsewhere, not here).
    const std::uint64_t b = !(c > 0) ? 0 : c >= kMax ? static_cast<std::uint64_t>(kMax) : static_cast<std::uint64_t>(c);
    k = (k << 21) | b;
  }
  return k;
}

std::vector<int> NeighborList::spatialOrder(const ParticleStore& store, const CanonicalGrid& order, const Vec3* xOrder) {
  const int n = store.nOwned();
  std::vector<std::uint64_t> key(static_cast<std::size_t>(n));
  const std::int64_t* id = store.id();
  for (int i = 0; i < n; ++i) key[static_cast<std::size_t>(i)] = order.key(xOrder[i]);
  std::vector<int> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  // Owned ids are unique: (key, id) is a strict total order.
  std::sort(perm.begin(), perm.end(), [&](int p, int q) {
    const auto kp = key[static_cast<std::size_t>(p)], kq = key[static_cast<std::size_t>(q)];
    return kp != kq ? kp < kq : id[p] < id[q];
  });
  return perm;
}

void NeighborList::build(const ParticleStore& store, double skin, const Vec3& lo, const Vec3& hi,
                         double binSize, const CanonicalGrid& order, const Vec3* xOrder, double farSkin, const char* inert) {
  const double reach = std::max(skin, farSkin);
  if (!xOrder) xOrder = store.x();
  const BinGrid g(lo, hi, binSize);
  const int nOwned = store.nOwned();
  const int nAll = store.size();
  const Vec3* x = store.x();
  const Vec3* sh = store.shift();
  const double* r = store.radius();
  const std::int64_t* id = store.id();

  // Canonical ranks of all local particles. Images of one particle share x and id; their
  // shifts tell them apart (the local index only breaks ties that cannot occur).
  key_.resize(static_cast<std::size_t>(nAll));
  for (int i = 0; i < nAll; ++i) key_[static_cast<std::size_t>(i)] = order.key(xOrder[i]);
  byRank_.resize(static_cast<std::size_t>(nAll));
  std::iota(byRank_.begin(), byRank_.end(), 0);
  std::sort(byRank_.begin(), byRank_.end(), [&](int p, int q) {
    const auto kp = key_[static_cast<std::size_t>(p)], kq = key_[static_cast<std::size_t>(q)];
    if (kp != kq) return kp < kq;
    if (id[p] != id[q]) return id[p] < id[q];
    for (int c = 0; c < 3; ++c)
      if (sh[p][c] != sh[q][c]) return sh[p][c] < sh[q][c];
    return p < q;
  });
  rank_.resize(static_cast<std::size_t>(nAll));
  for (int k = 0; k < nAll; ++k) rank_[static_cast<std::size_t>(byRank_[static_cast<std::size_t>(k)])] = k;
  const int* rk = rank_.data();

  std::vector<Vec3> pos(static_cast<std::size_t>(nAll));
  binHead_.assign(static_cast<std::size_t>(g.total()), -1);
  next_.assign(static_cast<std::size_t>(nAll), -1);
  std::vector<std::array<int, 3>> cell(static_cast<std::size_t>(nAll));
  for (int i = nAll - 1; i >= 0; --i) {
    pos[static_cast<std::size_t>(i)] = x[i] + sh[i];
    const auto& p = pos[static_cast<std::size_t>(i)];
    auto& c = cell[static_cast<std::size_t>(i)];
    c = {g.coord(0, p.x()), g.coord(1, p.y()), g.coord(2, p.z())};
    const int b = g.index(c[0], c[1], c[2]);
    next_[static_cast<std::size_t>(i)] = binHead_[static_cast<std::size_t>(b)];
    binHead_[static_cast<std::size_t>(b)] = i;
  }

  // Walk the particles in canonical order; each takes its partners of higher rank (at
  // least one of the two owned), sorted by rank. Particle i then meets first the partners
  // ranked below it (in their turns, in increasing rank), then its own: increasing rank.
  pairs_.clear();
  far_.clear();
  std::vector<int> cand;
  for (int k = 0; k < nAll; ++k) {
    const int i = byRank_[static_cast<std::size_t>(k)];
    const bool iOwned = i < nOwned;
    const auto& c = cell[static_cast<std::size_t>(i)];
    const Vec3& pi = pos[static_cast<std::size_t>(i)];
    cand.clear();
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
            if (rk[j] <= k || (!iOwned && j >= nOwned)) continue;  // once; never ghost-ghost
            const double cut = r[i] + r[j] + reach;
            if ((pi - pos[static_cast<std::size_t>(j)]).squaredNorm() >= cut * cut) continue;
            cand.push_back(j);
          }
        }
      }
    }
    std::sort(cand.begin(), cand.end(), [&](int p, int q) { return rk[p] < rk[q]; });
    for (const int j : cand) {
      const double cut = r[i] + r[j] + skin;
      const bool near = (pi - pos[static_cast<std::size_t>(j)]).squaredNorm() < cut * cut;
      if (near && inert && (inert[i] || inert[j])) continue;
      (near ? pairs_ : far_).push_back(id[i] < id[j] ? Pair{i, j} : Pair{j, i});
    }
  }
  partners_.assign(static_cast<std::size_t>(nOwned), 0);
  for (const auto* list : {&pairs_, &far_})
    for (const Pair& p : *list) {
      if (p.a < nOwned) ++partners_[static_cast<std::size_t>(p.a)];
      if (p.b < nOwned) ++partners_[static_cast<std::size_t>(p.b)];
    }
}

std::size_t NeighborList::memoryBytes() const {
  return (pairs_.capacity() + far_.capacity()) * sizeof(Pair) +
         (rank_.capacity() + byRank_.capacity() + partners_.capacity() + binHead_.capacity() + next_.capacity()) * sizeof(int) +
         key_.capacity() * sizeof(std::uint64_t);
}

}  // namespace meltdem
