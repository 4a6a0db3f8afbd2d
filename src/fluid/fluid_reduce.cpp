#include "fluid/fluid_reduce.hpp"

#include <cstdint>

namespace meltdem::fluid {

namespace {
void sumArrays(MPI_Comm comm, std::vector<std::vector<Fixed>*> arrays) {
  std::size_t n = 0;
  for (auto* a : arrays) n += a->size();
  std::vector<std::int64_t> limbs(n * kLimbs), out(n * kLimbs);
  std::size_t k = 0;
  for (auto* a : arrays)
    for (Fixed f : *a) toLimbs(f, &limbs[kLimbs * k++]);
  MPI_Allreduce(limbs.data(), out.data(), static_cast<int>(limbs.size()), MPI_INT64_T, MPI_SUM, comm);
  k = 0;
  for (auto* a : arrays)
    for (Fixed& f : *a) f = fromLimbs(&out[kLimbs * k++]);
}
}  // namespace

void allSum(MPI_Comm comm, std::vector<Fixed>& v) { sumArrays(comm, {&v}); }

void allSum(MPI_Comm comm, CellDeltas& d) { sumArrays(comm, {&d.mass, &d.heat, &d.solid}); }

}  // namespace meltdem::fluid
