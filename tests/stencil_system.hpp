#pragma once
// A random diagonally dominant, non-symmetric (1 + 2D)-point system on a
// StructBox (gas/struct_system.hpp's rows: nothing beyond a walled edge,
// the other edge across a periodic one), and its direct solution (Eigen
// SparseLU of the rows as given): what the linear-solver tests solve.
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <cmath>
#include <random>
#include <vector>

#include "field_difference.hpp"
#include "ibdem/gas/struct_system.hpp"

namespace ibdem::test {

template <int D>
struct StencilSystem {
  std::vector<double> coef, b, exact;
};

// Off-diagonals -coupling x U(0.5, 1.5), the diagonal `base` plus their
// magnitudes; b = sin(0.37 q) + 0.1 U.
template <int D>
StencilSystem<D> stencil_system(const StructBox<D>& box, double coupling, double base = 1.0) {
  constexpr int S = StructSystem<D>::kSlots;
  const std::size_t n = box.size();
  std::array<int, D> ext{};
  for (int a = 0; a < D; ++a) ext[a] = box.hi[a] - box.lo[a] + 1;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  StencilSystem<D> sys;
  sys.coef.assign(n * S, 0.0);
  sys.b.resize(n);
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t q = 0; q < n; ++q) {
    std::array<int, D> c{};
    std::size_t r = q;
    for (int a = 0; a < D; ++a) {
      c[a] = static_cast<int>(r % static_cast<std::size_t>(ext[a]));
      r /= static_cast<std::size_t>(ext[a]);
    }
    double diag = base;
    for (int a = 0; a < D; ++a)
      for (int side = 0; side < 2; ++side) {
        std::array<int, D> o = c;
        o[a] += side ? 1 : -1;
        if (o[a] < 0 || o[a] >= ext[a]) {
          if (!box.periodic[a]) continue;  // nothing beyond a wall: the slot stays 0
          o[a] = (o[a] + ext[a]) % ext[a];
        }
        long idx = 0;
        for (int e = D - 1; e >= 0; --e) idx = idx * ext[e] + o[e];
        const double w = -coupling * u(rng);
        sys.coef[q * S + 1 + 2 * a + side] = w;
        diag -= w;
        t.emplace_back(static_cast<int>(q), static_cast<int>(idx), w);
      }
    sys.coef[q * S] = diag;
    t.emplace_back(static_cast<int>(q), static_cast<int>(q), diag);
    sys.b[q] = std::sin(0.37 * q) + 0.1 * u(rng);
  }
  Eigen::SparseMatrix<double> A(static_cast<int>(n), static_cast<int>(n));
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
  const Eigen::VectorXd x = lu.solve(Eigen::Map<const Eigen::VectorXd>(sys.b.data(), static_cast<Eigen::Index>(n)));
  sys.exact.assign(x.data(), x.data() + n);
  return sys;
}

}  // namespace ibdem::test
