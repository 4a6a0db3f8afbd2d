#include "walls/primitive_wall.hpp"

#include <cmath>

namespace meltdem {

PrimitiveWall PrimitiveWall::fromCommand(const cmd::PrimitiveWall& c) {
  PrimitiveWall w;
  w.name = c.name;
  w.material = c.materialIndex;
  w.type = c.type;
  w.axis = static_cast<int>(c.axis);
  w.offset = c.offset;
  w.direction = c.direction >= 0 ? 1 : -1;
  w.centerA = c.centerA;
  w.centerB = c.centerB;
  w.radius = c.radius;
  w.temperature = c.temperature;
  return w;
}

WallContact contactWith(const PrimitiveWall& w, const Vec3& x, double r) {
  WallContact c;
  if (w.type == cmd::WallType::Plane) {
    const double dist = (x[w.axis] - w.offset) * w.direction;
    c.overlap = r - dist;
    c.n = Vec3::Zero();
    c.n[w.axis] = w.direction;
    return c;
  }
  // Cylinder: particles inside; the contact normal points from the mantle to the axis.
  const int a1 = (w.axis + 1) % 3, a2 = (w.axis + 2) % 3;
  const double da = x[a1] - w.centerA, db = x[a2] - w.centerB;
  const double rho = std::sqrt(da * da + db * db);
  c.overlap = r - (w.radius - rho);
  c.n = Vec3::Zero();
  if (rho > 0) {
    c.n[a1] = -da / rho;
    c.n[a2] = -db / rho;
  } else {
    c.n[a1] = 1;  // on the axis: no contact unless r > R, any direction will do
  }
  return c;
}

}  // namespace meltdem
