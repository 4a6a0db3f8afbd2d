#include "contact/contact_forces.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>

namespace meltdem {

ContactForces::ContactForces(const MaterialTable& materials, WallList walls, bool imageShifts, const double* clock)
    : mat_(materials), walls_(std::move(walls)), imageShifts_(imageShifts), clock_(clock),
      batch_(std::make_unique<contact::HertzBatch>()) {
  pairFn_ = contact::dispatchModel(mat_.particleModel, [](auto tag) -> PairFn {
    using M = decltype(tag);
    return &ContactForces::pairLoop<M::normal, M::tangential, M::rolling>;
  });
  wallFn_ = contact::dispatchModel(mat_.wallModel, [](auto tag) -> WallFn {
    using M = decltype(tag);
    return &ContactForces::wallLoop<M::normal, M::tangential, M::rolling>;
  });
}

namespace {

// Adds evaluated pair contacts to both ends and the books, in list order. Forces go
// straight into both ends, ghosts included (their sums are never read): the list order
// makes each particle's sum run over its partners in canonical order.
struct PairBooks {
  Vec3* f;
  Vec3* t;
  char* touch;
  ContactForces::TouchingPair* tp;
  const std::int64_t* id;
  int nOwned;
  std::size_t nt;
  double maxRatio, energy;
  std::int64_t maxA, maxB, contacts;

