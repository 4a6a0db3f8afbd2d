#include "fluid/liquid_level.hpp"

#include <algorithm>
#include <cmath>

namespace meltdem::fluid {

Submerged submergedAt(double radius, double heightOfCentre, double level) {
  const double h = std::clamp(level - heightOfCentre + radius, 0.0, 2.0 * radius);
  Submerged s;
  s.volume = M_PI * h * h * (3.0 * radius - h) / 3.0;
  if (h > 0 && h < 2.0 * radius) s.section = M_PI * h * (2.0 * radius - h);  // pi (r^2 - d^2), d = r - h
  return s;
}

double displacedLevel(double liquidLevel, double area, double previous, double volume, double section) {
  const double slope = 1.0 - section / area;
  const double f = previous - liquidLevel - volume / area;
  if (!(slope > 0)) return liquidLevel + volume / area;
  return previous - f / slope;
}

}  // namespace meltdem::fluid
