// Plane Poiseuille and Couette flow on the staggered grid: the observed
// order of the velocity error under grid refinement.
//
// Poiseuille: a channel of height H between no-slip walls, periodic along
// x, driven by a body force (gravity along x); the steady profile is
// u = rho g y (H - y) / (2 mu). The central differences of the viscous
// term are exact for a parabola; the error comes from the no-slip wall
// (the ghost value mirrors the first cell), O(h^2).
// Couette: the upper wall starts moving at U at t = 0 (Stokes' second
// problem in a channel); the exact profile at time t is the series
//   u = U y/H + sum_k 2U (-1)^k / (k pi) sin(k pi y/H) exp(-k^2 pi^2 nu t / H^2).
// The steady Couette profile is linear and reproduced exactly, so the
// transient is the test: explicit Euler in time with dt proportional to
// h^2 (dt = 0.2 h^2 / nu) makes the total error O(h^2).
// Required: observed order >= 1.8 between the two finest grids (the issue's
// figure; 2 is the design order, 1.8 leaves room for the pre-asymptotic
// range of the coarse grids).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "gas_fixture.hpp"

using namespace ibdem;

namespace {

constexpr double H = 1e-3, mu = 1.8e-5;

// The gas solvers under test: 0.4's (BiCGSTAB with a diagonal
// preconditioner, explicit viscous terms) and the default (multigrid
// pressure correction, implicit viscous predictor).
struct Solvers {
  const char* name;
  LinearSolverKind linear;
  bool implicit_viscous;
  double tolerance;  // SIMPLE; the multigrid run stops at 1e-10, where the
                     // wall error it must resolve is still 1e4 x larger
};
constexpr Solvers kSolvers[] = {{"bicgstab, explicit viscous", LinearSolverKind::Bicgstab, false, 1e-12},
                                {"multigrid, implicit viscous", LinearSolverKind::Multigrid, true, 1e-10}};

test::GasBox<2> channel(int ny, const Solvers& sv) {
  test::GasBox<2> b;
  b.n = {4, ny};
  b.lo = {0, 0};
  b.hi = {4 * H / ny, H};
  b.periodic = {true, false};
  b.s.viscosity = mu;
  b.s.tolerance = sv.tolerance;
  b.s.linear_solver = sv.linear;
  b.s.implicit_viscous = sv.implicit_viscous;
  return b;
}

double order(double e_coarse, double e_fine) { return std::log(e_coarse / e_fine) / std::log(2.0); }

}  // namespace

TEST_CASE("plane Poiseuille flow converges at second order", "[gas][verification]") {
  const Solvers& sv = GENERATE(kSolvers[0], kSolvers[1]);
  std::printf("%s\n", sv.name);
  const double gx = 1.0;  // m/s^2 body force along x
  std::vector<double> errs;
  for (int ny : {8, 16, 32}) {
    auto b = channel(ny, sv);
    b.s.gravity = {gx, 0, 0};
    b.s.vertical_axis = 1;
    const double h = H / ny;
    auto g0 = b.make();
    const double rho = g0.initial_density(), nu = mu / rho;
    b.s.dt = 0.2 * h * h / nu;
    auto g = b.make();
    // Run to steady state: 20 decay times H^2 / (pi^2 nu) of the slowest mode.
    const int steps = static_cast<int>(20 * H * H / (M_PI * M_PI * nu) / b.s.dt) + 1;
    for (int k = 0; k < steps; ++k) g.step({&g.void_fraction()});
    const double e = test::channel_error(g, [&](double y) { return rho * gx * y * (H - y) / (2 * mu); });
    const double umax = rho * gx * H * H / (8 * mu);
    std::printf("Poiseuille ny = %3d  steps %6d  max error %.3e m/s (%.2e of u_max)\n", ny, steps, e, e / umax);
    errs.push_back(e);
  }
  for (std::size_t k = 1; k < errs.size(); ++k) std::printf("  order %.3f\n", order(errs[k - 1], errs[k]));
  CHECK(order(errs[errs.size() - 2], errs.back()) >= 1.8);
}

