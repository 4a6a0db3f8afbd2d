#pragma once
// The free surface of the builtin liquid in a vessel of cross-section A (liquid_cross_section)
// as pure functions. The liquid alone stands at L_liq = H + (liquid - liquid at start) /
// (rho_f A); what is submerged lifts it: the level L solves
//   A (L - L_liq) = V_sub(L),
// V_sub the volume of the particles below L. f(L) = L - L_liq - V_sub(L)/A rises with slope
// 1 - S(L)/A, S the particles' section in the plane of L, so while S < A the root is unique.
// One Newton step per time step from the last level tracks it: exact in one step when no
// particle cuts the surface (S = 0), quadratic otherwise, and the level moves little per step.
namespace meltdem::fluid {

struct Submerged {
  double volume = 0;   // m^3 of the sphere below the level
  double section = 0;  // m^2: the sphere's section in the level's plane (0 when it does not cut it)
};

// A sphere of radius r whose centre is at heightOfCentre (along -g).
Submerged submergedAt(double radius, double heightOfCentre, double level);

// The Newton step from `previous`, with volume and section the sums of submergedAt at
// `previous` over every particle. A section at or beyond the vessel's (particles wider than
// it) has no unique level: the step falls back to the fixed point L_liq + V_sub / A.
double displacedLevel(double liquidLevel, double area, double previous, double volume, double section);

}  // namespace meltdem::fluid
