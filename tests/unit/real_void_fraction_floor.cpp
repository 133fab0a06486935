// The real void fraction beside a body (Eq. 20, eps = (eps_e - alpha) /
// (1 - alpha)) and its floor (issue 21, item 3: particle volume spread into
// cells a body fills). Two particles of radius 40 um, each at a cell centre
// of a 10 x 10 grid of 100 um cells (depth 100 um), so the hat weights put
// all of its volume (0.268 of the cell) into that cell: eps_e = 0.732 there.
// One cell is 75 % body (eps_e - alpha < 0: held at the 0.05 floor and
// counted), the other 50 % body (eps = 0.464: not floored); no cell's eps_e
// is floored. Exact counts: nothing here is approximate. This is
// coupling_at_bodies = "cell" (0.4's), where whole-cell weights allow it;
// "fluid" keeps the volume out of solid (verification/coupling_at_bodies.cpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "gas_fixture.hpp"
#include "ibdem/coupling/gas_particle_coupling.hpp"

using namespace ibdem;

TEST_CASE("cells where a body leaves no room for the particles' volume are counted at the floor", "[unit][coupling]") {
  test::GasBox<2> b;
  b.n = {10, 10};
  b.lo = {0.0, 0.0};
  b.hi = {1e-3, 1e-3};
  b.depth = 1e-4;
  GasSolver<2> gas = b.make();
  const GasGrid<2>& g = gas.grid();
  Particles<2> p;
  p.add({0.25e-3, 0.45e-3}, Vec<2>::zero(), 0.0, 40e-6, 2500, 0, 0);  // the centre of cell (2, 4)
  p.add({0.65e-3, 0.45e-3}, Vec<2>::zero(), 0.0, 40e-6, 2500, 0, 1);  // the centre of cell (6, 4)
  std::vector<double> alpha(g.total, 0.0);
  auto cell_of = [&](const Vec<2>& x) {
    const Stencil<2> st = grid_stencil(g, x);
    int best = 0;
    for (int c = 1; c < Stencil<2>::kCorners; ++c)
      if (st.w[c] > st.w[best]) best = c;
    REQUIRE(st.w[best] == Approx(1.0).margin(1e-12));
    return st.idx[best];
  };
  alpha[cell_of(p.x[0])] = 0.75;
  alpha[cell_of(p.x[1])] = 0.5;
  GasParticleCoupling<2> cpl(g, drag::DiFelice{}, 0.05, void2d::Model::Slab, atbodies::Model::Cell);
  cpl.set_solid_fraction(&alpha);
  const auto& eps = cpl.void_fraction(p, p.size());
  const double eps_e = 1 - 4.0 / 3.0 * M_PI * std::pow(40e-6, 3) / g.cell_volume();
  CHECK(eps[cell_of(p.x[0])] == Approx(eps_e).epsilon(1e-12));
  CHECK(cpl.floored_cells() == 0);
  cpl.deposit_drag(p, p.size(), gas);
  CHECK(cpl.real_floored_cells() == 1);
  CHECK(cpl.max_real_floored_cells() == 1);
  alpha[cell_of(p.x[0])] = 0.0;  // the body moved away
  cpl.deposit_drag(p, p.size(), gas);
  CHECK(cpl.real_floored_cells() == 0);
  CHECK(cpl.max_real_floored_cells() == 1);  // the run's worst stays
}
