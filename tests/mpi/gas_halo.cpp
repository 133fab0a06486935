// The gas grid divided into slabs (parallel/gas_halo.hpp) against the
// whole grid on one process. Run under mpirun with 1, 2 and 4 ranks
// (tests/CMakeLists.txt: mpi_gas_halo_N).
//
// 2-D and 3-D grids, cut along the first and the last axis, periodic and
// walled, shares even and uneven (each at least the two ghost layers a
// halo one rank deep needs). A whole field W holds distinct values in
// every entry, with its ghost planes along a periodic axis the wrapped
// interior (as the solver's periodic fill leaves them). Checked, exactly
// (the halo copies values, so nothing but equality is right):
//  - fill(): a rank's part with the planes beyond its cuts overwritten,
//    once filled, is W's part, ghost planes included; a stencil reaching
//    two cells either way along the axis (the TVD convection's reach)
//    then gives on every interior cell the whole grid's value;
//  - gather(): the parts put together on rank 0 are W;
//  - add_back(): every rank spreads weights from its cells two planes
//    either way (into its ghost planes where they straddle a cut, as the
//    coupling's hat weights do); handed back they equal the same
//    spreading on the whole grid with the periodic wrap folded in
//    (integer weights: the sums are exact in any order);
//  - a share thinner than the ghost layers is refused, naming it.
#include <mpi.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "ibdem/parallel/gas_halo.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/mpi_env.hpp"

using namespace ibdem;

namespace {

constexpr int kG = GasGrid<2>::kGhost;

template <int D>
GasGrid<D> grid(std::array<int, D> n, std::array<bool, D> periodic) {
  std::array<double, D> lo{}, hi{};
  for (int a = 0; a < D; ++a) {
    lo[a] = -0.01 * (a + 1);
    hi[a] = lo[a] + 1e-3 * n[a];
  }
  return GasGrid<D>(n, lo, hi, periodic, 1e-4);
}

// The shares of `cells` cells between `ranks`: even, or uneven (rank 0
// the fewest, kGhost, the rest spread over the others).
std::vector<int> shares(int cells, int ranks, bool uneven) {
  std::vector<int> first(ranks + 1, 0);
  first[ranks] = cells;
  if (uneven && ranks > 1) {
    first[1] = kG;
    for (int r = 2; r < ranks; ++r) first[r] = kG + (r - 1) * (cells - kG) / (ranks - 1);
  } else {
    for (int r = 1; r < ranks; ++r) first[r] = r * cells / ranks;
  }
  return first;
}

// Coordinate of storage index k along axis a (-kGhost .. n + kGhost).
template <int D>
int along(const GasGrid<D>& g, std::size_t k, int a) {
  return g.coords(k)[a];
}

// W: distinct values; ghost planes along a periodic `axis` the wrap.
template <int D>
std::vector<double> whole_field(const GasGrid<D>& g, int axis) {
  std::vector<double> w(g.total);
  for (std::size_t k = 0; k < g.total; ++k) w[k] = 0.5 + static_cast<double>(k) * 1.25;
  if (g.periodic[axis]) {
    const int n = g.n[axis];
    for (std::size_t k = 0; k < g.total; ++k) {
      auto c = g.coords(k);
      if (c[axis] < 0 || c[axis] >= n) {
        c[axis] = (c[axis] + n) % n;
        w[k] = w[g.index(c)];
      }
    }
  }
  return w;
}

// Integer weights spread from each interior cell (of `g`, a part or the
// whole; `gid`: the domain's index of the cell) to its planes -2 .. 2.
template <int D>
void spread(const GasGrid<D>& g, int axis, std::vector<double>& f) {
  const int w[5] = {1, 3, 5, 3, 1};
  for (std::size_t c : g.interior()) {
    auto i = g.coords(c);
    std::array<int, D> gid = i;
    for (int a = 0; a < D; ++a) gid[a] += g.first[a];
    double q = 1;
    for (int a = 0; a < D; ++a) q += (a + 2) * gid[a];
    for (int d = -2; d <= 2; ++d) {
      auto j = i;
      j[axis] += d;
      f[g.index(j)] += w[d + 2] * q;
    }
  }
}

template <int D>
void check_halo(std::array<int, D> n, std::array<bool, D> periodic, int axis, bool uneven) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const GasGrid<D> whole = grid<D>(n, periodic);
  const GasHalo<D> halo(whole, SystemRanks{MPI_COMM_WORLD, axis, shares(n[axis], ranks, uneven)});
  const GasGrid<D>& loc = halo.local();
  const int nl = loc.n[axis];
  INFO(D << "-D, axis " << axis << (periodic[axis] ? " periodic" : " walled") << (uneven ? ", uneven" : "")
         << ", rank " << rank << " of " << ranks << " with " << nl << " planes");
  const std::vector<double> W = whole_field(whole, axis);

