// Coupling next to a body, [gas] coupling_at_bodies = "fluid" (issue 21,
// item 3; coupling/coupling_at_bodies.hpp). A body fills x < 1.5 mm of a
// 4 x 4 mm box of 16 x 16 cells with a smooth edge (alpha from (1 -
// tanh((x - 1.5 mm) / 0.2 mm)) / 2 at cell centres and faces, as Eqs. 25-27
// give it, clipped to exactly 1 below x = 1.2 mm) and moves along y at
// 0.02 m/s; 120 spheres of 40-60 um lie on its fluid side, x > 1.2 mm, some
// inside its edge, so their hat weights reach the solid cells at x = 1.125 mm.
//  - Volume: no particle volume lands in solid, so eps_e = 1 where alpha =
//    1, and none is lost: sum (1 - eps_e) V_cell = sum V_p to round-off
//    (1e-12: sums of ~500 terms of 1e-13 m^3).
//  - Eq. 16: the gas velocity the particles feel at each face is
//    (eps_e u - alpha U_obj) / (eps_e - alpha), u the unified velocity
//    G / (eps_e rho). The predictor sets u_f from G* and the SIMPLE loop then
//    corrects G by the pressure: they agree to the step's convergence
//    (tolerance 1e-11 here; measured 3e-12 of the largest |u|, checked
//    within 1e-9 of it, far below the factor eps_e (1 - alpha) / (eps_e -
//    alpha), up to 1.22 here, by which 0.4's G* / (eps_e rho) differs).
//  - Momentum: with the interstitial velocity in both the particles' drag
//    and the gas's semi-implicit drag, the drag on all particles is minus
//    the drag field on the gas to round-off (1e-12), as without bodies.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gas_fixture.hpp"
#include "ibdem/coupling/gas_particle_coupling.hpp"
#include "random_bed.hpp"

using namespace ibdem;

namespace {

constexpr double kEdge = 1.5e-3, kWidth = 2e-4, kU = 0.02;

// A tanh edge stretched by 10 % and clipped, so that cells well inside are
// exactly solid (alpha = 1) and cells well outside exactly gas.
double body_alpha(double x) { return std::clamp(1.1 * 0.5 * (1 - std::tanh((x - kEdge) / kWidth)) - 0.05, 0.0, 1.0); }

struct BodyFields {
  std::vector<double> cells;
  FaceFields<2> faces, velocity;
};

BodyFields body_on(const GasGrid<2>& g) {
  BodyFields b;
  b.cells.assign(g.total, 0.0);
  for (int a = 0; a < 2; ++a) {
    b.faces[a].assign(g.total, 0.0);
    b.velocity[a].assign(g.total, 0.0);
  }
  for (int j = -GasGrid<2>::kGhost; j < g.n[1] + GasGrid<2>::kGhost; ++j)
    for (int i = -GasGrid<2>::kGhost; i < g.n[0] + GasGrid<2>::kGhost; ++i) {
      const std::size_t k = g.index({i, j});
      const double xc = g.lower[0] + (i + 0.5) * g.h[0], xf = g.lower[0] + i * g.h[0];
      b.cells[k] = body_alpha(xc);
      b.faces[0][k] = body_alpha(xf);  // the x-face at the cell's lower x
      b.faces[1][k] = body_alpha(xc);  // the y-face at the cell's x
      b.velocity[1][k] = kU;
    }
  return b;
}

test::GasBox<2> box() {
  test::GasBox<2> b;
  b.n = {16, 16};
  b.lo = {0.0, 0.0};
  b.hi = {4e-3, 4e-3};
  b.depth = 1e-4;
  b.s.gravity = {0, -9.81, 0};
  b.s.dt = 2e-5;
  b.s.tolerance = 1e-11;
  b.s.interstitial_at_bodies = true;
  return b;
}

Particles<2> bed() {
  Box where;
  where.lower = {kEdge - 3e-4, 2e-4, 0};
  where.upper = {3.8e-3, 3.8e-3, 0};
  return test::random_particles<2>(where, 120, 40e-6, 60e-6, 0.05, 11);
}

}  // namespace

