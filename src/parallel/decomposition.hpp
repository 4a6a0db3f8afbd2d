#pragma once
// Decomposition: the 3-D grid of rank subdomains over the simulation box. One rank is a
// 1x1x1 grid: there is no separate serial path. Cut planes per axis can be moved by load
// balancing; every rank holds the same cuts, so ownership is a pure function of position.
#include <array>
#include <vector>

#include "core/vec3.hpp"

namespace meltdem {

class Decomposition {
 public:
  Decomposition() = default;
  // grid: ranks per axis (product = nranks); choose with chooseGrid when the deck does not.
  Decomposition(const Vec3& lo, const Vec3& hi, std::array<bool, 3> periodic,
                std::array<int, 3> grid, int rank);

  // The grid of nranks that minimises the subdomain surface for a box of this extent.
  static std::array<int, 3> chooseGrid(int nranks, const Vec3& extent);

  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }
  Vec3 length() const { return hi_ - lo_; }
  bool periodic(int axis) const { return periodic_[static_cast<std::size_t>(axis)]; }
  const std::array<bool, 3>& periodicFlags() const { return periodic_; }
  int grid(int axis) const { return grid_[static_cast<std::size_t>(axis)]; }
  const std::array<int, 3>& gridDims() const { return grid_; }
  int rank() const { return rank_; }
  int nranks() const { return grid_[0] * grid_[1] * grid_[2]; }
  const std::array<int, 3>& coords() const { return coords_; }

  Vec3 subLo() const;
  Vec3 subHi() const;
  const std::vector<double>& cuts(int axis) const { return cuts_[static_cast<std::size_t>(axis)]; }
  void setCuts(int axis, std::vector<double> cuts);

  int rankOf(const std::array<int, 3>& c) const;
  std::array<int, 3> coordsOf(int rank) const;
  // Grid index along `axis` owning coordinate x (clamped into the grid).
  int cellOf(int axis, double x) const;
  int ownerOf(const Vec3& x) const;
  // Neighbouring rank across the lower (dir = -1) or upper (+1) face, -1 where a fixed
  // boundary is; the same rank when the axis has one slab and is periodic.
  int neighbor(int axis, int dir) const;

 private:
  Vec3 lo_{0, 0, 0}, hi_{1, 1, 1};
  std::array<bool, 3> periodic_{false, false, false};
  std::array<int, 3> grid_{1, 1, 1};
  std::array<int, 3> coords_{0, 0, 0};
  int rank_ = 0;
  std::array<std::vector<double>, 3> cuts_;
};

}  // namespace meltdem