TEST_CASE("transient Couette flow converges at second order", "[gas][verification]") {
  const Solvers& sv = GENERATE(kSolvers[0], kSolvers[1]);
  std::printf("%s\n", sv.name);
  const double U = 0.01;
  std::vector<double> errs;
  for (int ny : {8, 16, 32, 64}) {
    auto b = channel(ny, sv);
    b.bc[3].type = GasFace::Wall;
    b.bc[3].wall_velocity = {U, 0, 0};
    const double h = H / ny;
    auto g0 = b.make();
    const double rho = g0.initial_density(), nu = mu / rho;
    const double t_end = 0.05 * H * H / nu;
    const int steps = static_cast<int>(std::ceil(t_end / (0.2 * h * h / nu)));
    b.s.dt = t_end / steps;
    auto g = b.make();
    for (int k = 0; k < steps; ++k) g.step({&g.void_fraction()});
    auto exact = [&](double y) {
      double u = U * y / H;
      for (int k = 1; k <= 400; ++k)
        u += 2 * U * (k % 2 ? -1.0 : 1.0) / (k * M_PI) * std::sin(k * M_PI * y / H) *
             std::exp(-k * k * M_PI * M_PI * nu * t_end / (H * H));
      return u;
    };
    const double e = test::channel_error(g, exact);
    std::printf("Couette    ny = %3d  steps %6d  max error %.3e m/s (%.2e of U)\n", ny, steps, e, e / U);
    errs.push_back(e);
  }
  for (std::size_t k = 1; k < errs.size(); ++k) std::printf("  order %.3f\n", order(errs[k - 1], errs[k]));
  CHECK(order(errs[errs.size() - 2], errs.back()) >= 1.8);
}

// [gas.drive]: a periodic channel held at a mean superficial velocity U.
// Steady plane Poiseuille flow with mean velocity U needs the pressure
// gradient dp/dx = -12 mu U / H^2; the drive must find it (1 %: the
// O(h^2) wall error at ny = 32 is 0.1 %, the rest is the approach to
// steady state) and hold the mean flux at rho_0 U.
// The channel at ny = 32 driven along x at U, its step 0.2 h^2 / nu.
struct DrivenChannel {
  test::GasBox<2> b;
  double rho, nu;
};
DrivenChannel driven_channel(double U) {
  const int ny = 32;
  DrivenChannel c{channel(ny, kSolvers[1]), 0, 0};
  c.b.s.drive_axis = 0;
  c.b.s.drive_velocity = U;
  c.rho = c.b.make().initial_density();
  c.nu = mu / c.rho;
  c.b.s.dt = 0.2 * (H / ny) * (H / ny) / c.nu;
  return c;
}

TEST_CASE("the drive holds a periodic channel at its mass flow rate", "[gas][verification]") {
  const double U = 0.02;
  auto [b, rho, nu] = driven_channel(U);
  auto g = b.make();
  const int steps = static_cast<int>(12 * H * H / (M_PI * M_PI * nu) / b.s.dt) + 1;
  for (int k = 0; k < steps; ++k) g.step({&g.void_fraction()});
  const auto& gr = g.grid();
  double mean = 0;
  for (std::size_t c : g.interior_cells()) mean += g.mass_flux(0)[c];
  mean /= static_cast<double>(gr.cells);
  const double expected = -12 * mu * U / (H * H);
  std::printf("drive: dp/dx %.5f Pa/m (exact %.5f), mean mass flux %.6e (target %.6e)\n", g.drive_gradient(), expected,
              mean, rho * U);
  CHECK(g.drive_gradient() == Approx(expected).epsilon(0.01));
  CHECK(mean == Approx(rho * U).epsilon(1e-6));
}

