#include "sim/contact_forces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meltdem {

ContactForces::ContactForces(const MaterialTable& materials, std::vector<PrimitiveWall> walls)
    : mat_(materials), walls_(std::move(walls)) {
  using NM = cmd::NormalModel;
  using TM = cmd::TangentialModel;
  using RM = cmd::RollingModel;
  auto choosePair = [](const cmd::ContactModel& m) -> PairFn {
#define MELTDEM_PAIR(n, t, r) \
  if (m.normal == n && m.tangential == t && m.rolling == r) return &ContactForces::pairLoop<n, t, r>;
    MELTDEM_PAIR(NM::Hertz, TM::History, RM::Off)
    MELTDEM_PAIR(NM::Hertz, TM::History, RM::Cdt)
    MELTDEM_PAIR(NM::Hertz, TM::NoHistory, RM::Off)
    MELTDEM_PAIR(NM::Hertz, TM::NoHistory, RM::Cdt)
    MELTDEM_PAIR(NM::Hooke, TM::History, RM::Off)
    MELTDEM_PAIR(NM::Hooke, TM::History, RM::Cdt)
    MELTDEM_PAIR(NM::Hooke, TM::NoHistory, RM::Off)
    MELTDEM_PAIR(NM::Hooke, TM::NoHistory, RM::Cdt)
#undef MELTDEM_PAIR
    return nullptr;
  };
  auto chooseWall = [](const cmd::ContactModel& m) -> WallFn {
#define MELTDEM_WALL(n, t, r) \
  if (m.normal == n && m.tangential == t && m.rolling == r) return &ContactForces::wallLoop<n, t, r>;
    MELTDEM_WALL(NM::Hertz, TM::History, RM::Off)
    MELTDEM_WALL(NM::Hertz, TM::History, RM::Cdt)
    MELTDEM_WALL(NM::Hertz, TM::NoHistory, RM::Off)
    MELTDEM_WALL(NM::Hertz, TM::NoHistory, RM::Cdt)
    MELTDEM_WALL(NM::Hooke, TM::History, RM::Off)
    MELTDEM_WALL(NM::Hooke, TM::History, RM::Cdt)
    MELTDEM_WALL(NM::Hooke, TM::NoHistory, RM::Off)
    MELTDEM_WALL(NM::Hooke, TM::NoHistory, RM::Cdt)
#undef MELTDEM_WALL
    return nullptr;
  };
  pairFn_ = choosePair(mat_.particleModel);
  wallFn_ = chooseWall(mat_.wallModel);
}

template <cmd::NormalModel N, cmd::TangentialModel T, cmd::RollingModel R>
void ContactForces::pairLoop(ParticleStore& store, const NeighborList& list, double dt) {
  const auto& pairs = list.pairs();
  const std::size_t np = pairs.size();
  pairHistory_.resize(np, Vec3::Zero());
  pairTouch_.resize(np, 0);
  if (touching_.size() < np) touching_.resize(np);
  // Raw pointers and local accumulators: the char stores to `touch` may alias anything, so
  // members and vector internals would otherwise be reloaded after each of them.
  const NeighborList::Pair* pr = pairs.data();
  Vec3* hist = pairHistory_.data();
  char* touch = pairTouch_.data();
  TouchingPair* tp = touching_.data();
  std::size_t nt = 0;
  const Vec3* x = store.x();
  const Vec3* sh = store.shift();
  const Vec3* v = store.v();
  const Vec3* w = store.omega();
  const double* rad = store.radius();
  const double* m = store.mass();
  const std::int64_t* mat = store.material();
  const std::int64_t* fixed = store.fixedFlag();
  const std::int64_t* id = store.id();
  const int nOwned = store.nOwned();
  // Forces go straight into both ends, ghosts included (their sums are never read): the
  // list order makes each particle's sum run over its partners in canonical order.
  Vec3* f = store.force();
  Vec3* t = store.torque();
  std::fill_n(f, store.size(), Vec3::Zero());
  std::fill_n(t, store.size(), Vec3::Zero());
  double maxRatio = stats_.maxOverlapRatio, energy = 0;
  std::int64_t maxA = stats_.maxOverlapIdA, maxB = stats_.maxOverlapIdB, contacts = 0;
  for (std::size_t p = 0; p < np; ++p) {
    const int a = pr[p].a, b = pr[p].b;
    const Vec3 d = (x[a] - x[b]) + (sh[a] - sh[b]);
    const double rsum = rad[a] + rad[b];
    const double r2 = d.squaredNorm();
    if (r2 >= rsum * rsum) {
      if (touch[p]) {
        hist[p].setZero();
        touch[p] = 0;
      }
      continue;
    }
    const double dist = std::sqrt(r2);
    contact::ContactGeom g;
    g.overlap = rsum - dist;
    g.n = dist > 0 ? Vec3(d / dist) : Vec3(0, 0, 1);
    g.Reff = rad[a] * rad[b] / rsum;
    if (fixed[a] && !fixed[b]) g.meff = m[b];
    else if (fixed[b] && !fixed[a]) g.meff = m[a];
    else g.meff = m[a] * m[b] / (m[a] + m[b]);
    g.armA = rad[a] - 0.5 * g.overlap;
    g.armB = rad[b] - 0.5 * g.overlap;
    g.va = v[a];
    g.vb = v[b];
    g.wa = w[a];
    g.wb = w[b];
    const contact::PairParams& pp = mat_.particlePair(static_cast<int>(mat[a]), static_cast<int>(mat[b]));
    const contact::ContactResult res = contact::evaluateT<N, T, R>(pp, g, hist[p], dt);
    touch[p] = 1;
    f[a] += res.force;
    t[a] += res.torqueA;
    f[b] -= res.force;
    t[b] += res.torqueB;
    tp[nt++] = {static_cast<int>(p), g.overlap, res.contactRadius};
    const double ratio = g.overlap / std::min(rad[a], rad[b]);
    const bool both = a < nOwned && b < nOwned;
    if (ratio > maxRatio) {
      maxRatio = ratio;
      maxA = id[a];
      maxB = id[b];
    }
    // A pair with a ghost is computed on two ranks: each books half of it.
    energy += (both ? 1.0 : 0.5) * res.elasticEnergy;
    contacts += both ? 2 : 1;
  }
  stats_.maxOverlapRatio = maxRatio;
  stats_.maxOverlapIdA = maxA;
  stats_.maxOverlapIdB = maxB;
  stats_.elasticEnergy += energy;
  stats_.contacts += contacts;
  nTouching_ = nt;
}

