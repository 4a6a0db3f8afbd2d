#pragma once
// A resumed run's thermo CSVs: the file the interrupted run was writing at the checkpoint
// keeps its rows up to the checkpoint and loses those written after it, so the file the
// resumed run appends to is one history; the files of earlier column sets stay as they are.
// A failed rewrite leaves the file as it was. Plain file I/O on the calling process (rank 0
// of the log).
#include <cstdint>
#include <string>

namespace meltdem {

struct ThermoFile {
  std::string name;       // thermo.csv, or thermo_STEP.csv of a column change at STEP
  std::int64_t from = 0;  // the step its rows start at
  bool exists = false;
};

// The CSV of `outDir` whose rows were being written at `step`: thermo_S.csv with the
// largest S <= step, else thermo.csv (exists false when there is none).
ThermoFile thermoFileAt(const std::string& outDir, std::int64_t step);

struct ThermoHistory {
  bool kept = false;  // the file existed with this header and now ends at the checkpoint
  std::string error;  // why the file could not be read or rewritten ("" when it could)
};

// Rewrites `path` to its header line, which must be `header`, the rows and comment lines
// before the first row whose `step` column exceeds lastStep, or that is cut short (a full
// disk ends a file mid-row), and then `marker` (a comment line). The new text is written
// aside and renamed over `path` once complete, so on any error (error set) `path` is
// untouched. rewritten: the resumed run writes a row at lastStep itself (its log schedule
// is due there), so the last kept row at lastStep was written after the checkpoint and goes
// too. A missing file, or one with another header, is left alone with kept = false.
ThermoHistory keepThermoRowsUpTo(const std::string& path, const std::string& header, std::int64_t lastStep, bool rewritten,
                                 const std::string& marker);

}  // namespace meltdem
