#pragma once
// Pieces shared by the gas solver's source files.
#include "ibdem/gas/gas_solver.hpp"

namespace ibdem {
namespace detail {

// Calls fn(storage index) for every stored entry whose coordinate along
// axis b is c (ghost layers of the other axes included).
template <int D, class F>
void for_each_in_plane(const GasGrid<D>& g, int b, int c, F&& fn) {
  const std::size_t sb = static_cast<std::size_t>(g.stride[b]);
  const std::size_t block = sb * static_cast<std::size_t>(g.m[b]);
  const std::size_t outer = g.total / block;
  const std::size_t off = static_cast<std::size_t>(c + GasGrid<D>::kGhost) * sb;
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t in = 0; in < sb; ++in) fn(o * block + off + in);
}

}  // namespace detail

}  // namespace ibdem
