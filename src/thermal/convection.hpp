#pragma once
// Particle-fluid convection : the Ranz-Marshall correlation, the implicit lumped update
// shared by the uniform model, and a surface split between the liquid and the gas above it.
// Pure scalar functions, SI units.
// Sign: the convective heat into a particle is hA (Tf - T), positive when the fluid is hotter.
namespace meltdem::thermal {

// Nu = 2 + 0.6 Re^(1/2) Pr^(1/3) (Ranz & Marshall 1952). Re < 0 is treated as 0.
double nusseltRanzMarshall(double Re, double Pr);

// h = Nu kf / d with Re = rhof |u| d / mu, Pr = cf mu / kf; |u| is the slip speed between
// particle and fluid. W/(m^2 K).
double htcRanzMarshall(double kf, double mu, double rhof, double cf, double slipSpeed,
                       double diameter);

// Backward-Euler temperature INCREMENT of a lumped body of heat capacity C = m c (J/K) over
// dt, with an explicit heat rate Q (W) and convection hA (W/K) towards Tf taken at the new
// temperature T' = T + dT:  C dT = dt (Q + hA (Tf - T')), i.e.
//   dT = dt (Q + hA (Tf - T)) / (C + dt hA).
// Unconditionally stable, and for Q = 0 T' never passes Tf. Written as an increment so it
// stays accurate when dt hA >> C (T' -> Tf + Q/hA without cancellation).
double implicitConvectionIncrement(double C, double T, double Q, double hA, double Tf, double dt);

// A surface partly in the liquid, partly in the gas: h A and temperature of each part. The
// internal models see one exchange, hA = hA_l + hA_g towards the hA-weighted temperature,
// which is exact for a surface at one temperature (the lumped and shell models have one).
struct ConvectionShares {
  double hALiquid = 0, tLiquid = 0, hAGas = 0, tGas = 0;
};
double combinedHA(const ConvectionShares& c);
// A part with hA = 0 leaves the other's temperature exactly, so a deck without gas keeps its bits.
double combinedTemperature(const ConvectionShares& c);
// The gas's part of the heat `joules` that a step of length dt exchanged with the combined
// surface: the step held the surface at T* = Tf - joules / (dt hA), and the gas gave
// dt hA_g (T_g - T*). Exactly 0 without gas and exactly `joules` without liquid.
double gasShare(const ConvectionShares& c, double joules, double dt);

}  // namespace meltdem::thermal