TEST_CASE("no particle volume lands in a body and none is lost", "[gas][coupling][ibm][verification]") {
  const auto b = box();
  const GasGrid<2> g = b.grid();
  const BodyFields body = body_on(g);
  const Particles<2> p = bed();
  GasParticleCoupling<2> cpl(g, drag::DiFelice{});
  cpl.set_solid_fraction(&body.cells, &body.faces);
  const auto& eps = cpl.void_fraction(p, p.size());
  REQUIRE(cpl.floored_cells() == 0);
  REQUIRE(cpl.real_floored_cells() == 0);
  double vp = 0, spread = 0, solid_eps_min = 1;
  for (std::size_t i = 0; i < p.size(); ++i) vp += 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3);
  int solid = 0;
  for (std::size_t c : g.interior()) {
    spread += (1 - eps[c]) * g.cell_volume();
    if (body.cells[c] == 1.0) {
      ++solid;
      solid_eps_min = std::min(solid_eps_min, eps[c]);
    }
  }
  std::printf("particle volume %.6e m^3, spread %.6e m^3 (relative %.1e); %d solid cells, smallest eps_e there %.17g\n",
              vp, spread, std::abs(spread - vp) / vp, solid, solid_eps_min);
  CHECK(solid > 0);
  CHECK(solid_eps_min == 1.0);
  CHECK(std::abs(spread - vp) < 1e-12 * vp);

  // 0.4's whole-cell weights put volume into the body's edge cells.
  GasParticleCoupling<2> cell(g, drag::DiFelice{}, 0.05, void2d::Model::Slab, atbodies::Model::Cell);
  cell.set_solid_fraction(&body.cells, &body.faces);
  const auto& e0 = cell.void_fraction(p, p.size());
  double into_solid = 0;
  double solid_eps0 = 1;
  for (std::size_t c : g.interior()) {
    into_solid += (1 - e0[c]) * body.cells[c] * g.cell_volume();
    if (body.cells[c] == 1.0) solid_eps0 = std::min(solid_eps0, e0[c]);
  }
  std::printf("whole-cell weights: %.1f %% of the particle volume in the body's share of cells, eps_e down to %.4f in solid\n",
              100 * into_solid / vp, solid_eps0);
  CHECK(into_solid > 0.01 * vp);  // what the fluid weights remove
  CHECK(solid_eps0 < 1);  // the test reaches solid cells
}

TEST_CASE("beside a moving body the particles feel Eq. 16's gas velocity, and drag stays equal and opposite",
          "[gas][coupling][ibm][verification]") {
  const auto b = box();
  GasSolver<2> gas(b.grid(), b.s, b.bc, true);
  const GasGrid<2>& g = gas.grid();
  const BodyFields body = body_on(g);
  Particles<2> p = bed();
  GasParticleCoupling<2> cpl(g, drag::DiFelice{});
  cpl.set_solid_fraction(&body.cells, &body.faces);
  gas.initialize(cpl.void_fraction(p, p.size()));
  std::vector<Vec<2>> f;
  double worst_balance = 0, worst_eq16 = 0, umax = 0, ratio_max = 0;
  for (int k = 1; k <= 20; ++k) {
    for (std::size_t i = 0; i < p.size(); ++i) p.x[i] += b.s.dt * p.v[i];
    const auto& eps = cpl.void_fraction(p, p.size());
    cpl.deposit_drag(p, p.size(), gas);
    GasStepInput<2> in{&eps, &cpl.drag_coefficient(), &cpl.drag_source(), &body.faces, &body.velocity};
    gas.step(in);
    cpl.particle_forces(p, p.size(), gas, f);
    const auto F = cpl.gas_drag_field(gas);
    for (int a = 0; a < 2; ++a) {
      double on_particles = 0, on_gas = 0, scale = 0;
      for (const auto& d : cpl.particle_drag()) {
        on_particles += d[a];
        scale += std::abs(d[a]);
      }
      for (double v : F[a]) on_gas -= v * g.cell_volume();
      worst_balance = std::max(worst_balance, std::abs(on_particles + on_gas) / scale);
      const std::ptrdiff_t sa = g.stride[a];
      for (std::size_t q : gas.solved_faces(a)) umax = std::max(umax, std::abs(gas.velocity(a)[q]));
      for (std::size_t q : gas.solved_faces(a)) {
        const double ef = 0.5 * (gas.void_fraction()[q - sa] + gas.void_fraction()[q]);
        const double al = body.faces[a][q];
        if (al > 0.9) continue;  // Eq. 16 capped (alpha <= 0.95) and floored inside the body
        const double uf = (ef * gas.velocity(a)[q] - al * body.velocity[a][q]) / (ef - al);  // Eq. 16
        worst_eq16 = std::max(worst_eq16, std::abs(gas.fluid_velocity(a)[q] - uf));
        ratio_max = std::max(ratio_max, ef * (1 - al) / (ef - al));
      }
    }
  }
  std::printf("20 gas steps: |drag on particles + on gas| / sum |drag| <= %.2e; |u_f - Eq. 16| <= %.2e m/s "
              "(largest |u| %.3e m/s); eps_e (1 - alpha) / (eps_e - alpha) up to %.3f\n",
              worst_balance, worst_eq16, umax, ratio_max);
  CHECK(umax > 1e-3);
  CHECK(ratio_max > 1.05);  // the interstitial velocity differs from G* / (eps_e rho) here
  CHECK(worst_balance < 1e-12);
  CHECK(worst_eq16 < 1e-9 * umax);
}
