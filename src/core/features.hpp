#pragma once
// Build-time modules (CMake options). With MELTDEM_THERMAL=OFF the thermal and melting code
// is not compiled at all: every call into it sits in an `if constexpr (kThermal)` branch,
// which is discarded (not even linked), and enable_heat_transfer is refused at its deck line.
#ifndef MELTDEM_THERMAL
#define MELTDEM_THERMAL 1
#endif

namespace meltdem {
inline constexpr bool kThermal = MELTDEM_THERMAL != 0;
}  // namespace meltdem
