#include "particles/particle_store.hpp"

#include <algorithm>

namespace meltdem {

ParticleStore::ParticleStore() {
  constexpr std::uint32_t kState = kMigrate | kCheckpoint | kBorder;
  fId_ = addField({"id", FieldType::Int64, 1, kState});
  fX_ = addField({"x", FieldType::Double, 3, kState | kForward});
  fV_ = addField({"v", FieldType::Double, 3, kState | kForward});
  fOmega_ = addField({"omega", FieldType::Double, 3, kState | kForward});
  // Forces travel and are checkpointed because a step's second half-kick and the next
  // step's first use them: recomputing them would advance the contact histories twice.
  fForce_ = addField({"force", FieldType::Double, 3, kMigrate | kCheckpoint});
  fTorque_ = addField({"torque", FieldType::Double, 3, kMigrate | kCheckpoint});
  fRadius_ = addField({"radius", FieldType::Double, 1, kState});
  fMass_ = addField({"mass", FieldType::Double, 1, kState});
  fMaterial_ = addField({"material", FieldType::Int64, 1, kState});
  fFixed_ = addField({"fixed", FieldType::Int64, 1, kState});
}

FieldId ParticleStore::addField(const FieldInfo& info) {
  const int before = registry_.size();
  const FieldId f = registry_.add(info);
  if (registry_.size() > before) {
    columns_.emplace_back();
    columns_.back().assign(static_cast<std::size_t>(nTotal_) * info.bytesPerParticle(), 0);
  }
  return f;
}

void ParticleStore::resizeColumns(int n) {
  for (int f = 0; f < registry_.size(); ++f)
    columns_[static_cast<std::size_t>(f)].resize(static_cast<std::size_t>(n) *
                                                  registry_.info(f).bytesPerParticle());
  shift_.resize(static_cast<std::size_t>(n), Vec3::Zero());
  nTotal_ = n;
}

int ParticleStore::appendOwned() {
  clearGhosts();
  resizeColumns(nOwned_ + 1);
  const int i = nOwned_++;
  for (int f = 0; f < registry_.size(); ++f) {
    const std::size_t b = registry_.info(f).bytesPerParticle();
    std::memset(columns_[static_cast<std::size_t>(f)].data() + static_cast<std::size_t>(i) * b, 0, b);
  }
  shift_[static_cast<std::size_t>(i)].setZero();
  return i;
}

void ParticleStore::removeOwned(const std::vector<char>& remove) {
  clearGhosts();
  int k = 0;
  for (int i = 0; i < nOwned_; ++i) {
    if (remove[static_cast<std::size_t>(i)]) continue;
    if (k != i) copyParticle(i, k);
    ++k;
  }
  nOwned_ = k;
  resizeColumns(k);
}

void ParticleStore::clearGhosts() { resizeColumns(nOwned_); }

int ParticleStore::appendGhost() {
  const int i = nTotal_;
  resizeColumns(nTotal_ + 1);
  shift_[static_cast<std::size_t>(i)].setZero();
  return i;
}

void ParticleStore::permuteOwned(const std::vector<int>& perm) {
  clearGhosts();
  for (int f = 0; f < registry_.size(); ++f) {
    const std::size_t b = registry_.info(f).bytesPerParticle();
    auto& c = columns_[static_cast<std::size_t>(f)];
    std::vector<unsigned char> out(c.size());
    for (std::size_t k = 0; k < perm.size(); ++k)
      std::memcpy(out.data() + k * b, c.data() + static_cast<std::size_t>(perm[k]) * b, b);
    c.swap(out);
  }
}

void ParticleStore::copyParticle(int src, int dst) {
  for (int f = 0; f < registry_.size(); ++f) {
    const std::size_t b = registry_.info(f).bytesPerParticle();
    auto& c = columns_[static_cast<std::size_t>(f)];
    std::memcpy(c.data() + static_cast<std::size_t>(dst) * b,
                c.data() + static_cast<std::size_t>(src) * b, b);
  }
  shift_[static_cast<std::size_t>(dst)] = shift_[static_cast<std::size_t>(src)];
}

std::size_t ParticleStore::packedBytes(const std::vector<FieldId>& fields) const {
  std::size_t n = 0;
  for (FieldId f : fields) n += registry_.info(f).bytesPerParticle();
  return n;
}

void ParticleStore::pack(int i, const std::vector<FieldId>& fields, unsigned char* out) const {
  for (FieldId f : fields) {
    const std::size_t b = registry_.info(f).bytesPerParticle();
    std::memcpy(out, columns_[static_cast<std::size_t>(f)].data() + static_cast<std::size_t>(i) * b, b);
    out += b;
  }
}

void ParticleStore::unpack(int i, const std::vector<FieldId>& fields, const unsigned char* in) {
  for (FieldId f : fields) {
    const std::size_t b = registry_.info(f).bytesPerParticle();
    std::memcpy(columns_[static_cast<std::size_t>(f)].data() + static_cast<std::size_t>(i) * b, in, b);
    in += b;
  }
}

}  // namespace meltdem
