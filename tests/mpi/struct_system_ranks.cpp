// The gas's "multigrid" linear solver with its box shared out between MPI
// ranks (issue 19, gas/struct_system.hpp SystemRanks) against the same
// solver on one process and against a direct solve. Run under mpirun with
// 1, 2 and 4 ranks (tests/CMakeLists.txt: mpi_struct_system_ranks_N).
//
// The random non-symmetric systems of unit_struct_system (boxes starting
// away from 0, periodic and walled axes, 2-D and 3-D), as the pressure
// correction (PFMG-preconditioned BiCGSTAB) and as the viscous predictor
// (PFMG alone), the shares cut along the first and the last axis, evenly
// and unevenly with rank 0's share empty. Checked:
//  - every rank receives the whole solution, the same bits on every rank;
//  - it is the direct solution within 1e-9 relative (asked: 1e-11, as in
//    unit_struct_system);
//  - it is the one-process solution to round-off, 1e-12 relative
//    (measured: at most 4.8e-16 on 2 and 4 ranks), in at most one
//    iteration more (measured: the same count): the parallel multigrid is
//    the same cycle (red-black and Jacobi sweeps do not depend on the
//    order of the points); only hypre's global sums are taken in another
//    order. A solve one iteration apart would differ by about the
//    tolerance (1e-11) and fail: it would not be the same algorithm.
#include <mpi.h>

#include <catch2/catch.hpp>
#include <cstdio>

#include "ibdem/util/mpi_env.hpp"
#include "rank_fields.hpp"
#include "stencil_system.hpp"

using namespace ibdem;

namespace {

template <int D>
void check_shared(const StructBox<D>& box, double coupling, int axis, bool uneven, SystemKind kind) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const test::StencilSystem<D> s = test::stencil_system<D>(box, coupling);
  const std::size_t n = box.size();
  SystemRanks shares{MPI_COMM_WORLD, axis, std::vector<int>(ranks + 1, 0)};
  const int lo = box.lo[axis], ext = box.hi[axis] - lo + 1;
  shares.first[ranks] = box.hi[axis] + 1;
  for (int r = 1; r < ranks; ++r) shares.first[r] = lo + r * ext / ranks;
  if (uneven && ranks > 1) {  // rank 0 nothing, the others the planes evenly
    shares.first[1] = lo;
    for (int r = 2; r < ranks; ++r) shares.first[r] = lo + (r - 1) * ext / (ranks - 1);
  }
  auto one = make_struct_system<D>(LinearSolverKind::Multigrid, box, 1, kind);
  auto shared = make_struct_system<D>(LinearSolverKind::Multigrid, box, 1, kind, shares);
  std::vector<double> x1(n, 0.0), xr(n, 0.0);
  const long its1 = one->solve(s.coef, s.b, x1, 1e-11, 0.0, true);
  const long itsr = shared->solve(s.coef, s.b, xr, 1e-11, 0.0, true);
  const double to_exact = test::max_relative_difference(xr, s.exact);
  const double to_one = test::max_relative_difference(xr, x1);
  if (rank == 0)
    std::printf("%d-D box of %zu, %s, shares along %d%s: %ld iterations (one process %ld), to exact %.2g, to one "
                "process %.2g\n",
                D, n, kind == SystemKind::General ? "BiCGSTAB+PFMG" : "PFMG", axis, uneven ? " (uneven)" : "", itsr,
                its1, to_exact, to_one);
  INFO(D << "-D, axis " << axis << (uneven ? ", uneven" : "") << ", iterations " << itsr << " against " << its1);
  CHECK(test::same_on_every_rank(xr));
  CHECK(to_exact <= 1e-9);
  CHECK(to_one <= 1e-12);
  CHECK(itsr <= its1 + 1);
  CHECK(shared->fallbacks() == 0);
}

template <int D>
void check_all(const StructBox<D>& box) {
  for (SystemKind kind : {SystemKind::General, SystemKind::DiagonallyDominant})
    for (int axis : {0, D - 1})
      for (bool uneven : {false, true}) check_shared<D>(box, kind == SystemKind::General ? 3.0 : 0.2, axis, uneven, kind);
}

}  // namespace

TEST_CASE("the multigrid solve shared out between ranks equals one process's", "[mpi][gas][linear]") {
  ensure_mpi();
  StructBox<2> b2;
  b2.lo = {0, 1};
  b2.hi = {15, 23};
  b2.periodic = {true, false};
  check_all<2>(b2);
  b2.lo = {1, 0};
  b2.hi = {30, 11};
  b2.periodic = {false, true};
  check_all<2>(b2);
  StructBox<3> b3;
  b3.lo = {0, 1, 0};
  b3.hi = {7, 12, 9};
  b3.periodic = {true, false, true};
  check_all<3>(b3);
}
