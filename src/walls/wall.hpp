#pragma once
// Wall: what the contact loops, the insertion and the heat conduction need from any wall
// (a primitive plane or cylinder, a triangle mesh). A wall has a name, a material and
// optionally a temperature it is held at; geometrically it answers two questions:
//   * overlap(x, r, time): the deepest overlap of a sphere with it at `time` (a moving mesh
//     at its pose then; <= 0 apart), for insertion;
//     reaches(x, r, margin): whether it may touch after moving by margin, for the candidate
//     pick at each neighbour-list rebuild (a per-particle rule, so the same on every rank
//     count; for primitive walls overlap > -margin).
//   * pick(...): the candidates among n particles at a neighbour-list rebuild, and what
//     each may touch until the next one (a mesh: the triangles within reach), kept in a
//     WallCache beside the contact loop so the per-step contact search visits only those.
//   * contacts(candidates, ...): the contacts of many particles in one call, so the
//     per-candidate inner loop is the implementation's own, free of virtual calls. Each
//     contact names its candidate slot and a key (a wall may touch one sphere at several
//     places: the tangential history is kept per (particle, wall, key)); hits come out in
//     ascending (slot, key), each (slot, key) at most once.
// A moving wall (a mesh with a motion) is a pure function of time: contacts() take the time,
// each hit carries the wall's velocity at the contact point, and travel(t0, t1) bounds how
// far any point of the wall moves between two times, so the loop knows when a cache built
// at t0 no longer covers the wall (it then picks again; the hits never depend on when).
// Tangential springs against a rotating wall are kept in its body frame (world =
// orientation(time) * body): a spring held in static friction then turns with the wall
// exactly, and one against a wall that does not rotate is unchanged.
// Primitive walls report exactly one contact per candidate with key 0, touching or not
// (overlap <= 0 means apart), so the loops see every candidate's overlap.
// Tangential histories leave the contact loop keyed by historyPartner(wallIndex, key),
// negative ids that never collide with particle ids (>= 0) nor between walls:
//   primitive wall k:          -1 - k                          (k < 2^40)
//   key p of mesh wall k:      -2^40 - k * 2^32 - p            (k < 2^20, 0 <= p < 2^31)
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/vec3.hpp"
#include "walls/ray.hpp"

namespace meltdem {

struct WallHit {
  int slot = 0;        // index into the candidate span passed to contacts()
  int key = 0;         // history key within this wall and particle
  double overlap = 0;  // > 0 in contact
  Vec3 n{0, 0, 1};     // unit, from the wall towards the particle centre
  Vec3 velocity{0, 0, 0};  // of the wall's surface at the contact point
};

// Per candidate s, the items it may touch: items[start[s], start[s+1]). Invalid (no pick
// with a finite margin yet): contacts() search from scratch. A wall may also keep, for its
// own per-step rejection, each item's gap (its distance from the candidate at the pick) and
// each candidate's anchor (where it was then, in the wall's frame).
struct WallCache {
  std::vector<int> start, items;
  std::vector<double> gap;
  std::vector<Vec3> anchor;
  double pickTime = 0;
  bool valid = false;
  void clear() {
    start.assign(1, 0);
    items.clear();
    gap.clear();
    anchor.clear();
    valid = false;
  }
};

class Wall {
 public:
  Wall(std::string name, int material, std::optional<double> temperature)
      : name_(std::move(name)), material_(material), temperature_(temperature) {}
  virtual ~Wall() = default;
  Wall(const Wall&) = delete;
  Wall& operator=(const Wall&) = delete;

  const std::string& name() const { return name_; }
  int material() const { return material_; }
  const std::optional<double>& temperature() const { return temperature_; }

  virtual double overlap(const Vec3& x, double r, double time) const = 0;
  // Whether the sphere may touch the wall after moving up to `margin` (infinite: always).
  // The default suits a wall that does not move.
  virtual bool reaches(const Vec3& x, double r, double margin) const { return overlap(x, r, 0.0) > -margin; }
  // Appends to `cand` the particles i < n that may touch the wall until the next rebuild
  // (moving `margin` relative to it), ascending; fills `cache` for them (default: none).
  virtual void pick(int n, const Vec3* x, const double* rad, double margin, double time, std::vector<int>& cand,
                    WallCache& cache) const {
    (void)time;
    cache.clear();
    for (int i = 0; i < n; ++i)
      if (reaches(x[i], rad[i], margin)) cand.push_back(i);
  }
  // Appends the contacts of the spheres (x[cand[s]], rad[cand[s]]) at `time` to `out` (see
  // above); `cache` is the one pick() filled for these candidates.
  virtual void contacts(std::span<const int> cand, const Vec3* x, const double* rad, double time,
                        const WallCache& cache, std::vector<WallHit>& out) const = 0;
  // Whether the wall moves, and a bound on how far any of its points moves from t0 to t1.
  virtual bool moves() const { return false; }
  virtual double travel(double /*t0*/, double /*t1*/) const { return 0; }
  virtual Vec3 angularVelocity(double /*time*/) const { return Vec3::Zero(); }
  virtual bool rotates() const { return false; }
  virtual Eigen::Matrix3d orientation(double /*time*/) const { return Eigen::Matrix3d::Identity(); }
  // The point torques on the wall are taken about at `time` (a rotating mesh: on its axis).
  virtual Vec3 torqueOrigin(double /*time*/) const { return Vec3::Zero(); }
  // Whether the wall reports its force and torque as log columns (id_NAME.force_x ...).
  virtual bool reportsLoad() const { return false; }
  virtual std::int64_t historyPartner(int wallIndex, int key) const = 0;
  // The nearest point where the ray o + t d (t in (tMin, tMax), d unit) meets the wall at
  // `time` (a moving mesh at its pose then), for radiation; a wall that cannot be seen
  // (the default) is never hit.
  virtual bool rayHit(const Vec3& o, const Vec3& d, double tMin, double tMax, double time, RayHit& hit) const {
    (void)o, (void)d, (void)tMin, (void)tMax, (void)time, (void)hit;
    return false;
  }

 private:
  std::string name_;
  int material_ = 0;
  std::optional<double> temperature_;
};

using WallList = std::vector<std::shared_ptr<const Wall>>;

inline constexpr std::int64_t kMeshPartnerBase = std::int64_t{1} << 40;
inline std::int64_t primitivePartnerId(int wallIndex) { return -1 - static_cast<std::int64_t>(wallIndex); }
inline std::int64_t meshPartnerId(int wallIndex, int key) {
  return -kMeshPartnerBase - (static_cast<std::int64_t>(wallIndex) << 32) - key;
}

}  // namespace meltdem
