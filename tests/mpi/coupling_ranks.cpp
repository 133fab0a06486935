// The gas-particle coupling with the particles divided between MPI ranks
// (issue 19, coupling/gas_particle_coupling.hpp set_ranks) against the same
// coupling with all particles on one process. Run under mpirun with 1, 2
// and 4 ranks (tests/CMakeLists.txt: mpi_coupling_ranks_N).
//
// 2-D and 3-D boxes of gas, periodic along x, 400 / 600 particles of which a
// third sit within one cell of a cut between slabs (their hat weights
// straddle it), swirling on prescribed circles (no DEM: only the coupling
// and the gas are under test); 20 coupled gas steps. Each rank keeps the
// particles of its slab of x. Checked at every step:
//  - every rank's void fraction, drag coefficient B and source S equal
//    bit for bit (they are summed on rank 0 and sent to all);
//  - they equal the one-process fields within 1e-13 of each field's
//    largest value (another summation order: round-off; measured: printed);
//  - each particle's force (Eq. 3) equals the one-process force for the
//    same particle within 1e-9 of the largest force (the figure
//    for the gas): the force holds V_p grad p, a difference of pressures
//    near 1e5 Pa across a cell that differ by ~1 Pa, so the gas's
//    round-off (1e-16 of the pressure) grows by p / dp; measured 1.1e-12
//    (2-D) and 1.5e-11 (3-D);
//  - the drag on all particles of all ranks is minus the drag on the gas
//    to round-off (1e-12 of the sum of |drag|, as on one process).
#include <mpi.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "gas_fixture.hpp"
#include "ibdem/coupling/gas_particle_coupling.hpp"
#include "ibdem/util/mpi_env.hpp"
#include "field_difference.hpp"
#include "random_bed.hpp"
#include "rank_fields.hpp"

using namespace ibdem;

