#pragma once
// ContactHistoryStore: the tangential springs of active contacts, kept with each owned
// particle and keyed by (particle id, partner id) — partner ids < 0 name walls
// (-1 - wall index). Both particles of a pair keep a copy, in the pair's canonical
// orientation (lower id first), so the history survives the migration of either one and
// exists exactly where the pair is computed. Between rebuilds the live values sit in the
// force loop's per-pair arrays; this store is refreshed from them at every rebuild.
//
// Storage is one flat array of 40-byte records, sorted by (id, partner) on demand (the
// first lookup after additions): a hash map of per-particle vectors cost about twice that
// per spring in nodes, heap blocks and capacity slack, and it is alive at every rebuild.
// When the ids are dense (the usual case) a sorted store also keeps where each id's records
// start, so a lookup is two loads instead of a binary search over every record: a rebuild
// looks up every pair of the new list.
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "parallel/comm.hpp"

namespace meltdem {

struct HistoryEntry {
  std::int64_t partner = 0;
  Vec3 spring{0, 0, 0};
};

class ContactHistoryStore : public MigrationPayload {
 public:
  void clear() {
    recs_.clear();
    sorted_ = true;
    gone_ = 0;
    indexed_ = false;
  }
  // Room for n records (save() knows the count; avoids the slack of repeated growth).
  void reserve(std::size_t n) { recs_.reserve(n); }
  void add(std::int64_t id, std::int64_t partner, const Vec3& spring) {
    recs_.push_back({id, {partner, spring}});
    sorted_ = false;
    indexed_ = false;
  }
  // The spring of (id, partner), or nullptr when that contact was not active. The pointer
  // is valid until the store changes.
  const Vec3* find(std::int64_t id, std::int64_t partner) const;
  std::size_t size() const;
  // All entries in increasing (id, partner) order (tests).
  std::vector<std::pair<std::int64_t, HistoryEntry>> sorted() const;
  // f(id, entry) for every entry in increasing (id, partner) order, without a copy
  // (checkpoints: the store can be most of a rank's memory).
  template <class F>
  void forEachSorted(F f) const {
    ensureSorted();
    compact();
    for (const Record& r : recs_) f(r.id, r.e);
  }

  void take(std::int64_t id, std::vector<unsigned char>& out) override;
  void adopt(std::int64_t id, const unsigned char* data, std::size_t n) override;
  void drop(std::int64_t id) override;

 private:
  struct Record {
    std::int64_t id;
    HistoryEntry e;
  };
  // Taken or dropped records keep their place (the order by id holds, and lookups scan an
  // id's few records) with this partner, which no wall or particle has; compact() removes
  // them (before a sort, or when all records are read).
  static constexpr std::int64_t kGone = INT64_MIN;
  void compact() const;
  void ensureSorted() const;
  std::pair<std::size_t, std::size_t> rangeOf(std::int64_t id) const;
  void buildIndex() const;
  mutable std::vector<Record> recs_;
  mutable bool sorted_ = true;
  mutable std::size_t gone_ = 0;
  // The records of id i are [start_[i - base_], start_[i - base_ + 1]) while indexed_;
  // start_ stays empty when the ids are too sparse for it to pay.
  mutable std::vector<std::size_t> start_;
  mutable std::int64_t base_ = 0;
  mutable bool indexed_ = false;
};

}  // namespace meltdem
