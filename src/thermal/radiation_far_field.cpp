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
              std::uint64_t seed, std::vector<double>& shares, FarWork& work, std::span<const MediumHole> holes) {
  const std::size_t ns = sc.surfaces.size(), nr = static_cast<std::size_t>(std::max(0, sc.rays));
  shares.assign(ns + 1, 0.0);
  if (work.lattice.size() != nr) {
    work.lattice.resize(nr);
    for (std::size_t k = 0; k < nr; ++k) work.lattice[k] = fibonacciDirection(static_cast<int>(k), sc.rays);
  }
  Rng rng(seed);
  const Eigen::Matrix3d turn = randomRotation(rng);
  const double span = (sc.hi - sc.lo).norm();
  const double nudge = 1e-10 * span;  // a reflected ray leaves its surface by this much
  auto segment = [&](const Vec3& o, const Vec3& d, bool first, double tMax = kInf) {
    FarSegment g;
    g.tExit = exitDistance(sc, o, d, g.axis);
    g.t = std::min(g.tExit * (1 + 1e-12) + nudge, tMax);
    RayHit h;
    for (std::size_t k = 0; k < ns; ++k)
      if (sc.surfaces[k].hit(o, d, first ? 0.0 : nudge, g.t, sc.time, h)) {
        g.t = h.t;
        g.hit = h;
        g.hitSurface = static_cast<int>(k);
      }
    if (!first && raySphere(o, d, x, r, nudge, g.t, h)) {
      g.t = h.t;
      g.hit = h;
      g.hitSurface = -1;
      g.self = true;
    }
    return g;
  };
  // Which directions a near neighbour takes: those within its angular radius asin(r_j / d_j)
  // of the direction towards it, seen from the centre (cos(angle) > sqrt(1 - (r_j/d_j)^2)),
  // unless a surface is nearer. In the lattice's own frame (the neighbour's direction turned
  // back) the lattice is ordered by z, so a neighbour's cone covers one contiguous run of
  // directions: only those are tested. coneDist[k]: the nearest neighbour taking direction k.
  auto& coneDist = work.reach;
  coneDist.assign(nr, kInf);
  const Eigen::Matrix3d back = turn.transpose();
  const double n2 = 0.5 * static_cast<double>(nr);
  for (const NearSphere& s : near) {
    const Vec3 v = s.x - x;
    const double dd = v.norm();
    if (dd <= s.r) {  // overlapping this deep: it hides everything
      std::fill(coneDist.begin(), coneDist.end(), 0.0);
      break;
    }
    const Vec3 u = back * (v / dd);
    const double cosHalf = std::sqrt(std::max(0.0, 1 - (s.r / dd) * (s.r / dd))), dist = dd - s.r;
    // The cone's z range, cos(polar -+ half), from cos/sin of both angles; it reaches a pole
    // when the pole lies inside it (u_z within the cone's cosine of it).
    const double sinHalf = s.r / dd, uz = std::clamp(u[2], -1.0, 1.0), sinPolar = std::sqrt(std::max(0.0, 1 - uz * uz));
    const double zHi = uz >= cosHalf ? 1.0 : uz * cosHalf + sinPolar * sinHalf;
    const double zLo = -uz >= cosHalf ? -1.0 : uz * cosHalf - sinPolar * sinHalf;
    // z_k = 1 - (2k + 1) / n, so k = (1 - z) n / 2 - 1/2; one more on each side for rounding.
    const auto k0 = static_cast<std::size_t>(std::max(0.0, std::floor((1 - zHi) * n2 - 0.5) - 1));
    const auto k1 = static_cast<std::size_t>(std::min(static_cast<double>(nr), std::ceil((1 - zLo) * n2 - 0.5) + 2));
    for (std::size_t k = k0; k < k1; ++k)
      if (work.lattice[k].dot(u) > cosHalf && dist < coneDist[k]) coneDist[k] = dist;
  }
  // The medium starts where the near neighbours end (those are explicit, the medium stands for
  // the particles beyond them): farther than `clear` from the centre.
  double clear = r;
  for (const NearSphere& s : near) clear = std::max(clear, (s.x - x).norm() + s.r);
  const MediumGrid* medium = sc.medium && !sc.medium->clear() ? sc.medium : nullptr;
  auto transmitted = [&](const Vec3& o, const Vec3& d, double t) {
    const Vec3 oc = o - x;
    const double b = oc.dot(d), disc = b * b - (oc.squaredNorm() - clear * clear);
    double tau;
    if (disc <= 0) {
      tau = opticalDepth(*medium, o, d, 0, t, holes);
    } else {
      const double ta = -b - std::sqrt(disc), tb = -b + std::sqrt(disc);
      tau = opticalDepth(*medium, o, d, 0, std::min(ta, t), holes) +
            opticalDepth(*medium, o, d, std::max(tb, 0.0), t, holes);
    }
    return std::exp(-tau);
  };
  // The first segment of each direction no neighbour takes before a surface.
  auto& seg = work.seg;
  seg.resize(nr);
  work.blocked.assign(nr, 0);
  unsigned char* blocked = work.blocked.data();
  for (std::size_t k = 0; k < nr; ++k) {
    const Vec3 d = turn * work.lattice[k];
    const FarSegment& g = seg[k] = segment(x, d, true, coneDist[k]);
    // A neighbour beyond a periodic face is a ghost's image, in front of the ray's re-entry.
    const bool periodicExit = g.axis >= 0 && sc.periodic[static_cast<std::size_t>(g.axis)];
    blocked[k] = g.hitSurface < 0 && coneDist[k] < kInf && (g.t >= coneDist[k] || periodicExit);
  }
  int free = 0;
  work.nearest = kInf;
  for (std::size_t k = 0; k < nr; ++k) {
    if (blocked[k]) continue;  // the near field's direction
    ++free;
    work.nearest = std::min(work.nearest, seg[k].t);
    Vec3 o = x, d = turn * work.lattice[k];
    double w = 1;
    int wraps = 0;
    FarSegment g = seg[k];
    for (int bounce = 0; bounce <= kMaxBounces && w > 0;) {
      if (medium) {
        w *= transmitted(o, d, g.self || g.hitSurface >= 0 ? g.t : g.tExit);
      }
      if (g.self) {
        w *= 1 - eps;  // what the particle absorbs of its own light exchanges nothing
        o = o + g.t * d;
        d = cosineDirection(g.hit.n, rng);
        ++bounce;
      } else if (g.hitSurface < 0) {
        if (!(g.axis >= 0 && sc.periodic[static_cast<std::size_t>(g.axis)] && ++wraps <= kMaxWraps)) {
          shares[ns] += w;  // out through a fixed boundary
          w = 0;
          break;
        }
        o = o + g.tExit * d;
        o[g.axis] = d[g.axis] > 0 ? sc.lo[g.axis] : sc.hi[g.axis];
      } else {
        const FarSurface& fs = sc.surfaces[static_cast<std::size_t>(g.hitSurface)];
        if (fs.sink) {
          shares[static_cast<std::size_t>(g.hitSurface)] += w * fs.emissivity;
          w *= 1 - fs.emissivity;
        }
        o = o + g.t * d;
        d = cosineDirection(g.hit.n, rng);
        ++bounce;
      }
      if (w < kRouletteWeight) w = rng.uniform() * kRouletteWeight < w ? kRouletteWeight : 0.0;
      if (w == 0) break;
      g = segment(o, d, false);
    }
  }
  if (free > 0)
    for (double& v : shares) v /= free;
  return free;
}

}  // namespace meltdem::thermal
