#pragma once
// Every column the log (thermo.csv and the terminal) can show, with its unit and meaning:
// the one table the deck parser checks status_style against, the modules name their values
// by, thermo.units lists and docs/deck.md (status_style) describes. Module columns are written
// id_ID.NAME with the id of their command (enable_heat_transfer, insertion_rate, a mesh).
#include <string_view>

namespace meltdem::cmd {

enum class ColumnNeeds { Run, Heat, Melting, Radiation, Fluid };

struct ThermoColumnInfo {
  const char* name;
  const char* unit;
  const char* meaning;
  ColumnNeeds needs;  // Run: always there; Heat: enable_heat_transfer; Melting: enable_particle_melting;
                      // Radiation: enable_heat_transfer ... enable_radiation yes
};

inline constexpr ThermoColumnInfo kRunColumns[] = {
    {"time", "s", "simulated time", ColumnNeeds::Run},
    {"step", "1", "steps done", ColumnNeeds::Run},
    {"particles", "1", "particles in the run", ColumnNeeds::Run},
    {"ke", "J", "translational + rotational kinetic energy", ColumnNeeds::Run},
    {"mech_energy", "J", "kinetic + rotational + elastic (contact springs) - sum m g.x", ColumnNeeds::Run},
    {"mech_energy_drift", "1", "(E - E_ref) / E_scale since the reference line", ColumnNeeds::Run},
    {"momentum_drift", "1", "|P - P_ref| / P_scale since the reference line", ColumnNeeds::Run},
    {"max_overlap_ratio", "1", "largest overlap / smaller radius at the last force evaluation", ColumnNeeds::Run},
    {"dt_rayleigh_fraction", "1", "time step / smallest Rayleigh time of the moving particles", ColumnNeeds::Run},
    {"dt_hertz_fraction", "1", "time step / Hertz contact time at the fastest particle's speed", ColumnNeeds::Run},
    {"dt_thermal_fraction", "1", "time step / explicit conduction limit of the contacts", ColumnNeeds::Heat},
    {"wall_s", "s", "wall-clock time since the start", ColumnNeeds::Run},
    {"steps_per_s", "1/s", "steps per wall-clock second since the last line", ColumnNeeds::Run},
    {"liquid_level", "m", "height of the builtin fluid's free surface along -g", ColumnNeeds::Fluid},
};

// status_style's word for every column the run can log: the run columns that apply, then the
// modules' columns.
inline constexpr std::string_view kAllColumns = "all";

// Members of id_HEAT.NAME.
inline constexpr ThermoColumnInfo kHeatColumns[] = {
    {"thermal_energy", "J", "heat held by the particles", ColumnNeeds::Heat},
    {"mean_temperature", "K", "mean particle (surface) temperature", ColumnNeeds::Heat},
    {"min_temperature", "K", "lowest particle (surface) temperature", ColumnNeeds::Heat},
    {"max_temperature", "K", "highest particle (surface) temperature", ColumnNeeds::Heat},
    {"heat_in", "J", "heat received from walls, the fluid and sources", ColumnNeeds::Heat},
    {"energy_error", "1", "relative error of the energy books", ColumnNeeds::Heat},
    {"molten_mass", "kg", "mass melted so far", ColumnNeeds::Melting},
    {"removed_mass", "kg", "mass of remnants deleted below the minimum size", ColumnNeeds::Melting},
    {"liquid_mass", "kg", "liquid in the builtin fluid's cells (the molten mass without cells)", ColumnNeeds::Melting},
    {"solidified_mass", "kg", "liquid solidified on particles so far", ColumnNeeds::Melting},
    {"mass_error", "1", "relative error of the mass books", ColumnNeeds::Melting},
    {"radiated", "J", "heat radiated to walls and the surroundings (negative: received)", ColumnNeeds::Radiation},
    {"radiated_walls", "J", "the part of radiated that went to walls (negative: received from them)", ColumnNeeds::Radiation},
    {"radiated_surroundings", "J", "the part of radiated that went to the surroundings (negative: received)", ColumnNeeds::Radiation},
    {"radiated_between_particles", "J", "heat particles gained net by radiation from other particles", ColumnNeeds::Radiation},
    {"wall_heat", "J", "heat conducted in from walls held at a temperature (part of heat_in)", ColumnNeeds::Heat},
    {"convected", "J", "heat received from the builtin fluid's liquid by convection", ColumnNeeds::Fluid},
    {"gas_heat", "J", "heat received by convection from the gas above the liquid level (part of heat_in)", ColumnNeeds::Fluid},
};

// Members of id_INSERTION.NAME (insertion_rate).
inline constexpr ThermoColumnInfo kInsertionColumns[] = {
    {"inserted", "1", "particles inserted so far", ColumnNeeds::Run},
    {"inserted_mass", "kg", "mass inserted so far", ColumnNeeds::Run},
    {"melted", "1", "inserted particles melted away so far", ColumnNeeds::Run},
};

// Members of id_MESH.NAME: the load the particles put on a mesh.
inline constexpr ThermoColumnInfo kMeshLoadColumns[] = {
    {"force_x", "N", "force of the particles on the mesh, x", ColumnNeeds::Run},
    {"force_y", "N", "force of the particles on the mesh, y", ColumnNeeds::Run},
    {"force_z", "N", "force of the particles on the mesh, z", ColumnNeeds::Run},
    {"torque_x", "N m", "torque of the particles on the mesh about the origin (a rotating mesh: its axis point), x", ColumnNeeds::Run},
    {"torque_y", "N m", "torque of the particles on the mesh about the origin (a rotating mesh: its axis point), y", ColumnNeeds::Run},
    {"torque_z", "N m", "torque of the particles on the mesh about the origin (a rotating mesh: its axis point), z", ColumnNeeds::Run},
};

// The entry of a column name (COLUMN, or id_ID.MEMBER of any module), nullptr when unknown.
inline const ThermoColumnInfo* findColumn(std::string_view name) {
  const auto dot = name.rfind('.');
  const bool member = name.substr(0, 3) == "id_" && dot != std::string_view::npos;
  const std::string_view key = member ? name.substr(dot + 1) : name;
  auto in = [&](const auto& table) -> const ThermoColumnInfo* {
    for (const ThermoColumnInfo& c : table)
      if (key == c.name) return &c;
    return nullptr;
  };
  if (!member) return in(kRunColumns);
  if (const auto* c = in(kHeatColumns)) return c;
  if (const auto* c = in(kInsertionColumns)) return c;
  return in(kMeshLoadColumns);
}

// The columns of a deck without status_style.
inline constexpr const char* kDefaultColumns[] = {"time",        "step",          "particles",         "ke",
                                                   "mech_energy", "mech_energy_drift", "max_overlap_ratio", "dt_hertz_fraction",
                                                   "wall_s",      "steps_per_s"};

}  // namespace meltdem::cmd
