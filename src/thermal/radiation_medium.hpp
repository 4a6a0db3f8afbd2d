#pragma once
// What a ray meets beyond a particle's near neighbours inside a packing: the particles there,
// as an absorbing medium on a coarse grid over the domain. The near field knows only the
// spheres within the radiation cutoff; a ray that slips between them would otherwise cross
// the rest of a bed unhindered and carry a buried particle's view to walls and surroundings
// it cannot see. A cell has the extinction coefficient of the particles whose centres lie in
// it, beta = sum(pi r^2) / V_void (the inverse mean chord of the voids of a packing of
// opaque spheres: 0.87 d at a porosity of 0.4), when their solid fraction there is at least
// kPackedFraction; a looser cell (lone pieces, a thin stream) is clear, for its particles
// shade a few per cent of a view at most and a medium would only blur them over the cell
// (64 rays sampling a faint medium are noise where a sphere's real shadow is a sliver). A
// ray's weight falls by exp(-integral beta
// dl) along the part of its path farther than `clear` from the centre of the particle that
// sent it; the sender and its near neighbours (explicit in the near field) are taken out of
// their cells for its rays, so a lone piece does not shade itself. What the medium absorbs
// exchanges nothing: it lands on particles beyond the cutoff, taken at the sender's own
// temperature. The cells are summed in fixed-point integers, so the grid has the same bits
// on any rank count. Pure functions of their arguments.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec3.hpp"

namespace meltdem::thermal {

inline constexpr double kPackedFraction = 0.1;
inline constexpr double kMinPorosity = 0.1;  // V_void is at least this share of a cell
inline constexpr std::size_t kMaxMediumCells = 32768;

struct MediumGrid {
  Vec3 lo{0, 0, 0};
  double h = 0;  // cubic cells, the last of each axis reaching the domain's end
  std::array<int, 3> n{0, 0, 0};
  std::vector<double> beta;      // per cell (x fastest), 1/m; empty: no cell is packed
  std::vector<double> perArea;   // per cell: beta per m^2 of projected area, 1 / V_void
  bool clear() const { return beta.empty(); }
  std::size_t cells() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
};

// The grid's shape over the domain [lo, hi] for particles of radius up to rmax: cubic cells of
// side max(4 rmax, (volume / kMaxMediumCells)^(1/3)), no extinction yet.
MediumGrid mediumShape(const Vec3& lo, const Vec3& hi, double rmax);
// Adds, per cell, the particles whose centres lie in it (x clamped into the grid): sums[2 c] their
// projected area, sums[2 c + 1] their volume, in fixed point (units of h^2 and h^3 over 2^32).
// sums must hold 2 cells() entries.
void binParticles(const MediumGrid& g, std::span<const Vec3> x, std::span<const double> r,
                  std::span<std::int64_t> sums);
// The cells' extinction from the (global) sums of binParticles.
void setExtinction(MediumGrid& g, std::span<const std::int64_t> sums);
// The cell of a point (clamped into the grid; periodic images are wrapped by the caller).
std::size_t mediumCell(const MediumGrid& g, const Vec3& x);
// A sphere taken out of its cell for one sender's rays: beta there falls by `beta`.
struct MediumHole {
  std::size_t cell;
  double beta;
};
// The hole sphere (x, r) leaves in g.
MediumHole mediumHole(const MediumGrid& g, const Vec3& x, double r);
// The optical depth integral beta dl along o + t d (|d| = 1) for t in [t0, t1], o inside the
// grid's domain (points outside it are taken in the nearest cell), less the holes.
double opticalDepth(const MediumGrid& g, const Vec3& o, const Vec3& d, double t0, double t1,
                    std::span<const MediumHole> holes = {});

}  // namespace meltdem::thermal
