#include "sim/contact_forces.hpp"

#include <algorithm>
#include <cmath>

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
  pairOut_.resize(np);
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
  for (std::size_t p = 0; p < np; ++p) {
    const int a = pairs[p].a, b = pairs[p].b;
    const Vec3 d = (x[a] - x[b]) + (sh[a] - sh[b]);
    const double rsum = rad[a] + rad[b];
    const double r2 = d.squaredNorm();
    PairResult& out = pairOut_[p];
    if (r2 >= rsum * rsum) {
      pairHistory_[p].setZero();
      pairTouch_[p] = 0;
      out = PairResult{};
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
    const contact::ContactResult res = contact::evaluateT<N, T, R>(pp, g, pairHistory_[p], dt);
    pairTouch_[p] = 1;
    out.force = res.force;
    out.torqueA = res.torqueA;
    out.torqueB = res.torqueB;
    out.contactRadius = res.contactRadius;
    out.overlap = g.overlap;
    const double ratio = g.overlap / std::min(rad[a], rad[b]);
    const bool ownedA = a < nOwned, ownedB = b < nOwned;
    if (ratio > stats_.maxOverlapRatio) {
      stats_.maxOverlapRatio = ratio;
      stats_.maxOverlapIdA = id[a];
      stats_.maxOverlapIdB = id[b];
    }
    // A pair with a ghost is computed on two ranks: each books half of it.
    const double share = (ownedA && ownedB) ? 1.0 : 0.5;
    stats_.elasticEnergy += share * res.elasticEnergy;
    if (ownedA && ownedB) stats_.contacts += 2;
    else stats_.contacts += 1;
  }
  // Sum per owned particle in slot order (partners by increasing global id).
  Vec3* f = store.force();
  Vec3* t = store.torque();
  const auto& slots = list.slots();
  for (int i = 0; i < nOwned; ++i) {
    Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
    for (int s = list.slotBegin(i); s < list.slotEnd(i); ++s) {
      const PairSlot& sl = slots[static_cast<std::size_t>(s)];
      const PairResult& r = pairOut_[static_cast<std::size_t>(sl.pair)];
      if (sl.sign > 0) {
        fi += r.force;
        ti += r.torqueA;
      } else {
        fi -= r.force;
        ti += r.torqueB;
      }
    }
    f[i] = fi;
    t[i] = ti;
  }
}

template <cmd::NormalModel N, cmd::TangentialModel T, cmd::RollingModel R>
void ContactForces::wallLoop(ParticleStore& store, double dt) {
  const int nOwned = store.nOwned();
  const std::size_t nw = walls_.size();
  wallHistory_.resize(static_cast<std::size_t>(nOwned) * nw, Vec3::Zero());
  wallTouch_.resize(static_cast<std::size_t>(nOwned) * nw, 0);
  wallOverlap_.assign(static_cast<std::size_t>(nOwned) * nw, 0.0);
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
  for (int i = 0; i < nOwned; ++i) {
    for (std::size_t k = 0; k < nw; ++k) {
      const std::size_t h = static_cast<std::size_t>(i) * nw + k;
      const WallContact wc = contactWith(walls_[k], x[i], rad[i]);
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
      const contact::PairParams& pp = mat_.wallPair(static_cast<int>(mat[i]), walls_[k].material);
      const contact::ContactResult res = contact::evaluateT<N, T, R>(pp, g, wallHistory_[h], dt);
      wallTouch_[h] = 1;
      f[i] += res.force;
      t[i] += res.torqueA;
      stats_.wallForce[k] += res.force;
      const double ratio = wc.overlap / rad[i];
      if (ratio > stats_.maxOverlapRatio) {
        stats_.maxOverlapRatio = ratio;
        stats_.maxOverlapIdA = id[i];
        stats_.maxOverlapIdB = -1 - static_cast<std::int64_t>(k);
      }
      stats_.elasticEnergy += res.elasticEnergy;
    }
  }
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
  for (std::size_t p = 0; p < pairs.size() && p < pairTouch_.size(); ++p) {
    if (!pairTouch_[p]) continue;
    const int a = pairs[p].a, b = pairs[p].b;
    if (a < nOwned) out.add(id[a], id[b], pairHistory_[p]);
    if (b < nOwned) out.add(id[b], id[a], pairHistory_[p]);
  }
  const std::size_t nw = walls_.size();
  for (int i = 0; i < nOwned; ++i)
    for (std::size_t k = 0; k < nw; ++k) {
      const std::size_t h = static_cast<std::size_t>(i) * nw + k;
      if (h < wallTouch_.size() && wallTouch_[h])
        out.add(id[i], -1 - static_cast<std::int64_t>(k), wallHistory_[h]);
    }
}

void ContactForces::load(const ParticleStore& store, const NeighborList& list,
                         const ContactHistoryStore& in) {
  const int nOwned = store.nOwned();
  const std::int64_t* id = store.id();
  const auto& pairs = list.pairs();
  pairHistory_.assign(pairs.size(), Vec3::Zero());
  pairTouch_.assign(pairs.size(), 0);
  pairOut_.assign(pairs.size(), PairResult{});
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const int a = pairs[p].a, b = pairs[p].b;
    const Vec3* h = a < nOwned ? in.find(id[a], id[b]) : in.find(id[b], id[a]);
    if (h) {
      pairHistory_[p] = *h;
      pairTouch_[p] = 1;
    }
  }
  const std::size_t nw = walls_.size();
  wallHistory_.assign(static_cast<std::size_t>(nOwned) * nw, Vec3::Zero());
  wallTouch_.assign(static_cast<std::size_t>(nOwned) * nw, 0);
  wallOverlap_.assign(static_cast<std::size_t>(nOwned) * nw, 0.0);
  for (int i = 0; i < nOwned; ++i)
    for (std::size_t k = 0; k < nw; ++k)
      if (const Vec3* h = in.find(id[i], -1 - static_cast<std::int64_t>(k))) {
        wallHistory_[static_cast<std::size_t>(i) * nw + k] = *h;
        wallTouch_[static_cast<std::size_t>(i) * nw + k] = 1;
      }
}

}  // namespace meltdem
