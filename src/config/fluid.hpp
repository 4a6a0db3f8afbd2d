#pragma once
// The builtin fluid: its temperature, the heat-transfer coefficient and its cells.
// Plain settings, validated by the deck parser; physics modules read them and never parse.
#include <optional>

#include "core/source_loc.hpp"
#include "core/vec3.hpp"

namespace meltdem::cmd {

// enable_cfd_coupling [model builtin] fluid_temperature TF
//   [heat_transfer_coefficient H | ranz_marshall fluid_conductivity KF fluid_viscosity MU
//    fluid_density RHOF fluid_heat_capacity CF fluid_velocity (..)] [cell_size DX]
//   [initial_liquid_mass M_PER_CELL] [cell_heat_capacity C_PER_CELL]
//   [fluid_density RHOF [fluid_viscosity MU] [drag_model schiller_naumann|di_felice]
//    [fluid_velocity (..)] [liquid_level H [liquid_cross_section A]
//     [gas_temperature TG (gas_heat_transfer_coefficient HG | gas_ranz_marshall gas_conductivity KG
//      gas_viscosity MUG gas_density RHOG gas_heat_capacity CG [gas_velocity (..)])]]]
// fluid_density (with or without ranz_marshall) makes the liquid push back: buoyancy and
// drag (fluid/fluid_forces.hpp). Without it the liquid only exchanges heat.
// Without ranz_marshall, `fluid_heat_capacity C_PER_CELL` also sets
// cellHeatCapacity; with it, fluid_heat_capacity is the specific heat CF (parser header).
enum class HeatTransferCoefficientModel { Constant, RanzMarshall };
// The furnace gas above the liquid's level (and below it over an empty pool): held at its
// temperature, an infinite reservoir like the surroundings of radiation.
struct GasConvection {
  SourceLoc loc;
  double temperature = 0;
  HeatTransferCoefficientModel htcModel = HeatTransferCoefficientModel::Constant;
  double heatTransferCoefficient = 0;  // W/(m^2 K), constant model
  double conductivity = 0, viscosity = 0, density = 0, heatCapacity = 0;  // Ranz-Marshall
  Vec3 velocity{0, 0, 0};
};

// Single sphere (Schiller-Naumann) or a sphere in a bed (Di Felice, with the cell's solid fraction).
enum class DragModel { SchillerNaumann, DiFelice };

struct EnableCfdCoupling {
  SourceLoc loc;
  double fluidTemperature = 0;
  HeatTransferCoefficientModel htcModel = HeatTransferCoefficientModel::Constant;
  double heatTransferCoefficient = 0;  // W/(m^2 K), constant model
  double fluidConductivity = 0, fluidViscosity = 0, fluidDensity = 0, fluidHeatCapacity = 0;
  Vec3 fluidVelocity{0, 0, 0};
  bool forces = false;                       // fluid_density given: buoyancy and drag
  DragModel dragModel = DragModel::SchillerNaumann;
  std::optional<double> liquidLevel;         // height along -gravity; unset: liquid everywhere
  std::optional<double> levelCrossSection;   // m^2: the level rises by the melt's volume / A
  std::optional<double> cellSize;            // default: 4 largest diameters, of the particles present or to come
  double initialLiquidMass = 0;              // kg per cell
  std::optional<double> cellHeatCapacity;    // J/K per cell: fluid temperature evolves; unset = held
  // With radiation: the free surface at liquidLevel radiates as a grey surface of this
  // emissivity at fluidTemperature (a held fluid only); unset: it does not radiate.
  std::optional<double> liquidEmissivity;
  SourceLoc liquidEmissivityLoc;
  std::optional<GasConvection> gas;  // unset: a surface out of the liquid exchanges nothing by convection
};

}  // namespace meltdem::cmd