namespace {

int rank_of(double x, double L, int ranks) { return std::min(ranks - 1, static_cast<int>(x / L * ranks)); }

template <int D>
void coupling_case(std::array<int, D> n, std::size_t count) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  test::GasBox<D> b;
  b.n = n;
  const double L = 0.004;
  for (int a = 0; a < D; ++a) {
    b.lo[a] = 0;
    b.hi[a] = L * n[a] / n[0];
  }
  b.periodic[0] = true;
  b.s.gravity = {0, -9.81, 0};
  b.s.dt = 2e-5;
  b.s.tolerance = 1e-8;
  b.s.threads = 1;
  b.depth = 1e-4;
  Box box;
  box.periodic[0] = true;
  for (int a = 0; a < D; ++a) {
    box.lower[a] = b.lo[a] + (a == 0 ? 0.0 : 2e-4);
    box.upper[a] = b.hi[a] - (a == 0 ? 0.0 : 2e-4);
  }
  Particles<D> all = test::random_particles<D>(box, count, 40e-6, 60e-6, 0.05, 7);
  // A third of them next to a cut of 4 slabs (also a cut of 2): within a cell.
  const double h = L / n[0];
  for (std::size_t i = 0; i < all.size(); i += 3) {
    const int cut = 1 + static_cast<int>(i % 3);  // x = L/4, L/2, 3L/4
    all.x[i][0] = cut * L / 4 + h * (static_cast<double>(i % 7) / 3.5 - 1.0);
  }
  const std::vector<Vec<D>> x0 = all.x;
  std::vector<std::uint32_t> mine_rows;
  Particles<D> mine = all;
  auto move_and_split = [&](int k) {
    const double t = k * b.s.dt, r = 3e-4, omega = 400.0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      const double ph = omega * t + 0.7 * static_cast<double>(i);
      all.x[i] = x0[i];
      all.x[i][0] = std::fmod(x0[i][0] + r * std::cos(ph) + L, L);
      all.x[i][1] += r * std::sin(ph);
      all.v[i] = Vec<D>::zero();
      all.v[i][0] = -r * omega * std::sin(ph);
      all.v[i][1] = r * omega * std::cos(ph);
    }
    mine_rows.clear();
    for (std::uint32_t i = 0; i < all.size(); ++i)
      if (rank_of(all.x[i][0], L, ranks) == rank) mine_rows.push_back(i);
    mine = all;
    mine.keep(mine_rows);
  };
  move_and_split(0);
  GasSolver<D> gas_one(b.grid(), b.s, b.bc), gas_ranks(b.grid(), b.s, b.bc);
  GasParticleCoupling<D> one(gas_one.grid(), drag::DiFelice{}), divided(gas_ranks.grid(), drag::DiFelice{});
  divided.set_ranks(MPI_COMM_WORLD);
  gas_one.initialize(one.void_fraction(all, all.size()));
  gas_ranks.initialize(divided.void_fraction(mine, mine.size()));
  double worst_field = 0, worst_force = 0, worst_balance = 0;
  bool same = true;
  std::vector<Vec<D>> f_one, f_ranks;
  for (int k = 1; k <= 20; ++k) {
    move_and_split(k);
    const auto& e1 = one.void_fraction(all, all.size());
    const auto& e2 = divided.void_fraction(mine, mine.size());
    one.deposit_drag(all, all.size(), gas_one);
    divided.deposit_drag(mine, mine.size(), gas_ranks);
    same = same && test::same_on_every_rank(e2);
    worst_field = std::max(worst_field, test::max_relative_difference(e1, e2));
    for (int a = 0; a < D; ++a) {
      same = same && test::same_on_every_rank(divided.drag_coefficient()[a]) && test::same_on_every_rank(divided.drag_source()[a]);
      worst_field = std::max(worst_field, test::max_relative_difference(one.drag_coefficient()[a], divided.drag_coefficient()[a]));
      worst_field = std::max(worst_field, test::max_relative_difference(one.drag_source()[a], divided.drag_source()[a]));
    }
    gas_one.step({&e1, &one.drag_coefficient(), &one.drag_source()});
    gas_ranks.step({&e2, &divided.drag_coefficient(), &divided.drag_source()});
    one.particle_forces(all, all.size(), gas_one, f_one);
    divided.particle_forces(mine, mine.size(), gas_ranks, f_ranks);
    double fmax = 0, df = 0;
    for (const auto& f : f_one)
      for (int a = 0; a < D; ++a) fmax = std::max(fmax, std::abs(f[a]));
    for (std::size_t q = 0; q < mine_rows.size(); ++q)
      for (int a = 0; a < D; ++a) df = std::max(df, std::abs(f_ranks[q][a] - f_one[mine_rows[q]][a]));
    MPI_Allreduce(MPI_IN_PLACE, &df, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    worst_force = std::max(worst_force, df / fmax);
    const auto F = divided.gas_drag_field(gas_ranks);
    for (int a = 0; a < D; ++a) {
      double sums[2] = {0, 0};  // on this rank's particles, |.|
      for (const auto& d : divided.particle_drag()) {
        sums[0] += d[a];
        sums[1] += std::abs(d[a]);
      }
      MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
      double on_gas = 0;
      for (double v : F[a]) on_gas -= v * gas_ranks.grid().cell_volume();
      worst_balance = std::max(worst_balance, std::abs(sums[0] + on_gas) / sums[1]);
    }
  }
  if (rank == 0)
    std::printf("%d-D, %zu particles on %d ranks: fields %.2e of their largest, forces %.2e, drag balance %.2e\n", D,
                count, ranks, worst_field, worst_force, worst_balance);
  CHECK(same);
  CHECK(worst_field < 1e-13);
  CHECK(worst_force < 1e-9);
  CHECK(worst_balance < 1e-12);
}

}  // namespace

TEST_CASE("coupling with the particles divided between ranks equals one process", "[mpi][coupling]") {
  ensure_mpi();
  coupling_case<2>({24, 24}, 400);
  coupling_case<3>({12, 12, 12}, 600);
}
