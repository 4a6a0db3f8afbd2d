#include "files/dataset_docs.hpp"

#include <array>

namespace meltdem::io {

namespace {

struct Entry {
  std::string_view name, units, description;
};

// Per-particle fields (a checkpoint's particles/ group, a dump's root).
constexpr std::array kFields{
    Entry{"id", "1", "global particle id"},
    Entry{"x", "m", "position (x, y, z)"},
    Entry{"v", "m/s", "velocity"},
    Entry{"omega", "rad/s", "angular velocity"},
    Entry{"force", "N", "force of the last evaluation"},
    Entry{"torque", "N m", "torque of the last evaluation"},
    Entry{"radius", "m", "radius"},
    Entry{"mass", "kg", "mass"},
    Entry{"material", "1", "index into the deck's materials list, in its order"},
    Entry{"fixed", "1", "1 for a particle that does not move"},
    Entry{"x_rebuild", "m", "position at the last scheduled neighbour-list rebuild (decides the next, and the canonical summation order)"},
    Entry{"temperature", "K", "temperature (the surface cell's with the shell model)"},
    Entry{"heat_source", "W", "heat source of the particle (set particle_property heatSource)"},
    Entry{"shell_temperature", "K", "temperature of each shell, centre first"},
    Entry{"initial_radius", "m", "radius when the particle was created"},
    Entry{"shell_grid_radius", "m", "outer radius of the shell model's grid"},
    Entry{"drag_coefficient", "kg/s", "linear drag coefficient of the builtin liquid"},
    Entry{"spin_drag_coefficient", "kg m^2/s", "rotational drag coefficient of the builtin liquid"},
};

constexpr std::array kState{
    Entry{"time", "s", "simulated time"},
    Entry{"clock", "s", "time and time step of the clock's epoch (time = epoch time + (step - epoch step) dt)"},
    Entry{"next_log_time", "s", "when the next log line is due"},
    Entry{"next_restart_time", "s", "when the next periodic checkpoint is due"},
    Entry{"next_dump_time", "s", "when the next dump is due"},
    Entry{"log_schedule", "s", "anchor and interval of the log lines"},
    Entry{"restart_schedule", "s", "anchor and interval of the periodic checkpoints"},
    Entry{"dump_schedule", "s", "anchor and interval of the dumps"},
    Entry{"max_overlap_ratio", "1", "largest overlap / radius seen so far"},
    Entry{"skin", "m", "neighbour skin in use"},
    Entry{"radius_growth", "m", "radius growth since the last scheduled rebuild"},
    Entry{"cuts_x", "m", "subdomain boundaries along x"},
    Entry{"cuts_y", "m", "subdomain boundaries along y"},
    Entry{"cuts_z", "m", "subdomain boundaries along z"},
    Entry{"heat_in", "J", "heat received from walls, the fluid and sources"},
    Entry{"heat_reference", "J", "reference thermal energy of the energy books"},
    Entry{"molten_mass", "kg", "mass melted so far"},
    Entry{"removed_mass", "kg", "mass of remnants deleted below the minimum size"},
    Entry{"removed_energy", "J", "energy of the deleted remnants"},
    Entry{"liquid_energy", "J", "energy of the liquid made by melting"},
    Entry{"mass_reference", "kg", "reference mass of the mass books"},
};

constexpr std::array kInts{
    Entry{"step", "1", "steps done"},
    Entry{"command_index", "1", "deck command a resume continues with (0-based)"},
    Entry{"in_simulate", "1", "1 when written inside a simulate command"},
    Entry{"steps_left", "1", "steps left in that simulate command"},
    Entry{"max_id", "1", "largest particle id used so far"},
    Entry{"lost_particles", "1", "particles that left the domain"},
    Entry{"melted_particles", "1", "particles deleted below the minimum size"},
    Entry{"started", "1", "1 once a simulate command has run"},
    Entry{"clock_epoch_step", "1", "step of the clock's epoch"},
    Entry{"log_schedule_count", "1", "log lines written since the schedule's anchor"},
    Entry{"restart_schedule_count", "1", "periodic checkpoints since the schedule's anchor"},
    Entry{"dump_schedule_count", "1", "dumps since the schedule's anchor"},
};

constexpr std::array kContacts{
    Entry{"id_i", "1", "particle id of the contact's owner"},
    Entry{"id_j", "1", "partner: a particle id, -1-k for primitive wall k, -2^40 - k 2^32 - p for patch p of mesh k"},
    Entry{"history", "m", "tangential spring (x, y, z)"},
};

template <std::size_t N>
const Entry* find(const std::array<Entry, N>& table, std::string_view name) {
  for (const Entry& e : table)
    if (e.name == name) return &e;
  return nullptr;
}

}  // namespace

const char* errorBookNames() {
  return "has_reference, energy_reference (J), energy_scale (J), peak_kinetic_energy (J), momentum_reference_x, "
         "momentum_reference_y, momentum_reference_z (kg m/s), momentum_scale (kg m/s), reference_count, "
         "worst_mech_energy_drift, worst_momentum_drift, worst_energy_error, worst_mass_error, worst_dt_rayleigh_fraction, "
         "worst_dt_hertz_fraction, worst_dt_thermal_fraction";
}

DatasetDoc describeDataset(std::string_view group, std::string_view name) {
  const Entry* e = nullptr;
  if (group == "particles" || group.empty()) e = find(kFields, name);
  else if (group == "contacts") e = find(kContacts, name);
  else if (group == "state/int") e = find(kInts, name);
  else if (group == "state") {
    if (name == "error_books") return {"", std::string("live error measures, in order: ") + errorBookNames()};
    if (name.rfind("wall_load_", 0) == 0)
      return {"N, N m", "force (x, y, z) and torque (x, y, z) the particles exert on mesh " + std::string(name.substr(10)) +
                            " at this step, for the first log line of a resume"};
    e = find(kState, name);
  } else if (group == "fluid") {
    if (name == "grid")
      return {"", "cell grid: low corner x, y, z (m), cell size (m), cells along x, y, z, heat capacity per cell (J/K)"};
    if (name == "liquid_mass") return {"kg", "liquid held by each cell, x fastest"};
    if (name == "temperature") return {"K", "temperature of each cell, x fastest"};
    if (name == "solidified_mass") return {"kg", "liquid solidified from each cell so far, x fastest"};
  }
  if (e) return {std::string(e->units), std::string(e->description)};
  return {"", "meltdem " + std::string(group.empty() ? "dump" : group) + " entry '" + std::string(name) + "'"};
}

}  // namespace meltdem::io
