#pragma once
// Steady flow past a fixed circular cylinder (2-D) through the immersed
// boundary: inflow at x = 0, outflow at x = 30 D, slip walls 20 D apart
// (blockage 5 %), cylinder centre 8 D downstream of the inlet, mid-height.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "gas_fixture.hpp"
#include "ibdem/geometry/solid_shape.hpp"
#include "ibdem/ibm/immersed_boundary.hpp"
#include "ibdem/ibm/rigid_body.hpp"

namespace ibdem::test {

struct CylinderFlowResult {
  double cd = 0, cd_change = 0;  // C_D at the end, and its relative change over the last 10 D/U
  double cl = 0;
  double recirculation = 0;      // length of the closed wake behind the cylinder / D
  double wall_seconds = 0;
  long steps = 0;
  std::size_t cells = 0;
};

inline CylinderFlowResult cylinder_flow(int cells_per_diameter, double re, double t_end_convective, int threads,
                                        double cfl = 0.25, double length_d = 30, double height_d = 20,
                                        double upstream_d = 8,
                                        LinearSolverKind solver = LinearSolverKind::Multigrid) {
  const double D = 2e-3, U = 0.3, rho = 101325.0 * 0.0288 / (8.314472 * 293.0);
  const double h = D / cells_per_diameter;
  std::array<int, 2> n{static_cast<int>(std::lround(length_d * cells_per_diameter)),
                       static_cast<int>(std::lround(height_d * cells_per_diameter))};
  const double depth = 1e-3;
  GasGrid<2> grid(n, {0.0, 0.0}, {n[0] * h, n[1] * h}, {false, false}, depth);
  GasSettings s = gas_defaults();
  s.viscosity = rho * U * D / re;
  s.dt = cfl * h / U;  // convective CFL in the free stream (about 1.5 x that beside the cylinder)
  s.tolerance = 1e-7;
  s.max_iterations = 20;
  s.threads = threads;
  s.linear_solver = solver;
  std::array<GasBoundary, 4> bc{};
  bc[0].type = GasFace::MassInflow;
  bc[0].velocity = U;
  bc[0].ramp_time = 2 * D / U;  // a smooth start: an impulsive one overshoots CFL 1 beside the cylinder
  bc[1].type = GasFace::Outflow;
  bc[2].type = bc[3].type = GasFace::Slip;
  GasSolver<2> gas(grid, s, bc, true);
  std::vector<RigidBody<2>> bodies;
  const Vec<2> centre{{upstream_d * D, 0.5 * n[1] * h}};
  bodies.emplace_back("cylinder", std::shared_ptr<const SolidShape>(make_cylinder(0.5 * D, {{0, 0, 1}}, 0)), BodyMotion{},
                      0, centre, depth);
  ImmersedBoundary<2> ibm(grid, {n[0] * h, n[1] * h}, threads);
  ibm.update(bodies);
  gas.initialize(std::vector<double>(grid.total, 1.0));
  const double q = 0.5 * rho * U * U * D * depth;
  const long steps = std::lround(t_end_convective * D / U / s.dt);
  const long window = std::lround(10 * D / U / s.dt);
  CylinderFlowResult r;
  double cd_before = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> eps(grid.total, 1.0);
  for (long k = 1; k <= steps; ++k) {
    gas.step(test::with_bodies(eps, ibm));
    if (k == steps - window || k == steps) {
      ibm.collect_forces(bodies, gas);
      if (k == steps - window) cd_before = bodies[0].gas_force[0] / q;
    }
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cd = bodies[0].gas_force[0] / q;
  r.cl = bodies[0].gas_force[1] / q;
  r.cd_change = std::abs(r.cd - cd_before) / std::abs(r.cd);
  r.steps = steps;
  r.cells = grid.cells;
  // Recirculation: on the centre line, the first x-face behind the
  // cylinder where u_x turns positive (linear between faces).
  const auto& ux = gas.velocity(0);
  const int jc = static_cast<int>(std::floor(centre[1] / h));  // the two rows around the centre line
  auto u_at = [&](int i) { return 0.5 * (ux[grid.index({i, jc - 1})] + ux[grid.index({i, jc})]); };
  const double rear = centre[0] + 0.5 * D;
  int i = static_cast<int>(std::ceil(rear / h));
  while (i < n[0] && u_at(i) >= 0) ++i;  // into the wake (alpha-smeared rear surface)
  while (i < n[0] && u_at(i) < 0) ++i;
  if (i < n[0] && i > 0) {
    const double x1 = (i - 1) * h, x2 = i * h, u1 = u_at(i - 1), u2 = u_at(i);
    const double x0 = x1 + (x2 - x1) * (-u1) / (u2 - u1);
    r.recirculation = (x0 - rear) / D;
  }
  return r;
}

}  // namespace ibdem::test
