#pragma once
// The far field of thermal radiation: where the part of a particle's view that its near
// neighbours (radiation_network.hpp) do not fill ends up. Walls are grey and diffuse, so
// the answer is a set of exchange factors (Gebhart's): B_k, the share of the particle's
// emission that surface k finally absorbs after any number of diffuse reflections, and
// B_env, the share that leaves the scene. They make an isothermal enclosure a black cavity
// whatever its emissivities (every share ends absorbed somewhere at the same temperature),
// and by reciprocity the particle's net gain from surface k is eps_i A_i B_k sigma (T_k^4 -
// T_i^4).
//
// Method (exact as the number of rays grows): `rays` directions from the particle's centre
// (a spherical Fibonacci lattice turned by a rotation drawn from the particle's id, so the
// pattern is the particle's own on any rank count and at every evaluation). A sphere seen
// from its centre is an isotropic emitter: the share of its emission that reaches a surface
// it sees whole is the solid angle of that surface over 4 pi. A direction that meets a near
// neighbour first belongs to the near field and is dropped; each free one is traced: at a
// surface held at a temperature eps_w of its weight is absorbed and the rest reflected
// diffusely (cosine-distributed about the normal); a refractory surface (adiabatic, when the
// deck asks for it) reflects everything; the particle itself, met again after a reflection,
// absorbs eps_i of what returns and reflects the rest; near neighbours are transparent to
// reflected light (their share of it goes to what lies behind them). A ray leaves through a
// fixed boundary of the simulation domain to the surroundings and re-enters through a
// periodic one. A ray whose weight fell below kRouletteWeight goes on with the probability
// weight / kRouletteWeight at that weight, else ends (Russian roulette: the expected shares
// are unchanged, and a ray in a grey cavity ends after a few reflections instead of tens);
// after kMaxBounces reflections what it still carries returns to the particle. Beyond its near
// neighbours a ray crosses the far particles of a packing as an absorbing medium
// (radiation_medium.hpp), when the scene has one: what the medium absorbs returns to the
// particle too (it exchanges nothing).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec3.hpp"
#include "thermal/radiation_medium.hpp"
#include "walls/wall.hpp"

namespace meltdem::thermal {

struct FarSurface {
  const Wall* wall = nullptr;  // null: the plane n . x = offset (a liquid's free surface)
  Vec3 n{0, 0, 1};
  double offset = 0;
  double emissivity = 0;  // absorbed share of what reaches it (a sink)
  bool sink = true;       // held at a temperature; false: refractory, reflects everything
  bool hit(const Vec3& o, const Vec3& d, double tMin, double tMax, double time, RayHit& h) const {
    return wall ? wall->rayHit(o, d, tMin, tMax, time, h) : rayPlane(o, d, n, offset, tMin, tMax, h);
  }
  bool moves() const { return wall && wall->moves(); }
};

struct FarScene {
  std::vector<FarSurface> surfaces;
  Vec3 lo{0, 0, 0}, hi{1, 1, 1};  // the simulation domain
  std::array<bool, 3> periodic{false, false, false};
  double time = 0;  // the pose of moving meshes
  int rays = 64;
  const MediumGrid* medium = nullptr;  // the far particles of packings, or none
};

struct NearSphere {
  Vec3 x;
  double r;
};

inline constexpr int kMaxBounces = 100;
inline constexpr double kRouletteWeight = 0.05;
inline constexpr int kMaxWraps = 64;  // periodic re-entries of one ray before it counts as gone

// What a ray o + t d meets first: a surface (hitSurface >= 0, at t), the particle itself
// (after a reflection), or the domain's boundary through `axis` at tExit.
struct FarSegment {
  double t = 0, tExit = 0;
  int hitSurface = -1, axis = -1;
  bool self = false;
  RayHit hit;
};

// Scratch space of farShares, kept by the caller so a trace allocates nothing.
struct FarWork {
  std::vector<Vec3> lattice;  // the untouched lattice of `rays` directions
  std::vector<double> reach;
  std::vector<unsigned char> blocked;
  std::vector<FarSegment> seg;
  double nearest = 0;  // out: the shortest free first segment (to a surface or the boundary)
};

// The exchange factors of a sphere (x, r, emissivity eps) against `scene`, given its near
// neighbours: shares[k] for surface k, shares[surfaces.size()] for the surroundings, each a
// share of the free directions' emission (with what returns to the particle, they sum to 1).
// Returns the number of free directions (0: every direction met a neighbour; shares all 0).
// holes: the sphere and its near neighbours taken out of the medium (mediumHole), if any.
int farShares(const FarScene& scene, const Vec3& x, double r, double eps, std::span<const NearSphere> near,
              std::uint64_t seed, std::vector<double>& shares, FarWork& work, std::span<const MediumHole> holes = {});

// The i-th of n directions of the spherical Fibonacci lattice (unit vectors).
Vec3 fibonacciDirection(int i, int n);

}  // namespace meltdem::thermal
