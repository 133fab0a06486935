// The 2-D void fraction models (coupling/void_fraction_2d.hpp, issue 21):
// "slab" and "hoomans" on a hexagonal close packing of equal discs, whose
// values are known in closed form:
// - hoomans: the discs' area fraction pi / (2 sqrt 3) maps onto the
//   spheres' close packing, eps = 1 - pi / (3 sqrt 2) = 0.25952 (the
//   conversion's design; Hoomans et al. 1996), to round-off;
// - slab (depth = d): spheres of radius r at the discs' density 1 / (2
//   sqrt 3 r^2) in a slab 2 r deep: eps = 1 - pi / (3 sqrt 3) = 0.39540.
// Coupling test: a periodic 10 x 10 grid filled with the packing (20 discs
// per cell row, 10 rows per cell, commensurate with the cells, so the
// hat-weight spreading gives every cell the same share): every cell equal
// to the closed form to round-off (1e-12; measured 4e-16).
#include <catch2/catch.hpp>
#include <cmath>

#include "ibdem/coupling/gas_particle_coupling.hpp"

using namespace ibdem;

TEST_CASE("Hoomans' conversion maps hexagonal discs onto close-packed spheres", "[unit][coupling]") {
  const double eps_2d = 1 - M_PI / (2 * std::sqrt(3.0));
  CHECK(void2d::hoomans(eps_2d) == Approx(1 - M_PI / (3 * std::sqrt(2.0))).epsilon(1e-14));
  CHECK(void2d::hoomans(1.0) == 1.0);
  CHECK(void2d::hoomans(0.9) > 0.9);  // a dilute plane is more void in 3-D (exponent 3/2)
}

TEST_CASE("2-D void fraction of a close-packed layer: slab and hoomans", "[unit][coupling]") {
  const double r = 50e-6, dx = 2 * r, dy = std::sqrt(3.0) * r;
  const int per_x = 20, per_y = 10, cells = 10;  // discs per cell along x, rows per cell along y
  const double hx = per_x * dx, hy = per_y * dy;
  GasGrid<2> grid({cells, cells}, {0.0, 0.0}, {cells * hx, cells * hy}, {true, true}, 2 * r);
  Particles<2> p;
  std::int64_t id = 0;
  for (int j = 0; j < per_y * cells; ++j)
    for (int i = 0; i < per_x * cells; ++i)
      p.add({(i + 0.5 * (j % 2) + 0.25) * dx, (j + 0.5) * dy}, {0.0, 0.0}, 0.0, r, 2500, 0, id++);
  for (const auto& [model, expect] : {std::pair{void2d::Model::Slab, 1 - M_PI / (3 * std::sqrt(3.0))},
                                      std::pair{void2d::Model::Hoomans, 1 - M_PI / (3 * std::sqrt(2.0))}}) {
    GasParticleCoupling<2> cpl(grid, drag::DiFelice{}, 0.05, model);
    const auto& eps = cpl.void_fraction(p, p.size());
    double mean = 0, worst = 0;
    for (std::size_t c : grid.interior()) {
      mean += eps[c];
      worst = std::max(worst, std::abs(eps[c] - expect));
    }
    mean /= grid.cells;
    INFO((model == void2d::Model::Slab ? "slab" : "hoomans") << ": mean " << mean << ", expected " << expect
                                                            << ", worst cell off by " << worst);
    CHECK(worst < 1e-12);
    CHECK(mean == Approx(expect).epsilon(1e-12));
  }
}
