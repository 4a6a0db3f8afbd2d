#pragma once
// The radiation interval (enable_heat_transfer ... radiation_interval K): the radiative heat
// rates evaluated at one step are applied unchanged over the next K steps. Each particle's
// rate is held, so the energy a pair moves leaves one end and enters the other exactly as it
// does at K = 1, and the books still close to round-off.
//
// Holding a rate over K dt is forward Euler with the step K dt for radiation: against
// evaluating it every step, the heat each interval exchanges is off by at most
// (K - 1) dt / (2 tau) relative, tau = C / (4 eps sigma A T^3) the radiative time scale
// (the local error of Euler, h f' f / 2, over its step h f). The default keeps that below
// kIntervalError at the stiffest particle of the scene (the hottest view, as the stability
// check assumes), and at most kMaxInterval steps; holding is stable while K dt is at most
// half of tau (the explicit limit the heat update keeps).
#include <cstdint>

namespace meltdem::thermal {

inline constexpr double kIntervalError = 1e-4;
inline constexpr int kMaxInterval = 100;

// The default interval for the step dt and the shortest radiative time scale tau (s).
int defaultRadiationInterval(double dt, double tau);
// K dt within half of the radiative limit tau (the same margin as the heat sub-steps).
bool radiationIntervalStable(int interval, double dt, double tau);
// Whether the step evaluates the radiative rates: every step while they are not held, and
// every K-th step (of the global step count, so a restart keeps the phase) while they are.
bool evaluatesRadiation(std::int64_t step, int interval, bool holding);

}  // namespace meltdem::thermal
