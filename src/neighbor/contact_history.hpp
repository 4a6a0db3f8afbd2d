#pragma once
// ContactHistoryStore: the tangential springs of active contacts, kept with each owned
// particle and keyed by (particle id, partner id) — partner ids < 0 name walls
// (-1 - wall index). Both particles of a pair keep a copy, in the pair's canonical
// orientation (lower id first), so the history survives the migration of either one and
// exists exactly where the pair is computed. Between rebuilds the live values sit in the
// force loop's per-pair arrays; this store is refreshed from them at every rebuild.
#include <cstdint>
#include <unordered_map>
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
  void clear() { byParticle_.clear(); }
  void add(std::int64_t id, std::int64_t partner, const Vec3& spring) {
    byParticle_[id].push_back({partner, spring});
  }
  // The spring of (id, partner), or nullptr when that contact was not active.
  const Vec3* find(std::int64_t id, std::int64_t partner) const;
  const std::vector<HistoryEntry>* entries(std::int64_t id) const;
  std::size_t particleCount() const { return byParticle_.size(); }
  // All entries in increasing (id, partner) order (checkpoints, tests).
  std::vector<std::pair<std::int64_t, HistoryEntry>> sorted() const;

  void take(std::int64_t id, std::vector<unsigned char>& out) override;
  void adopt(std::int64_t id, const unsigned char* data, std::size_t n) override;
  void drop(std::int64_t id) override { byParticle_.erase(id); }

 private:
  std::unordered_map<std::int64_t, std::vector<HistoryEntry>> byParticle_;
};

}  // namespace meltdem