  void add(std::size_t p, int a, int b, const Vec3& force, const Vec3& torqueA, const Vec3& torqueB, double overlap,
           double ratio, double contactRadius, double elastic) {
    touch[p] = 1;
    f[a] += force;
    t[a] += torqueA;
    f[b] -= force;
    t[b] += torqueB;
    tp[nt++] = {a, b, overlap, contactRadius};
    const bool both = a < nOwned && b < nOwned;
    if (ratio > maxRatio) {
      maxRatio = ratio;
      maxA = id[a];
      maxB = id[b];
    }
    // A pair with a ghost is computed on two ranks: each books half of it.
    energy += (both ? 1.0 : 0.5) * elastic;
    contacts += both ? 2 : 1;
  }
};

}  // namespace

template <cmd::NormalModel N, cmd::TangentialModel T, cmd::RollingModel R>
void ContactForces::pairLoop(ParticleStore& store, const NeighborList& list, double dt) {
  const auto& pairs = list.pairs();
  const std::size_t np = pairs.size();
  pairHistory_.resize(np, Vec3::Zero());
  pairTouch_.resize(np, 0);
  // Raw pointers, and copies of them and of the books in the hot loops: the char stores to
  // `touch` may alias anything a pointer reaches (members, vector internals, variables the
  // lambdas capture), which would otherwise be reloaded after each of them.
  const NeighborList::Pair* pr = pairs.data();
  Vec3* hist = pairHistory_.data();
  char* touch = pairTouch_.data();
  TouchingPair* tp = touching_.data();
  // The touching list grows to the largest touching count seen plus a quarter (about half
  // the list pairs touch in a settled bed; sizing it to the list cost 24 bytes per pair).
  auto room = [&](std::size_t used, std::size_t more) {
    const std::size_t need = used + more;
    if (touching_.size() >= need) return;
    touching_.reserve(need + need / 4);
    touching_.resize(touching_.capacity());
    tp = touching_.data();
  };
  const Vec3* x = store.x();
  const Vec3* sh = store.shift();
  const Vec3* v = store.v();
  const Vec3* w = store.omega();
  const double* rad = store.radius();
  const double* m = store.mass();
  const std::int64_t* mat = store.material();
  const std::int64_t* fixed = store.fixedFlag();
  const std::int64_t* id = store.id();
  Vec3* f = store.force();
  Vec3* t = store.torque();
  std::fill_n(f, store.size(), Vec3::Zero());
  std::fill_n(t, store.size(), Vec3::Zero());
  PairBooks books{f, t, touch, tp, id, store.nOwned(), 0, stats_.maxOverlapRatio, 0, stats_.maxOverlapIdA,
                  stats_.maxOverlapIdB, 0};
  if constexpr (N == cmd::NormalModel::Hertz) {
    // Touching pairs are gathered into SIMD lanes, evaluated a batch at a time, and booked
    // in list order: the same sums, in the same order, as one pair at a time.
    contact::HertzBatch& bt = *batch_;
    constexpr int kLanes = contact::HertzBatch::kLanes;
    int lane[kLanes];  // list index of each lane
    int nb = 0;
    auto flush = [&] {
      contact::hertzBatch<T, R>(bt, nb, dt);
      room(books.nt, static_cast<std::size_t>(nb));
      books.tp = tp;
      // A copy no pointer reaches: the char stores to `touch` cannot alias it.
      PairBooks bk = books;
      const NeighborList::Pair* const lpr = pr;
      Vec3* const lhist = hist;
      for (int k = 0; k < nb; ++k) {
        const auto p = static_cast<std::size_t>(lane[k]);
        const int a = lpr[p].a, b = lpr[p].b;
        if constexpr (T == cmd::TangentialModel::History) lhist[p] = Vec3(bt.hx[k], bt.hy[k], bt.hz[k]);
        bk.add(p, a, b, Vec3(bt.fx[k], bt.fy[k], bt.fz[k]), Vec3(bt.tax[k], bt.tay[k], bt.taz[k]),
               Vec3(bt.tbx[k], bt.tby[k], bt.tbz[k]), bt.overlap[k], bt.ratio[k], bt.contactRadius[k],
               bt.energy[k]);
      }
      books = bk;
      nb = 0;
    };
    // Lanes that every pair fills alike are filled once: the parameters of a one-material
    // scene, and the fixed flags when no local particle is fixed.
    const bool oneMaterial = mat_.count() == 1;
    if (oneMaterial) bt.setParamsAll(contact::lawParams<N>(mat_.particlePair(0, 0)));
    const bool anyFixed = anyFixed_;
    if (!anyFixed) {
      std::fill_n(bt.fixedA, kLanes, 0.0);
      std::fill_n(bt.fixedB, kLanes, 0.0);
    }
    // A chunk of list pairs at a time: first which of them touch, without a branch on it
    // (about half do, in no order a branch predictor could learn), then the touching ones
    // into lanes, in list order, their positions still in L1. Without periodic boundaries
    // every image shift is 0: the loop skips adding them (the same choice on every rank,
    // made from the deck).
    constexpr std::size_t kChunk = 256;
    int hit[kChunk];
    auto gather = [&](auto shifted) {
      // Copies the char stores cannot alias, so they stay in registers through the loops.
      const NeighborList::Pair* const lpr = pr;
      const Vec3* const lx = x;
      const Vec3* const lsh = sh;
      const double* const lrad = rad;
      Vec3* const lhist = hist;
      char* const ltouch = touch;
      const Vec3* const lv = v;
      const Vec3* const lw = w;
      const double* const lm = m;
      const std::int64_t* const lfixed = fixed;
      auto offset = [&](int a, int b) {
        Vec3 d = lx[a] - lx[b];
        if constexpr (decltype(shifted)::value) d += lsh[a] - lsh[b];
        return d;
      };
      for (std::size_t p0 = 0; p0 < np; p0 += kChunk) {
        const std::size_t p1 = std::min(np, p0 + kChunk);
        int nh = 0;
        for (std::size_t p = p0; p < p1; ++p) {
          const int a = lpr[p].a, b = lpr[p].b;
          const double rsum = lrad[a] + lrad[b];
          const bool on = offset(a, b).squaredNorm() < rsum * rsum;
          hit[nh] = static_cast<int>(p);
          nh += on ? 1 : 0;
          // A pair that stopped touching drops its spring (rare: a well-predicted branch).
          if ((static_cast<unsigned>(ltouch[p] != 0) & static_cast<unsigned>(!on)) != 0) {
            lhist[p].setZero();
            ltouch[p] = 0;
          }
        }
        for (int h = 0; h < nh; ++h) {
          const auto p = static_cast<std::size_t>(hit[h]);
          const int a = lpr[p].a, b = lpr[p].b;
          const Vec3 d = offset(a, b);
          const int k = nb++;
          lane[k] = static_cast<int>(p);
          bt.dx[k] = d.x();
          bt.dy[k] = d.y();
          bt.dz[k] = d.z();
          bt.ra[k] = lrad[a];
          bt.rb[k] = lrad[b];
          bt.ma[k] = lm[a];
          bt.mb[k] = lm[b];
          if (anyFixed) {
            bt.fixedA[k] = lfixed[a] != 0 ? 1.0 : 0.0;
            bt.fixedB[k] = lfixed[b] != 0 ? 1.0 : 0.0;
          }
          bt.setMotion(k, lv[a], lv[b], lw[a], lw[b]);
          if (!oneMaterial)
            bt.setParams(k, contact::lawParams<N>(mat_.particlePair(static_cast<int>(mat[a]), static_cast<int>(mat[b]))));
          if constexpr (T == cmd::TangentialModel::History) bt.setSpring(k, lhist[p]);
          if (nb == kLanes) flush();
        }
      }
    };
    if (imageShifts_) gather(std::true_type{});
    else gather(std::false_type{});
    if (nb > 0) flush();
  } else {
    for (std::size_t p = 0; p < np; ++p) {
      const int a = pr[p].a, b = pr[p].b;
      const Vec3 d = (x[a] - x[b]) + (sh[a] - sh[b]);
      const double rsum = rad[a] + rad[b];
      if (d.squaredNorm() >= rsum * rsum) {
        if (touch[p]) {
          hist[p].setZero();
          touch[p] = 0;
        }
        continue;
      }
      const contact::Geometry g =
          contact::pairGeometry(contact::d3(d), rad[a], rad[b], m[a], m[b], fixed[a] != 0, fixed[b] != 0);
      const contact::PairParams& pp = mat_.particlePair(static_cast<int>(mat[a]), static_cast<int>(mat[b]));
      const contact::ContactResult res =
          contact::evaluateT<N, T, R>(pp, contact::contactGeom(g, v[a], v[b], w[a], w[b]), hist[p], dt);
      room(books.nt, 1);
      books.tp = tp;
      books.add(p, a, b, res.force, res.torqueA, res.torqueB, g.overlap, g.overlap / std::min(rad[a], rad[b]),
                res.contactRadius, res.elasticEnergy);
    }
  }
  stats_.maxOverlapRatio = books.maxRatio;
  stats_.maxOverlapIdA = books.maxA;
  stats_.maxOverlapIdB = books.maxB;
  stats_.elasticEnergy += books.energy;
  stats_.contacts += books.contacts;
  nTouching_ = books.nt;
}

template <cmd::NormalModel N, cmd::TangentialModel T, cmd::RollingModel R>
void ContactForces::wallLoop(ParticleStore& store, double dt) {
  const int nOwned = store.nOwned();
  const std::size_t nw = walls_.size();
  if (wallCand_.size() != nw || wallCandOwned_ != nOwned)
    pickWallCandidates(store, std::numeric_limits<double>::infinity());  // no load() yet: all
  const double time = now();
  for (std::size_t k = 0; k < nw; ++k)
    if (wallCache_[k].valid && walls_[k]->moves() && walls_[k]->travel(wallCache_[k].pickTime, time) > wallSlack_[k])
      pickWall(k, store);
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
  // This step's contacts replace the last step's; a contact keeps its spring when the last
  // step had the same (particle, key). Both lists ascend in (particle, key) per wall.
  WallHits& nowHits = wallScratch_;
  const WallHits& before = wallHits_;
  nowHits.clear();
  nowHits.start.assign(nw + 1, 0);
  // Wall by wall: each particle still adds its walls in deck order after its pairs.
  for (std::size_t k = 0; k < nw; ++k) {
    const Wall& wall = *walls_[k];
    const std::vector<int>& cand = wallCand_[k];
    hitScratch_.clear();
    wall.contacts(cand, x, rad, time, wallCache_[k], hitScratch_);
    std::size_t o = before.start.size() == nw + 1 ? before.start[k] : 0;
    const std::size_t oEnd = before.start.size() == nw + 1 ? before.start[k + 1] : 0;
    const contact::PairParams* pp = nullptr;
    std::int64_t lastMat = -1;
    Vec3 wallF = Vec3::Zero();
    const bool moving = wall.moves();
    const Vec3 wallOmega = wall.angularVelocity(time);
    const Vec3 origin = wall.torqueOrigin(time);
    // Springs against a rotating wall are stored in its body frame (walls/wall.hpp).
    const bool rotates = wall.rotates();
    const Eigen::Matrix3d toWorld = rotates ? wall.orientation(time) : Eigen::Matrix3d::Identity();
    const std::size_t base = nowHits.particle.size();
    nowHits.resize(base + hitScratch_.size());
    // Books contact h (in hit order, so each particle's sum and the wall's run in that order).
    auto finish = [&](std::size_t h, const Vec3& force, const Vec3& torqueA, const Vec3& torqueB,
                      const Vec3& springWorld, double elastic) {
      const WallHit& hit = hitScratch_[h];
      const int i = cand[static_cast<std::size_t>(hit.slot)];
      const std::size_t q = base + h;
      nowHits.history[q] = rotates ? Vec3(toWorld.transpose() * springWorld) : springWorld;
      nowHits.touch[q] = 1;
      f[i] += force;
      t[i] += torqueA;
      wallF += force;
      // On the wall: the reaction at the contact point (on the wall's surface), and the
      // law's torque on the other body.
      const Vec3 point = x[i] - (rad[i] - hit.overlap) * hit.n;
      nowHits.force[q] = -force;
      nowHits.torque[q] = (point - origin).cross(-force) + torqueB;
      const double ratio = hit.overlap / rad[i];
      if (ratio > stats_.maxOverlapRatio) {
        stats_.maxOverlapRatio = ratio;
        stats_.maxOverlapIdA = id[i];
        stats_.maxOverlapIdB = -1 - static_cast<std::int64_t>(k);
      }
      stats_.elasticEnergy += elastic;
    };
    // Hertz contacts go through the SIMD lanes (the scalar law's bits), booked in hit order.
    [[maybe_unused]] contact::HertzBatch& bt = *batch_;
    [[maybe_unused]] int lane[contact::HertzBatch::kLanes];
    [[maybe_unused]] int nb = 0;
    [[maybe_unused]] auto flush = [&] {
      contact::hertzWallBatch<T, R>(bt, nb, dt);
      for (int b = 0; b < nb; ++b)
        finish(static_cast<std::size_t>(lane[b]), Vec3(bt.fx[b], bt.fy[b], bt.fz[b]),
               Vec3(bt.tax[b], bt.tay[b], bt.taz[b]), Vec3(bt.tbx[b], bt.tby[b], bt.tbz[b]),
               Vec3(bt.hx[b], bt.hy[b], bt.hz[b]), bt.energy[b]);
      nb = 0;
    };
    const bool oneMaterial = mat_.count() == 1;
    if (oneMaterial) pp = &mat_.wallPair(0, wall.material());
    if constexpr (N == cmd::NormalModel::Hertz)
      if (oneMaterial) bt.setParamsAll(contact::lawParams<N>(*pp));
    for (std::size_t h = 0; h < hitScratch_.size(); ++h) {
      const WallHit& hit = hitScratch_[h];
      const int i = cand[static_cast<std::size_t>(hit.slot)];
      while (o < oEnd && (before.particle[o] < i || (before.particle[o] == i && before.key[o] < hit.key))) ++o;
      Vec3 spring = Vec3::Zero();
      char touch = 0;
      if (o < oEnd && before.particle[o] == i && before.key[o] == hit.key) {
        spring = before.history[o];
        touch = before.touch[o];
      }
      const std::size_t q = base + h;
      nowHits.key[q] = hit.key;
      nowHits.particle[q] = i;
      nowHits.overlap[q] = hit.overlap;  // fixed particles still touch (and conduct)
      // Without fixed particles or a second material, two columns (two cache misses per
      // contact) are not read.
      const bool isFixed = anyFixed_ && fixed[i] != 0;
      if (isFixed || hit.overlap <= 0) {
        nowHits.history[q] = isFixed ? spring : Vec3::Zero();
        nowHits.touch[q] = isFixed ? touch : 0;
        nowHits.force[q] = Vec3::Zero();
        nowHits.torque[q] = Vec3::Zero();
        continue;
      }
      if (!oneMaterial && mat[i] != lastMat) {
        lastMat = mat[i];
        pp = &mat_.wallPair(static_cast<int>(mat[i]), wall.material());
      }
      if (rotates) spring = toWorld * spring;
      const Vec3 vWall = moving ? hit.velocity : Vec3::Zero();
      const Vec3 wWall = moving ? wallOmega : Vec3::Zero();
      if constexpr (N == cmd::NormalModel::Hertz) {
        const int b = nb++;
        lane[b] = static_cast<int>(h);
        bt.overlap[b] = hit.overlap;
        bt.dx[b] = hit.n.x();
        bt.dy[b] = hit.n.y();
        bt.dz[b] = hit.n.z();
        bt.ra[b] = rad[i];
        bt.ma[b] = m[i];
        bt.setMotion(b, v[i], vWall, w[i], wWall);
        if (!oneMaterial) bt.setParams(b, contact::lawParams<N>(*pp));
        bt.setSpring(b, spring);
        if (nb == contact::HertzBatch::kLanes) flush();
      } else {
        const contact::ContactGeom g = contact::contactGeom(
            contact::wallGeometry(hit.overlap, contact::d3(hit.n), rad[i], m[i]), v[i], vWall, w[i], wWall);
        const contact::ContactResult res = contact::evaluateT<N, T, R>(*pp, g, spring, dt);
        finish(h, res.force, res.torqueA, res.torqueB, spring, res.elasticEnergy);
      }
    }
    if constexpr (N == cmd::NormalModel::Hertz)
      if (nb > 0) flush();
    nowHits.start[k + 1] = nowHits.particle.size();
    stats_.wallForce[k] += wallF;
  }
  std::swap(wallHits_, wallScratch_);
}

void ContactForces::WallHits::resize(std::size_t n) {
  key.resize(n);
  particle.resize(n);
  history.resize(n);
  force.resize(n);
  torque.resize(n);
  touch.resize(n);
  overlap.resize(n);
}

void ContactForces::WallHits::clear() {
  start.clear();
  key.clear();
  particle.clear();
  history.clear();
  force.clear();
  torque.clear();
  touch.clear();
  overlap.clear();
}

void ContactForces::pickWallCandidates(const ParticleStore& store, double margin) {
  // A particle farther than radius + margin from a wall cannot reach it before the next
  // rebuild; its overlap stays at 0 (apart) for readers such as heat conduction. Springs
  // start unloaded (load() fills them in).
  const std::size_t nw = walls_.size();
  pickMargin_ = margin;
  wallCand_.assign(nw, {});
  wallCache_.assign(nw, WallCache{});
  wallSlack_.assign(nw, 0.0);
  for (std::size_t k = 0; k < nw; ++k) {
    if (walls_[k]->moves() && std::isfinite(margin)) wallSlack_[k] = 0.5 * margin;
    pickWall(k, store);
  }
  wallHits_.clear();
  wallCandOwned_ = store.nOwned();
}

void ContactForces::pickWall(std::size_t k, const ParticleStore& store) {
  wallCand_[k].clear();
  const double* rad = store.radius();
  if (inert_ && inert_->size() >= static_cast<std::size_t>(store.nOwned())) {
    // An inert particle reaches no wall: a radius of -infinity fails every wall's test.
    pickRadius_.assign(rad, rad + store.nOwned());
    for (int i = 0; i < store.nOwned(); ++i)
      if ((*inert_)[static_cast<std::size_t>(i)]) pickRadius_[static_cast<std::size_t>(i)] = -std::numeric_limits<double>::infinity();
    rad = pickRadius_.data();
  }
  walls_[k]->pick(store.nOwned(), store.x(), rad, pickMargin_ + wallSlack_[k], now(), wallCand_[k], wallCache_[k]);
}

void ContactForces::compute(ParticleStore& store, const NeighborList& list, double dt) {
  stats_ = ContactStats{};
  stats_.wallForce.assign(walls_.size(), Vec3::Zero());
  const std::int64_t* fixed = store.fixedFlag();
  anyFixed_ = std::any_of(fixed, fixed + store.size(), [](std::int64_t q) { return q != 0; });
  (this->*pairFn_)(store, list, dt);
  if (!walls_.empty()) (this->*wallFn_)(store, dt);
  else wallHits_.clear();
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
  for (const char w : wallHits_.touch) count += w ? 1 : 0;
  out.reserve(count);
  for (std::size_t p = 0; p < pairs.size() && p < pairTouch_.size(); ++p) {
    if (!pairTouch_[p]) continue;
    const int a = pairs[p].a, b = pairs[p].b;
    if (a < nOwned) out.add(id[a], id[b], pairHistory_[p]);
    if (b < nOwned) out.add(id[b], id[a], pairHistory_[p]);
  }
  const std::size_t nw = walls_.size();
  for (std::size_t k = 0; k < nw && wallHits_.start.size() == nw + 1; ++k)
    for (std::size_t h = wallHits_.start[k]; h < wallHits_.start[k + 1]; ++h)
      if (wallHits_.touch[h])
        out.add(id[wallHits_.particle[h]], walls_[k]->historyPartner(static_cast<int>(k), wallHits_.key[h]),
                wallHits_.history[h]);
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
  // The contacts at the positions of this rebuild name the springs to look up (the next
  // compute sees the same positions, so the same contacts).
  const Vec3* x = store.x();
  const double* rad = store.radius();
  wallHits_.start.assign(nw + 1, 0);
  for (std::size_t k = 0; k < nw; ++k) {
    hitScratch_.clear();
    walls_[k]->contacts(wallCand_[k], x, rad, now(), wallCache_[k], hitScratch_);
    for (const WallHit& hit : hitScratch_) {
      const int i = wallCand_[k][static_cast<std::size_t>(hit.slot)];
      const Vec3* h = in.find(id[i], walls_[k]->historyPartner(static_cast<int>(k), hit.key));
      wallHits_.key.push_back(hit.key);
      wallHits_.particle.push_back(i);
      wallHits_.overlap.push_back(0.0);  // apart until the next compute
      wallHits_.history.push_back(h ? *h : Vec3::Zero());
      wallHits_.touch.push_back(h ? 1 : 0);
      wallHits_.force.push_back(Vec3::Zero());
      wallHits_.torque.push_back(Vec3::Zero());
    }
    wallHits_.start[k + 1] = wallHits_.particle.size();
  }
}

}  // namespace meltdem
