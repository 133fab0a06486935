#pragma once
// The staggered (MAC) gas grid of the paper's Fig. A1: pressure, density
// and void fractions at cell centres, each velocity component on the cell
// faces normal to it. Every field, cell or face, is stored on the same
// index space: the n[a] interior cells of each axis plus kGhost layers on
// each side. Face array `a` at index (i, j, k) is the face on the lower-`a`
// side of cell (i, j, k), so faces 0..n[a] along `a` are the real ones.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ibdem {

template <int D>
struct GasGrid {
  static constexpr int kGhost = 2;  // the TVD stencil reaches two cells upstream

  std::array<int, D> n{};         // interior cells per axis
  std::array<double, D> h{};      // cell size per axis, m
  std::array<double, D> lower{};  // domain corner, m
  // A rank's part of a divided grid (part(), parallel/gas_halo.hpp): the
  // domain's index of its cell 0 per axis (0 for a whole grid), so that
  // positions are computed from the domain's indices, the same bits as
  // on one rank.
  std::array<int, D> first{};
  std::array<int, D> domain{};  // the domain's cells per axis (n for a whole grid)
  std::array<bool, D> periodic{};
  double depth = 1;               // 2-D slab depth, m (1 in 3-D)

  std::array<int, D> m{};                 // n + 2 kGhost
  std::array<std::ptrdiff_t, D> stride{};  // index step per axis
  std::size_t total = 0;                   // stored entries per field
  std::size_t cells = 0;                   // interior cells

  GasGrid() = default;
  GasGrid(std::array<int, D> n_, std::array<double, D> lo, std::array<double, D> hi, std::array<bool, D> per,
          double depth_)
      : n(n_), lower(lo), domain(n_), periodic(per), depth(D == 2 ? depth_ : 1.0) {
    total = 1;
    cells = 1;
    for (int a = 0; a < D; ++a) {
      h[a] = (hi[a] - lo[a]) / n[a];
      m[a] = n[a] + 2 * kGhost;
      stride[a] = static_cast<std::ptrdiff_t>(total);
      total *= static_cast<std::size_t>(m[a]);
      cells *= static_cast<std::size_t>(n[a]);
    }
  }

  // Cell volume (Eq. 8's V_cell); in 2-D the slab depth makes it a volume.
  double cell_volume() const {
    double v = depth;
    for (int a = 0; a < D; ++a) v *= h[a];
    return v;
  }
  // Area of a face normal to axis a.
  double face_area(int a) const { return cell_volume() / h[a]; }

  // Storage index of interior-relative coordinates (each in [-kGhost, n + kGhost)).
  std::size_t index(const std::array<int, D>& i) const {
    std::ptrdiff_t k = 0;
    for (int a = 0; a < D; ++a) k += (i[a] + kGhost) * stride[a];
    return static_cast<std::size_t>(k);
  }
  std::array<int, D> coords(std::size_t k) const {
    std::array<int, D> i{};
    for (int a = 0; a < D; ++a) {
      i[a] = static_cast<int>(k % static_cast<std::size_t>(m[a])) - kGhost;
      k /= static_cast<std::size_t>(m[a]);
    }
    return i;
  }
  double cell_center(int a, int i) const { return lower[a] + (first[a] + i + 0.5) * h[a]; }
  double face_position(int a, int i) const { return lower[a] + (first[a] + i) * h[a]; }

  // Cells first_cell .. first_cell + count - 1 along `axis` of this grid,
  // with their own kGhost layers: a rank's slab. `lower` stays the
  // domain's corner (a position's cell index is (x - lower) / h - first);
  // cell size and positions as here.
  GasGrid part(int axis, int first_cell, int count) const {
    GasGrid g = *this;
    g.n[axis] = count;
    g.first[axis] = first[axis] + first_cell;
    g.total = 1;
    g.cells = 1;
    for (int a = 0; a < D; ++a) {
      g.m[a] = g.n[a] + 2 * kGhost;
      g.stride[a] = static_cast<std::ptrdiff_t>(g.total);
      g.total *= static_cast<std::size_t>(g.m[a]);
      g.cells *= static_cast<std::size_t>(g.n[a]);
    }
    return g;
  }

  // Storage indices of the interior cells, in storage order.
  std::vector<std::size_t> interior() const {
    std::vector<std::size_t> out;
    out.reserve(cells);
    std::array<int, D> i{};
    for_each_box(i, 0, [&](const std::array<int, D>& c) { out.push_back(index(c)); });
    return out;
  }

 private:
  template <class F>
  void for_each_box(std::array<int, D>& i, int a, F&& f) const {
    const int axis = D - 1 - a;  // outermost loop over the last axis
    for (i[axis] = 0; i[axis] < n[axis]; ++i[axis]) {
      if (a + 1 < D)
        for_each_box(i, a + 1, f);
      else
        f(i);
    }
  }
};

// Calls fn(storage index) for every stored entry whose coordinate along
// axis b is c (ghost layers of the other axes included), in storage order.
template <int D, class F>
void for_each_in_plane(const GasGrid<D>& g, int b, int c, F&& fn) {
  const std::size_t sb = static_cast<std::size_t>(g.stride[b]);
  const std::size_t block = sb * static_cast<std::size_t>(g.m[b]);
  const std::size_t outer = g.total / block;
  const std::size_t off = static_cast<std::size_t>(c + GasGrid<D>::kGhost) * sb;
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t in = 0; in < sb; ++in) fn(o * block + off + in);
}

}  // namespace ibdem
