#include "parallel/decomposition.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace meltdem {

Decomposition::Decomposition(const Vec3& lo, const Vec3& hi, std::array<bool, 3> periodic,
                             std::array<int, 3> grid, int rank)
    : lo_(lo), hi_(hi), periodic_(periodic), grid_(grid), rank_(rank) {
  coords_ = coordsOf(rank);
  for (int a = 0; a < 3; ++a) {
    auto& c = cuts_[static_cast<std::size_t>(a)];
    const int n = grid_[static_cast<std::size_t>(a)];
    c.resize(static_cast<std::size_t>(n) + 1);
    for (int k = 0; k <= n; ++k) c[static_cast<std::size_t>(k)] = lo_[a] + (hi_[a] - lo_[a]) * k / n;
    c.front() = lo_[a];
    c.back() = hi_[a];
  }
}

std::array<int, 3> Decomposition::chooseGrid(int nranks, const Vec3& extent) {
  std::array<int, 3> best{nranks, 1, 1};
  double bestArea = std::numeric_limits<double>::max();
  for (int px = 1; px <= nranks; ++px) {
    if (nranks % px) continue;
    for (int py = 1; py <= nranks / px; ++py) {
      if ((nranks / px) % py) continue;
      const int pz = nranks / px / py;
      const double sx = extent.x() / px, sy = extent.y() / py, sz = extent.z() / pz;
      const double area = sx * sy + sy * sz + sx * sz;
      // Ties keep the first grid found, so every rank picks the same one.
      if (area < bestArea * (1 - 1e-12)) {
        bestArea = area;
        best = {px, py, pz};
      }
    }
  }
  return best;
}

Vec3 Decomposition::subLo() const {
  return {cuts_[0][static_cast<std::size_t>(coords_[0])], cuts_[1][static_cast<std::size_t>(coords_[1])],
          cuts_[2][static_cast<std::size_t>(coords_[2])]};
}
Vec3 Decomposition::subHi() const {
  return {cuts_[0][static_cast<std::size_t>(coords_[0]) + 1], cuts_[1][static_cast<std::size_t>(coords_[1]) + 1],
          cuts_[2][static_cast<std::size_t>(coords_[2]) + 1]};
}

void Decomposition::setCuts(int axis, std::vector<double> cuts) {
  if (cuts.size() != static_cast<std::size_t>(grid_[static_cast<std::size_t>(axis)]) + 1)
    throw std::logic_error("setCuts: wrong number of cut planes");
  cuts.front() = lo_[axis];
  cuts.back() = hi_[axis];
  cuts_[static_cast<std::size_t>(axis)] = std::move(cuts);
}

int Decomposition::rankOf(const std::array<int, 3>& c) const {
  return c[0] + grid_[0] * (c[1] + grid_[1] * c[2]);
}

std::array<int, 3> Decomposition::coordsOf(int r) const {
  return {r % grid_[0], (r / grid_[0]) % grid_[1], r / (grid_[0] * grid_[1])};
}

int Decomposition::cellOf(int axis, double x) const {
  const auto& c = cuts_[static_cast<std::size_t>(axis)];
  const auto it = std::upper_bound(c.begin() + 1, c.end() - 1, x);
  return static_cast<int>(it - (c.begin() + 1));
}

int Decomposition::ownerOf(const Vec3& x) const {
  return rankOf({cellOf(0, x.x()), cellOf(1, x.y()), cellOf(2, x.z())});
}

int Decomposition::neighbor(int axis, int dir) const {
  auto c = coords_;
  const std::size_t a = static_cast<std::size_t>(axis);
  c[a] += dir;
  if (c[a] < 0 || c[a] >= grid_[a]) {
    if (!periodic_[a]) return -1;
    c[a] = (c[a] + grid_[a]) % grid_[a];
  }
  return rankOf(c);
}

}  // namespace meltdem
