#include "thermal/radiation_module.hpp"

#include <algorithm>

#include "core/errors.hpp"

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
  return store.addField({"radiation_view_scale", FieldType::Double, 1, 0});
}
FieldId addReferenceField(ParticleStore& store) {
  // The position and radius the pair geometry is cached for: a per-particle state, so it
  // travels and is restarted with the particle.
  return store.addField({"radiation_reference", FieldType::Double, 4, kBorder | kMigrate | kCheckpoint});
}
FieldId addHeldField(ParticleStore& store) {
  // The rates held over the radiation interval: they belong to the particle until the next
  // evaluation, so they travel and are restarted with it.
  return store.addField({"radiation_held_rate", FieldType::Double, 2, kMigrate | kCheckpoint});
}
}  // namespace

RadiationModule::RadiationModule(const cmd::EnableHeatTransfer& cfg, const std::vector<cmd::MaterialProperties>& materials,
                                 ParticleStore& store, HeatModule& heat, ContactModule& contacts)
    : cfg_(cfg),
      contacts_(contacts),
      network_({emissivities(cfg, materials), cfg.maxRelativeRadius,
                cfg.surroundingsTemperature.value_or(cfg.initialParticleTemperature)},
               addScaleField(store), addReferenceField(store)) {
  heat.setRadiation(&network_, addHeldField(store));
}

void RadiationModule::prepareRun(StepContext& ctx) {
  // A wall radiates to the particles within the cutoff gap (R/2 - 1) r of it: its
  // candidates must reach that far beyond contact (the skin covers their travel).
  const auto& walls = contacts_.forces().walls();
  const auto& eps = network_.settings().emissivity;
  if (std::none_of(walls.begin(), walls.end(), [&](const auto& w) {
        return w->temperature() && eps[static_cast<std::size_t>(w->material())] > 0;
      })) {
    contacts_.setWallReach(0);
    return;
  }
  double rmax = 0, g = 0;
  for (int i = 0; i < ctx.store.nOwned(); ++i) rmax = std::max(rmax, ctx.store.radius()[i]);
  MPI_Allreduce(&rmax, &g, 1, MPI_DOUBLE, MPI_MAX, ctx.comm.mpi());
  contacts_.setWallReach((0.5 * cfg_.maxRelativeRadius - 1) * g);
}

}  // namespace meltdem::thermal
