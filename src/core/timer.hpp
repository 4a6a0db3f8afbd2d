#pragma once
// WallTimer: monotonic wall-clock seconds since construction or reset.
#include <chrono>

namespace meltdem {
class WallTimer {
 public:
  WallTimer() : t0_(std::chrono::steady_clock::now()) {}
  void reset() { t0_ = std::chrono::steady_clock::now(); }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};
}  // namespace meltdem
