#pragma once
// What a gas solver on a rank's slab of the grid needs from the ranks
// beside it (issue 19): the ghost planes beyond each cut filled from the
// neighbour's interior, as a periodic axis fills them from its own far
// end. Implemented by parallel/gas_halo.hpp (MPI); the gas code sees only
// this, so it does not depend on how the planes travel.
#include <mpi.h>

#include <vector>

#include "ibdem/gas/grid.hpp"

namespace ibdem {

template <int D>
class GasGhostExchange {
 public:
  virtual ~GasGhostExchange() = default;
  virtual const GasGrid<D>& whole() const = 0;  // the domain's grid
  virtual const GasGrid<D>& local() const = 0;  // this rank's slab (GasGrid::part)
  virtual int axis() const = 0;                 // the cut axis
  virtual bool divided() const = 0;             // more than one share
  // Whether the ghost planes below / above the slab along axis() come from
  // a neighbouring rank (false at a non-periodic end of the domain).
  virtual bool cut_below() const = 0;
  virtual bool cut_above() const = 0;
  // Fills the ghost planes beyond every cut of a field on local().
  virtual void fill(std::vector<double>& f) const = 0;
  // Adds what was spread into the ghost planes beyond every cut to the
  // neighbour's planes they lie on, then zeroes them (the coupling's hat
  // weights straddle cuts; fill() again to read them).
  virtual void add_back(std::vector<double>& f) const = 0;
  virtual MPI_Comm comm() const = 0;  // the ranks sharing the grid
  // This rank's part of a field on whole() (local, no messages); the field
  // on whole() on rank `root` from every rank's part (collective; empty
  // elsewhere).
  virtual std::vector<double> part(const std::vector<double>& whole_field) const = 0;
  virtual std::vector<double> gather(const std::vector<double>& f, int root = 0) const = 0;
};

}  // namespace ibdem
