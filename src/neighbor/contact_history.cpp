#include "neighbor/contact_history.hpp"

#include <algorithm>
#include <cstring>

namespace meltdem {

void ContactHistoryStore::compact() const {
  if (gone_ == 0) return;
  std::erase_if(recs_, [](const Record& r) { return r.e.partner == kGone; });  // keeps the order
  gone_ = 0;
  indexed_ = false;
}

void ContactHistoryStore::ensureSorted() const {
  if (sorted_) return;
  compact();
  std::sort(recs_.begin(), recs_.end(), [](const Record& p, const Record& q) {
    return p.id != q.id ? p.id < q.id : p.e.partner < q.e.partner;
  });
  sorted_ = true;
}

void ContactHistoryStore::buildIndex() const {
  indexed_ = true;
  start_.clear();
  if (recs_.empty()) return;
  base_ = recs_.front().id;
  const std::int64_t span = recs_.back().id - base_ + 1;
  // Sparse ids (a span far beyond the record count) keep the binary search.
  if (span <= 0 || static_cast<std::uint64_t>(span) > 4 * recs_.size() + 1024) return;
  start_.assign(static_cast<std::size_t>(span) + 1, 0);
  std::size_t k = 0;
  for (std::int64_t i = 0; i < span; ++i) {
    start_[static_cast<std::size_t>(i)] = k;
    while (k < recs_.size() && recs_[k].id == base_ + i) ++k;
  }
  start_[static_cast<std::size_t>(span)] = k;
}

std::pair<std::size_t, std::size_t> ContactHistoryStore::rangeOf(std::int64_t id) const {
  ensureSorted();
  if (!indexed_) buildIndex();
  if (!start_.empty()) {
    if (id < base_ || id - base_ >= static_cast<std::int64_t>(start_.size()) - 1) return {0, 0};
    const auto i = static_cast<std::size_t>(id - base_);
    return {start_[i], start_[i + 1]};
  }
  const auto lo = std::partition_point(recs_.begin(), recs_.end(), [&](const Record& r) { return r.id < id; });
  auto hi = lo;
  while (hi != recs_.end() && hi->id == id) ++hi;
  return {static_cast<std::size_t>(lo - recs_.begin()), static_cast<std::size_t>(hi - recs_.begin())};
}

const Vec3* ContactHistoryStore::find(std::int64_t id, std::int64_t partner) const {
  const auto [lo, hi] = rangeOf(id);
  for (std::size_t k = lo; k < hi; ++k)
    if (recs_[k].e.partner == partner) return &recs_[k].e.spring;
  return nullptr;
}

std::size_t ContactHistoryStore::size() const {
  ensureSorted();
  compact();
  return recs_.size();
}

std::vector<std::pair<std::int64_t, HistoryEntry>> ContactHistoryStore::sorted() const {
  ensureSorted();
  compact();
  std::vector<std::pair<std::int64_t, HistoryEntry>> out;
  out.reserve(recs_.size());
  for (const Record& r : recs_) out.emplace_back(r.id, r.e);
  return out;
}

void ContactHistoryStore::take(std::int64_t id, std::vector<unsigned char>& out) {
  const auto [lo, hi] = rangeOf(id);
  for (std::size_t k = lo; k < hi; ++k) {
    if (recs_[k].e.partner == kGone) continue;
    const std::size_t at = out.size();
    out.resize(at + sizeof(HistoryEntry));
    std::memcpy(out.data() + at, &recs_[k].e, sizeof(HistoryEntry));
    recs_[k].e.partner = kGone;
    ++gone_;
  }
}

void ContactHistoryStore::adopt(std::int64_t id, const unsigned char* data, std::size_t n) {
  const std::size_t k = n / sizeof(HistoryEntry);
  for (std::size_t j = 0; j < k; ++j) {
    Record r{id, {}};
    std::memcpy(static_cast<void*>(&r.e), data + j * sizeof(HistoryEntry), sizeof(HistoryEntry));
    recs_.push_back(r);
  }
  if (k > 0) {
    sorted_ = false;
    indexed_ = false;
  }
}

void ContactHistoryStore::drop(std::int64_t id) {
  const auto [lo, hi] = rangeOf(id);
  for (std::size_t k = lo; k < hi; ++k)
    if (recs_[k].e.partner != kGone) {
      recs_[k].e.partner = kGone;
      ++gone_;
    }
}

}  // namespace meltdem
