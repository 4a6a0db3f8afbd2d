#pragma once
// Comm: the four ways particle data crosses subdomain boundaries. Nothing physical lives
// here; which fields travel is decided by their FieldRegistry flags.
//
//   migrate()        owned particles whose centre left this subdomain move to the rank that
//                    now owns them, with every kMigrate field and their attached payload
//                    (contact histories). With wrap = true periodic coordinates are wrapped
//                    into the box first; without, a particle slightly past a periodic face
//                    stays with the edge slab (its image reaches the far side as a ghost).
//                    Particles beyond a fixed boundary are removed and reported, unless
//                    removeLost is false: then they stay, with the rank nearest to them
//                    (a resume keeps them until the rebuild the uninterrupted run removes them at).
//   exchangeGhosts() drops all ghosts and builds copies of every particle within `cutoff`
//                    of a face, edge or corner of a neighbour (and of this rank's own
//                    periodic images), axis by axis: x, then y including the x ghosts, then z.
//                    Ghosts get the owner's bits and an exact image shift.
//   updateGhosts(f)  refreshes the given fields of existing ghosts (same lists, same order).
//   reverseSum(f)    adds the given fields of ghosts back into their owners, undoing the
//                    swaps in reverse order.
// Every call is collective over the communicator.
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "parallel/decomposition.hpp"
#include "particles/particle_store.hpp"

namespace meltdem {

// Extra per-particle data that travels with migrating particles, keyed by global id.
class MigrationPayload {
 public:
  virtual ~MigrationPayload() = default;
  // Appends the payload of particle `id` (which leaves this rank) to out, and forgets it.
  virtual void take(std::int64_t id, std::vector<unsigned char>& out) = 0;
  // Adopts a payload that arrived with particle `id`.
  virtual void adopt(std::int64_t id, const unsigned char* data, std::size_t n) = 0;
  // Forgets a particle that was removed (left through a fixed boundary).
  virtual void drop(std::int64_t id) = 0;
};

struct MigrateResult {
  std::vector<std::int64_t> lostIds;  // this rank's particles removed at fixed boundaries
  std::vector<Vec3> lostPositions;
};

class Comm {
 public:
  Comm(MPI_Comm comm, Decomposition decomp);

  MPI_Comm mpi() const { return comm_; }
  int rank() const { return decomp_.rank(); }
  int size() const { return decomp_.nranks(); }
  const Decomposition& decomposition() const { return decomp_; }
  Decomposition& decomposition() { return decomp_; }

  MigrateResult migrate(ParticleStore& store, MigrationPayload* payload, bool wrap = true,
                        const std::function<void(int)>& beforeRemove = {}, bool removeLost = true);
  void exchangeGhosts(ParticleStore& store, double cutoff);
  void updateGhosts(ParticleStore& store, const std::vector<FieldId>& fields);
  void reverseSum(ParticleStore& store, const std::vector<FieldId>& fields);

  // The smallest subdomain width / periodic length allowed for a ghost cutoff; throws
  // RuntimeFailure with the remedy when the decomposition is too fine for it.
  void checkCutoff(double cutoff) const;
  // Whether checkCutoff(cutoff) would pass (the same test, without the error).
  bool fitsCutoff(double cutoff) const { return !cutoffMisfit(cutoff); }
  // Why the decomposition is too fine for a ghost cutoff, and the remedy (none: it fits).
  struct CutoffMisfit {
    std::string what, remedy;
  };
  std::optional<CutoffMisfit> cutoffMisfit(double cutoff) const;
  // The largest ghost cutoff the decomposition holds (half a periodic length, a subdomain's
  // width along a cut axis; infinity when nothing bounds it).
  double cutoffRoom() const;

 private:
  struct Swap {
    int axis = 0, dir = 0;
    int sendRank = -1, recvRank = -1;
    std::vector<int> sendList;
    Vec3 sendShift{0, 0, 0};
    int recvFirst = 0, recvCount = 0;
  };
  void exchangeBytes(int sendRank, const std::vector<unsigned char>& out, int recvRank,
                     std::vector<unsigned char>& in);
  MPI_Comm comm_;
  Decomposition decomp_;
  std::vector<Swap> swaps_;
};

}  // namespace meltdem
