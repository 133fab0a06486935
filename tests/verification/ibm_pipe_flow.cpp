// [gas.drive] through an immersed pipe (the pneumatic-conveying set-up of
// scenes/pneumatic_conveying_*.toml without particles): a periodic box
// around an inverted cylinder along x, the drive holding the superficial
// velocity U of the gas side. Steady Hagen-Poiseuille flow (White, Viscous
// Fluid Flow, 3rd ed., Eq. 3-34): u(r) = 2U (1 - r^2/R^2), dp/dx = -8 mu U / R^2.
//
// Checks: (1) the flux summed over the faces, over their gas-side area
// (sum of 1 - alpha, Eq. 21), is rho_0 U to 1e-6 (what the drive holds; the
// box around the pipe carries none of it); (2) dp/dx and the centreline speed approach the
// exact values at first order in h (the diffuse surface of Eqs. 25-27
// shifts the effective radius by a fraction of h): the Richardson
// extrapolation 2 X(h/2) - X(h) from R/h = 5 and 10 must land within 3 %
// (measured: 1.4 % and 0.7 %, the two grids' departure from a straight
// line), and the finer grid within 2 % on its own (measured 0.3 % and
// 0.1 %; before the drive weighted faces by 1 - alpha it held the mean
// over the whole box, and the pipe's own flow was 2.1x and 3.0x too fast
// here, 1.54x in the pneumatic scenes).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "gas_fixture.hpp"
#include "ibdem/ibm/immersed_boundary.hpp"

using namespace ibdem;

namespace {
struct PipeResult {
  double open_flux_ratio;  // gas-side mean mass flux / (rho_0 U)
  double gradient_ratio;   // dp/dx / (-8 mu U / R^2)
  double centre_ratio;     // centreline u / 2U
};

PipeResult pipe(int cells_per_radius) {
  const double R = 1e-3, U = 0.05, mu = 1e-3;
  const double h = R / cells_per_radius;
  const int nyz = 2 * cells_per_radius + 6, nx = 4;  // three cells of solid each side
  const double half = 0.5 * nyz * h;
  GasGrid<3> grid({nx, nyz, nyz}, {0.0, -half, -half}, {nx * h, half, half}, {true, false, false}, 1.0);
  GasSettings s = gas_defaults();
  s.viscosity = mu;  // Re = 2 R U / nu ~ 0.1: laminar, quick to reach steady state
  s.drive_axis = 0;
  s.drive_velocity = U;
  s.tolerance = 1e-9;
  s.max_iterations = 30;
  const double rho = s.molar_mass * s.pressure / (GasSolver<3>::kGasConstant * s.temperature);
  const double nu = mu / rho;
  s.dt = 0.5 * h * h / (2 * 4.0 / 3.0 * nu * 3);  // half the explicit viscous limit in 3-D
  std::array<GasBoundary, 6> bc{};
  GasSolver<3> gas(grid, s, bc, true);
  std::vector<RigidBody<3>> bodies;
  bodies.emplace_back("pipe", std::shared_ptr<const SolidShape>(make_inverted(make_cylinder(R, {{1, 0, 0}}, 0))),
                      BodyMotion{}, 0, Vec<3>{{0.5 * nx * h, 0.0, 0.0}}, 1.0);
  ImmersedBoundary<3> ibm(grid, {nx * h, half, half}, 1);
  ibm.update(bodies);
  gas.initialize(std::vector<double>(grid.total, 1.0));
  // The slowest mode decays as exp(-j_0^2 nu t / R^2), j_0 = 2.405: 4 R^2/nu
  // leaves e^-23 of the start-up.
  const long steps = std::lround(4 * R * R / nu / s.dt);
  const std::vector<double> eps(grid.total, 1.0);
  for (long k = 0; k < steps; ++k) gas.step(test::with_bodies(eps, ibm));

  const auto& alpha = ibm.face_alpha()[0];
  double flux = 0, open = 0, centre = 0;
  int nc = 0;
  for (std::size_t k : grid.interior()) {
    flux += gas.mass_flux(0)[k];  // already (1 - alpha) G* + alpha rho U_obj (Eq. 21), U_obj = 0
    open += 1 - alpha[k];
    const auto i = grid.coords(k);
    const double y = grid.cell_center(1, i[1]), z = grid.cell_center(2, i[2]);
    if (std::hypot(y, z) < 0.75 * h) {  // the four cells around the axis (even nyz)
      centre += gas.velocity(0)[k] / (1 - (y * y + z * z) / (R * R));  // their u scaled to the axis
      ++nc;
    }
  }
  REQUIRE(nc > 0);
  return {flux / open / (rho * U), gas.drive_gradient() / (-8 * mu * U / (R * R)), centre / nc / (2 * U)};
}
}  // namespace

TEST_CASE("the drive holds the superficial velocity inside an immersed pipe (Hagen-Poiseuille)", "[ibm][gas]") {
  std::printf("R/h  gas-side flux/target  dp/dx / exact  u_centre / 2U\n");
  const PipeResult c = pipe(5), f = pipe(10);
  for (const auto& [q, r] : {std::pair{5, c}, std::pair{10, f}})
    std::printf("%3d  %.8f            %.4f         %.4f\n", q, r.open_flux_ratio, r.gradient_ratio, r.centre_ratio);
  const double g_ex = 2 * f.gradient_ratio - c.gradient_ratio, u_ex = 2 * f.centre_ratio - c.centre_ratio;
  std::printf("Richardson-extrapolated: dp/dx / exact %.4f, u_centre / 2U %.4f\n", g_ex, u_ex);
  CHECK(c.open_flux_ratio == Approx(1.0).epsilon(1e-6));
  CHECK(f.open_flux_ratio == Approx(1.0).epsilon(1e-6));
  CHECK(g_ex == Approx(1.0).margin(0.03));
  CHECK(u_ex == Approx(1.0).margin(0.03));
  CHECK(f.gradient_ratio == Approx(1.0).margin(0.02));
  CHECK(f.centre_ratio == Approx(1.0).margin(0.02));
  CHECK(std::abs(f.gradient_ratio - 1) < std::abs(c.gradient_ratio - 1));
}
