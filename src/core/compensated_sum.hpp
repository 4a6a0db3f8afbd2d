#pragma once
// CompensatedSum: a running sum that carries its own rounding error (Neumaier's variant of
// Kahan summation). The books of a melting run add ~1e8 small increments (molten mass per
// particle per step) to totals that are 1e4-1e6 times larger; plain += drifts by ~1e-12
// relative over such a run (measured on inputs/melting_bed.in), compensated sums stay at
// ~1e-15. value() is the best double for the sum; the pair (sum, carry) is the exact state
// to checkpoint.
#include <cmath>

namespace meltdem {

struct CompensatedSum {
  double sum = 0, carry = 0;
  CompensatedSum& operator+=(double x) {
    const double t = sum + x;
    carry += std::fabs(sum) >= std::fabs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
    return *this;
  }
  CompensatedSum& operator-=(double x) { return *this += -x; }
  double value() const { return sum + carry; }
  void set(double v) {
    sum = v;
    carry = 0;
  }
};

}  // namespace meltdem
