#include "sim/thermo_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "config/thermo_columns.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "parallel/fail_everywhere.hpp"
#include "sim/schedule.hpp"
#include "sim/thermo_history.hpp"
#include "sim/thermo_units.hpp"

namespace meltdem {

void ThermoLog::openColumns() {
  const SceneSettings& set = sc_.settings;
  std::vector<std::string> offered;
  for (auto& m : sc_.modules)
    for (auto& c : m->columns()) offered.push_back(c);
  auto isOffered = [&](const std::string& col) { return std::find(offered.begin(), offered.end(), col) != offered.end(); };
  const std::string heatId = sc_.heat ? "id_" + sc_.heatId() + "." : "";
  std::vector<std::string> columns;
  auto addOnce = [&](const std::string& col) {
    if (std::find(columns.begin(), columns.end(), col) == columns.end()) columns.push_back(col);
  };
  for (const auto& col : set.statusColumns) {
    if (col == cmd::kAllColumns) {
      for (const cmd::ThermoColumnInfo& c : cmd::kRunColumns)
        if (c.needs == cmd::ColumnNeeds::Run || (c.needs == cmd::ColumnNeeds::Heat && sc_.heat) || isOffered(c.name))
          addOnce(c.name);
      for (const auto& c : offered) addOnce(c);
      continue;
    }
    columns.push_back(col);
    if (col == "dt_thermal_fraction" && !sc_.heat)
      throw InputError(set.statusLoc, "status_style column 'dt_thermal_fraction' needs enable_heat_transfer",
                       "remove the column, or add enable_heat_transfer before simulate");
    if (col == "liquid_level" && !isOffered(col))
      throw InputError(set.statusLoc, "status_style column 'liquid_level' needs a free surface",
                       "remove the column, or give enable_cfd_coupling ... liquid_level H");
    if (col.rfind("id_", 0) != 0) continue;
    if (isOffered(col)) continue;
    const auto dot = col.find('.');
    const std::string id = col.substr(3, dot == std::string::npos ? std::string::npos : dot - 3);
    if (!sc_.heat || "id_" + id + "." != heatId)
      throw InputError(set.statusLoc, "status_style column '" + col + "' names no enable_heat_transfer id",
                       sc_.heat ? "the heat transfer id is '" + sc_.heatId() + "'" : "add enable_heat_transfer ... id " + id);
    throw InputError(set.statusLoc, "status_style column '" + col + "' needs enable_particle_melting",
                     "add enable_particle_melting minimum_volume V after enable_heat_transfer");
  }
  columns_ = columns;
  // Each set of columns gets its own CSV with its own header: thermo.csv first, then
  // thermo_STEP.csv.
  std::string failure;
  if (opts_.writeFiles && sc_.rank == 0 && columns_ != csvColumns_) {
    std::string header;
    for (const auto& col : columns_) header += (header.empty() ? "" : ",") + col;
    std::string name = csvColumns_.empty() ? "thermo.csv" : "thermo_" + std::to_string(sc_.step) + ".csv";
    // The first CSV of a resume continues the one the interrupted run was writing at the
    // checkpoint, cut back to it. Had that file other columns (the checkpoint was taken
    // before a change at its step), the change opens its own file, as it did in that run.
    ThermoHistory history;
    if (csvColumns_.empty() && !opts_.resumedFrom.empty()) {
      const ThermoFile at = thermoFileAt(opts_.outDir, sc_.step);
      name = at.name;
      const std::string marker = "# resumed from " + opts_.resumedFrom + " at step " + std::to_string(sc_.step);
      sc_.outputs.add((std::filesystem::path(opts_.outDir) / (name + ".resume_tmp")).string());
      if (at.exists)
        history = keepThermoRowsUpTo((std::filesystem::path(opts_.outDir) / name).string(), header, sc_.step,
                                     schedule.due(sc_.time, sc_.dt), marker);
      if (at.exists && !history.kept && at.from < sc_.step) name = "thermo_" + std::to_string(sc_.step) + ".csv";
    }
    const std::string path = (std::filesystem::path(opts_.outDir) / name).string();
    if (!history.error.empty()) {
      failure = history.error + ": check the output folder (--out)";
    } else {
      sc_.outputs.add(path);
      csv_ = std::make_unique<std::ofstream>(path, history.kept ? std::ios::app : std::ios::trunc);
      if (!history.kept) *csv_ << header << "\n";
      csv_->flush();
      if (!*csv_) failure = "cannot write " + path + ": check the output folder (--out)";
      const std::string unitsPath = (std::filesystem::path(opts_.outDir) / unitsFileOf(name)).string();
      std::vector<ColumnDoc> docs;
      for (const auto& col : columns_) docs.push_back(describeColumn(col));
      sc_.outputs.add(unitsPath);
      std::ofstream units(unitsPath, std::ios::trunc);
      units << thermoUnitsText(docs);
      units.flush();
      if (!units && failure.empty()) failure = "cannot write " + unitsPath + ": check the output folder (--out)";
      if (history.kept) sc_.log.info(name + " continues from the checkpoint's step " + std::to_string(sc_.step));
      else if (name != "thermo.csv") sc_.log.info("the log columns changed: " + name + " continues the log from step " + std::to_string(sc_.step));
    }
    csvColumns_ = columns_;
  }
  failEverywhere(sc_.mpi, !failure.empty(), failure);
}

void ThermoLog::beginRun(std::int64_t steps) {
  runStartStep_ = sc_.step;
  runEndStep_ = sc_.step + steps;
  runStartWall_ = wall_.seconds();
  lastLogWall_ = runStartWall_;
  lastLogStep_ = sc_.step;
  // An interval changed since the last simulate counts from this one's start, where that
  // one's final line was written (retiming at the next line would wait for the old interval).
  if (schedule.count > 0 && sc_.settings.logInterval != schedule.every) {
    schedule.start(sc_.time, sc_.settings.logInterval);
    schedule.advancePast(sc_.time, sc_.dt);
  }
  if (schedule.due(sc_.time, sc_.dt)) write(true);
}

void ThermoLog::maybeWrite(bool last) {
  if (schedule.due(sc_.time, sc_.dt) || last) write(last);
}

std::vector<std::pair<std::string, double>> ThermoLog::values(const RunGuards::LiveSample& ls) const {
  const double wall = wall_.seconds();
  const double sps = wall > lastLogWall_ ? static_cast<double>(sc_.step - lastLogStep_) / (wall - lastLogWall_) : 0;
  std::vector<std::pair<std::string, double>> out;
  for (const auto& col : columns_) {
    double val = 0;
    if (col == "time") val = sc_.time;
    else if (col == "step") val = static_cast<double>(sc_.step);
    else if (col == "particles") val = ls.particles;
    else if (col == "ke") val = ls.mech.kinetic + ls.mech.rotational;
    else if (col == "max_overlap_ratio") val = ls.maxOverlapRatio;
    else if (col == "mech_energy") val = ls.mech.mechanical();
    else if (col == "mech_energy_drift") val = ls.drift.mechEnergy;
    else if (col == "momentum_drift") val = ls.drift.momentum;
    else if (col == "dt_rayleigh_fraction") val = ls.dtRayleigh;
    else if (col == "dt_hertz_fraction") val = ls.dtHertz;
    else if (col == "wall_s") val = wall;
    else if (col == "steps_per_s") val = sps;
    else
      for (const ModuleSample& ms : ls.modules)
        for (const auto& [name, v] : ms.columns)
          if (name == col) val = v;
    out.emplace_back(col, val);
  }
  return out;
}

void ThermoLog::write(bool force) {
  if (!force && !schedule.due(sc_.time, sc_.dt)) return;
  const RunGuards::LiveSample live = guards_.liveSample();
  const auto vals = values(live);
  schedule.retime(sc_.settings.logInterval);
  schedule.advancePast(sc_.time, sc_.dt);
  bool writeFailed = false;
  if (sc_.rank == 0) {
    if (csv_) {
      std::string line;
      for (const auto& [name, v] : vals) {
        std::string field;  // NaN: an empty field, which reads as NaN in pandas and numpy
        if (name == "step" || name == "particles") field = std::to_string(static_cast<long long>(v));
        else if (!std::isnan(v)) field = fmtShortest(v);
        line += (line.empty() ? "" : ",") + field;
      }
      *csv_ << line << "\n";
      csv_->flush();
      if (!*csv_) writeFailed = true;
    }
    {
      // Progress over the whole deck (all its simulate commands), the ETA from the
      // current rate, and the rate itself since the last line.
      const double wallNow = wall_.seconds();
      const std::int64_t deckSteps = std::max<std::int64_t>(deckSteps_, runEndStep_);
      const double done = deckSteps > 0 ? std::min(1.0, static_cast<double>(sc_.step) / static_cast<double>(deckSteps)) : 1;
      const double rate = wallNow > lastLogWall_ ? static_cast<double>(sc_.step - lastLogStep_) / (wallNow - lastLogWall_) : 0;
      const double eta = rate > 0 ? static_cast<double>(deckSteps - std::min(deckSteps, sc_.step)) / rate : 0;
      const double particles = static_cast<double>(live.particles);
      std::string line;
      for (const auto& [name, v] : vals) line += name + " " + fmtG(v, 6) + "  ";
      char head[64];
      std::snprintf(head, sizeof head, "[%5.1f%%] ", 100 * done);
      const std::string tail = fmtG(rate, 3) + " steps/s  " + fmtG(rate * particles, 3) + " particle-steps/s  ETA " + fmtG(eta, 3) + " s";
      Transcript::line(head + line + tail);
      if (!opts_.quiet) {
        if (opts_.progressLine) std::printf("\r%s%s%s   ", head, line.c_str(), tail.c_str());
        else std::printf("%s%s%s\n", head, line.c_str(), tail.c_str());
        std::fflush(stdout);
      }
    }
  }
  // A full disk or a vanished folder ends the run on every rank, naming the file.
  failEverywhere(sc_.mpi, writeFailed,
                 "cannot write " + (std::filesystem::path(opts_.outDir) / "thermo.csv").string() +
                     ": the disk is full or the folder is gone; the last checkpoint written is intact");
  lastLogStep_ = sc_.step;
  lastLogWall_ = wall_.seconds();
}

void ThermoLog::endRun(std::int64_t steps, double wallSeconds, double particleSteps) {
  RunRecord rec;
  rec.steps = steps;
  rec.wallSeconds = wallSeconds;
  // Touching pairs seen from owned particles, both ends counted (LIGGGHTS's contact/atom).
  const ContactForces* cf = sc_.contact->forcesIfAny();
  double local[3] = {static_cast<double>(sc_.store.nOwned()), cf ? static_cast<double>(cf->stats().contacts) : 0.0, particleSteps},
         all[3];
  MPI_Allreduce(local, all, 3, MPI_DOUBLE, MPI_SUM, sc_.mpi);
  const double np = all[0];
  // The particle-steps actually done: a run that melts or drains its particles counts
  // each step with the particles it had.
  rec.particleStepsPerSecond = rec.wallSeconds > 0 ? all[2] / rec.wallSeconds : 0;
  rec.contactsPerParticle = np > 0 ? all[1] / np : 0;
  runs.push_back(rec);
  if (sc_.log.rank0() && !opts_.quiet && opts_.progressLine) std::printf("\n");
}

}  // namespace meltdem
