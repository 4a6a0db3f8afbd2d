#include "parallel/shared_read.hpp"

#include <algorithm>
#include <cstdint>

namespace meltdem {

namespace {
void bcastString(MPI_Comm comm, std::string& s) {
  std::int64_t n = static_cast<std::int64_t>(s.size());
  MPI_Bcast(&n, 1, MPI_INT64_T, 0, comm);
  s.resize(static_cast<std::size_t>(n));
  // In pieces: an MPI count is an int, and a file may hold more bytes than that.
  constexpr std::int64_t kPiece = std::int64_t{1} << 30;
  for (std::int64_t at = 0; at < n; at += kPiece)
    MPI_Bcast(s.data() + at, static_cast<int>(std::min(kPiece, n - at)), MPI_CHAR, 0, comm);
}
}  // namespace

bool readOnRankZero(MPI_Comm comm, const std::function<bool(std::string& out, std::string& why)>& read, std::string& out,
                    std::string& why) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  int ok = 0;
  if (rank == 0) ok = read(out, why) ? 1 : 0;
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
  bcastString(comm, ok ? out : why);
  return ok != 0;
}

}  // namespace meltdem
