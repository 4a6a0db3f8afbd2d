#pragma once
// When a periodic event (a log line, a checkpoint, a dump) is due next. Pure.
#include <cmath>
#include <limits>

namespace meltdem {

// The first of next, next + every, next + 2 every, ... that lies after `now`. Repeated
// addition keeps the times a run has always had; an interval far below the time step (or
// below the spacing of doubles near `now`) jumps instead of looping for ever. every <= 0
// or NaN means never again.
inline double advanceSchedule(double next, double every, double now) {
  if (!(every > 0)) return 1e300;
  if (next > now) return next;
  const double behind = (now - next) / every;
  if (behind > 64) next += std::floor(behind - 8) * every;
  while (next <= now) {
    const double after = next + every;
    if (after == next) return std::nextafter(now, std::numeric_limits<double>::infinity());
    next = after;
  }
  return next;
}

}  // namespace meltdem
