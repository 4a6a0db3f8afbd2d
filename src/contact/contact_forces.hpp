#pragma once
// ContactForces: evaluates every particle-particle pair of the neighbour list once (in its
// orientation, lower id first) in list order, adding it straight into both particles, then
// every particle-wall contact of the owned particles. The list order (NeighborList) makes
// each particle's sum run over its partners in canonical order, then its walls in deck
// order, on any rank count. The loops are instantiated per combination of contact
// sub-models (contact::dispatchModel), so the hot loop never branches on options; Hertz
// pairs are gathered into SIMD batches (contact/hertz_batch.hpp, the scalar law's bits)
// and booked in list order, as one pair at a time would be, and so are Hertz wall contacts
// (booked in the wall's order); Hooke contacts call the scalar law (contact::evaluateT) with
// the same geometry functions. Live tangential
// histories sit in per-pair arrays beside the list; save()/load() move them to and from
// the ContactHistoryStore at rebuilds.
// Walls see only their candidates: the particles within radius + skin of the wall at the
// last load() (a per-particle rule, so the same on every rank; between rebuilds no particle
// moves farther than the skin), with what each may touch cached by the wall (a mesh: its
// triangles). A moving wall is picked with half a skin more, and picked again (locally,
// between rebuilds) once it has travelled that far: the contacts never depend on when the
// pick was made, only the cost does. Each wall gives its candidates' contacts in one call
// (walls/wall.hpp), so the per-candidate geometry is inlined in the wall's own loop; a
// contact keeps its spring from the last step when (particle, key) is the same. The wall's
// surface velocity at the contact point enters the law as the other body's velocity, and a
// spring against a rotating wall is kept in the wall's body frame, so it turns with the wall
// (the law's projection onto the tangent plane alone would leave it fixed in space under a
// face whose normal the rotation keeps, as a turntable's).
#include <memory>
#include <span>
#include <vector>

#include "contact/hertz_batch.hpp"
#include "neighbor/contact_history.hpp"
#include "neighbor/neighbor_list.hpp"
#include "contact/material_table.hpp"
#include "walls/wall.hpp"

namespace meltdem {

struct ContactStats {
  double maxOverlapRatio = 0;  // max overlap / radius of the smaller sphere
  std::int64_t maxOverlapIdA = -1, maxOverlapIdB = -1;  // -1 - wall index for walls
  double elasticEnergy = 0;    // springs of owned pairs (half each for cross-rank pairs)
  std::int64_t contacts = 0;   // owned ends of touching pairs (a pair of two owned counts 2)
  std::vector<Vec3> wallForce; // per wall: total force the wall exerts on owned particles
};

class ContactForces {
 public:
  // imageShifts: the scene has a periodic boundary, so ghosts may carry image shifts.
  // clock: the scene's time, which places moving walls (nullptr: time 0).
  ContactForces(const MaterialTable& materials, WallList walls, bool imageShifts, const double* clock = nullptr);

  const WallList& walls() const { return walls_; }
  // Sets force and torque of every owned particle to the contact sum (overwrites).
  void compute(ParticleStore& store, const NeighborList& list, double dt);
  // Histories of active contacts -> store (before migration); store -> pairs (after a rebuild,
  // which also picks the wall candidates with the neighbour skin).
  void save(const ParticleStore& store, const NeighborList& list, ContactHistoryStore& out) const;
  // Particles that take part in no contact (melting remnants), per local particle; read
  // at each wall pick. Null: none.
  void setInert(const std::vector<char>* mask) { inert_ = mask; }
  void load(const ParticleStore& store, const NeighborList& list, const ContactHistoryStore& in, double skin);
  const ContactStats& stats() const { return stats_; }

  // The touching pairs of the last compute, in list order (read by heat conduction).
  struct TouchingPair {
    int a, b;              // local indices, as in the neighbour list's pair
    double overlap;        // > 0
    double contactRadius;  // of the contact law
  };
  std::span<const TouchingPair> touching() const { return {touching_.data(), nTouching_}; }
  // The contacts of wall k at the last compute, ascending in (particle, key): the owned
  // particle of each and its overlap (<= 0: apart; a primitive wall lists every candidate,
  // the particles that may touch it before the next rebuild). Every other particle's
  // overlap with wall k is 0.
  std::span<const int> wallContactParticles(int k) const { return wallHitSpan(wallHits_.particle, k); }
  std::span<const double> wallContactOverlaps(int k) const { return wallHitSpan(wallHits_.overlap, k); }
  // Per contact of wall k at the last compute: its history key, the force and torque on the
  // wall (the torque about Wall::torqueOrigin; zero when apart).
  std::span<const int> wallContactKeys(int k) const { return wallHitSpan(wallHits_.key, k); }
  std::span<const Vec3> wallContactForces(int k) const { return wallHitSpan(wallHits_.force, k); }
  std::span<const Vec3> wallContactTorques(int k) const { return wallHitSpan(wallHits_.torque, k); }

 private:
  template <cmd::NormalModel N, cmd::TangentialModel T, cmd::RollingModel R>
  void pairLoop(ParticleStore& store, const NeighborList& list, double dt);
  template <cmd::NormalModel N, cmd::TangentialModel T, cmd::RollingModel R>
  void wallLoop(ParticleStore& store, double dt);
  void pickWallCandidates(const ParticleStore& store, double margin);
  void pickWall(std::size_t k, const ParticleStore& store);
  double now() const { return clock_ ? *clock_ : 0.0; }

  using PairFn = void (ContactForces::*)(ParticleStore&, const NeighborList&, double);
  using WallFn = void (ContactForces::*)(ParticleStore&, double);
  const MaterialTable& mat_;
  WallList walls_;
  bool imageShifts_;
  const double* clock_ = nullptr;
  PairFn pairFn_ = nullptr;
  WallFn wallFn_ = nullptr;
  std::vector<Vec3> pairHistory_;
  std::vector<char> pairTouch_;
  std::vector<TouchingPair> touching_;  // [0, nTouching_) valid; grows, never shrinks
  std::size_t nTouching_ = 0;
  bool anyFixed_ = false;  // some local particle is fixed (set by compute for both loops)
  std::unique_ptr<contact::HertzBatch> batch_;  // SIMD lanes of the Hertz pair and wall loops
  // Per wall k: its candidates (owned indices, ascending), what the wall cached for them,
  // the margin they were picked with, and the travel a moving wall may make before a new pick.
  std::vector<std::vector<int>> wallCand_;
  std::vector<WallCache> wallCache_;
  std::vector<double> wallSlack_;
  double pickMargin_ = 0;
  const std::vector<char>* inert_ = nullptr;  // per local particle (setInert)
  std::vector<double> pickRadius_;
  // Per wall k, its contacts [start[k], start[k+1]): key, owned index, spring, touching,
  // overlap, force and torque on the wall.
  struct WallHits {
    std::vector<std::size_t> start;
    std::vector<int> key, particle;
    std::vector<Vec3> history, force, torque;
    std::vector<char> touch;
    std::vector<double> overlap;
    void resize(std::size_t n);
    void clear();
  };
  template <class V>
  std::span<const V> wallHitSpan(const std::vector<V>& a, int k) const {
    const auto u = static_cast<std::size_t>(k);
    if (wallHits_.start.size() <= u + 1) return {};
    return {a.data() + wallHits_.start[u], a.data() + wallHits_.start[u + 1]};
  }
  WallHits wallHits_, wallScratch_;
  std::vector<WallHit> hitScratch_;
  int wallCandOwned_ = -1;  // owned count when the candidates were picked
  ContactStats stats_;
};

}  // namespace meltdem
