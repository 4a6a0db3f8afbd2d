#pragma once
// One reader for all ranks: rank 0 reads (a file, through the caller's function) and every
// rank gets the outcome and the bytes it read, so no input can differ between ranks (a file
// edited between two ranks' reads, a node-local copy). Collective: every rank of `comm`
// calls it in the same order.
#include <mpi.h>

#include <functional>
#include <string>

namespace meltdem {

// `read(out, why)` runs on rank 0 only; returns its result on every rank, with its `out`
// (on success) or `why` (on failure).
bool readOnRankZero(MPI_Comm comm, const std::function<bool(std::string& out, std::string& why)>& read, std::string& out,
                    std::string& why);

}  // namespace meltdem
