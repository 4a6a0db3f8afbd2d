#pragma once
// gatherAll: every rank's values, concatenated in rank order, on every rank (collective),
// for tests that compare a distributed state with a one-rank run or a closed form.
#include <mpi.h>

#include <cstdint>
#include <vector>

namespace meltdem::testsupport {

template <class T>
MPI_Datatype mpiTypeOf();
template <>
inline MPI_Datatype mpiTypeOf<double>() {
  return MPI_DOUBLE;
}
template <>
inline MPI_Datatype mpiTypeOf<std::int64_t>() {
  return MPI_INT64_T;
}

template <class T>
std::vector<T> gatherAll(MPI_Comm comm, const T* local, int n) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  std::vector<int> counts(static_cast<std::size_t>(size)), displs(counts.size());
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int r = 0; r < size; ++r) {
    displs[static_cast<std::size_t>(r)] = total;
    total += counts[static_cast<std::size_t>(r)];
  }
  std::vector<T> all(static_cast<std::size_t>(total));
  MPI_Allgatherv(local, n, mpiTypeOf<T>(), all.data(), counts.data(), displs.data(), mpiTypeOf<T>(), comm);
  return all;
}

template <class T>
std::vector<T> gatherAll(MPI_Comm comm, const std::vector<T>& local) {
  return gatherAll(comm, local.data(), static_cast<int>(local.size()));
}

}  // namespace meltdem::testsupport