// [gas.drive] ramp_time: the held mean flux rises linearly from 0 over
// the ramp and stays at rho_0 U after it. Each step's drive gradient is
// solved for that step's target, so the mean after step n is rho_0 U
// min(1, n dt / T) up to round-off (1e-9 relative: the sums over 32 x 4
// faces of a flux ~1e-2); the gradient during the ramp pushes at least
// the gas's acceleration, rho dU/dt (plus the walls' shear).
TEST_CASE("a drive's ramp raises the held mass flow linearly, then holds it", "[gas][verification]") {
  const double U = 0.02;
  auto [b, rho, nu] = driven_channel(U);
  const int ramp_steps = 40;
  b.s.drive_ramp_time = ramp_steps * b.s.dt;
  auto g = b.make();
  auto mean_flux = [&] {
    double m = 0;
    for (std::size_t c : g.interior_cells()) m += g.mass_flux(0)[c];
    return m / static_cast<double>(g.grid().cells);
  };
  double worst = 0, ramp_gradient = 0;
  for (int n = 1; n <= 2 * ramp_steps; ++n) {
    g.step({&g.void_fraction()});
    const double target = rho * U * std::min(1.0, static_cast<double>(n) / ramp_steps);
    worst = std::max(worst, std::abs(mean_flux() - target) / (rho * U));
    if (n == ramp_steps / 2) ramp_gradient = g.drive_gradient();
  }
  std::printf("drive ramp: largest |mean flux - rho U n dt / T| %.3e of rho U; dp/dx mid-ramp %.4f Pa/m, "
              "after %.4f Pa/m\n", worst, ramp_gradient, g.drive_gradient());
  CHECK(worst < 1e-9);
  // Mid-ramp the drive pushes at least the acceleration of the whole gas.
  CHECK(-ramp_gradient >= rho * U / b.s.drive_ramp_time);
}

// The implicit viscous predictor removes the explicit limit: plane Couette
// flow started from rest at 20 x 1 / (2 nu_n sum 1/h^2) (nu_n = 4/3 mu /
// rho, the stability report's limit) runs stably to the steady linear
// profile, which the scheme holds exactly (the central stencil is exact
// for a line; the slowest mode has decayed to 1e-12 after 3 viscous times
// in backward Euler). What is left is set by the SIMPLE tolerance: the
// pressure from the cell masses differs from p* by up to tolerance x p,
// and its gradient drives the gas. Measured: the error is 1e4 x the
// tolerance x U (9.8e-5 at 1e-8, 1.1e-6 at 1e-10, 1.25e-8 at 1e-12), so
// at 1e-12 it must be below 1e-7 U (8 x the measured value) and fall by
// at least 30 from 1e-10 (the ratio 100 of the tolerances, less margin).
// Every step must converge: before p* - p^n was kept apart from p*, the
// loop stalled at 1e-16 (c dt / h)^2 = 7e-9 and the error was 2e-2 U.
TEST_CASE("Couette flow at 20 x the explicit viscous step reaches the exact profile", "[gas][verification]") {
  const int ny = 16;
  const double U = 0.01, h = H / ny;
  auto run = [&](double tolerance) {
    auto b = channel(ny, kSolvers[1]);
    b.s.tolerance = tolerance;
    b.bc[3].type = GasFace::Wall;
    b.bc[3].wall_velocity = {U, 0, 0};
    auto g0 = b.make();
    const double rho = g0.initial_density(), nu_n = 4.0 / 3.0 * mu / rho;
    b.s.dt = 20 * 1 / (2 * nu_n * 2 / (h * h));
    auto g = b.make();
    const int steps = static_cast<int>(std::ceil(3 * H * H / (mu / rho) / b.s.dt));
    long unconverged = 0;
    for (int k = 0; k < steps; ++k)
      if (g.step({&g.void_fraction()}).residual > b.s.tolerance) ++unconverged;
    const double e = test::channel_error(g, [&](double y) { return U * y / H; });
    std::printf("stiff Couette ny = %d, tolerance %.0e, dt = 20 x the explicit limit (%d steps, %ld unconverged): "
                "max error %.2e of U\n", ny, tolerance, steps, unconverged, e / U);
    CHECK(unconverged == 0);
    return e;
  };
  const double e10 = run(1e-10), e12 = run(1e-12);
  CHECK(e12 < 1e-7 * U);
  CHECK(e10 / e12 > 30);
}
