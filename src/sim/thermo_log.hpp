#pragma once
// The thermo log: one line every write_to_terminal_timestep of simulated time (and at the
// end of each simulate) to thermo.csv and the terminal, with the columns of status_style
// (config/thermo_columns.hpp; `all` names every column the run and its modules offer), numbers
// in the shortest text that reads back to the same double, units and meanings in the sidecar
// thermo.units (sim/thermo_units.hpp). When the columns change between simulate commands,
// thermo.csv is continued by thermo_STEP.csv. A resume
// into the same --out keeps the rows up to the checkpoint of the CSV written at its step and
// appends after a "# resumed from FILE at step S" line (thermo_history.hpp). Also the
// per-simulate run records of summary.json (steps, wall time, particle-steps per second).
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/timer.hpp"
#include "sim/run_guards.hpp"
#include "sim/scene.hpp"
#include "sim/summary.hpp"

namespace meltdem {

struct ThermoOptions {
  std::string outDir = ".";
  bool quiet = false, writeFiles = true, progressLine = false;
  std::string resumedFrom;  // meltdem resume: the checkpoint; thermo.csv of --out is continued
};

class ThermoLog {
 public:
  ThermoLog(Scene& scene, RunGuards& guards, ThermoOptions opts) : sc_(scene), guards_(guards), opts_(std::move(opts)) {}

  // Checks the requested columns against the table and the modules present (InputError at
  // status_style), expands `all`, opens a new CSV and its units when the columns changed.
  void openColumns();
  void beginRun(std::int64_t steps);
  // The steps of the deck's simulate commands together, for the progress percentage.
  void setDeckSteps(std::int64_t steps) { deckSteps_ = steps; }
  // A line when one is due, or always when `last` (the end of a simulate).
  void maybeWrite(bool last);
  // particleSteps: this rank's owned particles summed over the steps done.
  void endRun(std::int64_t steps, double wallSeconds, double particleSteps);

  const WallTimer& wall() const { return wall_; }
  std::vector<RunRecord> runs;
  Schedule schedule;  // rows at multiples of the log interval

 private:
  void write(bool force);
  std::vector<std::pair<std::string, double>> values(const RunGuards::LiveSample& s) const;

  Scene& sc_;
  RunGuards& guards_;
  std::int64_t deckSteps_ = 0;
  ThermoOptions opts_;
  WallTimer wall_;
  std::vector<std::string> columns_;     // this run's columns
  std::vector<std::string> csvColumns_;  // the header of the CSV being written
  std::unique_ptr<std::ofstream> csv_;
  std::int64_t lastLogStep_ = 0, runStartStep_ = 0, runEndStep_ = 0;
  double lastLogWall_ = 0, runStartWall_ = 0;
};

}  // namespace meltdem
