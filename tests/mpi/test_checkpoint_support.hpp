#pragma once
// Shared by the checkpoint and dump tests: per-test temp folders, a store whose every
// checkpoint value is a function of (particle id, field name, component) so any rank can
// check any particle it holds, and deterministic contacts and state.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "files/checkpoint.hpp"
#include "support/mpi_gather.hpp"
#include "support/temp_dir.hpp"

namespace meltdem::iotest {

inline int worldRank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
inline int worldSize() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

using testsupport::TempDir;  // tests/support/temp_dir.hpp

inline std::uint64_t mix(std::uint64_t z) {  // splitmix64 finaliser
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
inline std::uint64_t nameHash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}
// The 8 bytes of component c of field `name` for particle `id`: raw random bits, so NaN
// payloads, subnormals and signed zeros all go through the file too.
inline std::uint64_t valueBits(std::int64_t id, const std::string& name, int c) {
  if (name == "id") return static_cast<std::uint64_t>(id);
  return mix(nameHash(name) ^ mix(static_cast<std::uint64_t>(id) * 64 + static_cast<std::uint64_t>(c)));
}

// The extra module fields the tests register beside the core ones.
inline void registerExtras(ParticleStore& s) {
  s.addField({"shell_temperature", FieldType::Double, 10, kCheckpoint | kMigrate});
  s.addField({"wall_hits", FieldType::Int64, 2, kCheckpoint | kMigrate});
  s.addField({"scratch", FieldType::Double, 1, kForward});  // not checkpointed
}

// Particles per rank: uneven, and the last rank empty when there is more than one.
inline int countFor(int rank, int size) {
  if (size == 1) return 317;
  return rank == size - 1 ? 0 : 60 + 97 * rank;
}
inline std::int64_t idOf(std::int64_t globalIndex) { return (globalIndex * 7919) % 100003 + 5; }

inline void fillParticles(ParticleStore& s, std::int64_t firstGlobal, int n) {
  const auto fields = s.registry().withFlag(kCheckpoint);
  for (int k = 0; k < n; ++k) {
    const int i = s.appendOwned();
    const std::int64_t id = idOf(firstGlobal + k);
    for (FieldId f : fields) {
      const FieldInfo& fi = s.registry().info(f);
      for (int c = 0; c < fi.width; ++c) {
        const std::uint64_t b = valueBits(id, fi.name, c);
        std::memcpy(s.bytes(f) + (static_cast<std::size_t>(i) * fi.width + c) * 8, &b, 8);
      }
    }
  }
}

// This rank's part of the standard test set on `comm` (world ranks' counts).
inline void fillRankShare(ParticleStore& s, int rank, int size) {
  std::int64_t first = 0;
  for (int r = 0; r < rank; ++r) first += countFor(r, size);
  fillParticles(s, first, countFor(rank, size));
}
inline std::int64_t totalFor(int size) {
  std::int64_t n = 0;
  for (int r = 0; r < size; ++r) n += countFor(r, size);
  return n;
}

// Number of (particle, field, component) values that differ from valueBits.
inline int mismatches(ParticleStore& s) {
  int bad = 0;
  const auto fields = s.registry().withFlag(kCheckpoint);
  for (int i = 0; i < s.nOwned(); ++i) {
    const std::int64_t id = s.id()[i];
    for (FieldId f : fields) {
      const FieldInfo& fi = s.registry().info(f);
      for (int c = 0; c < fi.width; ++c) {
        std::uint64_t b = 0;
        std::memcpy(&b, s.bytes(f) + (static_cast<std::size_t>(i) * fi.width + c) * 8, 8);
        bad += b != valueBits(id, fi.name, c);
      }
    }
  }
  return bad;
}

// All ids held by the ranks of comm, sorted, on every rank.
inline std::vector<std::int64_t> allIds(MPI_Comm comm, ParticleStore& s) {
  std::vector<std::int64_t> ids = testsupport::gatherAll(comm, s.id(), s.nOwned());
  std::sort(ids.begin(), ids.end());
  return ids;
}
inline std::vector<std::int64_t> expectedIds(int size) {
  std::vector<std::int64_t> ids;
  for (std::int64_t g = 0; g < totalFor(size); ++g) ids.push_back(idOf(g));
  std::sort(ids.begin(), ids.end());
  return ids;
}

// Contacts: rank 1 keeps none; walls appear as negative partners.
inline std::vector<io::ContactRecord> contactsFor(int rank, int size) {
  const int n = size > 1 && rank == 1 ? 0 : 11 + 7 * rank;
  std::vector<io::ContactRecord> out;
  for (int k = 0; k < n; ++k) {
    io::ContactRecord c;
    c.id = 1000 * rank + k;
    c.partner = k % 3 == 0 ? -1 - k % 4 : c.id + 1 + k;
    for (int d = 0; d < 3; ++d) {
      const std::uint64_t b = valueBits(c.id * 31 + c.partner, "spring", d);
      std::memcpy(&c.spring[d], &b, 8);
    }
    out.push_back(c);
  }
  return out;
}
inline bool sameRecord(const io::ContactRecord& a, const io::ContactRecord& b) {
  return a.id == b.id && a.partner == b.partner && std::memcmp(a.spring.data(), b.spring.data(), 24) == 0;
}

inline io::CheckpointState testState() {
  io::CheckpointState s;
  s.reals["time"] = {1.25e-3};
  s.reals["books"] = {1.5, -2.0, 1e300, 5e-324};
  s.reals["fluid_cells"] = {};
  s.ints["step"] = {4242};
  s.ints["rng"] = {-1, 0x7fffffffffffffffLL, 12345, 0};
  s.deck = "# resolved deck\nvariable r equal 1e-3\nenable_heat_transfer initial_particle_temperature "
           "273.15\n\"quoted\" & <xml> \xc3\xa9\n";
  return s;
}

// what() of the InputError readCheckpoint throws, or a note saying it threw none.
inline std::string readError(MPI_Comm comm, const std::string& path) {
  ParticleStore s;
  registerExtras(s);
  try {
    io::readCheckpoint(comm, path, s);
  } catch (const InputError& e) {
    return s.nOwned() == 0 ? e.what() : std::string("store modified; ") + e.what();
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return "no error";
}

}  // namespace meltdem::iotest
