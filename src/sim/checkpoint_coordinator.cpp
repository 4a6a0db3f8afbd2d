#include "sim/checkpoint_coordinator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/errors.hpp"
#include "core/format.hpp"
#include "core/interrupt.hpp"
#include "files/checkpoint.hpp"
#include "files/h5_util.hpp"
#include "files/mesh_xdmf.hpp"
#include "files/output_manifest.hpp"
#include "files/writable_folder.hpp"
#include "parallel/exchange_all.hpp"
#include "sim/schedule.hpp"
#include "sim/step_loop.hpp"
#include "walls/mesh_wall.hpp"

namespace meltdem {

std::string CheckpointCoordinator::outPath(const std::string& file) const {
  const std::filesystem::path p(file);
  return p.is_absolute() ? file : (std::filesystem::path(outDir_) / p).string();
}

void CheckpointCoordinator::writeRestart(const std::string& path) {
  const UncutSection whole;  // a signal's deadline waits: no torn NAME.tmp
  // Live histories go to the store (the list stays valid: the run goes on).
  if (sc_.listValid)
    for (auto& m : sc_.modules) m->beforeListChange(sc_.store, sc_.list, sc_.history);
  std::vector<io::ContactRecord> records;
  records.reserve(sc_.history.size());
  sc_.history.forEachSorted([&](std::int64_t id, const HistoryEntry& e) { records.push_back({id, e.partner, e.spring}); });
  io::CheckpointState st;
  const bool inSimulate = loop_->inSimulate && !pastDeckEnd;
  st.ints["step"] = {sc_.step};
  st.ints["command_index"] = {static_cast<std::int64_t>(commandIndex)};
  st.ints["in_simulate"] = {inSimulate ? 1 : 0};
  st.ints["steps_left"] = {inSimulate ? loop_->stepsLeftInCommand : 0};
  std::int64_t maxId = 0;
  MPI_Allreduce(&sc_.maxIdSeen, &maxId, 1, MPI_INT64_T, MPI_MAX, sc_.mpi);
  st.ints["max_id"] = {maxId};
  st.ints["lost_particles"] = {sc_.lostParticles};
  st.ints["melted_particles"] = {sc_.meltedAway};
  st.ints["started"] = {sc_.started ? 1 : 0};
  st.reals["time"] = {sc_.time};
  st.reals["clock"] = {sc_.clock.epochTime, sc_.clock.dt};
  st.ints["clock_epoch_step"] = {sc_.clock.epochStep};
  for (const auto& [name, sch] : {std::pair<const char*, const Schedule*>{"log", &thermo_.schedule}, {"restart", &restartSchedule},
                                  {"dump", &dumpSchedule}}) {
    st.reals[std::string("next_") + name + "_time"] = {sch->next()};
    st.reals[std::string(name) + "_schedule"] = {sch->anchor, sch->every};
    st.ints[std::string(name) + "_schedule_count"] = {sch->count};
  }
  // The overlap of the force evaluation just done is checked only at the next step.
  const ContactForces* cf = sc_.contact->forcesIfAny();
  double ov = cf ? cf->stats().maxOverlapRatio : 0, gov = 0;
  MPI_Allreduce(&ov, &gov, 1, MPI_DOUBLE, MPI_MAX, sc_.mpi);
  st.reals["max_overlap_ratio"] = {std::max(guards_.maxOverlapRatio, gov)};
  st.reals["error_books"] = guards_.errors.pack();
  st.reals["skin"] = {sc_.skinUsed};
  st.reals["radius_growth"] = {sc_.radiusGrowth};
  for (auto& m : sc_.modules) m->save(sc_.store, sc_.mpi, st);
  // Cut planes: a resume on the same rank count continues with the balanced decomposition.
  for (int a = 0; a < 3; ++a) st.reals["cuts_" + std::string(1, static_cast<char>('x' + a))] = sc_.comm->decomposition().cuts(a);
  // The deck's folder and the files it read, absolute: a resume from any folder finds the
  // same files (and notices one edited since), and so does a resume of this file's resume.
  st.deck = io::sourcesHeader(deck_.folder, deck_.files) + deck_.resolvedText;
  if (sc_.rank == 0) {
    sc_.outputs.add(path + ".tmp");
    sc_.outputs.add(path);
  }
  io::writeCheckpoint(sc_.mpi, path, sc_.store, records, st);
  sc_.log.info("step " + std::to_string(sc_.step) + ": checkpoint " + path + " (" + std::to_string(sc_.globalCount()) + " particles)");
}

void CheckpointCoordinator::writeNamedRestart(const std::string& path) {
  writeRestart(path);
  namedFiles_.insert(path);
}

void CheckpointCoordinator::loadRestart(const std::string& path, const SourceLoc& loc) {
  if (sc_.globalCount() > 0)
    throw InputError(loc, "read_restart after particles were created", "read_restart replaces insertion: remove the particle commands before it");
  io::CheckpointRead r = io::readCheckpoint(sc_.mpi, path, sc_.store);
  const io::CheckpointState& st = r.state;
  validateLoaded(path, loc, st);
  // The file's slab goes to the ranks owning each particle (no wrap: bits stay as written).
  // A particle past a fixed boundary stays: the uninterrupted run removes (and counts) it
  // at its next rebuild, and until then it still touches its neighbours.
  sc_.store.clearGhosts();
  sc_.comm->migrate(sc_.store, nullptr, false, {}, false);
  // Each record goes to the rank that now owns its particle (through a directory rank by
  // id), so no rank holds more than its share of the file's contacts. The history store is
  // keyed by (id, partner): the order records arrive in does not matter.
  const std::vector<io::ContactRecord> mine = routeToOwners(sc_.mpi, sc_.store.id(), sc_.store.nOwned(), std::move(r.contacts),
                                                            [](const io::ContactRecord& rec) { return rec.id; });
  sc_.history.clear();
  sc_.history.reserve(mine.size());
  for (const auto& c : mine) sc_.history.add(c.id, c.partner, c.spring);

  sc_.step = st.integer("step");
  sc_.time = st.real("time");
  sc_.maxIdSeen = st.integer("max_id");
  sc_.lostParticles = st.integer("lost_particles");
  sc_.meltedAway = st.integer("melted_particles");
  // Files written before the clock was stored continue from their time as a new epoch.
  if (const auto it = st.reals.find("clock"); it != st.reals.end() && it->second.size() == 2) {
    sc_.clock.epochTime = it->second[0];
    sc_.clock.dt = it->second[1];
    sc_.clock.epochStep = st.integer("clock_epoch_step");
  } else {
    sc_.clock = RunClock{sc_.time, sc_.step, 0};
  }
  for (const auto& [name, sch] : {std::pair<const char*, Schedule*>{"log", &thermo_.schedule}, {"restart", &restartSchedule},
                                  {"dump", &dumpSchedule}}) {
    const auto it = st.reals.find(std::string(name) + "_schedule");
    const auto ic = st.ints.find(std::string(name) + "_schedule_count");
    if (it != st.reals.end() && it->second.size() == 2 && ic != st.ints.end() && ic->second.size() == 1) {
      *sch = Schedule{it->second[0], it->second[1], ic->second[0]};
    } else {
      *sch = Schedule{};
      sch->start(st.real(std::string("next_") + name + "_time"), 0);
    }
  }
  guards_.maxOverlapRatio = st.real("max_overlap_ratio");
  if (const auto it = st.reals.find("error_books"); it != st.reals.end()) guards_.errors.unpack(it->second);
  sc_.skinUsed = st.real("skin", 0.0);
  sc_.radiusGrowth = st.real("radius_growth", 0.0);
  for (auto& m : sc_.modules) m->load(st, sc_.rank, loc);
  Decomposition& d = sc_.comm->decomposition();
  bool sameGrid = r.writtenOnRanks == sc_.nranks;
  for (int a = 0; a < 3 && sameGrid; ++a) {
    const auto it = st.reals.find("cuts_" + std::string(1, static_cast<char>('x' + a)));
    sameGrid = it != st.reals.end() && it->second.size() == d.cuts(a).size();
    if (sameGrid) d.setCuts(a, it->second);
  }
  // The checkpoint holds this state's forces, so the next step needs no new evaluation
  // (evaluating would advance the contact histories a second time).
  sc_.started = st.integer("started") != 0;
  sc_.forcesValid = true;
  sc_.listValid = false;
  sc_.log.info("restarted from " + path + " at step " + std::to_string(sc_.step) + ", time " + std::to_string(sc_.time) + " (" +
               std::to_string(r.totalParticles) + " particles, written on " + std::to_string(r.writtenOnRanks) + " rank(s))");
}

void CheckpointCoordinator::validateLoaded(const std::string& path, const SourceLoc& loc, const io::CheckpointState& st) const {
  // Each value read is checked as a deck value would be: a damaged or foreign file is an
  // input error naming the particle, not a crash or a silent wrong run.
  const SceneSettings& set = sc_.settings;
  const ParticleStore& s = sc_.store;
  const auto nMaterials = static_cast<std::int64_t>(set.materialNames.size());
  std::string why;
  // Between rebuilds a particle may be up to the skin past a boundary (wrapped or lost at
  // the next rebuild).
  const double margin = st.real("skin", 0.0);
  const double time = st.real("time", 0.0);
  if (!(time >= 0 && time < 1e300) || st.integer("step") < 0)
    why = "state/time " + fmtG(time) + " s or state/int/step " + std::to_string(st.integer("step")) + " is not a valid clock";
  for (int i = 0; i < s.nOwned() && why.empty(); ++i) {
    const std::string who = "particle " + std::to_string(s.id()[i]);
    const Vec3& x = s.x()[i];
    if (s.material()[i] < 0 || s.material()[i] >= nMaterials)
      why = who + " has material index " + std::to_string(s.material()[i]) + ", but the deck defines " +
            std::to_string(nMaterials) + " material(s)";
    else if (!x.allFinite() || !s.v()[i].allFinite() || !s.omega()[i].allFinite())
      why = who + " has a non-finite position, velocity or angular velocity";
    else if (!(s.radius()[i] > 0 && s.radius()[i] < 1e300) || !(s.mass()[i] > 0 && s.mass()[i] < 1e300))
      why = who + " has radius " + fmtG(s.radius()[i]) + " m and mass " + fmtG(s.mass()[i]) + " kg";
    else if (set.domain)
      for (int a = 0; a < 3 && why.empty(); ++a)
        if (x[a] < set.domain->low[a] - margin || x[a] > set.domain->high[a] + margin)
          why = who + " at " + fmtG(x[a]) + " m along " + std::string(1, static_cast<char>('x' + a)) +
                " lies outside the deck's simulation_domain [" + fmtG(set.domain->low[a]) + ", " + fmtG(set.domain->high[a]) + "]";
  }
  int bad = why.empty() ? 0 : 1, anyBad = 0;
  MPI_Allreduce(&bad, &anyBad, 1, MPI_INT, MPI_MAX, sc_.mpi);
  if (!anyBad) return;
  // The lowest failing rank's reason, on every rank.
  struct {
    int bad, rank;
  } mine{bad ? -sc_.rank : -sc_.nranks, sc_.rank}, first{};
  MPI_Allreduce(&mine, &first, 1, MPI_2INT, MPI_MAXLOC, sc_.mpi);
  int len = static_cast<int>(why.size());
  MPI_Bcast(&len, 1, MPI_INT, first.rank, sc_.mpi);
  why.resize(static_cast<std::size_t>(len));
  MPI_Bcast(why.data(), len, MPI_CHAR, first.rank, sc_.mpi);
  throw InputError(loc, "checkpoint " + path + ": " + why,
                   "the file is damaged or belongs to another deck: resume it with the deck it was written with");
}

void CheckpointCoordinator::checkOutputs() const {
  const SceneSettings& set = sc_.settings;
  if (!set.output || !set.output->writeParticles) return;
  const FieldRegistry& reg = sc_.store.registry();
  for (const auto& f : set.output->particleProperties) {
    if (reg.contains(f)) continue;
    std::string known;
    for (FieldId k = 0; k < reg.size(); ++k) known += (known.empty() ? "" : ", ") + reg.info(k).name;
    throw InputError(set.output->loc, "output_settings particle property '" + f + "' does not exist in this run",
                     "fields of this run: " + known);
  }
}

void CheckpointCoordinator::checkFolders() const {
  if (!probeFolders) return;
  const SceneSettings& set = sc_.settings;
  auto check = [&](const std::string& folder, const SourceLoc& loc, const std::string& what, const std::string& remedy) {
    std::string why = sc_.rank == 0 ? io::folderWriteProblem(folder) : std::string();
    io::h5::bcast(sc_.mpi, why);
    if (!why.empty()) throw InputError(loc, "cannot write " + what + " into the folder '" + folder + "': " + why, remedy);
  };
  // A new run removes the earlier run's files inside --out (its list); a folder outside
  // holds no list, so an earlier run's files there would mix with this run's.
  auto earlier = [&](const std::string& folder, const SourceLoc& loc, const std::string& prefix, const std::string& suffix,
                     const std::string& what) {
    if (!freshRun || !outsideChecked_.insert(folder).second) return;
    // A file in `folder` lies inside --out when the folder is --out or below it.
    const bool outside = sc_.rank == 0 && !io::isInside(outDir_, folder + "/x");
    std::string found = outside ? io::steppedFileIn(folder, prefix, suffix) : std::string();
    io::h5::bcast(sc_.mpi, found);
    if (!found.empty())
      throw InputError(loc, "the folder '" + folder + "', outside --out, already holds " + what + " of an earlier run (" + found +
                                "): a new run removes only what the last run wrote inside --out, and its files would mix with these",
                       "remove them (" + folder + "/" + prefix + "*" + suffix + "), or give a name relative to --out");
  };
  if (dumping()) {
    const std::string dir = outPath(set.output->folder);
    check(dir, set.output->loc, "particle dumps", "give output_settings a folder you can write to (relative names are inside --out)");
    earlier(dir, set.output->loc, "particles_", ".h5", "particle dumps");
  }
  if (set.restart) {
    const std::string dir = std::filesystem::path(outPath(set.restart->filePattern)).parent_path().string();
    check(dir.empty() ? "." : dir, set.restart->loc, "checkpoints",
          "give restart a file pattern in a folder you can write to (relative names are inside --out)");
    const std::string name = std::filesystem::path(set.restart->filePattern).filename().string();
    const auto at = name.find("%s");
    if (!dir.empty() && at != std::string::npos) earlier(dir, set.restart->loc, name.substr(0, at), name.substr(at + 2), "checkpoints");
  }
}

void CheckpointCoordinator::periodicOutputs() {
  const SceneSettings& set = sc_.settings;
  const double dt = sc_.dt, time = sc_.time;
  if (set.restart) restartSchedule.retime(set.restart->everyTime);
  if (set.restart && restartSchedule.due(time, dt)) {
    restartSchedule.advancePast(time, dt);
    std::string file = set.restart->filePattern;
    const auto at = file.find("%s");
    if (at != std::string::npos) file.replace(at, 2, std::to_string(sc_.step));
    const std::string path = outPath(file);
    writeRestart(path);
    restartFiles_.push_back(path);
    while (static_cast<int>(restartFiles_.size()) > set.restart->keep) {
      // A file a write_restart named is the user's, even when a periodic one had its name.
      if (sc_.rank == 0 && !namedFiles_.count(restartFiles_.front())) std::remove(restartFiles_.front().c_str());
      restartFiles_.erase(restartFiles_.begin());
    }
  }
  dumpIfDue();
}

bool CheckpointCoordinator::dumping() const { return sc_.settings.output && sc_.settings.output->writeParticles; }

void CheckpointCoordinator::startOfRun() {
  // An interval changed since the last simulate (the log's, which a dump without its own
  // follows) counts from this one's start, where that one's final dump was written, as the
  // log's does; retiming at the next dump would wait for the old interval.
  if (dumping() && dumpSchedule.count > 0 && dumpInterval() != dumpSchedule.every) dumpSchedule.start(sc_.time, dumpInterval());
  dumpIfDue();
}

double CheckpointCoordinator::dumpInterval() const {
  const SceneSettings& set = sc_.settings;
  return set.output->everyTime.value_or(set.logInterval > 0 ? set.logInterval : 1e300);
}

void CheckpointCoordinator::dumpIfDue() {
  if (!dumping()) return;
  dumpSchedule.retime(dumpInterval());
  if (!dumpSchedule.due(sc_.time, sc_.dt)) return;
  dumpSchedule.advancePast(sc_.time, sc_.dt);
  if (lastDumpStep_ != sc_.step) dumpNow();
}

void CheckpointCoordinator::endOfRun() {
  if (dumping() && lastDumpStep_ != sc_.step) dumpNow();
}

void CheckpointCoordinator::dumpNow() {
  const UncutSection whole;
  checkOutputs();
  // writeDump creates the folder, and a failure there ends every rank with its name.
  const std::string dir = outPath(sc_.settings.output->folder);
  if (resumedAtStep_ >= 0) readEarlierDumps(dir);
  // A dump at a step the history already has (the checkpoint's own) takes its place.
  while (!dumps_.empty() && dumps_.back().step >= sc_.step) dumps_.pop_back();
  if (sc_.rank == 0)
    for (const std::string& f : {"particles_" + std::to_string(sc_.step) + ".h5", std::string("particles.xdmf.tmp"), std::string("particles.xdmf")})
      sc_.outputs.add(dir + "/" + f);
  for (auto& frames : meshFrames_)
    while (!frames.empty() && frames.back().step >= sc_.step) frames.pop_back();
  dumps_.push_back(io::writeDump(sc_.mpi, dir, sc_.step, sc_.time, sc_.store, sc_.settings.output->particleProperties, dumps_));
  dumpMeshes(dir, sc_.time);
  lastDumpStep_ = sc_.step;
}

void CheckpointCoordinator::readEarlierDumps(const std::string& dir) {
  // Rank 0 writes the indexes; the others keep no history. The dumps past the checkpoint's
  // step were written after it and are left out (the resumed run writes its own).
  if (sc_.rank == 0) {
    dumps_ = io::readDumpHistory(dir, resumedAtStep_, sc_.settings.output->particleProperties);
    // A mesh's motion is a function of time alone: its earlier frames are those of the
    // earlier dumps' times.
    const WallList& walls = sc_.settings.walls;
    meshFrames_.assign(walls.size(), {});
    for (std::size_t k = 0; k < walls.size(); ++k)
      if (const auto* mesh = dynamic_cast<const MeshWall*>(walls[k].get()))
        for (const io::DumpRecord& r : dumps_) meshFrames_[k].push_back(meshFrame(*mesh, r.time, r.step));
  }
  resumedAtStep_ = -1;
}

io::MeshFrame CheckpointCoordinator::meshFrame(const MeshWall& mesh, double time, std::int64_t step) {
  const MeshPose pose = mesh.pose(time);
  io::MeshFrame f;
  f.time = time;
  f.step = step;
  for (const Vec3& v : mesh.mesh().vertices) f.vertices.push_back(pose.toWorld(v));
  return f;
}

void CheckpointCoordinator::dumpMeshes(const std::string& dir, double time) {
  // Rank 0 holds every mesh (all ranks do); its write error reaches every rank.
  const WallList& walls = sc_.settings.walls;
  std::string err;
  if (sc_.rank == 0) {
    meshFrames_.resize(walls.size());
    for (std::size_t k = 0; k < walls.size() && err.empty(); ++k) {
      const auto* mesh = dynamic_cast<const MeshWall*>(walls[k].get());
      if (!mesh) continue;
      meshFrames_[k].push_back(meshFrame(*mesh, time, sc_.step));
      sc_.outputs.add(dir + "/mesh_" + mesh->name() + ".xdmf.tmp");
      sc_.outputs.add(dir + "/mesh_" + mesh->name() + ".xdmf");
      err = io::writeTextAtomically(dir + "/mesh_" + mesh->name() + ".xdmf",
                                    io::meshXdmf(mesh->name(), mesh->mesh().triangles, meshFrames_[k]));
    }
  }
  int bad = err.empty() ? 0 : 1;
  MPI_Bcast(&bad, 1, MPI_INT, 0, sc_.mpi);
  if (bad) throw RuntimeFailure("cannot write the mesh index: " + (sc_.rank == 0 ? err : std::string("see rank 0")));
}

}  // namespace meltdem
