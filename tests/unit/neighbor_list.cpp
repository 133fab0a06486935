// The linked-cell list against a brute-force O(N^2) search (Cabana's test
// pattern): on random configurations, with and without periodic axes, in
// 2-D and 3-D, every pair closer than R_i + R_j + skin is listed once.
#include <catch2/catch.hpp>
#include <set>

#include "ibdem/dem/neighbor_list.hpp"
#include "random_bed.hpp"

using namespace ibdem;

namespace {

template <int D>
void compare_with_brute_force(std::array<bool, 3> periodic, std::uint64_t seed) {
  Box box;
  box.lower = {0.0, -1e-3, 0.5e-3};
  box.upper = {2.1e-3, 1.3e-3, 2.9e-3};
  box.periodic = periodic;
  const double skin = 20e-6;
  Particles<D> p = test::random_particles<D>(box, D == 3 ? 3000 : 200, 30e-6, 70e-6, 0.0, seed);
  // Move some particles slightly out of the box: the list must wrap them.
  for (std::size_t i = 0; i < p.size(); i += 7)
    for (int k = 0; k < D; ++k)
      if (periodic[k]) p.x[i][k] += (i % 2 ? 1 : -1) * 0.3 * box.length(k);
  NeighborList<D> nl;
  nl.configure(box, 70e-6, skin);
  nl.build(p);

  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const std::uint32_t j = nl.partner[k];
      // The stored image shift must give the minimum-image separation.
      const Vec<D> d = p.x[j] + nl.image_shift(nl.shift[k]) - p.x[i];
      const double cut = p.radius[i] + p.radius[j] + skin;
      CHECK(dot(d, d) < cut * cut);
      const auto key = std::minmax(i, j);
      CHECK(listed.insert({key.first, key.second}).second);  // listed once
    }
  std::size_t brute = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      Vec<D> d = p.x[j] - p.x[i];
      for (int k = 0; k < D; ++k)
        if (periodic[k]) d[k] -= box.length(k) * std::round(d[k] / box.length(k));
      const double cut = p.radius[i] + p.radius[j] + skin;
      if (dot(d, d) < cut * cut) {
        ++brute;
        CHECK(listed.count({i, j}) == 1);
      }
    }
  CHECK(brute == listed.size());
  CHECK(brute > p.size() / 4);  // the configuration is dense enough to mean something
}

}  // namespace

TEST_CASE("neighbor list equals brute force, 3-D", "[unit][neighbor]") {
  const auto seed = GENERATE(1u, 2u, 3u);
  compare_with_brute_force<3>({false, false, false}, seed);
  compare_with_brute_force<3>({true, false, false}, seed);
  compare_with_brute_force<3>({true, true, true}, seed);
}

TEST_CASE("neighbor list equals brute force, 2-D", "[unit][neighbor]") {
  const auto seed = GENERATE(1u, 2u, 3u);
  compare_with_brute_force<2>({false, false, false}, seed);
  compare_with_brute_force<2>({true, false, false}, seed);
  compare_with_brute_force<2>({true, true, false}, seed);
}

TEST_CASE("cell sorting keeps every particle and groups them by cell", "[unit][neighbor]") {
  Box box;
  box.upper = {1e-3, 1e-3, 1e-3};
  box.periodic = {true, true, true};
  Particles<3> p = test::random_particles<3>(box, 400, 20e-6, 40e-6, 0.0, 9);
  NeighborList<3> nl;
  nl.configure(box, 40e-6, 10e-6);
  auto order = nl.cell_order(p);
  std::set<std::uint32_t> seen(order.begin(), order.end());
  CHECK(seen.size() == p.size());
  p.permute(order);
  for (std::size_t i = 0; i < p.size(); ++i) CHECK(p.id[i] == order[i]);
  // Grouped: along the new order the cells never decrease, so each cell's
  // particles are contiguous; and there is more than one cell.
  int cells = 1;
  for (std::size_t i = 1; i < p.size(); ++i) {
    INFO("particle " << i);
    CHECK(nl.cell_index(p.x[i - 1]) <= nl.cell_index(p.x[i]));
    cells += nl.cell_index(p.x[i - 1]) != nl.cell_index(p.x[i]);
  }
  CHECK(cells > 20);
}