template <cmd::NormalModel N, cmd::TangentialModel T, cmd::RollingModel R>
void ContactForces::wallLoop(ParticleStore& store, double dt) {
  const int nOwned = store.nOwned();
  const std::size_t nw = walls_.size();
  if (wallCandStart_.size() != nw + 1 || wallCandOwned_ != nOwned)
    pickWallCandidates(store, std::numeric_limits<double>::infinity());  // no load() yet: all
  const Vec3* x = store.x();
  const Vec3* v = store.v();
  const Vec3* w = store.omega();
  const double* rad = store.radius();
  const double* m = store.mass();
  const std::int64_t* mat = store.material();
  const std::int64_t* fixed = store.fixedFlag();
  const std::int64_t* id = store.id();
  Vec3* f = store.force();
  Vec3* t = store.torque();
  // Wall by wall: each particle still adds its walls in deck order after its pairs.
  for (std::size_t k = 0; k < nw; ++k) {
    const PrimitiveWall& wall = walls_[k];
    const contact::PairParams* pp = nullptr;
    std::int64_t lastMat = -1;
    Vec3 wallF = Vec3::Zero();
    for (int c = wallCandStart_[k]; c < wallCandStart_[k + 1]; ++c) {
      const int i = wallCand_[static_cast<std::size_t>(c)];
      const auto h = static_cast<std::size_t>(c);
      const WallContact wc = contactWith(wall, x[i], rad[i]);
      wallOverlap_[h] = wc.overlap;  // fixed particles still touch (and conduct)
      if (fixed[i]) continue;
      if (wc.overlap <= 0) {
        wallHistory_[h].setZero();
        wallTouch_[h] = 0;
        continue;
      }
      contact::ContactGeom g;
      g.overlap = wc.overlap;
      g.n = wc.n;
      g.Reff = rad[i];
      g.meff = m[i];
      g.armA = rad[i] - wc.overlap;
      g.armB = 0;
      g.va = v[i];
      g.wa = w[i];
      if (mat[i] != lastMat) {
        lastMat = mat[i];
        pp = &mat_.wallPair(static_cast<int>(mat[i]), wall.material);
      }
      const contact::ContactResult res = contact::evaluateT<N, T, R>(*pp, g, wallHistory_[h], dt);
      wallTouch_[h] = 1;
      f[i] += res.force;
      t[i] += res.torqueA;
      wallF += res.force;
      const double ratio = wc.overlap / rad[i];
      if (ratio > stats_.maxOverlapRatio) {
        stats_.maxOverlapRatio = ratio;
        stats_.maxOverlapIdA = id[i];
        stats_.maxOverlapIdB = -1 - static_cast<std::int64_t>(k);
      }
      stats_.elasticEnergy += res.elasticEnergy;
    }
    stats_.wallForce[k] += wallF;
  }
}

