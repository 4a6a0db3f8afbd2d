#pragma once
// NeighborList: binned Verlet half list with a skin. Every pair of an owned particle with
// another particle (owned or ghost) closer than ra + rb + skin appears once, oriented with
// the lower global id first (`a`). For each owned particle the list also keeps its slots:
// the pairs it belongs to, sorted by partner id, so forces are summed in a fixed order on
// any rank count (DESIGN.md §3). Pair geometry uses x + shift, so periodic images are exact.
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "particles/particle_store.hpp"

namespace meltdem {

struct PairSlot {
  int pair;   // index into pairs()
  int sign;   // +1 when this particle is the pair's `a`, -1 when it is `b`
};

class NeighborList {
 public:
  struct Pair {
    int a, b;  // local indices, id[a] < id[b]
  };

  // Builds the list over all particles of the store (owned first, then ghosts), binning the
  // box [lo, hi] (the subdomain grown by the ghost cutoff).
  void build(const ParticleStore& store, double skin, const Vec3& lo, const Vec3& hi, double binSize);

  const std::vector<Pair>& pairs() const { return pairs_; }
  // Slots of owned particle i: [slotBegin(i), slotEnd(i)) into slots().
  int slotBegin(int i) const { return slotStart_[static_cast<std::size_t>(i)]; }
  int slotEnd(int i) const { return slotStart_[static_cast<std::size_t>(i) + 1]; }
  const std::vector<PairSlot>& slots() const { return slots_; }
  std::size_t memoryBytes() const;

  // Bin index order of the owned particles (for spatial sorting before ghosts are built).
  static std::vector<int> spatialOrder(const ParticleStore& store, const Vec3& lo,
                                       const Vec3& hi, double binSize);

 private:
  std::vector<Pair> pairs_;
  std::vector<int> slotStart_;
  std::vector<PairSlot> slots_;
  std::vector<int> binHead_, next_;
};

}  // namespace meltdem
