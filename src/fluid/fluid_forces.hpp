#pragma once
// The builtin liquid's forces on the particles (enable_cfd_coupling ... fluid_density RHOF
// [fluid_viscosity MU] [fluid_velocity U] [liquid_level H]): buoyancy and drag from the
// part of each sphere below the liquid level, added at the bodyForces hook from the
// current radius and mass. Created only when the deck gives fluid_density.
//
// Submerged part: with up = -g/|g| and the level H (FluidModule::level(), which may rise), a sphere of radius r at x is wet to
// the depth h = clamp(H - x.up + r, 0, 2r); the cap below the level has the exact volume
// V_sub = pi h^2 (3r - h)/3 and the fraction phi = V_sub / V. Without liquid_level the
// liquid is everywhere (phi = 1); above the level is gas that exerts no force. A level over
// an empty pool (FluidModule::pooled() false: the cells hold no liquid) has phi = 0 below it
// too, as convection wets nothing there, until melt arrives.
//   buoyancy   -rho_f V_sub g: the pressure on a sphere passes through its centre, so no torque.
//   drag       F = phi beta (u - v), from the velocity at the hook (the half-step one):
//              schiller_naumann (default, a single sphere): beta = 3 pi mu d f(Re),
//              f = 1 + 0.15 Re^0.687 (Re < 1000), 0.44 Re/24 above, Re = rho_f |u - v| d / mu;
//              di_felice (a bed): diFeliceBeta with eps = 1 - the solid fraction of the
//              sphere's cell (fluid_cells.hpp): the volumes of the spheres whose centres lie
//              in the cell, summed exactly over ranks (collective), over the cell's volume
//              inside the domain; eps is kept in [0.2, 1] (centre binning can overfill a cell).
//   spin drag  T = -phi 8 pi mu r^3 w (Stokes limit of a rotating sphere).
// The drag is implicit in the velocity (pipeline/module.hpp, integrate/velocity_verlet.hpp):
// this module adds only phi beta u to the force and leaves beta and gamma in two fields for
// the half kicks, so particles whose relaxation time m/beta is far below dt stay stable and
// no time step is refused for the drag. The coefficients are those of the last bodyForces,
// so they travel with the particle and are checkpointed (a resume continues bit for bit).
//
// Energy: the drag's work is reported as mechanical loss (it leaves the kinetic energy, the
// ke column) and is not booked as heat of the liquid or of the particles, so the heat books
// neither see nor need it. The liquid takes no momentum: its velocity is the deck's uniform U.
#include <vector>

#include "config/fluid.hpp"
#include "core/vec3.hpp"
#include "pipeline/module.hpp"

namespace meltdem::fluid {

// The wet depth h = clamp(level - heightOfCentre + r, 0, 2r) of a sphere (centre along up).
double wetDepth(double radius, double heightOfCentre, double level);
// The submerged fraction phi of a sphere whose centre is at heightOfCentre (along up).
double submergedFraction(double radius, double heightOfCentre, double level);
// The wetted fraction of its surface: the cap's 2 pi r h over 4 pi r^2, h / (2r).
double wettedFraction(double radius, double heightOfCentre, double level);
// f(Re) of Schiller-Naumann: the drag over the Stokes drag 3 pi mu d v.
double schillerNaumannFactor(double reynolds);
// Di Felice (1994): the drag on a sphere in a bed of fluid fraction eps is the drag on a
// lone sphere in the same volumetric flux, F0 = C_D rho_f (pi d^2/8) (eps w)^2 with
// C_D = (0.63 + 4.8 / sqrt(Re))^2 (Dallavalle), Re = rho_f eps w d / mu, times eps^-chi,
// chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2). Returned as beta with F = beta w:
// beta = (pi/8) mu d (0.63 sqrt(Re) + 4.8)^2 eps^(1 - chi), finite as Re -> 0.
double diFeliceExponent(double reynolds);
double diFeliceBeta(double mu, double rho, double d, double slip, double eps);

class FluidModule;

class FluidForces final : public Module {
 public:
  // `gravity` is the scene's, read at each hook (a deck may set it after this command).
  FluidForces(const cmd::EnableCfdCoupling& cfg, ParticleStore& store, const Vec3& gravity, const FluidModule& liquid);
  std::string name() const override { return "fluid forces"; }
  void prepareRun(StepContext& ctx) override;
  void bodyForces(StepContext& ctx) override;
  void particleAdded(ParticleStore& s, int i) override;
  FieldId implicitDragField() const override { return fBeta_; }
  FieldId implicitSpinDragField() const override { return fGamma_; }

 private:
  // Per cell of the liquid: the fluid fraction (collective; di_felice only).
  void fluidFractions(const ParticleStore& s, Comm& comm);

  cmd::EnableCfdCoupling cfg_;
  const Vec3& gravity_;
  const FluidModule& liquid_;
  std::vector<int> cellOf_;
  std::vector<double> eps_;
  FieldId fBeta_ = -1, fGamma_ = -1;
};

}  // namespace meltdem::fluid
