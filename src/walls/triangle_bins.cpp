#include "walls/triangle_bins.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

#include "core/errors.hpp"
#include "walls/triangle_contact.hpp"

namespace meltdem {
namespace {

// Separating-axis test of a triangle against the cube centred at the origin with half-size
// hs: the 3 box axes, the triangle normal and the 9 edge x axis products.
bool triangleOverlapsBox(const Vec3& a, const Vec3& b, const Vec3& c, double hs) {
  auto separated = [&](const Vec3& L) {
    const double pa = L.dot(a), pb = L.dot(b), pc = L.dot(c);
    const double r = hs * (std::abs(L.x()) + std::abs(L.y()) + std::abs(L.z()));
    return std::min({pa, pb, pc}) > r || std::max({pa, pb, pc}) < -r;
  };
  for (int k = 0; k < 3; ++k)
    if (separated(Vec3::Unit(k))) return false;
  const Vec3 e[3] = {b - a, c - b, a - c};
  if (separated(e[0].cross(e[1]))) return false;
  for (const Vec3& ei : e)
    for (int k = 0; k < 3; ++k) {
      const Vec3 L = ei.cross(Vec3::Unit(k));
      if (L.squaredNorm() > 0 && separated(L)) return false;
    }
  return true;
}

}  // namespace

TriangleBins::TriangleBins(const TriangleMesh& mesh, double cellSize) : h_(cellSize) {
  if (!(std::isfinite(cellSize) && cellSize > 0))
    throw InputError(
        SourceLoc{}, "mesh bin size must be a positive length",
        "use a bin size near the contact cutoff (the largest particle radius plus skin)");
  if (mesh.vertices.empty() || mesh.triangles.empty()) {
    offsets_.push_back(0);
    return;
  }
  Vec3 lo = mesh.vertices[0], hi = lo;
  for (const Vec3& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  origin_ = lo;
  // Rounding in the exact distance and in the bounds is a few ulps of the coordinates.
  slack_ = 1e-9 * (lo.cwiseAbs().cwiseMax(hi.cwiseAbs()).maxCoeff() + h_);
  bounds_.reserve(mesh.triangles.size());
  for (const auto& tri : mesh.triangles) {
    const Vec3 &A = mesh.vertices[tri[0]], &B = mesh.vertices[tri[1]], &C = mesh.vertices[tri[2]];
    const Vec3 n = (B - A).cross(C - A);
    const double len = n.norm();
    const Vec3 u = len > 0 ? Vec3(n / len) : Vec3::Zero();
    const double oa = u.dot(A), ob = u.dot(B), oc = u.dot(C);
    bounds_.push_back({A.cwiseMin(B).cwiseMin(C), A.cwiseMax(B).cwiseMax(C), u, std::min({oa, ob, oc}),
                       std::max({oa, ob, oc})});
  }
  constexpr std::int64_t kMaxDim = std::int64_t(1) << 21;
  for (int k = 0; k < 3; ++k) {
    const double cells = std::floor((hi[k] - lo[k]) / h_) + 1;
    if (!(cells <= double(kMaxDim)))
      throw InputError(SourceLoc{},
                       "mesh bin size " + std::to_string(h_) +
                           " gives more than 2^21 cells along "
                           "an axis of a mesh " +
                           std::to_string(hi[k] - lo[k]) + " long",
                       "use a larger bin size, or check the mesh units (scale)");
    dims_[k] = std::int64_t(cells);
  }

  auto cellOf = [&](double x, int k) {
    const auto i = std::int64_t(std::floor((x - origin_[k]) / h_));
    return std::clamp<std::int64_t>(i, 0, dims_[k] - 1);
  };
  // Rounding margins: a cell too many costs one test, a cell too few loses a contact.
  const double margin = 1e-6 * h_;
  const double hs = 0.5 * h_ * (1 + 1e-9);

  std::vector<std::pair<std::uint64_t, int>> pairs;
  for (int t = 0; t < int(mesh.triangles.size()); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3 &A = mesh.vertices[tri[0]], &B = mesh.vertices[tri[1]], &C = mesh.vertices[tri[2]];
    const Vec3 tlo = A.cwiseMin(B).cwiseMin(C), thi = A.cwiseMax(B).cwiseMax(C);
    const Vec3 n = (B - A).cross(C - A);
    int kz = 0;  // dominant normal axis: walk the columns across it
    n.cwiseAbs().maxCoeff(&kz);
    const int ka = (kz + 1) % 3, kb = (kz + 2) % 3;
    std::int64_t i0[3], i1[3];
    for (int k = 0; k < 3; ++k) {
      i0[k] = cellOf(tlo[k] - margin, k);
      i1[k] = cellOf(thi[k] + margin, k);
    }
    const double nA = n.dot(A);
    for (std::int64_t ia = i0[ka]; ia <= i1[ka]; ++ia)
      for (std::int64_t ib = i0[kb]; ib <= i1[kb]; ++ib) {
        // The plane's extent across this column, over the column clipped to the triangle's box.
        const double a0 = std::max(origin_[ka] + ia * h_, tlo[ka]);
        const double a1 = std::min(origin_[ka] + (ia + 1) * h_, thi[ka]);
        const double b0 = std::max(origin_[kb] + ib * h_, tlo[kb]);
        const double b1 = std::min(origin_[kb] + (ib + 1) * h_, thi[kb]);
        double zmin = tlo[kz], zmax = thi[kz];  // a degenerate triangle: its whole box
        if (n[kz] != 0) {
          zmin = thi[kz];
          zmax = tlo[kz];
          for (double xa : {a0, a1})
            for (double xb : {b0, b1}) {
              const double z = (nA - n[ka] * xa - n[kb] * xb) / n[kz];
              zmin = std::min(zmin, z);
              zmax = std::max(zmax, z);
            }
        }
        zmin = std::max(zmin, tlo[kz]);
        zmax = std::min(zmax, thi[kz]);
        const std::int64_t iz0 = cellOf(zmin - margin, kz), iz1 = cellOf(zmax + margin, kz);
        for (std::int64_t iz = iz0; iz <= iz1; ++iz) {
          std::int64_t idx[3];
          idx[ka] = ia;
          idx[kb] = ib;
          idx[kz] = iz;
          const Vec3 centre = origin_ + h_ * Vec3(idx[0] + 0.5, idx[1] + 0.5, idx[2] + 0.5);
          if (!triangleOverlapsBox(A - centre, B - centre, C - centre, hs)) continue;
          pairs.emplace_back(std::uint64_t(idx[0] + dims_[0] * (idx[1] + dims_[1] * idx[2])), t);
        }
      }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  tris_.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (i == 0 || pairs[i].first != pairs[i - 1].first) {
      keys_.push_back(pairs[i].first);
      offsets_.push_back(int(i));
    }
    tris_.push_back(pairs[i].second);
  }
  offsets_.push_back(int(pairs.size()));
}

std::vector<int> TriangleBins::query(const TriangleMesh& mesh, const Vec3& p, double cutoff) const {
  std::vector<int> found;
  query(mesh, p, cutoff, found);
  return found;
}

void TriangleBins::query(const TriangleMesh& mesh, const Vec3& p, double cutoff, std::vector<int>& found,
                         std::vector<double>* sqDist) const {
  found.clear();
  if (sqDist) sqDist->clear();
  if (keys_.empty() || !(cutoff >= 0)) return;
  std::int64_t i0[3], i1[3];
  for (int k = 0; k < 3; ++k) {
    const double lo = std::floor((p[k] - cutoff - origin_[k]) / h_);
    const double hi = std::floor((p[k] + cutoff - origin_[k]) / h_);
    if (hi < 0 || lo > double(dims_[k] - 1)) return;
    i0[k] = std::int64_t(std::max(lo, 0.0));
    i1[k] = std::int64_t(std::min(hi, double(dims_[k] - 1)));
  }
  // The cheap rejection's reach: the cutoff widened so rounding in either test cannot make
  // it drop a triangle the exact test below would keep.
  const double reach = cutoff * (1 + 1e-9) + slack_;
  // The cells of one x row have consecutive keys: one search per row, then a walk.
  for (std::int64_t iz = i0[2]; iz <= i1[2]; ++iz)
    for (std::int64_t iy = i0[1]; iy <= i1[1]; ++iy) {
      const auto row = std::uint64_t(dims_[0] * (iy + dims_[1] * iz));
      const std::uint64_t last = row + std::uint64_t(i1[0]);
      for (auto it = std::lower_bound(keys_.begin(), keys_.end(), row + std::uint64_t(i0[0]));
           it != keys_.end() && *it <= last; ++it) {
        const auto c = std::size_t(it - keys_.begin());
        for (int j = offsets_[c]; j < offsets_[c + 1]; ++j) {
          const int t = tris_[std::size_t(j)];
          if (!farFrom(bounds_[std::size_t(t)], p, reach)) found.push_back(t);
        }
      }
    }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  const double c2 = cutoff * cutoff;
  std::size_t kept = 0;
  for (const int t : found) {
    const auto& tri = mesh.triangles[t];
    const double d2 =
        closestPointOnTriangle(p, mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]).sqDist;
    if (d2 > c2) continue;
    found[kept++] = t;
    if (sqDist) sqDist->push_back(d2);
  }
  found.resize(kept);
}

}  // namespace meltdem
