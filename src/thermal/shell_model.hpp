#pragma once
// Shell (radially resolved) internal temperature model,
//
// Grid: n cells of equal thickness dr = R0/n on the particle's INITIAL radius R0; cell k
// spans [k dr, (k+1) dr] with volume V_k = 4/3 pi (r_{k+1}^3 - r_k^3) and one temperature
// T_k at its centre. Finite volume: face k|k+1 has conductance G_k = k 4 pi r_{k+1}^2 / dr,
// the centre is a symmetry point (no flux). Only the innermost `activeCells` = a cells
// (1 <= a <= n) are solved; cells a..n-1 are left untouched (melting sets them to Tmelt).
//
// Surface of the active region: r_s = a dr (or Rs inside the outer cell of a melting
// particle, below), A_s = 4 pi r_s^2, joined to the outer active node by the half-cell
// conductance G_h = k A_s / (w/2), w the outer cell's solid width (dr when whole), or, with
// surfaceLayer while the heated layer is thin, by the larger conductance that puts the
// surface at the layer's temperature (fixed over a step from the state at its start). All external heat Q_ext (W,
// contacts + walls + sources, positive into the particle) and the convection hA (Tf - Ts)
// arrive at that surface and cross the half cell into cell a-1, so the surface temperature
// is the one consistent with that total flux:
//   Ts = (G_h T_{a-1} + Q_ext + hA Tf) / (G_h + hA).
// Convection is thus the series conductance G_c = hA G_h / (hA + G_h) to Tf, minus the share
// beta = hA / (hA + G_h) of Q_ext that the raised surface passes straight on to the fluid.
//
// Energy books (both solvers): shellThermalEnergy changes over a step by dt Q_ext +
// *convectiveHeatAdded (J, heat from the fluid; the fluid must lose it). The solvers book it
// as sum_k rho c V_k dT_k - dt Q_ext from the computed increments, so the books close to
// round-off of the energy in doubles in every regime; in exact arithmetic it equals
// dt hA (Tf - Ts), Ts at the new temperatures (implicit) or the old ones (explicit).
// All functions are allocation-free; T holds n values (index 0 = centre).
namespace meltdem::thermal {

struct ShellParams {
  int n = 1;        // number of cells
  double R0 = 0;    // initial radius, m
  double k = 0;     // thermal conductivity, W/(m K)
  double rho = 0;   // density, kg/m^3
  double c = 0;     // specific heat, J/(kg K)
  // Radius of the solid surface, m, inside the outer active cell [(a-1) dr, a dr] of a
  // melting particle; 0 (or >= a dr): the active cells are whole. A partly melted outer cell
  // spans [(a-1) dr, Rs]: its capacity is that volume's, its node sits at the middle of it,
  // its half-cell and inner-face conductances use that width (w = Rs - (a-1) dr).
  double Rs = 0;
  // The outer cell's sub-cell profile (surface_layer.hpp), for the implicit solver: while
  // the layer heated (or cooled) from the surface is thinner than kSurfaceLayerDepth R and
  // the particle has not melted (Rs, when set, is not below R0), the
  // surface temperature is the early-time solution's for the energy the particle holds above
  // its centre's temperature, not the half-cell extrapolation, which starts the surface at the
  // conductance-weighted mean (2 k/w T_out + h Tf)/(2 k/w + h) of node and fluid, far from
  // the true start when h w / k is not small. The explicit step ignores it (its stability
  // limit is computed with the half cell).
  bool surfaceLayer = false;
};

// Volume of cell k, m^3.
double shellCellVolume(const ShellParams& p, int k);

// Backward Euler step, one tridiagonal (Thomas) solve, convection implicit. Unconditionally
// stable and monotone (M-matrix). workspace: >= 3n doubles of scratch (2n used today).
// convectiveHeatAdded may be null.
void shellStepImplicit(const ShellParams& p, double* T, int activeCells, double Qext, double hA,
                       double Tf, double dt, double* workspace, double* convectiveHeatAdded);

// Forward Euler step, convection explicit. Same signature as the implicit step so the caller
// can pick one by pointer; workspace is unused (may be null). Stable for
// dt <= shellExplicitStabilityLimit(p, hA, activeCells).
void shellStepExplicit(const ShellParams& p, double* T, int activeCells, double Qext, double hA,
                       double Tf, double dt, double* workspace, double* convectiveHeatAdded);

// The exact forward-Euler limit 2 / lambda_max of C^-1 L (L = the FV conductance matrix
// including G_c), lambda_max found by Sturm-sequence bisection on the symmetric similar
// matrix C^-1/2 L C^-1/2 to ~1e-14 relative and rounded down. At 1.01 times this value the
// highest mode grows (by |1 - 2.02| per step), at 0.99 times it decays. Cost ~ 60 a flops x 50;
// call it when a, hA or the properties change, not per step. +infinity if L = 0.
double shellExplicitStabilityLimit(const ShellParams& p, double hA, int activeCells);

// Surface temperature Ts (above) that contacts and walls should see. Pass the Q_ext of the
// step just taken (or the one about to be applied); with Q_ext = 0 it is the convective-only
// extrapolation. If contacts use the Ts of the previous step, the lag is stable while the
// particle's summed contact conductance stays below G_h + hA (true by far for a << R).
double shellSurfaceTemperature(const ShellParams& p, const double* T, int activeCells,
                               double Qext, double hA, double Tf);

// Sum over active cells of rho c V_k T_k, J (relative to T = 0 K); the outer cell counts
// the solid volume up to Rs.
double shellThermalEnergy(const ShellParams& p, const double* T, int activeCells);

// Volume of the solid in active cell k (the partial outer cell up to Rs), m^3.
double shellSolidVolume(const ShellParams& p, int k, int activeCells);

// Backward Euler step of a melting particle: the surface held at Tm (Dirichlet through the
// half cell of the outer node). Returns the heat (J) the surface conducted into the cells
// over dt; sum rho c V dT equals it to round-off. workspace: >= 2n doubles.
double shellStepMelting(const ShellParams& p, double* T, int activeCells, double Tm, double dt, double* workspace);

// The melting command's dT/dr at the boundary from the last two active nodes: (T_{a-1} - T_{a-2}) / dr,
// positive when temperature rises outward. For a = 1 a single cell holds one uniform
// temperature, so there is no resolved gradient: returns 0 (melting then runs on the
// external flux alone, as in the uniform model).
double shellSurfaceGradient(const ShellParams& p, const double* T, int activeCells);

// Half-cell conductance between the outer active node and the surface, W/K.
double shellSurfaceConductance(const ShellParams& p, int activeCells);

}  // namespace meltdem::thermal
