// DEM particles divided between MPI ranks (issue 19, parallel/particle_halo.hpp)
// against the same bed stepped by one process. Run under mpirun with 1, 2
// and 4 ranks (tests/CMakeLists.txt: mpi_dem_decomposition_N).
//
// The bed: 2,900 spheres (d = 100 um +- 5 %, soft glass, friction 0.3,
// rolling friction 0.1) jittered on a lattice in a box periodic along x
// (the split axis: the longest across gravity) with walls on y and z,
// thrown about at up to 0.5 m/s under gravity, 500 DEM steps of 0.2 x the
// Rayleigh step: about 20 neighbor-list rebuilds, and particles cross every
// cut and the periodic seam, so migration with contact histories (pairs,
// walls, rolling springs) and ghosts on both sides are all exercised.
//
// Tolerance: 1e-9 m on every position (the issue's). The ranks sum each
// particle's forces in another order than one process does, so the states
// differ by round-off, which the collisions amplify; measured: printed as
// "max |dx|" (7e-17 m on 2, 3 and 4 ranks; with the history of migrating
// pairs left behind it is 1.5e-7 m). With one rank and one thread
// distribute() must change nothing at all (exact).
#include <mpi.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>

#include "dem_fixture.hpp"
#include "ibdem/dem/checkpoint_pieces.hpp"
#include "ibdem/io/checkpoint_file.hpp"
#include "ibdem/parallel/particle_scatter.hpp"
#include "ibdem/parallel/slab_split.hpp"
#include "ibdem/util/mpi_env.hpp"

namespace {

using namespace ibdem;

struct Bed {
  Particles<3> p;
  Box box;
  std::vector<FlatWall> walls;
  MaterialTable mat;
  DemRun run;
  Vec<3> g{0.0, 0.0, -9.81};
};

Bed make_bed() {
  Bed b;
  const double d = 100e-6, pitch = 110e-6;
  const int nx = 29, ny = 10, nz = 10;
  b.box.lower = {0.0, 0.0, 0.0};
  b.box.upper = {nx * pitch, ny * pitch, 2.0 * nz * pitch};
  b.box.periodic = {true, false, false};
  const MaterialSpec glass = test::material(5e7, 0.3, 2500);
  b.mat = test::two_materials(glass, glass, 0.3, 0.05, 0.1);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::int64_t id = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double r = 0.5 * d * (1 + 0.05 * u(rng));
        const Vec<3> x{(i + 0.5) * pitch + 2e-6 * u(rng), (j + 0.5) * pitch + 2e-6 * u(rng),
                       (k + 0.5) * pitch + 2e-6 * u(rng)};
        const Vec<3> v{0.5 * u(rng), 0.3 * u(rng), 0.3 * u(rng)};
        b.p.add(x, v, Spin<3>{100 * u(rng), 100 * u(rng), 100 * u(rng)}, r, glass.density, 0, id++);
      }
  for (int a = 1; a < 3; ++a)
    for (int side : {-1, 1}) b.walls.push_back({a, side, side < 0 ? b.box.lower[a] : b.box.upper[a], 1});
  const double rmin = 0.5 * d * 0.95;
  b.run = {0.2 * rayleigh_time_step(rmin, glass.density, glass.youngs_modulus, glass.poisson_ratio), 0.2 * rmin, 1};
  return b;
}

DemSolver<3> solver(const Bed& b) { return DemSolver<3>(b.p, b.mat, b.box, b.walls, b.g, dem_defaults(), b.run); }

}  // namespace