void ContactForces::pickWallCandidates(const ParticleStore& store, double margin) {
  // A particle farther than radius + margin from a wall cannot reach it before the next
  // rebuild; its overlap stays at 0 (apart) for readers such as heat conduction. Springs
  // start unloaded (load() fills them in).
  const int nOwned = store.nOwned();
  const std::size_t nw = walls_.size();
  wallCandStart_.assign(nw + 1, 0);
  wallCand_.clear();
  const Vec3* x = store.x();
  const double* rad = store.radius();
  for (std::size_t k = 0; k < nw; ++k) {
    for (int i = 0; i < nOwned; ++i)
      if (contactWith(walls_[k], x[i], rad[i]).overlap > -margin) wallCand_.push_back(i);
    wallCandStart_[k + 1] = static_cast<int>(wallCand_.size());
  }
  wallOverlap_.assign(wallCand_.size(), 0.0);
  wallHistory_.assign(wallCand_.size(), Vec3::Zero());
  wallTouch_.assign(wallCand_.size(), 0);
  wallCandOwned_ = nOwned;
}

void ContactForces::compute(ParticleStore& store, const NeighborList& list, double dt) {
  stats_ = ContactStats{};
  stats_.wallForce.assign(walls_.size(), Vec3::Zero());
  (this->*pairFn_)(store, list, dt);
  if (!walls_.empty()) (this->*wallFn_)(store, dt);
  else wallOverlap_.clear();
}

void ContactForces::save(const ParticleStore& store, const NeighborList& list,
                         ContactHistoryStore& out) const {
  out.clear();
  const int nOwned = store.nOwned();
  const std::int64_t* id = store.id();
  const auto& pairs = list.pairs();
  std::size_t count = 0;
  for (std::size_t p = 0; p < pairs.size() && p < pairTouch_.size(); ++p)
    if (pairTouch_[p]) count += (pairs[p].a < nOwned) + (pairs[p].b < nOwned);
  for (const char w : wallTouch_) count += w ? 1 : 0;
  out.reserve(count);
  for (std::size_t p = 0; p < pairs.size() && p < pairTouch_.size(); ++p) {
    if (!pairTouch_[p]) continue;
    const int a = pairs[p].a, b = pairs[p].b;
    if (a < nOwned) out.add(id[a], id[b], pairHistory_[p]);
    if (b < nOwned) out.add(id[b], id[a], pairHistory_[p]);
  }
  const std::size_t nw = walls_.size();
  for (std::size_t k = 0; k < nw && wallCandStart_.size() == nw + 1; ++k)
    for (int c = wallCandStart_[k]; c < wallCandStart_[k + 1]; ++c)
      if (wallTouch_[static_cast<std::size_t>(c)])
        out.add(id[wallCand_[static_cast<std::size_t>(c)]], -1 - static_cast<std::int64_t>(k), wallHistory_[static_cast<std::size_t>(c)]);
}

void ContactForces::load(const ParticleStore& store, const NeighborList& list,
                         const ContactHistoryStore& in, double skin) {
  const int nOwned = store.nOwned();
  const std::int64_t* id = store.id();
  const auto& pairs = list.pairs();
  pairHistory_.assign(pairs.size(), Vec3::Zero());
  pairTouch_.assign(pairs.size(), 0);
  nTouching_ = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const int a = pairs[p].a, b = pairs[p].b;
    const Vec3* h = a < nOwned ? in.find(id[a], id[b]) : in.find(id[b], id[a]);
    if (h) {
      pairHistory_[p] = *h;
      pairTouch_[p] = 1;
    }
  }
  const std::size_t nw = walls_.size();
  // A full skin of margin: after a rebuild outside the schedule (balance, melting) a particle
  // may travel up to skin/2 beyond its position at the last scheduled one.
  pickWallCandidates(store, skin);
  for (std::size_t k = 0; k < nw; ++k)
    for (int c = wallCandStart_[k]; c < wallCandStart_[k + 1]; ++c) {
      const int i = wallCand_[static_cast<std::size_t>(c)];
      if (const Vec3* h = in.find(id[i], -1 - static_cast<std::int64_t>(k))) {
        wallHistory_[static_cast<std::size_t>(c)] = *h;
        wallTouch_[static_cast<std::size_t>(c)] = 1;
      }
    }
}

}  // namespace meltdem
