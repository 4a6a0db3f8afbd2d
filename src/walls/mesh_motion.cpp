#include "walls/mesh_motion.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace meltdem {
namespace {
double elapsed(const MeshMotion& m, double t) { return std::max(0.0, t - m.startTime); }
}  // namespace

MeshPose poseAt(const MeshMotion& m, double t) {
  const double tau = elapsed(m, t);
  MeshPose p;
  if (m.omega != 0) p.rotation = Eigen::AngleAxisd(m.omega * tau, m.axis).toRotationMatrix();
  p.shift = m.point + m.velocity * tau - p.rotation * m.point;
  return p;
}

Vec3 axisPointAt(const MeshMotion& m, double t) { return m.point + m.velocity * elapsed(m, t); }

SurfaceVelocity surfaceVelocityAt(const MeshMotion& m, double t) {
  if (t <= m.startTime) return {};
  return {m.velocity, m.axis, axisPointAt(m, t), m.omega};
}

Vec3 surfaceVelocity(const MeshMotion& m, double t, const Vec3& world) { return surfaceVelocityAt(m, t).at(world); }

double travelBound(const MeshMotion& m, double t0, double t1, double reach) {
  const double dt = std::abs(elapsed(m, t1) - elapsed(m, t0));
  return (m.velocity.norm() + std::abs(m.omega) * reach) * dt;
}

}  // namespace meltdem
