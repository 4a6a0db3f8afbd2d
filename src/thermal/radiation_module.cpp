#include "thermal/radiation_module.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "core/format.hpp"

namespace meltdem::thermal {

std::vector<double> emissivities(const cmd::EnableHeatTransfer& cfg, const std::vector<cmd::MaterialProperties>& materials) {
  std::vector<double> eps;
  std::vector<Diagnostic> missing;
  for (const auto& m : materials) {
    const auto e = m.emissivity ? m.emissivity : cfg.emissivity;
    if (!e)
      missing.push_back({cfg.loc, "material '" + m.name + "' has no emissivity, which enable_radiation yes needs",
                         "add emissivity E (0 - 1) to material_properties " + m.name + " at " + m.loc.str() +
                             ", or a default 'emissivity E' to enable_heat_transfer"});
    eps.push_back(e.value_or(0));
  }
  if (!missing.empty()) throw InputError(missing);
  return eps;
}

namespace {
FieldId addScaleField(ParticleStore& store) {
  // Recomputed every step from the owners' neighbours and sent to the ghosts: no flags.
  return store.addField({"radiation_view_sum", FieldType::Double, 1, 0});
}
FieldId addReferenceField(ParticleStore& store) {
  // The position and radius the pair geometry is cached for: a per-particle state, so it
  // travels and is restarted with the particle.
  return store.addField({"radiation_reference", FieldType::Double, 4, kBorder | kMigrate | kCheckpoint});
}
FieldId addBookedField(ParticleStore& store) {
  // Each particle's radiation books not yet added to the exact sums: its own, so they travel
  // and are restarted with it.
  return store.addField({"radiation_booked", FieldType::Double, 3, kMigrate | kCheckpoint});
}
FieldId addHeldField(ParticleStore& store) {
  // The rates held over the radiation interval (in, lost, lost to the surroundings): they
  // belong to the particle until the next evaluation, so they travel and are restarted with it.
  return store.addField({"radiation_held_rate", FieldType::Double, 3, kMigrate | kCheckpoint});
}
}  // namespace

Module::ReachAdvice RadiationModule::listReachAdvice(double room, double rmax, double skin) const {
  ReachAdvice adv;
  adv.at = cfg_.loc;
  adv.what = "radiation's reach " + fmtG(network_.listReach(rmax)) + " m (its pairs to max_relative_radius " +
             fmtG(cfg_.maxRelativeRadius) + " mean radii)";
  const double fit = RadiationNetwork::relativeRadiusWithin(room - 2 * rmax - skin, rmax);
  if (fit >= 2) adv.remedy = "lower max_relative_radius to " + fmtG(std::floor(fit * 100) / 100) + " or less";
  return adv;
}

RadiationModule::RadiationModule(const cmd::EnableHeatTransfer& cfg, const std::vector<cmd::MaterialProperties>& materials,
                                 ParticleStore& store, HeatModule& heat, ContactModule&)
    : cfg_(cfg),
      network_({emissivities(cfg, materials), cfg.maxRelativeRadius,
                cfg.surroundingsTemperature.value_or(cfg.initialParticleTemperature), cfg.radiationRays,
                cfg.radiationFarTolerance, cfg.refractoryWalls},
               addScaleField(store), addReferenceField(store),
               store.addField({"radiation_far_shares", FieldType::Double, RadiationNetwork::kFarSlots, kMigrate | kCheckpoint}),
               store.addField({"radiation_far_reference", FieldType::Double, RadiationNetwork::kFarRefSlots,
                               kMigrate | kCheckpoint})) {
  const FieldId held = addHeldField(store);
  heat.setRadiation(&network_, held, addBookedField(store));
}

}  // namespace meltdem::thermal
