#pragma once
// Linked-cell neighbor search with a skin (Verlet list, half: each pair
// once). Pairs are kept in CSR form by their first particle. Periodic axes
// are handled by a per-pair image shift fixed at build time, so positions
// need wrapping only at rebuilds.
#include <array>
#include <cstdint>
#include <vector>

#include "ibdem/dem/particles.hpp"

namespace ibdem {

struct Box {
  std::array<double, 3> lower{}, upper{};
  std::array<bool, 3> periodic{};
  double length(int k) const { return upper[k] - lower[k]; }
};

template <int D>
class NeighborList {
 public:
  // cell >= the largest pair cut-off (2 R_max + skin). Throws InputError if
  // a periodic axis is shorter than three cells.
  void configure(const Box& box, double max_radius, double skin, std::size_t expected_particles = 0);

  // Wraps periodic positions into the box, then lists every pair closer
  // than R_i + R_j + skin. Records the positions: a rebuild is due once a
  // particle has moved more than skin / 2 from them (tested in the drift).
  void build(Particles<D>& p);

  // With ghosts (particles from n_own on, copies of other ranks'): every
  // pair with an owned particle listed under an owned one (a pair first
  // listed under its ghost is turned round, its image shift inverted), pairs
  // of two ghosts dropped; ghosts keep empty ranges. Call after build.
  void keep_owned_first(std::size_t n_own);

  // The order that sorts particles by cell (for locality); call before build.
  std::vector<std::uint32_t> cell_order(Particles<D>& p);
  // The cell of a position inside the box (x fastest).
  int cell_index(const Vec<D>& x) const { return cell_of(x); }

  std::size_t pair_count() const { return partner.size(); }
  // The periodic image shift of a pair's partner, from its code (a table
  // look-up: the force loop reads it for every listed pair).
  const Vec<D>& image_shift(std::uint8_t code) const { return shifts_[code]; }
  double skin() const { return skin_; }
  // Positions at the last build (for the displacement test fused into the drift).
  const std::vector<Vec<D>>& build_positions() const { return x_build_; }
  int builds() const { return builds_; }
  // A checkpoint's list (the CSR arrays above are set directly).
  void restore(std::vector<Vec<D>> x_build, int builds) {
    x_build_ = std::move(x_build);
    builds_ = builds;
  }

  // CSR: the pairs of particle i are [offset[i], offset[i+1]).
  std::vector<std::uint32_t> offset, partner;
  std::vector<std::uint8_t> shift;  // 2 bits per axis: image of the partner (0: -L, 1: none, 2: +L)

 private:
  void wrap(Particles<D>& p) const;
  int cell_of(const Vec<D>& x) const;

  Box box_;
  double skin_ = 0, cell_ = 0;
  std::array<int, 3> nc_{1, 1, 1};
  std::array<double, 3> len_{};
  std::array<Vec<D>, 64> shifts_{};  // image shift by code: 2 bits per axis
  std::vector<Vec<D>> x_build_;
  std::vector<std::uint32_t> cell_start_, cell_items_;
  int builds_ = 0;
};

}  // namespace ibdem
