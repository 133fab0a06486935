#pragma once
// The gas grid divided into slabs between MPI ranks (issue 19): each rank
// keeps its cells of one axis (GasGrid::part) with the grid's kGhost
// layers, and the layers beyond a cut are filled from the neighbouring
// rank's interior (halo exchange), as a periodic axis fills them from its
// own far end. The reverse, add_back, hands what a rank spread into those
// layers (the coupling's hat weights straddle cuts) to the rank that owns
// the cells. gather / part move whole fields between rank 0 and the ranks
// (frames, checkpoints). The cuts are those of the linear solves
// (gas/struct_system.hpp SystemRanks), so a rank's rows there are its cells.
//
// Faces: a face field at index i along the axis is the lower face of cell
// i, so the rank owning cell i owns face i; the face on a cut is the upper
// rank's face 0 and the lower rank's first ghost plane.
#include <mpi.h>

#include <vector>

#include "ibdem/gas/ghost_exchange.hpp"
#include "ibdem/gas/grid.hpp"
#include "ibdem/gas/struct_system.hpp"

namespace ibdem {

template <int D>
class GasHalo final : public GasGhostExchange<D> {
 public:
  // `whole`: the domain's grid; `ranks`: the communicator, the axis and
  // ranks + 1 cell indices (ranks.first). Each share must hold at least
  // kGhost cells when the axis is divided (a halo one rank deep); throws
  // InputError naming the share otherwise.
  GasHalo(const GasGrid<D>& whole, SystemRanks ranks);

  const GasGrid<D>& local() const override { return local_; }
  const GasGrid<D>& whole() const override { return whole_; }
  int axis() const override { return ranks_.axis; }
  bool divided() const override { return ranks_.divided(); }
  const SystemRanks& ranks() const { return ranks_; }
  // Whether the ghost layers below / above this rank's cells come from a
  // neighbouring rank (false at a non-periodic domain end, and undivided).
  bool cut_below() const override { return below_ != MPI_PROC_NULL; }
  bool cut_above() const override { return above_ != MPI_PROC_NULL; }

  // Fills the kGhost planes beyond each cut of a field on local() from the
  // neighbour's interior planes (whole extent of the other axes, their
  // ghosts included). Undivided: nothing (the solver's periodic fill).
  void fill(std::vector<double>& f) const override;
  // Adds the kGhost planes beyond each cut to the neighbour's interior
  // planes they lie on, then zeroes them (fill() again to read them).
  void add_back(std::vector<double>& f) const override;
  MPI_Comm comm() const override { return ranks_.comm; }

  // This rank's part of a field on whole() (its planes and the kGhost
  // beyond them, as fill() would give them).
  std::vector<double> part(const std::vector<double>& whole_field) const override;
  // The field on whole() on rank `root`, from every rank's interior planes
  // (and the end ranks' planes beyond the domain's ends); empty elsewhere.
  std::vector<double> gather(const std::vector<double>& f, int root = 0) const override;

 private:
  GasGrid<D> whole_, local_;
  SystemRanks ranks_;
  int rank_ = 0, below_ = MPI_PROC_NULL, above_ = MPI_PROC_NULL;
  std::size_t plane_ = 0;  // stored entries per plane normal to the axis

  // Planes [from, from + count) along the axis (indices -kGhost .. n +
  // kGhost) of grid g's field f, packed plane by plane / added or copied back.
  static void pack(const GasGrid<D>& g, int axis, const std::vector<double>& f, int from, int count,
                   std::vector<double>& out);
  static void unpack(const GasGrid<D>& g, int axis, std::vector<double>& f, int from, int count,
                     const double* in, bool add);
};

}  // namespace ibdem
