#include "neighbor/contact_history.hpp"

#include <algorithm>
#include <cstring>

namespace meltdem {

const Vec3* ContactHistoryStore::find(std::int64_t id, std::int64_t partner) const {
  const auto it = byParticle_.find(id);
  if (it == byParticle_.end()) return nullptr;
  for (const HistoryEntry& e : it->second)
    if (e.partner == partner) return &e.spring;
  return nullptr;
}

const std::vector<HistoryEntry>* ContactHistoryStore::entries(std::int64_t id) const {
  const auto it = byParticle_.find(id);
  return it == byParticle_.end() ? nullptr : &it->second;
}

std::vector<std::pair<std::int64_t, HistoryEntry>> ContactHistoryStore::sorted() const {
  std::vector<std::pair<std::int64_t, HistoryEntry>> out;
  for (const auto& [id, list] : byParticle_)
    for (const HistoryEntry& e : list) out.emplace_back(id, e);
  std::sort(out.begin(), out.end(), [](const auto& p, const auto& q) {
    return p.first != q.first ? p.first < q.first : p.second.partner < q.second.partner;
  });
  return out;
}

void ContactHistoryStore::take(std::int64_t id, std::vector<unsigned char>& out) {
  const auto it = byParticle_.find(id);
  if (it == byParticle_.end()) return;
  const std::size_t at = out.size();
  out.resize(at + it->second.size() * sizeof(HistoryEntry));
  std::memcpy(out.data() + at, it->second.data(), it->second.size() * sizeof(HistoryEntry));
  byParticle_.erase(it);
}

void ContactHistoryStore::adopt(std::int64_t id, const unsigned char* data, std::size_t n) {
  if (n == 0) return;
  auto& list = byParticle_[id];
  const std::size_t k = n / sizeof(HistoryEntry);
  const std::size_t at = list.size();
  list.resize(at + k);
  std::memcpy(static_cast<void*>(list.data() + at), data, k * sizeof(HistoryEntry));
}

}  // namespace meltdem
