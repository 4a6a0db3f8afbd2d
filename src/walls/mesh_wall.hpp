#pragma once
// MeshWall: a triangle mesh as a Wall. Every rank holds the whole mesh, its topology and its
// TriangleBins (cell size: the largest particle diameter the scene expects, or the median
// edge), so a particle's contacts depend on the particle alone: the same on any rank count.
// Contacts go through sphereMeshContacts (walls/triangle_contact.hpp); each contact's key is
// its coplanar patch, so a sphere sliding across the flat joints of one face keeps one
// spring, and a sphere in a box corner has one spring per face. Contacts are two-sided.
// The bins and the topology are in the mesh's body frame (the loaded positions); a moving
// mesh (MeshMotion) maps each particle into that frame at the step's time, so nothing is
// rebinned as it moves. pick() keeps, per candidate, the triangles within radius + margin
// (queried once per neighbour-list rebuild), nearest first with their distances then;
// contacts() tests only those each step, and stops at the first one the candidate's travel
// since the pick cannot have brought within its radius.
#include <memory>

#include "walls/mesh_motion.hpp"
#include "walls/ray_bvh.hpp"
#include "walls/triangle_bins.hpp"
#include "walls/triangle_contact.hpp"
#include "walls/triangle_mesh.hpp"
#include "walls/wall.hpp"

namespace meltdem {

class MeshWall final : public Wall {
 public:
  // cellSize > 0: the bins' cell edge (a particle diameter is a good choice).
  MeshWall(std::string name, int material, std::optional<double> temperature, TriangleMesh mesh, double cellSize,
           MeshMotion motion = {});

  const TriangleMesh& mesh() const { return mesh_; }
  const MeshTopology& topology() const { return topo_; }
  const MeshMotion& motion() const { return motion_; }
  double cellSize() const { return bins_.cellSize(); }
  MeshPose pose(double time) const { return poseAt(motion_, time); }

  // At the pose of `time` (insertion checks against it). The deepest overlap when the
  // sphere touches; otherwise a value <= 0 (not the distance).
  double overlap(const Vec3& x, double r, double time) const override;
  bool reaches(const Vec3& x, double r, double margin) const override;
  void pick(int n, const Vec3* x, const double* rad, double margin, double time, std::vector<int>& cand,
            WallCache& cache) const override;
  void contacts(std::span<const int> cand, const Vec3* x, const double* rad, double time, const WallCache& cache,
                std::vector<WallHit>& out) const override;
  std::int64_t historyPartner(int wallIndex, int key) const override { return meshPartnerId(wallIndex, key); }
  bool moves() const override { return motion_.moves(); }
  double travel(double t0, double t1) const override { return travelBound(motion_, t0, t1, reach_); }
  Vec3 angularVelocity(double time) const override {
    return time > motion_.startTime ? Vec3(motion_.omega * motion_.axis) : Vec3::Zero();
  }
  bool rotates() const override { return motion_.omega != 0; }
  Eigen::Matrix3d orientation(double time) const override { return poseAt(motion_, time).rotation; }
  Vec3 torqueOrigin(double time) const override { return motion_.omega != 0 ? axisPointAt(motion_, time) : Vec3::Zero(); }
  bool reportsLoad() const override { return true; }
  bool rayHit(const Vec3& o, const Vec3& d, double tMin, double tMax, double time, RayHit& hit) const override;

 private:
  TriangleMesh mesh_;
  MeshTopology topo_;
  TriangleBins bins_;
  RayBvh bvh_;
  MeshMotion motion_;
  double reach_ = 0;  // farthest vertex from the motion's axis point (body frame)
};

}  // namespace meltdem
