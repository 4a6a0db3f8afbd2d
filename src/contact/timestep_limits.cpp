#include "contact/timestep_limits.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace meltdem::contact {

double rayleighTime(double radius, double density, double youngsModulus, double poissonsRatio) {
  const double G = youngsModulus / (2 * (1 + poissonsRatio));
  return std::numbers::pi * radius * std::sqrt(density / G) / (0.1631 * poissonsRatio + 0.8766);
}

double hertzContactTime(double meff, double Reff, double Estar, double v) {
  if (!(v > 0)) return std::numeric_limits<double>::infinity();
  return 2.868 * std::pow(meff * meff / (Reff * Estar * Estar * v), 0.2);
}

}  // namespace meltdem::contact
