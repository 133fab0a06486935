// Steady flow past a fixed circular cylinder at Re = 40 through the
// immersed boundary (Eqs. 21-27): drag coefficient and recirculation
// length against the literature band (tests/verification/data/
// cylinder_re40.csv), on two grids, D/h = 5 and 10, in a 50 D x 40 D
// domain (inflow 15 D upstream, slip walls: blockage 2.5 %).
#include <catch2/catch.hpp>
#include <cstdio>

#include "csv_data.hpp"
#include "ibm/cylinder_flow.hpp"

using namespace ibdem;

TEST_CASE("flow past a cylinder at Re = 40: C_D and L/D on refined grids", "[ibm][validation]") {
  double cd_lo = 0, cd_hi = 0, l_lo = 0, l_hi = 0;
  for (const auto& r : test::read_csv(IBDEM_TEST_DATA "/verification/data/cylinder_re40.csv")) {
    if (r.at("quantity") == "cd") { cd_lo = std::stod(r.at("low")); cd_hi = std::stod(r.at("high")); }
    if (r.at("quantity") == "recirculation") { l_lo = std::stod(r.at("low")); l_hi = std::stod(r.at("high")); }
  }
  std::printf("D/h  cells    steps  C_D     change/10 D/U  L/D    wall s\n");
  test::CylinderFlowResult coarse, fine;
  for (int q : {5, 10}) {
    // 40 D/U: the drag settles to 0.2-0.6 % over the last 10 D/U.
    const test::CylinderFlowResult r = test::cylinder_flow(q, 40, 40, 2, 0.25, 50, 40, 15);
    std::printf("%3d  %7zu  %5ld  %.4f  %.2e       %.3f  %.0f\n", q, r.cells, r.steps, r.cd, r.cd_change,
                r.recirculation, r.wall_seconds);
    (q == 5 ? coarse : fine) = r;
  }
  // Steady and symmetric.
  CHECK(fine.cd_change < 0.01);
  CHECK(std::abs(fine.cl) < 1e-3);
  // Converging from above (the smeared surface makes the body look bigger).
  CHECK(fine.cd < coarse.cd);
  // The finest grid run: C_D in the literature band, and L/D.
  CHECK(fine.cd >= cd_lo);
  CHECK(fine.cd <= cd_hi);
  CHECK(fine.recirculation >= l_lo);
  CHECK(fine.recirculation <= l_hi);
}
