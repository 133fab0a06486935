// The gas's linear solvers (gas/struct_system.hpp) on the same systems:
// hypre's PFMG-preconditioned BiCGSTAB ("multigrid") and Eigen's BiCGSTAB
// ("bicgstab") against a direct solve (Eigen SparseLU) of the rows as
// given, on boxes that start away from 0, with periodic and walled axes,
// a random diagonally dominant non-symmetric stencil; tolerance 1e-9
// relative, both asked for 1e-11.
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "ibdem/gas/struct_system.hpp"

using namespace ibdem;

namespace {

template <int D>
void check_box(const StructBox<D>& box, double coupling, double base = 1.0, double err_tol = 1e-9,
               long max_multigrid_its = 100) {
  constexpr int S = StructSystem<D>::kSlots;
  const std::size_t n = box.size();
  std::array<int, D> ext{};
  for (int a = 0; a < D; ++a) ext[a] = box.hi[a] - box.lo[a] + 1;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  std::vector<double> coef(n * S, 0.0), b(n);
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
        coef[q * S + 1 + 2 * a + side] = w;
        diag -= w;
        t.emplace_back(static_cast<int>(q), static_cast<int>(idx), w);
      }
    coef[q * S] = diag;
    t.emplace_back(static_cast<int>(q), static_cast<int>(q), diag);
    b[q] = std::sin(0.37 * q) + 0.1 * u(rng);
  }
  Eigen::SparseMatrix<double> A(static_cast<int>(n), static_cast<int>(n));
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
  const Eigen::VectorXd exact = lu.solve(Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(n)));
  for (auto kind : {LinearSolverKind::Multigrid, LinearSolverKind::Bicgstab}) {
    auto sys = make_struct_system<D>(kind, box, 1);
    std::vector<double> x(n, 0.0);
    const long its = sys->solve(coef, b, x, 1e-11, 0.0, true);
    double err = 0, ref = 0;
    for (std::size_t q = 0; q < n; ++q) {
      err = std::max(err, std::abs(x[q] - exact[static_cast<Eigen::Index>(q)]));
      ref = std::max(ref, std::abs(exact[static_cast<Eigen::Index>(q)]));
    }
    INFO((kind == LinearSolverKind::Multigrid ? "multigrid" : "bicgstab") << ", " << its << " iterations, coupling "
                                                                            << coupling);
    CHECK(err <= err_tol * ref);
    CHECK(sys->fallbacks() == 0);
    if (kind == LinearSolverKind::Multigrid) CHECK(its <= max_multigrid_its);
  }
}

}  // namespace

TEST_CASE("multigrid and bicgstab solve a box's stencil system", "[unit][gas][linear]") {
  for (double coupling : {0.2, 3.0}) {
    StructBox<2> b2;
    b2.lo = {0, 1};
    b2.hi = {15, 23};
    b2.periodic = {true, false};
    check_box<2>(b2, coupling);
    b2.lo = {1, 0};
    b2.hi = {30, 11};
    b2.periodic = {false, true};
    check_box<2>(b2, coupling);
    StructBox<3> b3;
    b3.lo = {0, 1, 0};
    b3.hi = {7, 12, 9};
    b3.periodic = {true, false, true};
    check_box<3>(b3, coupling);
  }
}

TEST_CASE("multigrid converges on small periodic boxes close to singular", "[unit][gas][linear]") {
  // The pressure correction of a closed or periodic gas: a Laplacian whose
  // diagonal exceeds the row sum only by the compressibility, 1e-5 of the
  // coupling here (a 4 x 8 channel at the Couette test's step: 3e-6). On
  // the settling-sphere box (4 x 80 x 4, periodic in x and z) red-black
  // smoothing stalled at 100 iterations; the solve must take few (10: 3-5
  // x what it measures) and stay accurate to the conditioning (1e5 x 1e-11).
  StructBox<3> b3;
  b3.hi = {3, 79, 3};
  b3.periodic = {true, false, true};
  check_box<3>(b3, 1.0, 1e-5, 1e-5, 10);
  StructBox<2> b2;
  b2.hi = {3, 7};
  b2.periodic = {true, false};
  check_box<2>(b2, 1.0, 1e-5, 1e-5, 10);
}
