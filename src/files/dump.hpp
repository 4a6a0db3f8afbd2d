#pragma once
// Particle dumps for ParaView: one HDF5 file per output step (written collectively, like a
// checkpoint but without the .tmp dance) holding /x (N x 3), /id (N) and the requested
// per-particle fields (N or N x width, float64 or int64) at the file's root, with root
// attributes time, step and particles; plus an XDMF index DIR/particles.xdmf (a temporal
// collection of Polyvertex grids) rewritten after every dump, via a temporary name and a
// rename, so it always lists every dump so far.
#include <mpi.h>

#include <string>
#include <vector>

#include "particles/particle_store.hpp"

namespace meltdem::io {

struct DumpRecord {
  std::string file;  // relative to the dump folder
  double time = 0;
  std::int64_t step = 0;
  std::int64_t particles = 0;
  std::vector<std::pair<std::string, int>> fields;  // name, width: "id" then the requested
  std::vector<std::string> intFields;                // those of `fields` stored as int64
};

// Collective. Writes DIR/particles_<step>.h5 (DIR is created if missing) with "x", "id" and
// `fields` (names of registered fields; an unknown name throws std::invalid_argument on every
// rank) and returns its record. Then rank 0 rewrites DIR/particles.xdmf listing `history` +
// this record; `history` is not modified (the caller appends the returned record). Throws
// RuntimeFailure on every rank when a file cannot be written.
DumpRecord writeDump(MPI_Comm comm, const std::string& dir, std::int64_t step, double time,
                     const ParticleStore& store, const std::vector<std::string>& fields,
                     const std::vector<DumpRecord>& history);

// Rank 0 only (plain reads, no MPI). The records of the dumps DIR/particles_STEP.h5 with
// STEP <= upToStep, in step order, as writeDump returned them: what a resumed run's index
// lists before its own dumps. A file that cannot be read as a dump is left out (ParaView
// could not read it either). The fields keep the order of `fields` (the requested ones),
// the others follow by name.
std::vector<DumpRecord> readDumpHistory(const std::string& dir, std::int64_t upToStep, const std::vector<std::string>& fields);

}  // namespace meltdem::io
