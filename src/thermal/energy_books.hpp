#pragma once
// The energy and mass books of heat transfer, melting and the builtin liquid (J, kg).
// LocalBooks is this rank's share, written by the heat module, the melting module and the
// fluid module as heat and mass move; HeatBooks is the global sum the log and the
// checkpoints show (a restart gives the whole of each book to rank 0). Each book is an
// exact fixed-point sum (core/exact_sum.hpp): the global value is the same bits on any rank
// count and after a restart on another one.
//
//   thermal energy  = sum m c T (uniform) or sum rho c V_k T_k (shell)
//   heat_in         = integral of walls + fluid + sources
//   reference       = thermal energy when heat was enabled + energy of particles added
//                     later + changes imposed by `set temperature` - energy of particles lost
//   radiated        = integral of the heat radiated to walls and the surroundings
//   wall heat       = the walls' conduction, part of heat_in (reported, not in the balance)
//   convected       = integral of the convection from the liquid (reported: it is part of
//                     heat_in for a held fluid, an exchange with the cells for an evolving one)
//   gas heat        = integral of the convection from the gas above the liquid's level, held
//                     at its temperature (an infinite reservoir): part of heat_in (reported)
//   energy_error    = (thermal energy + liquid energy + fluid heat + radiated
//                      - reference - heat_in) / reference
//   mass_error      = (particle mass + liquid mass - mass reference) / mass reference
// A remnant deleted below the melting threshold joins the liquid (its mass in its cell, its
// energy in the liquid energy), as melt would; removed mass / energy only count it.
// Liquid energy is c Tmelt + L per kg of liquid; with the builtin fluid's cells the initial
// liquid joins the reference, and when the fluid temperature evolves the cells' heat joins
// the left side and convection is an exchange with the cells, not heat_in.
#include <cmath>
#include <limits>

#include "core/exact_sum.hpp"

namespace meltdem::thermal {

// A running sum kept exactly, read as the nearest double. A non-finite or out-of-range
// contribution (a run going unstable) makes the book NaN instead of undefined.
class ExactBook {
 public:
  explicit ExactBook(int exponent) : exponent_(exponent), limit_(std::ldexp(1.0, 120 + exponent)) {}
  ExactBook& operator+=(double v) {
    add(v);
    return *this;
  }
  ExactBook& operator-=(double v) {
    add(-v);
    return *this;
  }
  ExactBook& operator=(double v) {
    fixed_ = 0;
    bad_ = false;
    add(v);
    return *this;
  }
  double value() const { return bad_ ? std::numeric_limits<double>::quiet_NaN() : toDouble(fixed_, exponent_); }
  operator double() const { return value(); }
  Fixed fixed() const { return fixed_; }
  bool bad() const { return bad_; }
  int exponent() const { return exponent_; }
  void set(Fixed f, bool bad) {
    fixed_ = f;
    bad_ = bad;
  }

 private:
  void add(double v) {
    if (!(std::abs(v) < limit_)) {  // computed once: ldexp is a library call, and add() runs per particle-step
      bad_ = true;
      return;
    }
    fixed_ += toFixed(v, exponent_);
  }
  Fixed fixed_ = 0;
  bool bad_ = false;
  int exponent_;
  double limit_;  // 2^(120 + exponent): the largest contribution the 128 bits take safely
};

struct LocalBooks {
  ExactBook heatIn{kEnergyExponent}, reference{kEnergyExponent}, radiated{kEnergyExponent};
  ExactBook molten{kMassExponent}, removedMass{kMassExponent}, removedEnergy{kEnergyExponent}, liquidEnergy{kEnergyExponent},
      massReference{kMassExponent};
  ExactBook wallHeat{kEnergyExponent}, convected{kEnergyExponent};
  // Radiation's split (reports): to the surroundings (part of radiated), and the heat
  // particles gained net from other particles.
  ExactBook radiatedEnv{kEnergyExponent}, radiatedPairs{kEnergyExponent};
  ExactBook gasHeat{kEnergyExponent};  // from the gas (part of heatIn)
};

struct HeatBooks {
  double thermalEnergy = 0, heatIn = 0, reference = 0, radiated = 0, wallHeat = 0, convected = 0;
  double radiatedSurroundings = 0, radiatedPairs = 0;  // reports of radiation's split
  double gasHeat = 0;                                  // report: the gas's part of heatIn
  double meanT = 0, minT = 0, maxT = 0;
  // Melting (zero without it).
  double particleMass = 0, moltenMass = 0, removedMass = 0, massReference = 0;
  double liquidEnergy = 0, removedEnergy = 0;
  // Liquid in the fluid cells (molten + removed mass when there are none), solidified mass, heat
  // held by an evolving fluid (0 when held).
  double liquidMass = 0, solidifiedMass = 0, fluidHeat = 0;
  double energyError() const {
    return reference != 0 ? (thermalEnergy + liquidEnergy + fluidHeat + radiated - reference - heatIn) / reference : 0;
  }
  double massError() const {
    return massReference != 0 ? (particleMass + liquidMass - massReference) / massReference : 0;
  }
};

}  // namespace meltdem::thermal