  // fill()
  const std::vector<double> expect = halo.part(W);
  std::vector<double> f = expect;
  for (std::size_t k = 0; k < loc.total; ++k) {
    const int c = along(loc, k, axis);
    if ((c < 0 && halo.cut_below()) || (c >= nl && halo.cut_above())) f[k] = -1e30;
  }
  halo.fill(f);
  CHECK(f == expect);
  // The stencil: f[+2] - 2 f[+1] + 3 f[0] - 2 f[-1] + f[-2] along the axis.
  const auto stencil = [&](const GasGrid<D>& g, const std::vector<double>& v, std::size_t c) {
    const std::ptrdiff_t s = g.stride[axis];
    return v[c + 2 * s] - 2 * v[c + s] + 3 * v[c] - 2 * v[c - s] + v[c - 2 * s];
  };
  bool same = true;
  for (std::size_t c : loc.interior()) {
    auto gi = loc.coords(c);
    gi[axis] += loc.first[axis];
    same = same && stencil(loc, f, c) == stencil(whole, W, whole.index(gi));
  }
  CHECK(same);

  // gather()
  const std::vector<double> back = halo.gather(f);
  if (rank == 0) CHECK(back == W);

  // add_back()
  std::vector<double> mine(loc.total, 0.0), ref(whole.total, 0.0);
  spread(loc, axis, mine);
  spread(whole, axis, ref);
  if (halo.divided() && whole.periodic[axis]) {  // fold the wrap, as the solver's periodic sum does
    for (std::size_t k = 0; k < whole.total; ++k) {
      auto c = whole.coords(k);
      if (c[axis] < 0 || c[axis] >= n[axis]) {
        const double v = ref[k];
        ref[k] = 0;
        c[axis] = (c[axis] + n[axis]) % n[axis];
        ref[whole.index(c)] += v;
      }
    }
  }
  const std::vector<double> before = mine;
  halo.add_back(mine);
  if (!halo.divided()) {
    CHECK(mine == before);  // one share: nothing crosses
  } else {
    const std::vector<double> want = halo.part(ref);
    bool ok = true;
    for (std::size_t k = 0; k < loc.total; ++k) {
      const int c = along(loc, k, axis);
      const bool cut_ghost = (c < 0 && halo.cut_below()) || (c >= nl && halo.cut_above());
      ok = ok && (cut_ghost ? mine[k] == 0.0 : mine[k] == want[k]);
    }
    CHECK(ok);
  }
}

template <int D>
void check_all(std::array<int, D> n) {
  for (int axis : {0, D - 1})
    for (bool per : {true, false})
      for (bool uneven : {false, true}) {
        std::array<bool, D> periodic{};
        periodic[axis] = per;
        periodic[(axis + 1) % D] = !per;
        check_halo<D>(n, periodic, axis, uneven);
      }
}

}  // namespace

TEST_CASE("the gas grid's halo across rank cuts equals the whole grid's fields", "[mpi][gas][halo]") {
  ensure_mpi();
  check_all<2>({16, 13});
  check_all<3>({9, 8, 11});
}

TEST_CASE("a gas slab thinner than its ghost layers is refused", "[mpi][gas][halo]") {
  ensure_mpi();
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const GasGrid<2> whole = grid<2>({16, 13}, {true, false});
  if (ranks == 1) {
    CHECK_NOTHROW(GasHalo<2>(whole, SystemRanks{MPI_COMM_WORLD, 0, {0, 16}}));
    return;
  }
  std::vector<int> first = shares(16, ranks, false);
  first[1] = 1;  // rank 0: one cell
  CHECK_THROWS_WITH(GasHalo<2>(whole, SystemRanks{MPI_COMM_WORLD, 0, first}),
                    Catch::Contains("rank 0's share is 1 cells") && Catch::Contains("2 ghost layers"));
  if (ranks != 2)
    CHECK_THROWS_WITH(GasHalo<2>(whole, SystemRanks{MPI_COMM_WORLD, 0, {0, 8, 16}}),
                      Catch::Contains("2 shares for " + std::to_string(ranks) + " ranks"));
}
