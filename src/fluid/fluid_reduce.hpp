#pragma once
// MPI side of the liquid cells: exact global sums of fixed-point per-cell values (the
// physics is in fluid_cells.hpp). Collective; every rank gets the same bits.
#include <mpi.h>

#include <vector>

#include "fluid/fluid_cells.hpp"

namespace meltdem::fluid {

// In place: v[k] becomes the sum over ranks of v[k] (exact, order independent).
void allSum(MPI_Comm comm, std::vector<Fixed>& v);
// All three delta arrays in one reduction.
void allSum(MPI_Comm comm, CellDeltas& d);

}  // namespace meltdem::fluid
