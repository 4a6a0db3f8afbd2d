#include "walls/ray.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace meltdem {

namespace {
// The normal n turned against the ray's direction.
Vec3 facing(const Vec3& n, const Vec3& d) { return n.dot(d) > 0 ? Vec3(-n) : n; }
}  // namespace

bool raySphere(const Vec3& o, const Vec3& d, const Vec3& c, double r, double tMin, double tMax, RayHit& hit) {
  const Vec3 oc = o - c;
  const double b = oc.dot(d), cc = oc.squaredNorm() - r * r;
  const double disc = b * b - cc;
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  double t = -b - s;
  if (t <= tMin) t = -b + s;
  if (t <= tMin || t >= tMax) return false;
  hit.t = t;
  hit.n = facing((o + t * d - c) / r, d);
  return true;
}

bool rayPlane(const Vec3& o, const Vec3& d, int axis, double offset, double tMin, double tMax, RayHit& hit) {
  if (d[axis] == 0) return false;
  const double t = (offset - o[axis]) / d[axis];
  if (!(t > tMin && t < tMax)) return false;
  hit.t = t;
  hit.n = Vec3::Zero();
  hit.n[axis] = d[axis] > 0 ? -1 : 1;
  return true;
}

bool rayPlane(const Vec3& o, const Vec3& d, const Vec3& n, double offset, double tMin, double tMax, RayHit& hit) {
  const double dn = n.dot(d);
  if (dn == 0) return false;
  const double t = (offset - n.dot(o)) / dn;
  if (!(t > tMin && t < tMax)) return false;
  hit.t = t;
  hit.n = dn > 0 ? Vec3(-n) : n;
  return true;
}

bool rayCylinder(const Vec3& o, const Vec3& d, int axis, double a, double b, double R, double tMin, double tMax,
                 RayHit& hit) {
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  const double ox = o[i] - a, oy = o[j] - b, dx = d[i], dy = d[j];
  const double A = dx * dx + dy * dy;
  if (A == 0) return false;  // along the axis: never meets the mantle
  const double B = ox * dx + oy * dy, C = ox * ox + oy * oy - R * R;
  const double disc = B * B - A * C;
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  double t = (-B - s) / A;
  if (t <= tMin) t = (-B + s) / A;
  if (t <= tMin || t >= tMax) return false;
  hit.t = t;
  Vec3 n = Vec3::Zero();
  n[i] = (ox + t * dx) / R;
  n[j] = (oy + t * dy) / R;
  hit.n = facing(n, d);
  return true;
}

bool rayTriangle(const Vec3& o, const Vec3& d, const Vec3& v0, const Vec3& v1, const Vec3& v2, double tMin,
                 double tMax, RayHit& hit) {
  const Vec3 e1 = v1 - v0, e2 = v2 - v0;
  const Vec3 p = d.cross(e2);
  const double det = e1.dot(p);
  if (det == 0) return false;
  const double inv = 1 / det;
  const Vec3 s = o - v0;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return false;
  const Vec3 q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0 || u + v > 1) return false;
  const double t = e2.dot(q) * inv;
  if (!(t > tMin && t < tMax)) return false;
  hit.t = t;
  hit.n = facing(e1.cross(e2).normalized(), d);
  return true;
}

}  // namespace meltdem
