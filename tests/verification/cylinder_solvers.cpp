// The pressure solver does not change the answer: flow past a cylinder at
// Re = 40 (D/h = 5, 50 D x 40 D, the validation test's coarse grid, 40
// convective times) with the multigrid and with 0.4's BiCGSTAB. Both
// solve each correction to the same residual, so C_D and the wake length
// must agree to 0.5 % (the bound); the SIMPLE tolerance 1e-7
// makes the difference a few 1e-6 of C_D.
#include <catch2/catch.hpp>
#include <cstdio>

#include "ibm/cylinder_flow.hpp"

using namespace ibdem;

TEST_CASE("cylinder at Re 40: multigrid and BiCGSTAB give the same C_D", "[ibm][gas][linear]") {
  const auto mg = test::cylinder_flow(5, 40, 40, 2, 0.25, 50, 40, 15, LinearSolverKind::Multigrid);
  const auto bi = test::cylinder_flow(5, 40, 40, 2, 0.25, 50, 40, 15, LinearSolverKind::Bicgstab);
  std::printf("multigrid: C_D %.6f  L/D %.4f  %.1f s\n", mg.cd, mg.recirculation, mg.wall_seconds);
  std::printf("bicgstab:  C_D %.6f  L/D %.4f  %.1f s\n", bi.cd, bi.recirculation, bi.wall_seconds);
  std::printf("relative difference of C_D %.2e\n", std::abs(mg.cd - bi.cd) / bi.cd);
  CHECK(mg.cd == Approx(bi.cd).epsilon(0.005));
  CHECK(mg.recirculation == Approx(bi.recirculation).epsilon(0.005));
}
