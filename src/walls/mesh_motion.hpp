#pragma once
// MeshMotion: a rigid motion of a mesh as a pure function of time, so any rank and any
// restart places the mesh alike. From startTime on, the mesh translates with `velocity`
// and rotates with angular speed `omega` (rad/s, right-handed) about `axis` through
// `point`; the axis point travels with the translation. With tau = max(0, t - startTime):
//   x(t) = point + velocity tau + R(axis, omega tau) (x0 - point)
// where x0 is the loaded (body) position. The surface velocity at a world point p is
// velocity + omega axis x (p - point - velocity tau) (0 before the start).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/vec3.hpp"

namespace meltdem {

struct MeshMotion {
  Vec3 velocity{0, 0, 0};
  Vec3 axis{0, 0, 1};  // unit
  Vec3 point{0, 0, 0};
  double omega = 0;
  double startTime = 0;
  bool moves() const { return omega != 0 || velocity.squaredNorm() != 0; }
};

// world = rotation * body + shift
struct MeshPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 shift{0, 0, 0};
  Vec3 toBody(const Vec3& w) const { return rotation.transpose() * (w - shift); }
  Vec3 toWorld(const Vec3& b) const { return rotation * b + shift; }
};

MeshPose poseAt(const MeshMotion& m, double t);
Vec3 surfaceVelocity(const MeshMotion& m, double t, const Vec3& world);
// The surface velocity field at one time, for many points: at(p) = surfaceVelocity(m, t, p).
struct SurfaceVelocity {
  Vec3 velocity{0, 0, 0}, axis{0, 0, 1}, axisPoint{0, 0, 0};
  double omega = 0;
  Vec3 at(const Vec3& world) const { return velocity + omega * axis.cross(world - axisPoint); }
};
SurfaceVelocity surfaceVelocityAt(const MeshMotion& m, double t);
// The axis point at time t (where torques on a rotating mesh are taken about).
Vec3 axisPointAt(const MeshMotion& m, double t);
// An upper bound on how far a body point within `reach` of the axis point moves from t0 to
// t1 (a chord is never longer than its arc: |omega| reach dt, plus |velocity| dt).
double travelBound(const MeshMotion& m, double t0, double t1, double reach);

}  // namespace meltdem
