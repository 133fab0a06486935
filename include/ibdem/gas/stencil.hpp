#pragma once
// Linear (hat) interpolation weights on the gas grid, shared by the
// coupling (spreading particles onto the grid, Eqs. 11, 14) and the probes
// (reading the gas at a point). A stencil is the 2^D nearest points of a
// staggered location: cell centres, or the faces of one velocity
// component. Indices that would fall outside a wall are folded back onto
// the nearest cell (or solved face), so weights always sum to one and
// nothing spread onto the grid is lost; periodic axes wrap.
#include <algorithm>
#include <array>
#include <cmath>

#include "ibdem/gas/grid.hpp"
#include "ibdem/util/vec.hpp"

namespace ibdem {

template <int D>
struct Stencil {
  static constexpr int kCorners = 1 << D;
  std::array<std::size_t, kCorners> idx;
  std::array<double, kCorners> w;

  template <class F>
  double gather(const F& field) const {
    double v = 0;
    for (int c = 0; c < kCorners; ++c) v += w[c] * field[idx[c]];
    return v;
  }
};

// face_axis < 0: cell centres; otherwise the faces of that component.
template <int D>
Stencil<D> grid_stencil(const GasGrid<D>& g, const Vec<D>& x, int face_axis = -1) {
  std::array<std::array<int, 2>, D> j{};
  std::array<std::array<double, 2>, D> w{};
  for (int b = 0; b < D; ++b) {
    const double s = (x[b] - g.lower[b]) / g.h[b] - (b == face_axis ? 0.0 : 0.5);
    const double j0 = std::floor(s);
    const double t = s - j0;
    // Domain indices, folded or wrapped over the domain; then the grid's own
    // (a rank's slab of a divided grid, GasGrid::part: a point beyond a cut
    // lands in the slab's ghost planes, whose owner gets it back).
    const int n = g.domain[b];
    const bool whole = g.n[b] == n;
    for (int k = 0; k < 2; ++k) {
      int jj = static_cast<int>(j0) + k;
      if (g.periodic[b]) {
        if (whole) jj = ((jj % n) + n) % n;
      } else if (b == face_axis) {
        jj = std::clamp(jj, 1, n - 1);  // the interior (solved) faces
      } else {
        jj = std::clamp(jj, 0, n - 1);
      }
      j[b][k] = jj - g.first[b];
      w[b][k] = k ? t : 1 - t;
    }
  }
  Stencil<D> st;
  for (int c = 0; c < Stencil<D>::kCorners; ++c) {
    std::array<int, D> i{};
    double wc = 1;
    for (int b = 0; b < D; ++b) {
      const int k = (c >> b) & 1;
      i[b] = j[b][k];
      wc *= w[b][k];
    }
    st.idx[c] = g.index(i);
    st.w[c] = wc;
  }
  return st;
}

// The weights times the fluid part 1 - alpha of each point, renormalised
// (issue 21: no particle volume or drag in solid). Continuous in the
// position as the hat weights are; left as they are where every point is
// solid (a particle inside a body), so nothing is lost.
template <int D>
void weight_by_fluid(Stencil<D>& st, const std::vector<double>& alpha) {
  std::array<double, Stencil<D>::kCorners> w;
  double sum = 0;
  for (int c = 0; c < Stencil<D>::kCorners; ++c) sum += w[c] = st.w[c] * std::max(0.0, 1 - alpha[st.idx[c]]);
  if (!(sum > 1e-9)) return;
  for (int c = 0; c < Stencil<D>::kCorners; ++c) st.w[c] = w[c] / sum;
}

}  // namespace ibdem
