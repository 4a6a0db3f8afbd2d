#pragma once
// The contact module: every scene has one. It owns the material table and the contact
// loops (ContactForces) and runs them at the contactForces hook; the live tangential
// histories move to the history store before the neighbour list changes and back after it
// is built (walls pick their candidates then, within contact + skin + wallReach).
// configure() (re)creates the loops when the walls or the materials change
// between simulate commands; the histories survive it through the store.
// Every wall that reports its load (a mesh) gets the log columns id_NAME.force_x/y/z and
// id_NAME.torque_x/y/z: the force and torque the particles exert on it (torque about the
// origin, or about the rotation axis point of a rotating mesh), summed in a fixed order so
// the numbers are the same on any rank count (contact/wall_loads.hpp).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "contact/contact_forces.hpp"
#include "contact/material_table.hpp"
#include "pipeline/module.hpp"
#include "walls/wall.hpp"

namespace meltdem {

class ContactModule final : public Module {
 public:
  ContactModule() = default;
  std::string name() const override { return "contacts"; }

  bool hasMaterials() const { return materials_ != nullptr; }
  void setMaterials(MaterialTable table) { materials_ = std::make_unique<MaterialTable>(std::move(table)); }
  const MaterialTable& materials() const { return *materials_; }
  // New contact loops over these walls (call after the histories were saved); imageShifts:
  // the scene has a periodic boundary.
  // clock: the scene's time (places moving walls).
  void configure(WallList walls, bool imageShifts, const double* clock = nullptr);
  bool configured() const { return forces_ != nullptr; }
  const ContactForces& forces() const { return *forces_; }
  const ContactForces* forcesIfAny() const { return forces_.get(); }

  std::vector<std::string> columns() const override;
  void sample(const ParticleStore& store, MPI_Comm comm, ModuleSample& out) const override;

  void contactForces(StepContext& ctx) override {
    forces_->compute(ctx.store, ctx.list, ctx.dt);
    heldLoads_.clear();
  }
  void beforeListChange(const ParticleStore& s, const NeighborList& list, ContactHistoryStore& out) override {
    if (forces_) forces_->save(s, list, out);
  }
  void afterListBuilt(const ParticleStore& s, const NeighborList& list, const ContactHistoryStore& in, double skin) override {
    forces_->setInert(inert_);
    forces_->load(s, list, in, skin + wallReach_);
  }
  // Particles without contacts (per local particle, refreshed before each list build; the
  // same mask the list was built with). Null: none.
  void setInert(const std::vector<char>* mask) { inert_ = mask; }
  // Walls also report the particles up to this far (m) beyond contact + skin, with their
  // gap as a negative overlap: for what interacts with walls apart (radiation). Set before
  // the list is built (a module's prepareRun).
  void setWallReach(double reach) { wallReach_ = reach; }

  // The wall loads of the checkpoint's step: a resume takes no force evaluation before its
  // first log line, which then shows the loads the uninterrupted run showed there.
  void save(const ParticleStore& store, MPI_Comm comm, SavedState& out) const override;
  void load(const SavedState& in, int rank, const SourceLoc& loc) override;

 private:
  // Force then torque on wall k (collective), or what a checkpoint held until the next step.
  std::vector<double> wallLoad(std::size_t k, const ParticleStore& store, MPI_Comm comm) const;
  std::map<std::string, std::vector<double>> heldLoads_;  // by wall name
  double wallReach_ = 0;
  const std::vector<char>* inert_ = nullptr;
  std::unique_ptr<MaterialTable> materials_;
  std::unique_ptr<ContactForces> forces_;
};

}  // namespace meltdem
