#pragma once
// What the heat update asks of the modules that join it, so that thermal/ knows neither
// melting/ nor fluid/ (they implement these and depend on thermal/):
//   PhaseChange   melting and solidification inside the particles (melting/)
//   Surroundings  the builtin liquid around them: its temperature per particle, where the
//                 convective heat and the molten mass go (fluid/)
// The heat module calls them inside its per-particle update in a fixed order (see
// heat_module.cpp), so the sums are the same on any rank count.
#include <optional>

#include "core/vec3.hpp"
#include "parallel/comm.hpp"
#include "particles/particle_store.hpp"
#include "thermal/shell_model.hpp"

namespace meltdem::thermal {

class PhaseChange {
 public:
  virtual ~PhaseChange() = default;
  // The radius the shell grid lives on, and the cells still holding solid.
  virtual double gridRadius(const ParticleStore& s, int i) const = 0;
  virtual int activeCells(const ParticleStore& s, int i, int shells) const = 0;
  // Particle life: a new particle (before the heat module books its energy), and one that
  // leaves the run through a fixed boundary.
  virtual void initParticle(ParticleStore& s, int i) = 0;
  virtual void bookLeaving(const ParticleStore& s, int i) = 0;

  // Uniform model: melt what the step's temperature above Tmelt pays for.
  virtual void meltUniform(ParticleStore& s, int i) = 0;
  // Shell model, before the shell solve: the melting temperature when the surface the step
  // starts from (extrapolated from the outer cell through the balance of its conduction,
  // convection and external heat) has reached it: the step then holds the surface there.
  // NaN when the particle only heats.
  virtual double meltingSurface(const ParticleStore& s, int i, const ShellParams& p, const double* cells, int active,
                                double q, double hA, double Tf) const = 0;
  // The melting point of particle i's material (+infinity when it does not melt). A heating
  // step whose surface ends above it started melting within the step: the surface is
  // reported (and conducts) at the melting point, the temperature the next step holds.
  virtual double meltingPoint(const ParticleStore& s, int i) const = 0;
  // After the solve: the heat left at the front (J, >= 0) and the superheat of any cell
  // melt; the mass and radius follow.
  virtual void frontMelt(ParticleStore& s, int i, const ShellParams& p, double* cells, int active, double latent) = 0;

  // After the step's heat: the remnants to delete (booked), and whether a particle's
  // temperature is exempt from the plausibility stop (melted away this step). Returns how
  // many of this rank's particles it selected: any ends the held radiative rates, whose
  // pairs would lose a partner.
  virtual int selectRemovals(const ParticleStore& s) = 0;
  virtual bool exemptFromPlausibility(const ParticleStore& s, int i) const = 0;

  // Solidification of the liquid on cold particles. Shell model: the front balance decides
  // (frontMelt with latent < 0 asks for -latent / L kg); after the liquid's grants,
  // settleFreezing gives back the latent heat of what was not granted.
  virtual bool solidifies() const = 0;
  // Whether liquid can freeze on particle i in this step: solidification is on and its cell
  // holds liquid. Only then is a front below its heat balance held at Tmelt; elsewhere a
  // cold surface heats as it would without solidification.
  virtual bool freezesAt(const ParticleStore& s, int i) const = 0;
  virtual void settleFreezing(ParticleStore& s) = 0;
  virtual double solidificationDemand(const ParticleStore& s, int i, double convectionJ, double Tf) const = 0;
  virtual double grow(ParticleStore& s, int i, double kg, double Tf) = 0;  // returns the energy gained (J)
  // Specific energy (J/kg) of the liquid the deck starts with (of the first material that melts).
  virtual double liquidSpecificEnergy() const = 0;
};

// A liquid's free surface as radiation sees it: the plane up . x = level, opaque, grey
// (emissivity) and held at `temperature`.
struct FreeSurface {
  Vec3 up{0, 0, 1};
  double level = 0, temperature = 0, emissivity = 0;
  bool operator==(const FreeSurface&) const = default;
};

class Surroundings {
 public:
  virtual ~Surroundings() = default;
  // The cells exist (built before the first step); until then the liquid holds no state.
  virtual bool active() const = 0;
  virtual void beginStep(const ParticleStore& s) = 0;
  virtual double temperatureAt(int i) const = 0;
  // The fraction of particle i's surface in the liquid (1 without a liquid level): the
  // convective h A is scaled by it, so a particle above the level exchanges nothing.
  virtual double wettedFraction(const ParticleStore& s, int i) const = 0;
  // kg of liquid in particle i's cell at the start of the step (after beginStep): all that
  // can freeze on the particles of that cell in this step.
  virtual double liquidAt(int i) const = 0;
  // The fraction of particle i's surface above a liquid's free surface: only that part
  // radiates (the liquid is opaque). 1 without a liquid level (the fluid is then taken as
  // transparent, a gas).
  virtual double dryFraction(const ParticleStore& s, int i) const = 0;
  virtual void bookConvection(int i, double joules) = 0;  // heat the liquid gave particle i (books it)
  virtual void liquidIn(int i, double kg) = 0;            // melt of particle i
  virtual void endStep(ParticleStore& s, Comm& comm) = 0; // solidification and the exchange (collective)
  virtual double liquidMass() const = 0;
  virtual double solidifiedMass() const = 0;
  virtual double fluidHeat() const = 0;
  virtual double maxGrowth() const = 0;
  // The free surface, when it radiates (the deck gave it an emissivity).
  virtual std::optional<FreeSurface> radiatingSurface() const { return std::nullopt; }
};

}  // namespace meltdem::thermal
