#pragma once
// Particles across MPI ranks (issue 19): each rank owns the particles of
// its slab (parallel/slab_split.hpp) and holds, after them, ghost copies of
// its neighbours' particles within the ghost width of its cuts (twice the
// largest radius plus the skin: every pair the neighbor list can need).
//
// At every neighbor-list rebuild (all ranks at once) owned particles that
// left the slab move to the neighbour with their per-particle contact
// state (walls, bodies) and their pair histories, then the ghosts are sent
// afresh; between rebuilds only the ghosts' position, velocity and spin
// travel, each step, along the same lists. Periodic ends of the split axis
// shift the copies by the period. Built on MPI point-to-point calls
// (MPI_Sendrecv with the two neighbours, MPI_PROC_NULL at a wall).
#include <mpi.h>

#include <cstdint>
#include <vector>

#include "ibdem/dem/contact_store.hpp"
#include "ibdem/dem/neighbor_list.hpp"
#include "ibdem/dem/particles.hpp"
#include "ibdem/parallel/slab_split.hpp"

namespace ibdem {

// A pair's contact history as seen from particle `a` (the one that moves).
template <int D>
struct PairRecord {
  std::int64_t a = 0, b = 0;  // particle ids
  contact::TangentialHistory<D> h{};
  Spin<D> roll{};
};

template <int D>
class ParticleHalo {
 public:
  ParticleHalo(MPI_Comm comm, SlabSplit split, double ghost_width);

  int rank() const { return rank_; }
  int ranks() const { return split_.ranks; }
  const SlabSplit& split() const { return split_; }
  double ghost_width() const { return ghost_; }
  // The box of this rank's neighbor list: its slab widened by the ghost
  // width (and the skin its particles may drift) along the split axis,
  // which is not periodic there; the other axes as the domain's.
  Box local_box(const Box& domain, double skin) const;

  // Indices (ascending) of the particles of a full set that this rank owns.
  std::vector<std::uint32_t> owned_of(const Particles<D>& p) const;
  // Owned particles (of the first n_own) now outside this rank's slab.
  std::vector<std::uint32_t> leaving(const Particles<D>& p, std::size_t n_own) const;

  // Drops the ghosts, sends `leave` (with their rows of every store and the
  // pair records `out`) to their neighbours and appends what arrives;
  // returns the new owned count and the records that came (`in`).
  std::size_t migrate(Particles<D>& p, std::size_t n_own, const std::vector<std::uint32_t>& leave,
                      const std::vector<ContactStore<D>*>& stores, const std::vector<PairRecord<D>>& out,
                      std::vector<PairRecord<D>>& in);
  // Appends ghost copies from both neighbours after the n_own owned ones
  // and records what was sent, for update_ghosts().
  void build_ghosts(Particles<D>& p, std::size_t n_own);
  // The ghosts' x, v and w from their owners (every step between rebuilds).
  void update_ghosts(Particles<D>& p, std::size_t n_own) const;

  // Every rank's owned particles (the first n_own of p) on rank 0, in id
  // order, with `width` doubles per particle of `extra` beside them (row i
  // of all_extra belongs to all's particle i); elsewhere `all` is empty.
  // Only the fields the outputs read (ParticleField::output); the others
  // of `all` stay empty.
  void gather_to_root(const Particles<D>& p, std::size_t n_own, const std::vector<double>& extra, int width,
                      Particles<D>& all, std::vector<double>& all_extra) const;

  // Collectives over every rank.
  double max(double x) const;
  double sum(double x) const;
  std::uint64_t sum(std::uint64_t x) const;
  MPI_Comm comm() const { return comm_; }

 private:
  MPI_Comm comm_;
  int rank_ = 0;
  SlabSplit split_;
  double ghost_ = 0;
  // Ghost lists: indices sent down (to the lower neighbour) and up, with the
  // periodic shift of the copies; counts received from above and below.
  std::vector<std::uint32_t> send_down_, send_up_;
  double shift_down_ = 0, shift_up_ = 0;
  std::size_t recv_from_up_ = 0, recv_from_down_ = 0;
};

}  // namespace ibdem
