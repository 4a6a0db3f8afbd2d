#include "thermal/radiation_interval.hpp"

#include <algorithm>
#include <cmath>

namespace meltdem::thermal {

int defaultRadiationInterval(double dt, double tau) {
  if (!(dt > 0) || !(tau > 0)) return 1;
  // (K - 1) dt / (2 tau) <= kIntervalError, bounded by the cap before the cast.
  const double k = std::floor(1 + 2 * kIntervalError * tau / dt);
  return static_cast<int>(std::clamp(k, 1.0, static_cast<double>(kMaxInterval)));
}

bool radiationIntervalStable(int interval, double dt, double tau) { return interval * dt <= 0.5 * tau; }

bool evaluatesRadiation(std::int64_t step, int interval, bool holding) {
  return !holding || interval <= 1 || step % interval == 0;
}

}  // namespace meltdem::thermal
