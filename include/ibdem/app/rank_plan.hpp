#pragma once
// How a scene is divided between N MPI ranks (issue 19, docs/parallel.md),
// and what N ranks refuse: slabs along one axis at equal particle counts,
// each at least twice the ghost width (or, the gas alone, equal cell
// counts, at least the halo's planes each). No MPI here: `ibdem run` under
// mpirun plans with it on rank 0, and `ibdem check --ranks N` (or check
// under mpirun) refuses what that run would.
#include <string>

#include "ibdem/dem/particles.hpp"
#include "ibdem/parallel/slab_split.hpp"
#include "ibdem/scene/scene.hpp"

namespace ibdem {

// The scene's domain as the DEM and the split see it (bounds, periodic axes).
Box scene_box(const Scene& s);

struct RankPlan {
  SlabSplit split;
  std::string said;  // "N MPI ranks, slabs along x cut at ...", as the run prints it
};

// Throws InputError naming the scene file when N ranks cannot share it.
template <int D>
RankPlan plan_rank_slabs(const Scene& s, const Particles<D>& p, int ranks);

}  // namespace ibdem
