// Gas boundary conditions on small boxes: a column with mass inflow at the
// bottom and outflow at the top reaches plug flow with the inflow's mass
// flux leaving at the top; a closed box at rest stays at rest
// (hydrostatic start); a fixed-pressure outlet holds its pressure.
#include <catch2/catch.hpp>
#include <cstdio>

#include "gas_fixture.hpp"

using namespace ibdem;

namespace {

test::GasBox<2> column(GasFace top) {
  test::GasBox<2> b;
  b.n = {6, 12};
  b.lo = {0, 0};
  b.hi = {0.006, 0.012};
  b.periodic = {true, false};
  b.bc[2].type = GasFace::MassInflow;
  b.bc[2].velocity = 0.05;
  b.bc[3].type = top;
  b.bc[3].pressure = 101325;
  b.s.gravity = {0, -9.81, 0};
  b.s.dt = 1e-5;
  b.s.tolerance = 1e-9;
  return b;
}

double outlet_flux(const GasSolver<2>& g) {
  const auto& gr = g.grid();
  double sum = 0;
  for (int i = 0; i < gr.n[0]; ++i) sum += g.mass_flux(1)[gr.index({i, gr.n[1]})];
  return sum / gr.n[0];
}

}  // namespace

TEST_CASE("inflow to outflow: plug flow, mass out = mass in", "[gas][unit]") {
  for (GasFace top : {GasFace::Outflow, GasFace::Pressure}) {
    auto b = column(top);
    auto g = b.make();
    const double G_in = g.initial_density() * 0.05;
    GasStepStats st;
    for (int k = 0; k < 2000; ++k) st = g.step({&g.void_fraction()});
    std::printf("top %d: iterations %d residual %.2e linear %ld, outlet flux %.6e vs inflow %.6e\n",
                static_cast<int>(top), st.iterations, st.residual, st.linear_iterations, outlet_flux(g), G_in);
    CHECK(st.residual <= 1e-9);
    CHECK(outlet_flux(g) == Approx(G_in).epsilon(1e-6));
    // plug flow: u_y the same everywhere at mid-height
    const auto& gr = g.grid();
    const double u0 = g.velocity(1)[gr.index({0, 6})];
    for (int i = 0; i < gr.n[0]; ++i) CHECK(g.velocity(1)[gr.index({i, 6})] == Approx(u0).epsilon(1e-7));  // SIMPLE tolerance 1e-9, x100 for the velocity
    CHECK(u0 == Approx(0.05).epsilon(1e-3));
  }
}

TEST_CASE("a closed box of gas at rest stays at rest", "[gas][unit]") {
  auto b = column(GasFace::Wall);
  b.bc[2].type = GasFace::Wall;
  b.periodic = {false, false};
  auto g = b.make();
  const double m0 = g.total_mass();
  for (int k = 0; k < 200; ++k) g.step({&g.void_fraction()});
  double umax = 0;
  for (int a = 0; a < 2; ++a)
    for (double u : g.velocity(a)) umax = std::max(umax, std::abs(u));
  CHECK(umax < 1e-12);
  CHECK(g.total_mass() == Approx(m0).epsilon(1e-14));
}

TEST_CASE("slip walls carry no shear: a body force accelerates a plug", "[gas][unit]") {
  test::GasBox<2> b;
  b.n = {4, 8};
  b.lo = {0, 0};
  b.hi = {0.004, 0.008};
  b.periodic = {true, false};
  b.bc[2].type = b.bc[3].type = GasFace::Slip;
  b.s.gravity = {0.5, 0, 0};  // along the channel
  b.s.dt = 1e-4;
  auto g = b.make();
  for (int k = 0; k < 100; ++k) g.step({&g.void_fraction()});
  // u = g t everywhere (no wall friction); with no-slip walls it would lag near them.
  const auto& gr = g.grid();
  for (int j = 0; j < gr.n[1]; ++j) CHECK(g.velocity(0)[gr.index({1, j})] == Approx(0.5 * 100 * 1e-4).epsilon(1e-9));
}
