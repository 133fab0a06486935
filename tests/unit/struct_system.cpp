// The gas's linear solvers (gas/struct_system.hpp) on the same systems:
// hypre's PFMG-preconditioned BiCGSTAB ("multigrid") and Eigen's BiCGSTAB
// ("bicgstab") against a direct solve (Eigen SparseLU) of the rows as
// given, on boxes that start away from 0, with periodic and walled axes,
// a random diagonally dominant non-symmetric stencil; tolerance 1e-9
// relative, both asked for 1e-11.
#include <catch2/catch.hpp>

#include "stencil_system.hpp"

using namespace ibdem;

namespace {

template <int D>
void check_box(const StructBox<D>& box, double coupling, double base = 1.0, double err_tol = 1e-9,
               long max_multigrid_its = 100) {
  const std::size_t n = box.size();
  const test::StencilSystem<D> s = test::stencil_system<D>(box, coupling, base);
  for (auto kind : {LinearSolverKind::Multigrid, LinearSolverKind::Bicgstab}) {
    auto sys = make_struct_system<D>(kind, box, 1);
    std::vector<double> x(n, 0.0);
    const long its = sys->solve(s.coef, s.b, x, 1e-11, 0.0, true);
    INFO((kind == LinearSolverKind::Multigrid ? "multigrid" : "bicgstab") << ", " << its << " iterations, coupling "
                                                                            << coupling);
    CHECK(test::max_relative_difference(x, s.exact) <= err_tol);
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
