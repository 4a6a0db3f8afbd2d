#pragma once
// Heat transfer: the internal temperature model of a particle and the conduction model.
// Plain settings, validated by the deck parser; physics modules read them and never parse.
#include <optional>
#include <string>

#include "core/source_loc.hpp"

namespace meltdem::cmd {

enum class InternalTemperatureModel { Uniform, Shell };

enum class ShellSolver { Implicit, Explicit };

enum class ConductionModel { Batchelor, Liggghts };

struct EnableHeatTransfer {
  SourceLoc loc;
  double initialParticleTemperature = 0;
  std::string id = "heat";
  InternalTemperatureModel internalModel = InternalTemperatureModel::Uniform;
  int numberOfShells = 1;                    // shell model only
  ShellSolver shellSolver = ShellSolver::Implicit;  // shell model only
  ConductionModel conductionModel = ConductionModel::Batchelor;
  bool areaCorrection = false;
  std::optional<double> maximumParticleTemperature;
  // Thermal radiation (enable_radiation yes): particles with each other, with walls held at
  // a temperature and with the surroundings at surroundingsTemperature.
  bool radiation = false;
  std::optional<double> emissivity;              // for materials without their own
  double maxRelativeRadius = 4;                  // pairs with centre distance <= this x mean radius
  std::optional<double> surroundingsTemperature; // default: initial_particle_temperature
  int radiationRays = 64;                        // far-field directions per particle (0: none)
  double radiationFarTolerance = 0.02;           // when a particle's far field is traced again
  bool refractoryWalls = false;                  // walls without a temperature reflect (else transparent)
  // Steps over which the radiative rates are held (thermal/radiation_interval.hpp); unset:
  // chosen from the radiative time scale at the first run.
  std::optional<int> radiationInterval;
  SourceLoc radiationIntervalLoc;
};

}  // namespace meltdem::cmd
