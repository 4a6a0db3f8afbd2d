#pragma once
// NeighborList: binned Verlet half list with a skin. Every pair of an owned particle with
// another particle (owned or ghost) closer than ra + rb + skin appears once, oriented with
// the lower global id first (`a`). The pairs are sorted by the canonical ranks of their two
// particles (the lower rank, then the higher), so that walking the list each particle meets
// its partners in increasing canonical order: adding each pair's force straight into both
// ends sums every particle's contacts in an order that does not depend on the rank count
// with no per-pair result buffer. Pair geometry uses x + shift, so periodic
// images are exact. Pairs that interact apart (radiation) reach farther than contact +
// skin: they are a second list, farPairs(), in the same order, so the contact loops do not
// walk them.
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "particles/particle_store.hpp"

namespace meltdem {

// The canonical order of particle images, the same on every rank count: the bin of the
// position at the last scheduled rebuild (x_rebuild) on a grid anchored at the global box
// (z slowest, x fastest), then the id, then the periodic shift. x_rebuild, not x, so that a
// rebuild the skin did not ask for (a new simulate, a resume, a load balance) keeps the
// order of a straight run. Bins keep neighbours close, so the list walks memory nearly in order.
struct CanonicalGrid {
  Vec3 lo{0, 0, 0};    // global box corner (the same on every rank)
  double inv = 1;      // 1 / bin size (a global value: the cutoff)
  std::uint64_t key(const Vec3& x) const;
};

class NeighborList {
 public:
  struct Pair {
    int a, b;  // local indices, id[a] < id[b]
  };

  // Builds the list over all particles of the store (owned first, then ghosts), binning the
  // box [lo, hi] (the subdomain grown by the ghost cutoff) by x, and ordering it by `order`
  // applied to xOrder (x_rebuild of every local particle, ghosts included; x when null):
  // pairs() within ra + rb + skin, farPairs() the others within ra + rb + farSkin (none
  // when farSkin <= skin).
  // inert (per local particle, or null): a pair with an inert particle is never a contact
  // pair; it is a far pair when it lies beyond contact + skin (a melting remnant, which no
  // longer collides but may still radiate).
  void build(const ParticleStore& store, double skin, const Vec3& lo, const Vec3& hi, double binSize,
             const CanonicalGrid& order, const Vec3* xOrder = nullptr, double farSkin = 0, const char* inert = nullptr);

  const std::vector<Pair>& pairs() const { return pairs_; }
  const std::vector<Pair>& farPairs() const { return far_; }
  // Number of pairs owned particle i belongs to (load-balance weight).
  int partnerCount(int i) const { return partners_[static_cast<std::size_t>(i)]; }
  // Canonical rank of every local particle (owned and ghosts) at the last build.
  const std::vector<int>& canonicalRank() const { return rank_; }
  std::size_t memoryBytes() const;

  // The owned particles in canonical order (the permutation applied before ghosts are
  // built, so that owned storage follows the order the list is walked in).
  static std::vector<int> spatialOrder(const ParticleStore& store, const CanonicalGrid& order, const Vec3* xOrder);

 private:
  std::vector<Pair> pairs_, far_;
  std::vector<int> rank_, byRank_, partners_;
  std::vector<std::uint64_t> key_;
  std::vector<int> binHead_, next_;
};

}  // namespace meltdem
