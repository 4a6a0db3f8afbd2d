// ContactHistoryStore lookups against a std::map of the same springs, through the
// operations a run performs on it: a rebuild's adds, migration (take on the sender, adopt on
// the receiver), removal (drop), and the lookups of the next list. Dense ids (the per-id
// start index) and sparse ids (the binary search) must answer alike. Exact: a lookup
// returns a stored value or nothing, so the tolerance is zero.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "neighbor/contact_history.hpp"

using meltdem::ContactHistoryStore;
using meltdem::HistoryEntry;
using meltdem::Vec3;

namespace {

using Reference = std::map<std::pair<std::int64_t, std::int64_t>, Vec3>;

void expectSameLookups(const ContactHistoryStore& store, const Reference& ref, const std::vector<std::int64_t>& ids,
                       const std::vector<std::int64_t>& partners, const char* when) {
  for (std::int64_t id : ids)
    for (std::int64_t partner : partners) {
      const Vec3* got = store.find(id, partner);
      const auto it = ref.find({id, partner});
      if (it == ref.end()) {
        EXPECT_EQ(got, nullptr) << when << ": (" << id << ", " << partner << ") should be absent";
      } else {
        ASSERT_NE(got, nullptr) << when << ": (" << id << ", " << partner << ") should be found";
        EXPECT_EQ(*got, it->second) << when << ": (" << id << ", " << partner << ")";
      }
    }
  EXPECT_EQ(store.size(), ref.size()) << when;
}

// ids = base + stride * k for k < n; every id gets up to 6 partners, one of them a wall.
void checkThroughARun(std::int64_t base, std::int64_t stride, int n) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(base + stride));
  std::vector<std::int64_t> ids;
  for (int k = 0; k < n; ++k) ids.push_back(base + stride * k);
  std::vector<std::int64_t> partners = ids;
  partners.push_back(-1);  // wall 0
  partners.push_back(-3);  // wall 2
  partners.push_back(base - 7);  // below every id
  partners.push_back(base + stride * n + 5);  // above every id
  ContactHistoryStore store;
  Reference ref;
  std::uniform_real_distribution<double> u(-1, 1);
  auto addSome = [&] {
    for (std::int64_t id : ids) {
      const int np = static_cast<int>(rng() % 7);
      for (int j = 0; j < np; ++j) {
        const std::int64_t partner = partners[rng() % partners.size()];
        if (ref.count({id, partner})) continue;
        const Vec3 s(u(rng), u(rng), u(rng));
        store.add(id, partner, s);
        ref[{id, partner}] = s;
      }
    }
  };
  addSome();
  std::vector<std::int64_t> probe = ids;
  probe.push_back(base - 1);
  probe.push_back(base + stride * n);
  probe.push_back(base + 1);  // between two ids when stride > 1
  expectSameLookups(store, ref, probe, partners, "after the adds");

  // Migration: a third of the ids leave (take), half of those come back later (adopt).
  std::vector<std::pair<std::int64_t, std::vector<unsigned char>>> moved;
  for (std::size_t k = 0; k < ids.size(); k += 3) {
    std::vector<unsigned char> bytes;
    store.take(ids[k], bytes);
    EXPECT_EQ(bytes.size() % sizeof(HistoryEntry), 0u);
    moved.emplace_back(ids[k], std::move(bytes));
  }
  Reference kept;
  for (const auto& [key, s] : ref)
    if ((key.first - base) / stride % 3 != 0) kept[key] = s;
  expectSameLookups(store, kept, probe, partners, "after take");

  // Removal of every fifth id still present.
  for (std::size_t k = 1; k < ids.size(); k += 5) {
    store.drop(ids[k]);
    std::erase_if(kept, [&](const auto& kv) { return kv.first.first == ids[k]; });
  }
  expectSameLookups(store, kept, probe, partners, "after drop");

  for (std::size_t k = 0; k < moved.size(); k += 2) {
    const auto& [id, bytes] = moved[k];
    store.adopt(id, bytes.data(), bytes.size());
    for (const auto& [key, s] : ref)
      if (key.first == id) kept[key] = s;
  }
  expectSameLookups(store, kept, probe, partners, "after adopt");

  // A rebuild starts over.
  store.clear();
  ref.clear();
  addSome();
  expectSameLookups(store, ref, probe, partners, "after clear and new adds");
}

}  // namespace

TEST(ContactHistory, DenseIdsLookUpLikeAMap) { checkThroughARun(0, 1, 300); }

TEST(ContactHistory, OffsetDenseIdsLookUpLikeAMap) { checkThroughARun(1000000, 1, 300); }

TEST(ContactHistory, SparseIdsLookUpLikeAMap) { checkThroughARun(5, 1000003, 200); }

TEST(ContactHistory, EmptyStoreFindsNothing) {
  ContactHistoryStore store;
  EXPECT_EQ(store.find(0, 1), nullptr);
  store.add(3, 4, Vec3(1, 2, 3));
  store.drop(3);
  EXPECT_EQ(store.find(3, 4), nullptr);
  EXPECT_EQ(store.size(), 0u);
}
