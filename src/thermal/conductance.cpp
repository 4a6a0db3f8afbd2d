#include "thermal/conductance.hpp"

#include <cmath>
#include <numbers>

namespace meltdem::thermal {

double areaCorrectedContactRadius(double aSim, double EstarSim, double EstarReal) {
  return aSim * std::cbrt(EstarSim / EstarReal);
}

}  // namespace meltdem::thermal
