#pragma once
// The radiation module (enable_heat_transfer ... enable_radiation yes): owns the radiation
// network (radiation_network.hpp) that the heat module adds to every heat (sub-)step, and
// makes the neighbour list reach the radiation cutoff ((R - 2) r_max beyond contact, and the
// references' lag) in its far pairs. Walls are seen through the far field's rays, at any
// distance. The heat books carry its `radiated` column; the heat module holds its rates over
// the radiation interval in a particle field registered here.
#include <vector>

#include "config/heat.hpp"
#include "config/materials.hpp"
#include "pipeline/module.hpp"
#include "thermal/heat_module.hpp"
#include "thermal/radiation_network.hpp"

namespace meltdem::thermal {

// The per-material emissivities: the material's own, else enable_heat_transfer's. Throws
// InputError (at the enable_heat_transfer line) naming each material that has neither.
std::vector<double> emissivities(const cmd::EnableHeatTransfer& cfg, const std::vector<cmd::MaterialProperties>& materials);

class RadiationModule final : public Module {
 public:
  RadiationModule(const cmd::EnableHeatTransfer& cfg, const std::vector<cmd::MaterialProperties>& materials,
                  ParticleStore& store, HeatModule& heat, ContactModule& contacts);
  std::string name() const override { return "radiation '" + cfg_.id + "'"; }
  double listReach(double rmax) const override { return network_.listReach(rmax); }
  ReachAdvice listReachAdvice(double room, double rmax, double skin) const override;
  void afterListBuilt(const ParticleStore&, const NeighborList&, const ContactHistoryStore&, double) override {
    network_.listChanged();
  }

 private:
  cmd::EnableHeatTransfer cfg_;
  RadiationNetwork network_;
};

}  // namespace meltdem::thermal
