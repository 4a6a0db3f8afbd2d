#pragma once
// Uniform (lumped) internal temperature model: m c dT/dt = Q.
// Contract: one particle per call, no allocation. The caller sums the explicit heat rate Q
// (contacts, walls, sources; W, positive into the particle) from the temperatures at the
// start of the step; convection hA (Tf - T) is taken at the END of the step (backward Euler),
// so a large hA never makes the update unstable.
//
// Energy books: the particle's energy C T changes by dt Q + convectiveHeat; convectiveHeat
// is the heat supplied by the fluid (the fluid must lose it). It is booked as C dT - dt Q
// from the increment dT = T' - T that T actually took after rounding (0 once T is within
// half an ulp of its steady state), which equals dt hA (Tf - T') in exact arithmetic; this
// form closes the books to round-off of C |T| even when dt hA >> C, where the flux form
// dt hA (Tf - T') would amplify the rounding of T' by dt hA / C.
namespace meltdem::thermal {

struct UniformStep {
  double T = 0;               // temperature at the end of the step, K
  double convectiveHeat = 0;  // J added by the fluid over the step (= dt hA (Tf - T))
  double heatRate = 0;        // W, total heat rate into the particle over the step:
                              // Q + hA (Tf - T) = C (T - T_old) / dt (the melting command's q)
};

// Advance T by dt. C = m c (J/K); hA = 0 means no fluid (Tf ignored).
UniformStep uniformStep(double C, double T, double Qexplicit, double hA, double Tf, double dt);

// Largest stable forward-Euler step for the explicit conduction through contacts and walls:
// returns m c / sumH, sumH = sum of the particle's contact and wall conductances (W/K,
// not the implicit convection). The global limit is the minimum over particles.
//
// Why this number: the explicit network update is T' = (I - dt C^-1 L) T with L the
// conductance Laplacian (plus fixed-temperature walls on the diagonal). Row i of C^-1 L has
// diagonal s_i = sumH_i / C_i and off-diagonal sum <= s_i, so by Gershgorin its eigenvalues
// lie in [0, 2 max s_i]; forward Euler is stable while dt lambda <= 2, i.e. for
// dt <= 1 / max s_i = min C_i / sumH_i. The bound is sharp: two equal bodies (C, H) have
// lambda = 2 H / C and diverge for dt > C / H (for unequal bodies the exact limit 2 C*/H,
// C* = C1 C2/(C1+C2), is larger than min C_i / H). Note T1 - T2 flips sign every step
// (stable but oscillating) once dt > C / (2 H): use half this limit for monotone decay.
// sumH <= 0 gives +infinity.
double uniformStabilityLimit(double m, double c, double sumH);

}  // namespace meltdem::thermal
