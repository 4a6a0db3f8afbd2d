#include "thermal/radiation_far_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "core/rng.hpp"

namespace meltdem::thermal {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// A unit vector cosine-distributed about the unit normal n (Malley's method).
Vec3 cosineDirection(const Vec3& n, Rng& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform();
  const double rr = std::sqrt(u1), phi = 2 * std::numbers::pi * u2;
  const Vec3 a = std::abs(n[0]) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  const Vec3 t = n.cross(a).normalized(), b = n.cross(t);
  return (rr * std::cos(phi) * t + rr * std::sin(phi) * b + std::sqrt(std::max(0.0, 1 - u1)) * n).normalized();
}

// A rotation uniformly distributed over SO(3) (Shoemake's quaternion).
Eigen::Matrix3d randomRotation(Rng& rng) {
  const double u1 = rng.uniform(), u2 = 2 * std::numbers::pi * rng.uniform(), u3 = 2 * std::numbers::pi * rng.uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)).normalized().toRotationMatrix();
}

// Where the ray o + t d leaves the domain, and through which axis.
double exitDistance(const FarScene& sc, const Vec3& o, const Vec3& d, int& axis) {
  double t = kInf;
  axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) continue;
    const double tk = ((d[k] > 0 ? sc.hi[k] : sc.lo[k]) - o[k]) / d[k];
    if (tk < t) t = tk, axis = k;
  }
  return std::max(t, 0.0);
}
}  // namespace

Vec3 fibonacciDirection(int i, int n) {
  const double z = 1 - (2.0 * i + 1) / n, rho = std::sqrt(std::max(0.0, 1 - z * z));
  const double phi = 2 * std::numbers::pi * std::fmod(i * 0.6180339887498949, 1.0);
  return {rho * std::cos(phi), rho * std::sin(phi), z};
}

int farShares(const FarScene& sc, const Vec3& x, double r, double eps, std::span<const NearSphere> near,
              std::uint64_t seed, std::vector<double>& shares) {
  const std::size_t ns = sc.surfaces.size();
  shares.assign(ns + 1, 0.0);
  Rng rng(seed);
  const Eigen::Matrix3d turn = randomRotation(rng);
  // Near neighbour j blocks the directions within its angular radius asin(r_j / d_j) of the
  // direction towards it, as seen from the centre: cos(angle) > sqrt(1 - (r_j/d_j)^2).
  struct Cone {
    Vec3 u;
    double cosHalf, dist;
  };
  std::vector<Cone> cones;
  cones.reserve(near.size());
  for (const NearSphere& s : near) {
    const Vec3 v = s.x - x;
    const double dd = v.norm();
    if (dd <= s.r) {  // overlapping this deep: it hides everything
      cones.push_back({Vec3(1, 0, 0), -2.0, 0.0});
      continue;
    }
    cones.push_back({v / dd, std::sqrt(std::max(0.0, 1 - (s.r / dd) * (s.r / dd))), dd - s.r});
  }
  const double span = (sc.hi - sc.lo).norm();
  const double nudge = 1e-10 * span;  // a reflected ray leaves its surface by this much
  int free = 0;
  for (int k = 0; k < sc.rays; ++k) {
    Vec3 o = x, d = turn * fibonacciDirection(k, sc.rays);
    double w = 1;
    bool first = true;
    int wraps = 0;
    for (int bounce = 0; bounce <= kMaxBounces && w >= kMinWeight;) {
      int axis = -1;
      const double tExit = exitDistance(sc, o, d, axis);
      double best = tExit * (1 + 1e-12) + nudge;
      int hitSurface = -1;
      RayHit hit, h;
      for (std::size_t s = 0; s < ns; ++s)
        if (sc.surfaces[s].wall->rayHit(o, d, first ? 0.0 : nudge, best, sc.time, h)) {
          best = h.t;
          hit = h;
          hitSurface = static_cast<int>(s);
        }
      bool self = false;
      if (first) {
        bool blocked = false;
        for (const Cone& c : cones)
          if (d.dot(c.u) > c.cosHalf && c.dist < best) {
            blocked = true;
            break;
          }
        if (blocked) break;  // the near field's direction
        ++free;
        first = false;
      } else if (raySphere(o, d, x, r, nudge, best, h)) {
        best = h.t;
        hit = h;
        self = true;
      }
      if (self) {
        w *= 1 - eps;  // what the particle absorbs of its own light exchanges nothing
        o = o + best * d;
        d = cosineDirection(hit.n, rng);
        ++bounce;
        continue;
      }
      if (hitSurface < 0) {
        if (axis >= 0 && sc.periodic[static_cast<std::size_t>(axis)] && ++wraps <= kMaxWraps) {
          o = o + tExit * d;
          o[axis] = d[axis] > 0 ? sc.lo[axis] : sc.hi[axis];
          continue;
        }
        shares[ns] += w;  // out through a fixed boundary
        w = 0;
        break;
      }
      const FarSurface& fs = sc.surfaces[static_cast<std::size_t>(hitSurface)];
      if (fs.sink) {
        shares[static_cast<std::size_t>(hitSurface)] += w * fs.emissivity;
        w *= 1 - fs.emissivity;
      }
      o = o + best * d;
      d = cosineDirection(hit.n, rng);
      ++bounce;
    }
  }
  if (free > 0)
    for (double& v : shares) v /= free;
  return free;
}

}  // namespace meltdem::thermal
