#pragma once
// A particle set made on rank 0 alone (read from a particle file, inserted,
// or read from a checkpoint) handed out along a slab split (issue 19): each
// rank receives the particles its slab owns, in the set's order (as
// ParticleHalo::owned_of keeps them), so no other rank ever holds the whole
// set. Rank 0 packs one field of one rank's rows at a time, in chunks.
#include <mpi.h>

#include <cstddef>

#include "ibdem/dem/particles.hpp"
#include "ibdem/parallel/slab_split.hpp"

namespace ibdem {

// Rank 0's split to every rank (the others' `split` is overwritten).
void broadcast_split(MPI_Comm comm, SlabSplit& split);

// On rank 0 `p` is the whole set; on return every rank's `p` holds the
// particles of its slab (split.owner of the coordinate on split.axis).
// `chunk` rows travel per message (a 3-D vector field: 24 MB at the default).
template <int D>
void scatter_particles(MPI_Comm comm, const SlabSplit& split, Particles<D>& p,
                       std::size_t chunk = std::size_t{1} << 20);

}  // namespace ibdem
