#pragma once
// Primitive walls: infinite planes and infinite cylinders (particles inside), each a Wall
// with one contact per candidate (key 0). The normal points from the wall to the particle
// centre, which the contact law needs (walls use the particle laws with
// R_b, m_b -> infinity).
#include <memory>

#include "config/geometry.hpp"
#include "walls/wall.hpp"

namespace meltdem {

struct WallContact {
  double overlap = 0;  // > 0 in contact
  Vec3 n{0, 0, 1};     // from the wall towards the particle centre
};

class PlaneWall final : public Wall {
 public:
  // direction: +1 particles above the offset along the axis, -1 below.
  PlaneWall(std::string name, int material, std::optional<double> temperature, int axis, double offset, int direction)
      : Wall(std::move(name), material, temperature), axis_(axis), offset_(offset), direction_(direction >= 0 ? 1 : -1) {}
  WallContact contactWith(const Vec3& x, double r) const {
    WallContact c;
    const double dist = (x[axis_] - offset_) * direction_;
    c.overlap = r - dist;
    c.n = Vec3::Zero();
    c.n[axis_] = direction_;
    return c;
  }
  double overlap(const Vec3& x, double r, double /*time*/) const override { return contactWith(x, r).overlap; }
  void contacts(std::span<const int> cand, const Vec3* x, const double* rad, double time, const WallCache& cache,
                std::vector<WallHit>& out) const override;
  std::int64_t historyPartner(int wallIndex, int) const override { return primitivePartnerId(wallIndex); }
  bool rayHit(const Vec3& o, const Vec3& d, double tMin, double tMax, double, RayHit& hit) const override {
    return rayPlane(o, d, axis_, offset_, tMin, tMax, hit);
  }

 private:
  int axis_ = 2;
  double offset_ = 0;
  int direction_ = 1;
};

class CylinderWall final : public Wall {
 public:
  // Axis parallel to coordinate `axis` through (centerA, centerB) in the other two axes, in
  // cyclic order; particles inside.
  CylinderWall(std::string name, int material, std::optional<double> temperature, int axis, double centerA,
               double centerB, double radius)
      : Wall(std::move(name), material, temperature), axis_(axis), centerA_(centerA), centerB_(centerB), radius_(radius) {}
  WallContact contactWith(const Vec3& x, double r) const;
  double overlap(const Vec3& x, double r, double /*time*/) const override { return contactWith(x, r).overlap; }
  void contacts(std::span<const int> cand, const Vec3* x, const double* rad, double time, const WallCache& cache,
                std::vector<WallHit>& out) const override;
  std::int64_t historyPartner(int wallIndex, int) const override { return primitivePartnerId(wallIndex); }
  bool rayHit(const Vec3& o, const Vec3& d, double tMin, double tMax, double, RayHit& hit) const override {
    return rayCylinder(o, d, axis_, centerA_, centerB_, radius_, tMin, tMax, hit);
  }

 private:
  int axis_ = 2;
  double centerA_ = 0, centerB_ = 0, radius_ = 0;
};

std::shared_ptr<const Wall> makePrimitiveWall(const cmd::PrimitiveWall& c);

}  // namespace meltdem
