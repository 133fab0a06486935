// A rotating body and a container: circular Couette flow between an inner
// cylinder turning at omega (motion "rotating", U_obj of Eq. 17) and a
// fixed outer cylinder (an inverted shape). Steady laminar solution
// (Landau & Lifshitz, Fluid Mechanics, section 18):
//   u_theta(r) = omega R1^2 (R2^2 / r - r) / (R2^2 - R1^2),
//   torque per length on the inner cylinder T = -4 pi mu omega R1^2 R2^2 / (R2^2 - R1^2).
#include <catch2/catch.hpp>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <vector>

#include "gas_fixture.hpp"
#include "ibdem/ibm/immersed_boundary.hpp"

using namespace ibdem;

namespace {
struct CouetteResult {
  double torque_ratio, velocity_error;  // torque / exact; rms of (u - exact) / (omega R1) in the gap
  std::vector<double> gap_u;            // u_x at the gap's x-faces, in order
  double dt = 0, explicit_limit = 0;
  long steps = 0;
  double seconds = 0;
};
// dt_factor: the gas step as a fraction of the explicit viscous limit
// h^2 rho / (4 (4/3) mu) (stability.cpp's gas_viscous_diffusion).
CouetteResult couette(int cells_per_r1, double dt_factor = 0.5, bool implicit_viscous = false) {
  const double R1 = 2e-3, R2 = 4e-3, omega = 5.0, depth = 1e-3;
  const double h = R1 / cells_per_r1, L = 2 * R2 + 8 * h;
  const int n = static_cast<int>(std::lround(L / h));
  GasGrid<2> grid({n, n}, {0.0, 0.0}, {n * h, n * h}, {false, false}, depth);
  GasSettings s = gas_defaults();
  s.viscosity = 1e-3;  // Re = omega R1^2 / nu = 0.024: laminar, and a short spin-up time
  const double rho = s.molar_mass * s.pressure / (GasSolver<2>::kGasConstant * s.temperature);
  const double limit = h * h * rho / (4 * 4.0 / 3.0 * s.viscosity);
  s.dt = dt_factor * limit;
  s.implicit_viscous = implicit_viscous;
  s.tolerance = 1e-9;
  s.max_iterations = 30;
  std::array<GasBoundary, 4> bc{};
  GasSolver<2> gas(grid, s, bc, true);
  const Vec<2> c{{0.5 * n * h, 0.5 * n * h}};
  BodyMotion spin;
  spin.kind = BodyMotion::Kind::Rotating;
  spin.angular_velocity = omega;
  std::vector<RigidBody<2>> bodies;
  bodies.emplace_back("inner", std::shared_ptr<const SolidShape>(make_cylinder(R1, {{0, 0, 1}}, 0)), spin, 0, c, depth);
  bodies.emplace_back("outer", std::shared_ptr<const SolidShape>(make_inverted(make_cylinder(R2, {{0, 0, 1}}, 0))),
                      BodyMotion{}, 0, c, depth);
  ImmersedBoundary<2> ibm(grid, {n * h, n * h}, 1);
  ibm.update(bodies);
  gas.initialize(std::vector<double>(grid.total, 1.0));
  const double nu = s.viscosity / rho;
  const long steps = std::lround(8 * (R2 - R1) * (R2 - R1) / nu / s.dt);  // 8 viscous times across the gap
  const std::vector<double> eps(grid.total, 1.0);
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 1; k <= steps; ++k) {
    bodies[0].set_time(k * s.dt);
    ibm.update(bodies);
    gas.step(test::with_bodies(eps, ibm));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ibm.collect_forces(bodies, gas);
  const double exact_T = -4 * M_PI * s.viscosity * omega * R1 * R1 * R2 * R2 / (R2 * R2 - R1 * R1) * depth;
  double e2 = 0;
  int m = 0;
  std::vector<double> gap_u;
  for (std::size_t k : grid.interior()) {
    const auto i = grid.coords(k);
    // x-faces: u_x = -u_theta sin(theta)
    const double x = grid.face_position(0, i[0]) - c[0], y = grid.cell_center(1, i[1]) - c[1];
    const double r = std::hypot(x, y);
    if (r < R1 + 2 * h || r > R2 - 2 * h) continue;  // the gap, clear of the smeared surfaces
    const double ut = omega * R1 * R1 * (R2 * R2 / r - r) / (R2 * R2 - R1 * R1);
    gap_u.push_back(gas.velocity(0)[k]);
    const double d = gas.velocity(0)[k] - (-ut * y / r);
    e2 += d * d;
    ++m;
  }
  return {bodies[0].gas_torque / exact_T, std::sqrt(e2 / m) / (omega * R1), gap_u, s.dt, limit, steps, seconds};
}
}  // namespace

