#pragma once
// Rays against the scene's surfaces, for thermal radiation beyond a particle's neighbours
// (thermal/radiation_far_field.hpp). A ray is o + t d, t > 0, d a unit vector; a hit gives
// the nearest t in (tMin, tMax) and the surface's unit normal turned towards the side the
// ray came from (where a diffuse reflection leaves). Pure functions of their arguments.
#include "core/vec3.hpp"

namespace meltdem {

struct RayHit {
  double t = 0;
  Vec3 n{0, 0, 1};
};

// A sphere (centre c, radius r) hit from outside or inside: the first crossing beyond tMin.
bool raySphere(const Vec3& o, const Vec3& d, const Vec3& c, double r, double tMin, double tMax, RayHit& hit);
// The plane x[axis] = offset, from either side.
bool rayPlane(const Vec3& o, const Vec3& d, int axis, double offset, double tMin, double tMax, RayHit& hit);
// The plane n . x = offset (n a unit vector), from either side.
bool rayPlane(const Vec3& o, const Vec3& d, const Vec3& n, double offset, double tMin, double tMax, RayHit& hit);
// The infinite cylinder of radius R about the line parallel to `axis` through (a, b) in the
// other two axes (cyclic order), from either side.
bool rayCylinder(const Vec3& o, const Vec3& d, int axis, double a, double b, double R, double tMin, double tMax,
                 RayHit& hit);
// A triangle (v0, v1, v2), either face (Moller-Trumbore).
bool rayTriangle(const Vec3& o, const Vec3& d, const Vec3& v0, const Vec3& v1, const Vec3& v2, double tMin,
                 double tMax, RayHit& hit);

}  // namespace meltdem
