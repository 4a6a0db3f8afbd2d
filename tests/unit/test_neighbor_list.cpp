// NeighborList against a brute-force O(N^2) search on a polydisperse set (radius ratio
// 1:10): every pair closer than ra + rb + skin must be found exactly once, oriented with
// the lower id first, and each particle's slots must run in increasing partner id.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/rng.hpp"
#include "neighbor/neighbor_list.hpp"

using namespace meltdem;

TEST(NeighborList, MatchesBruteForcePolydisperse) {
  ParticleStore s;
  Rng rng(7);
  const int n = 1500;
  for (int k = 0; k < n; ++k) {
    const int i = s.appendOwned();
    s.id()[i] = 1000 + (k * 7919) % n;  // ids in scrambled order
    s.x()[i] = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
    s.radius()[i] = rng.uniform() < 0.1 ? 0.05 : 0.005;  // 1:10
  }
  const double skin = 0.004;
  const double cutoff = 2 * 0.05 + skin;
  NeighborList list;
  list.build(s, skin, Vec3::Constant(-cutoff), Vec3::Constant(1 + cutoff), cutoff);

  std::set<std::pair<std::int64_t, std::int64_t>> expected, found;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double c = s.radius()[i] + s.radius()[j] + skin;
      if ((s.x()[i] - s.x()[j]).squaredNorm() < c * c)
        expected.insert({std::min(s.id()[i], s.id()[j]), std::max(s.id()[i], s.id()[j])});
    }
  for (const auto& p : list.pairs()) {
    EXPECT_LT(s.id()[p.a], s.id()[p.b]);
    EXPECT_TRUE(found.insert({s.id()[p.a], s.id()[p.b]}).second) << "pair listed twice";
  }
  EXPECT_EQ(found, expected);
  ASSERT_GT(expected.size(), 100u);  // the test exercises something

  for (int i = 0; i < n; ++i) {
    std::int64_t last = -1;
    for (int k = list.slotBegin(i); k < list.slotEnd(i); ++k) {
      const auto& sl = list.slots()[static_cast<std::size_t>(k)];
      const auto& p = list.pairs()[static_cast<std::size_t>(sl.pair)];
      const int self = sl.sign > 0 ? p.a : p.b, other = sl.sign > 0 ? p.b : p.a;
      EXPECT_EQ(self, i);
      EXPECT_GT(s.id()[other], last);
      last = s.id()[other];
    }
  }
}
