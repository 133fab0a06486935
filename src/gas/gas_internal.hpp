#pragma once
// Pieces shared by the gas solver's source files.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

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

// The pressure-correction system of Eq. A10, one row per interior cell,
// rows scaled by 1 / (eps_e M / RT) so that p' is in Pa and the diagonal
// is about one. Its pattern is built once; each correction rewrites the
// values in place.
template <int D>
struct GasSolver<D>::Linear {
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  static constexpr int kSlots = 1 + 2 * D;  // O, then W and E of each axis
  Matrix A;
  std::vector<std::array<std::ptrdiff_t, kSlots>> pos;  // offset into A's values, -1: none
  Eigen::VectorXd x, b, warm;
  Eigen::BiCGSTAB<Matrix, Eigen::DiagonalPreconditioner<double>> solver;

  explicit Linear(const GasSolver<D>& s) {
    const auto& cells = s.cells_;
    const std::size_t N = cells.size();
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(N * kSlots);
    auto neighbor = [&](std::size_t c, int a, int dir) { return s.ordinal_[c + dir * s.g_.stride[a]]; };
    for (std::size_t r = 0; r < N; ++r) {
      t.emplace_back(static_cast<int>(r), static_cast<int>(r), 0.0);
      for (int a = 0; a < D; ++a)
        for (int dir : {-1, 1})
          if (int o = neighbor(cells[r], a, dir); o >= 0) t.emplace_back(static_cast<int>(r), o, 0.0);
    }
    A.resize(static_cast<int>(N), static_cast<int>(N));
    A.setFromTriplets(t.begin(), t.end());
    A.makeCompressed();
    pos.assign(N, {});
    for (std::size_t r = 0; r < N; ++r) {
      auto& p = pos[r];
      p.fill(-1);
      p[0] = &A.coeffRef(static_cast<int>(r), static_cast<int>(r)) - A.valuePtr();
      for (int a = 0; a < D; ++a)
        for (int k = 0; k < 2; ++k)
          if (int o = neighbor(cells[r], a, k ? 1 : -1); o >= 0)
            p[1 + 2 * a + k] = &A.coeffRef(static_cast<int>(r), o) - A.valuePtr();
    }
    x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(N));
    b = x;
    warm = x;
    solver.setMaxIterations(20000);
  }
};

}  // namespace ibdem