TEST_CASE("circular Couette flow between a rotating cylinder and a container", "[ibm]") {
  std::printf("R1/h  torque/exact  rms velocity error / (omega R1)\n");
  double prev = 0, t5 = 0;
  for (int q : {5, 10}) {
    const CouetteResult r = couette(q);
    if (q == 5) t5 = r.torque_ratio;
    if (q == 10) {
      // First order in h: the Richardson extrapolation 2 T(h/2) - T(h) must
      // land on the exact torque (within 1 %, twice what the two grids' own
      // scatter about a straight line could explain).
      const double extrapolated = 2 * r.torque_ratio - t5;
      std::printf("Richardson-extrapolated torque / exact: %.4f\n", extrapolated);
      CHECK(extrapolated == Approx(1.0).margin(0.01));
    }
    std::printf("%4d  %.4f        %.4f\n", q, r.torque_ratio, r.velocity_error);
    // The diffuse surfaces (width ~0.3 h) shift the effective radii by a
    // fraction of h: first order in h. Tolerances from the measured
    // convergence: 10 % at R1/h = 5, 5 % at 10; errors must fall.
    CHECK(r.torque_ratio == Approx(1.0).margin(q == 5 ? 0.10 : 0.05));
    CHECK(r.velocity_error < (q == 5 ? 0.05 : 0.025));
    if (prev > 0) CHECK(r.velocity_error < prev);
    prev = r.velocity_error;
  }
}

TEST_CASE("stiff circular Couette flow at 20 x the explicit viscous step", "[ibm][gas]") {
  // The implicit viscous predictor at a gas step 20 x the explicit limit
  // tau, against the explicit scheme at the largest step it takes (0.95
  // tau) and at half of it (R1/h = 10).
  //
  // The step moves the immersed boundary: at steady state Eq. 21 gives
  // alpha (u - U_obj) = (1 - alpha) dt H, so the no-slip surface sits where
  // alpha / (1 - alpha) ~ dt nu / h^2; with the tanh of Eq. 25 it moves
  // into each solid by (w / 2) ln 2 per doubling of dt (w = sigma lambda h,
  // ~0.34 h). Above tau the solver blends with alpha' / (1 - alpha') = dt /
  // tau alpha / (1 - alpha) (GasSolver::blend), which holds the surface
  // where it is at dt = tau. So: the 20 x run within 2 % (the issue's
  // bound) of the explicit run at 0.95 tau in torque and in the velocity
  // in the gap; the step no longer matters above tau (5 x and 20 x within
  // 0.5 %); against the exact solution the error is the grid's at tau
  // (the explicit run's, + 1 %). The explicit run at 0.5 tau has the
  // surface half a doubling further out: printed, and the 3 % it differs
  // by stated in docs/gas.md.
  const CouetteResult ex = couette(10, 0.95, false);
  const CouetteResult half = couette(10, 0.5, false);
  const CouetteResult i5 = couette(10, 5.0, true);
  const CouetteResult i20 = couette(10, 20.0, true);
  std::printf("R1/h 10  explicit dt/limit 0.95: %ld steps %.1f s, torque/exact %.4f, velocity error %.4f\n", ex.steps,
              ex.seconds, ex.torque_ratio, ex.velocity_error);
  std::printf("         explicit dt/limit 0.5: %ld steps %.1f s, torque/exact %.4f, velocity error %.4f\n", half.steps,
              half.seconds, half.torque_ratio, half.velocity_error);
  for (const CouetteResult* r : {&i5, &i20})
    std::printf("         implicit dt/limit %4.1f: %ld steps %.1f s, torque/exact %.4f, velocity error %.4f\n",
                r->dt / r->explicit_limit, r->steps, r->seconds, r->torque_ratio, r->velocity_error);
  REQUIRE(ex.gap_u.size() == i20.gap_u.size());
  double d2 = 0;
  for (std::size_t k = 0; k < ex.gap_u.size(); ++k) d2 += (i20.gap_u[k] - ex.gap_u[k]) * (i20.gap_u[k] - ex.gap_u[k]);
  const double du = std::sqrt(d2 / static_cast<double>(ex.gap_u.size())) / (5.0 * 2e-3);  // / (omega R1)
  std::printf("         20 x against 0.95 x: torque %.4f, rms velocity difference / (omega R1) %.4f; "
              "against 0.5 x: torque %.4f\n", i20.torque_ratio / ex.torque_ratio, du,
              i20.torque_ratio / half.torque_ratio);
  CHECK(i20.dt == Approx(20 * i20.explicit_limit));
  CHECK(i20.torque_ratio / ex.torque_ratio == Approx(1.0).margin(0.02));
  CHECK(du < 0.02);
  CHECK(i20.torque_ratio / i5.torque_ratio == Approx(1.0).margin(0.005));
  CHECK(std::abs(i20.torque_ratio - 1) < std::abs(ex.torque_ratio - 1) + 0.01);
  CHECK(i20.velocity_error < ex.velocity_error + 0.01);
}
