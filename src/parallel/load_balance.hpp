#pragma once
// Load balancing by shifting cut planes (like LAMMPS `balance shift`): along every axis
// with more than one slab, the cuts move to the weighted quantiles of the particles'
// coordinates, so that every slab holds the same weight. Cuts are global (every rank
// computes the same ones from reduced histograms); no slab gets thinner than `minWidth`
// (the ghost cutoff). Only the decomposition changes: the caller migrates afterwards.
#include <mpi.h>

#include <vector>

#include "parallel/decomposition.hpp"

namespace meltdem {

// max / mean of the per-rank weights (1 = perfect). Collective.
double imbalanceFactor(MPI_Comm comm, double localWeight);

// New cut planes for `axis` from the local coordinates and weights. Collective. Returns the
// current cuts unchanged when the axis has one slab or the domain cannot fit the slabs at
// minWidth.
std::vector<double> balancedCuts(MPI_Comm comm, const Decomposition& d, int axis,
                                 const std::vector<double>& coord,
                                 const std::vector<double>& weight, double minWidth);

}  // namespace meltdem
