#pragma once
// Checkpoint coordinator: write_restart, restart every_time, read_restart and meltdem resume,
// and the particle dumps of output_settings. A checkpoint holds every kCheckpoint field, the
// live contact histories, the run's own state (step, time, where in the deck it was, the
// output schedules, the error measures) and each module's save(), so a resumed run
// continues bit for bit on any rank count.
#include <set>
#include <string>
#include <vector>

#include "deck/deck.hpp"
#include "files/checkpoint.hpp"
#include "files/dump.hpp"
#include "files/mesh_xdmf.hpp"
#include "sim/run_guards.hpp"
#include "sim/scene.hpp"
#include "sim/thermo_log.hpp"

namespace meltdem {

class StepLoop;
class MeshWall;

// Where the deck's execution stands (a resume replays the deck up to it).
struct DeckPosition {
  std::size_t commandIndex = 0;
  bool inSimulate = false;
  std::int64_t stepsLeft = 0;
};

class CheckpointCoordinator {
 public:
  CheckpointCoordinator(Scene& scene, RunGuards& guards, ThermoLog& thermo, const io::Deck& deck, std::string outDir)
      : sc_(scene), guards_(guards), thermo_(thermo), deck_(deck), outDir_(std::move(outDir)) {}
  void attach(StepLoop& loop) { loop_ = &loop; }

  void writeRestart(const std::string& path);
  // write_restart: the file is the deck's, never deleted by the periodic checkpoints' keep.
  void writeNamedRestart(const std::string& path);
  // Replaces the (empty) particle set by the checkpoint's (collective; InputError at loc).
  void loadRestart(const std::string& path, const SourceLoc& loc);
  // meltdem resume, once the checkpoint is loaded: the first dump lists the dumps the
  // interrupted run wrote up to the checkpoint's step in its indexes, as the straight run's do.
  void continueDumpsOfCheckpoint() { resumedAtStep_ = sc_.step; }
  // Checkpoints and dumps that are due after the step just done.
  void periodicOutputs();
  // A simulate's first and last states are dumped too (the first when due, the last always),
  // so ParaView shows where a run starts and where each simulate ends.
  void startOfRun();
  void endOfRun();
  // The dumps' particle properties exist in this run (InputError at output_settings).
  void checkOutputs() const;
  // Before step 1 (collective): the dump folder and the periodic checkpoints' folder exist
  // (created when missing) and take files; else an InputError at output_settings / restart.
  void checkFolders() const;
  bool probeFolders = true;  // false for meltdem check, which writes nothing and has no --out
  bool freshRun = true;      // false for meltdem resume, which continues the files it finds
  std::string outPath(const std::string& file) const;

  std::size_t commandIndex = 0;  // deck command being executed
  bool pastDeckEnd = false;      // the steps of a resume's --steps / --until-time after the deck
  Schedule restartSchedule, dumpSchedule;

 private:
  Scene& sc_;
  RunGuards& guards_;
  ThermoLog& thermo_;
  const io::Deck& deck_;
  std::string outDir_;
  StepLoop* loop_ = nullptr;
  std::vector<std::string> restartFiles_;
  std::set<std::string> namedFiles_;  // written by write_restart
  std::vector<io::DumpRecord> dumps_;
  std::int64_t lastDumpStep_ = -1;
  mutable std::set<std::string> outsideChecked_;  // folders outside --out checked for an earlier run's files
  std::int64_t resumedAtStep_ = -1;  // >= 0 until the first dump of a resume read the earlier ones
  bool dumping() const;
  double dumpInterval() const;  // output_settings every_time, else the log's interval
  void dumpIfDue();
  // Every value of a checkpoint just read, against the deck (collective; InputError at loc).
  void validateLoaded(const std::string& path, const SourceLoc& loc, const io::CheckpointState& st) const;
  void dumpNow();
  std::vector<std::vector<io::MeshFrame>> meshFrames_;  // per wall (empty: not a mesh), rank 0
  void dumpMeshes(const std::string& dir, double time);
  void readEarlierDumps(const std::string& dir);
  static io::MeshFrame meshFrame(const MeshWall& mesh, double time, std::int64_t step);
};

}  // namespace meltdem
