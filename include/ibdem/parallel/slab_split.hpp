#pragma once
// The domain cut into slabs along one axis, one per MPI rank (issue 19,
// first step: a 1 x 1 x N Cartesian split). The cuts fall at equal
// particle counts (the quantiles of the particles' coordinate), so a bed
// that fills part of the domain is shared evenly; each slab is at least
// `min_width` wide, so that ghosts come from the two neighbouring slabs
// only. No MPI here: the geometry of the split.
#include <vector>

#include "ibdem/dem/neighbor_list.hpp"
#include "ibdem/util/vec.hpp"

namespace ibdem {

struct SlabSplit {
  int axis = 0;
  int ranks = 1;
  bool periodic = false;       // the axis is periodic for the particles
  std::vector<double> cut;     // ranks + 1 positions, m: slab r is [cut[r], cut[r + 1])
  double length() const { return cut.back() - cut.front(); }
  // The slab of coordinate s along the axis (wrapped into the domain when
  // periodic; clamped to the end slabs otherwise).
  int owner(double s) const;
  // Neighbouring slabs (-1: none, at a non-periodic end).
  int lower_neighbor(int r) const { return r > 0 ? r - 1 : (periodic && ranks > 1 ? ranks - 1 : -1); }
  int upper_neighbor(int r) const { return r + 1 < ranks ? r + 1 : (periodic && ranks > 1 ? 0 : -1); }
};

// The axis to cut: the longest one across gravity (a bed spreads across
// gravity and piles along it), or the longest if gravity is zero.
template <int D>
int slab_axis(const Box& box, const Vec<D>& gravity);

// Cuts at equal particle counts along `axis`, widened where needed to
// min_width. Throws InputError if the domain is shorter than ranks x
// min_width along the axis (say how many ranks would fit).
template <int D>
SlabSplit balanced_slabs(const Box& box, int axis, const std::vector<Vec<D>>& x, int ranks, double min_width);

// A grid's cells per slab: slab r holds the cells of the split axis whose
// centre lies in [cut[r], cut[r + 1]), indices first[r] .. first[r + 1] - 1
// (n cells of size h from `lower`; ranks + 1 indices, 0 first and n last).
std::vector<int> cells_of_slabs(const SlabSplit& split, double lower, double h, int n);

}  // namespace ibdem
