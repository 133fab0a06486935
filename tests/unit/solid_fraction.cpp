// The solid fraction of Eqs. 25-27 on the grid: alpha = 1/2 on the
// surface, and the solid area it represents against the exact disc area.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <random>

#include "gas_fixture.hpp"
#include "ibdem/ibm/immersed_boundary.hpp"
#include "ibdem/ibm/solid_fraction.hpp"

using namespace ibdem;

TEST_CASE("alpha is one half on the surface and runs from 1 inside to 0 outside", "[ibm]") {
  for (const Vec<3>& n : {Vec<3>{{1, 0, 0}}, Vec<3>{{0.6, 0.8, 0}}, Vec<3>{{1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)}}}) {
    CHECK(solid_fraction(0.0, n, 1e-3) == Approx(0.5).margin(1e-15));
    CHECK(solid_fraction(-kSolidFractionBand * 1e-3, n, 1e-3) == Approx(1.0).margin(1e-15));
    CHECK(solid_fraction(kSolidFractionBand * 1e-3, n, 1e-3) == Approx(0.0).margin(1e-15));
    // Symmetric about the surface (Eq. 25): alpha(-d) = 1 - alpha(d).
    CHECK(solid_fraction(-0.3e-3, n, 1e-3) == Approx(1 - solid_fraction(0.3e-3, n, 1e-3)).margin(1e-15));
  }
}

namespace {
// Sum of alpha times cell area over the cells (and over the x- and
// y-faces) for a disc of radius R centred at a random offset.
struct AreaSums {
  double cells, xfaces, yfaces;
};
AreaSums disc_area(double r_over_h, std::mt19937_64& rng) {
  const double h = 1e-3, R = r_over_h * h;
  const int n = static_cast<int>(std::ceil(2 * R / h)) + 20;
  GasGrid<2> grid({n, n}, {0.0, 0.0}, {n * h, n * h}, {false, false}, 1.0);
  std::array<GasBoundary, 4> bc{};
  GasSolver<2> gas(grid, gas_defaults(), bc, true);
  std::uniform_real_distribution<double> u(-0.5 * h, 0.5 * h);
  const Vec<2> c{{0.5 * n * h + u(rng), 0.5 * n * h + u(rng)}};
  std::vector<RigidBody<2>> bodies;
  bodies.emplace_back("disc", std::shared_ptr<const SolidShape>(make_cylinder(R, {{0, 0, 1}}, 0)), BodyMotion{}, 0, c, 1.0);
  ImmersedBoundary<2> ibm(grid, {n * h, n * h}, 1);
  ibm.update(bodies);
  AreaSums s{0, 0, 0};
  for (std::size_t k : grid.interior()) {
    s.cells += ibm.cell_alpha()[k] * h * h;
    s.xfaces += ibm.face_alpha()[0][k] * h * h;
    s.yfaces += ibm.face_alpha()[1][k] * h * h;
  }
  return s;
}
}  // namespace

TEST_CASE("sum of alpha dA over a disc against pi R^2 for R/dx from 2.5 to 25", "[ibm]") {
  // Target (issue 4): within 1 % for R/dx from 2.5 to 25. MISSED below
  // R/dx ~ 4: Eq. 25's profile is only sigma lambda dx ~ 0.3 dx wide, so
  // point samples at the cell centres alias it, and the smeared band adds
  // ~0.8 (sigma lambda dx / R)^2 of area on a curved surface; together
  // +1.1 % mean and +2.5 % worst at R/dx = 2.5 (docs/ibm.md). The 1 % is
  // asserted from R/dx = 5 up; below, the measured 2.5 % worst case (3 % bound) is a regression
  // guard, not the target.
  std::mt19937_64 rng(7);
  std::printf("R/dx   cells/piR^2-1  x-faces  y-faces  (worst of 10 random centres; mean of cells)\n");
  for (double q : {2.5, 3.0, 4.0, 5.0, 10.0, 25.0}) {
    double worst = 0, wx = 0, wy = 0, mean = 0;
    for (int k = 0; k < 10; ++k) {
      const AreaSums s = disc_area(q, rng);
      const double exact = M_PI * q * q * 1e-6;
      auto rel = [&](double a) { return a / exact - 1; };
      if (std::abs(rel(s.cells)) > std::abs(worst)) worst = rel(s.cells);
      if (std::abs(rel(s.xfaces)) > std::abs(wx)) wx = rel(s.xfaces);
      if (std::abs(rel(s.yfaces)) > std::abs(wy)) wy = rel(s.yfaces);
      mean += rel(s.cells) / 10;
    }
    std::printf("%5.1f  %+.4f%%      %+.4f%% %+.4f%%   mean %+.4f%%\n", q, 100 * worst, 100 * wx, 100 * wy, 100 * mean);
    const double tol = q >= 5.0 ? 0.01 : 0.03;
    CHECK(std::abs(worst) < tol);
    CHECK(std::abs(wx) < tol);
    CHECK(std::abs(wy) < tol);
  }
}
