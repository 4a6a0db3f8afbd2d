#include "contact/contact_module.hpp"

#include "config/thermo_columns.hpp"
#include "contact/wall_loads.hpp"

namespace meltdem {
namespace {
const char* const kLoadPrefix = "wall_load_";  // + wall name: a checkpoint's /state entry
}

void ContactModule::configure(WallList walls, bool imageShifts, const double* clock) {
  forces_ = std::make_unique<ContactForces>(*materials_, std::move(walls), imageShifts, clock);
}

std::vector<std::string> ContactModule::columns() const {
  std::vector<std::string> out;
  if (!forces_) return out;
  for (const auto& w : forces_->walls())
    if (w->reportsLoad())
      for (const cmd::ThermoColumnInfo& c : cmd::kMeshLoadColumns) out.push_back("id_" + w->name() + "." + c.name);
  return out;
}

std::vector<double> ContactModule::wallLoad(std::size_t k, const ParticleStore& store, MPI_Comm comm) const {
  const WallList& walls = forces_->walls();
  if (const auto held = heldLoads_.find(walls[k]->name()); held != heldLoads_.end()) return held->second;
  const std::int64_t* id = store.id();
  const int wk = static_cast<int>(k);
  const auto particle = forces_->wallContactParticles(wk);
  const auto key = forces_->wallContactKeys(wk);
  const auto force = forces_->wallContactForces(wk);
  const auto torque = forces_->wallContactTorques(wk);
  std::vector<LoadRecord> mine;
  for (std::size_t h = 0; h < particle.size(); ++h) {
    if (force[h].squaredNorm() == 0 && torque[h].squaredNorm() == 0) continue;
    LoadRecord r;
    r.id = id[particle[h]];
    r.key = key[h];
    for (int d = 0; d < 3; ++d) r.force[d] = force[h][d], r.torque[d] = torque[h][d];
    mine.push_back(r);
  }
  std::vector<LoadRecord> all = gatherLoads(mine, comm);
  const WallLoad load = sumLoads(all);
  return {load.force[0], load.force[1], load.force[2], load.torque[0], load.torque[1], load.torque[2]};
}

void ContactModule::sample(const ParticleStore& store, MPI_Comm comm, ModuleSample& out) const {
  if (!forces_) return;
  const WallList& walls = forces_->walls();
  for (std::size_t k = 0; k < walls.size(); ++k) {
    if (!walls[k]->reportsLoad()) continue;
    const std::vector<double> load = wallLoad(k, store, comm);
    const std::string base = "id_" + walls[k]->name() + ".";
    for (int d = 0; d < 6; ++d) out.columns.emplace_back(base + cmd::kMeshLoadColumns[d].name, load[static_cast<std::size_t>(d)]);
  }
}

void ContactModule::save(const ParticleStore& store, MPI_Comm comm, SavedState& out) const {
  if (!forces_) return;
  const WallList& walls = forces_->walls();
  for (std::size_t k = 0; k < walls.size(); ++k)
    if (walls[k]->reportsLoad()) out.reals[std::string(kLoadPrefix) + walls[k]->name()] = wallLoad(k, store, comm);
}

void ContactModule::load(const SavedState& in, int, const SourceLoc&) {
  heldLoads_.clear();
  const std::string prefix(kLoadPrefix);
  for (const auto& [name, v] : in.reals)
    if (name.rfind(prefix, 0) == 0 && v.size() == 6) heldLoads_[name.substr(prefix.size())] = v;
}

}  // namespace meltdem