TEST_CASE("a bed stepped on N ranks ends where one process puts it, within 1e-9 m", "[mpi][dem]") {
  ensure_mpi();
  // Each rank with one thread, and with two (OpenMP inside a rank: the
  // ghost exchange runs on the main thread between barriers).
  const int threads = GENERATE(1, 2);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const Bed bed = make_bed();
  const int steps = 500;

  DemSolver<3> serial = solver(bed);
  for (int s = 0; s < steps; ++s) serial.step();

  Bed threaded = bed;
  threaded.run.threads = threads;
  DemSolver<3> par = solver(threaded);
  const int axis = slab_axis<3>(bed.box, bed.g);
  REQUIRE(axis == 0);
  double rmax = 0;
  for (double r : bed.p.radius) rmax = std::max(rmax, r);
  const SlabSplit split = balanced_slabs<3>(bed.box, axis, bed.p.x, ranks, 2 * (2 * rmax + bed.run.skin));
  par.distribute(MPI_COMM_WORLD, split);
  std::vector<std::int64_t> first;
  for (std::size_t i = 0; i < par.owned(); ++i) first.push_back(par.particles().id[i]);
  for (int s = 0; s < steps; ++s) par.step();

  // Every particle once, on the rank of its slab.
  const auto& p = par.particles();
  std::uint64_t n = par.owned(), total = 0, moved = 0;
  MPI_Allreduce(&n, &total, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  CHECK(total == bed.p.size());
  std::sort(first.begin(), first.end());
  double worst = 0, worst_v = 0;
  const double L = bed.box.length(0);
  for (std::size_t i = 0; i < par.owned(); ++i) {
    const std::uint32_t k = serial.index_of(p.id[i]);
    Vec<3> d = p.x[i] - serial.particles().x[k];
    d[0] -= L * std::round(d[0] / L);  // either may have wrapped at its last rebuild
    worst = std::max(worst, norm(d));
    worst_v = std::max(worst_v, norm(p.v[i] - serial.particles().v[k]));
    moved += !std::binary_search(first.begin(), first.end(), p.id[i]);
  }
  double all_worst = 0, all_worst_v = 0;
  std::uint64_t all_moved = 0;
  MPI_Allreduce(&worst, &all_worst, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(&worst_v, &all_worst_v, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(&moved, &all_moved, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  // The walls' load, summed over the ranks, against one process's.
  const auto loads = par.total_wall_loads();
  double load_err = 0, load_scale = 0;
  for (std::size_t w = 0; w < loads.size(); ++w) {
    load_err = std::max(load_err, norm(loads[w].impulse - serial.wall_loads()[w].impulse));
    load_scale = std::max(load_scale, norm(serial.wall_loads()[w].impulse));
  }
  if (rank == 0)
    std::printf("%d ranks x %d threads: %llu particles, %d rebuilds, %llu changed rank; max |dx| %.3g m, max |dv| %.3g m/s, "
                "wall impulse %.3g relative\n",
                ranks, threads, static_cast<unsigned long long>(total), par.neighbor_builds(),
                static_cast<unsigned long long>(all_moved), all_worst, all_worst_v, load_err / load_scale);
  CHECK(par.neighbor_builds() >= 10);
  if (ranks == 1 && threads == 1) {
    CHECK(all_worst == 0.0);  // distribute() on one rank is nothing
    CHECK(all_worst_v == 0.0);
  } else {
    if (ranks > 1) CHECK(all_moved > 20);  // migration was exercised
    CHECK(all_worst < 1e-9);
    CHECK(load_err <= 1e-9 * load_scale);
  }
}

// A checkpoint on several ranks is written by rank 0 from pieces fetched
// from every rank (dem/checkpoint_pieces.hpp): rows by id range, pair
// springs rank by rank. Written with pieces of ~1 kB (a few particles or
// records each: hundreds of requests, none on a chunk's edge) and of 64 MB
// (one of each), every entry must be the same bytes; each rank's own
// particles (fields and rows) must be in the file at their ids; and every
// pair spring of every rank must be there once.
TEST_CASE("a checkpoint fetched in small pieces or in one is the same file", "[mpi][dem][restart]") {
  ensure_mpi();
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (ranks == 1) {
    SUCCEED("one rank writes its checkpoint whole (save_state)");
    return;
  }
  const Bed bed = make_bed();
  DemSolver<3> par = solver(bed);
  double rmax = 0;
  for (double r : bed.p.radius) rmax = std::max(rmax, r);
  par.distribute(MPI_COMM_WORLD, balanced_slabs<3>(bed.box, 0, bed.p.x, ranks, 2 * (2 * rmax + bed.run.skin)));
  for (int s = 0; s < 200; ++s) par.step();
  const auto loads = par.total_wall_loads();
  const std::string dir = "mpi_checkpoint_pieces_" + std::to_string(ranks);
  if (rank == 0) std::filesystem::create_directories(dir);
  const std::uint64_t mine = par.pair_record_count();
  std::uint64_t records = 0;
  MPI_Allreduce(&mine, &records, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  CHECK(records > 200);  // springs to check (389 after the 200 steps: ~30 pieces of ~1 kB)
  for (const std::size_t bytes : {std::size_t{1000}, std::size_t{64} << 20}) {
    CheckpointPieces<3> pieces(par);
    if (rank == 0) {
      CheckpointWriter w(dir + "/pieces_" + std::to_string(bytes) + ".h5");
      par.save_gathered(w, pieces, loads, bytes);
      w.commit();
      pieces.end();
    } else {
      pieces.serve();
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
  const CheckpointReader small(dir + "/pieces_1000.h5"), one(dir + "/pieces_" + std::to_string(std::size_t{64} << 20) + ".h5");
  if (rank == 0) {
    REQUIRE(small.names() == one.names());
    for (const auto& name : one.names()) {
      INFO(name);
      CHECK(small.bytes(name) == one.bytes(name));
    }
  }
  // Every particle once, in id order; this rank's own fields and rows (the
  // last D values: the position at the last build) at their ids.
  const std::vector<std::int64_t> file_id = small.read_integers("dem/particles/id");
  REQUIRE(file_id.size() == bed.p.size());
  for (std::size_t k = 0; k < file_id.size(); ++k) REQUIRE(file_id[k] == static_cast<std::int64_t>(k));
  const std::vector<double> xb = small.read_doubles("dem/neighbor/build_positions", 3);
  const std::vector<double> x = small.read_doubles("dem/particles/x", 3), f = small.read_doubles("dem/particles/f", 3);
  const std::vector<std::int64_t> mat = small.read_integers("dem/particles/material");
  REQUIRE(xb.size() == 3 * bed.p.size());
  const int width = par.checkpoint_row_width();
  std::vector<double> row;
  std::size_t wrong = 0;
  for (std::uint32_t i = 0; i < par.owned(); ++i) {
    row.clear();
    par.append_checkpoint_rows(&i, 1, row);
    const std::int64_t id = par.particles().id[i];
    for (int k = 0; k < 3; ++k) {
      wrong += row[width - 3 + k] != xb[3 * id + k];
      wrong += par.particles().x[i][k] != x[3 * id + k] || par.particles().f[i][k] != f[3 * id + k];
    }
    wrong += par.particles().material[i] != mat[id];
  }
  CHECK(wrong == 0);
  // Every rank's pair springs, each once.
  const std::vector<std::int64_t> ids = small.read_integers("dem/contacts/records/ids");
  REQUIRE(ids.size() == 2 * records);
  std::set<std::pair<std::int64_t, std::int64_t>> in_file;
  for (std::size_t k = 0; k < records; ++k) in_file.insert({ids[2 * k], ids[2 * k + 1]});
  CHECK(in_file.size() == records);
  std::vector<PairRecord<3>> own;
  std::size_t from = 0, missing = 0;
  par.pair_records(from, SIZE_MAX, own);
  REQUIRE(own.size() == mine);
  for (const auto& r : own) missing += !in_file.count({r.a, r.b});
  CHECK(missing == 0);
}

// Under mpirun rank 0 alone makes the particle set and hands every rank its
// slab's part (parallel/particle_scatter.hpp): each rank must end with
// exactly the particles a rank keeping its slab of the whole set keeps
// (ParticleHalo::owned_of: the set's order), every field the same bytes,
// whether the rows travel 37 at a time (many messages, none on a field's
// edge) or in one message; the split itself is rank 0's on every rank.
TEST_CASE("a set made on rank 0 reaches every rank as its slab's part, field for field", "[mpi][dem]") {
  ensure_mpi();
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const Bed bed = make_bed();  // every rank makes it here, as the reference
  double rmax = 0;
  for (double r : bed.p.radius) rmax = std::max(rmax, r);
  SlabSplit split;
  if (rank == 0) split = balanced_slabs<3>(bed.box, 0, bed.p.x, ranks, 2 * (2 * rmax + bed.run.skin));
  broadcast_split(MPI_COMM_WORLD, split);
  const SlabSplit ref = balanced_slabs<3>(bed.box, 0, bed.p.x, ranks, 2 * (2 * rmax + bed.run.skin));
  CHECK(split.axis == ref.axis);
  CHECK(split.ranks == ranks);
  CHECK(split.periodic == ref.periodic);
  CHECK(split.cut == ref.cut);
  std::vector<std::uint32_t> own;
  for (std::uint32_t i = 0; i < bed.p.size(); ++i)
    if (ref.owner(bed.p.x[i][ref.axis]) == rank) own.push_back(i);
  Particles<3> expect = bed.p;
  expect.keep(own);
  for (const std::size_t chunk : {std::size_t{37}, std::size_t{1} << 20}) {
    INFO("rows per message " << chunk << ", rank " << rank << " of " << ranks);
    Particles<3> p;
    if (rank == 0) p = bed.p;  // the others start empty
    scatter_particles(MPI_COMM_WORLD, split, p, chunk);
    REQUIRE(p.size() == expect.size());
    if (ranks > 1) CHECK(p.size() < bed.p.size());
    int fields = 0;
    Particles<3>::for_each_field(p, [&](const ParticleField& f, const auto& a) {
      Particles<3>::for_each_field(expect, [&](const ParticleField& g, const auto& b) {
        if (std::string(f.name) != g.name) return;
        ++fields;
        INFO(f.name);
        REQUIRE(a.size() == b.size());
        CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
      });
    });
    CHECK(fields == 12);
    std::uint64_t mine = p.size(), all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    CHECK(all == bed.p.size());
  }
}
