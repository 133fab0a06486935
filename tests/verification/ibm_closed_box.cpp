// A closed container moving through the gas grid: the vibrated box of
// scenes/vibrated_bed_air.toml without particles (2-D, 0.25 mm cells, the
// inverted 8.25 mm x 13.2 mm box, y = A sin(2 pi f t), A = 0.9 mm,
// f = 55 Hz, Eq. 33; gas step 2e-5 s; the domain's top and bottom open, as
// in the scene). The paper's case 3 needs the box closed to the air ("no
// air leaving or entering"), with only the diffuse surface of Eqs. 25-27
// and the virtual force of Eqs. 23-24 to keep it so.
//
// Closed form for a leak-free rigid container (the gas inside moves as one
// body: the acoustic time across it, 40 us, is 1/450 of the period):
//   (1) the mean gas velocity inside equals the box velocity A w cos(w t);
//   (2) the pressure difference between two heights inside is the weight
//       and inertia of the column between them, rho (g + a) dy, with the
//       box acceleration a = -A w^2 sin(w t).
// Measured by least squares over two periods (after 2 ms), in phase with
// and in quadrature to the box velocity / acceleration.
//
// Then with a porous plug held fixed in the lab (a bed the box moves
// around: rows at y = 5-7.5 mm, Darcy drag B = 5e5 kg/m^3/s, that of a
// packed bed of the paper's particles): every bit of the box's swept flux
// must pass through the plug, so the pressure drop across it is
// B L A w cos(w t) (Darcy; L = 2.5 mm), 389 Pa, the size of the bed's in
// case 3. Air bypassing the plug through the walls would lower it.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "gas_fixture.hpp"
#include "ibdem/ibm/immersed_boundary.hpp"

using namespace ibdem;

namespace {

// Least squares y = c0 + c1 s + c2 c over samples (s, c, y).
std::array<double, 3> fit3(const std::vector<std::array<double, 3>>& samples) {
  double M[3][3] = {}, v[3] = {};
  for (const auto& q : samples) {
    const double x[3] = {1.0, q[0], q[1]};
    for (int i = 0; i < 3; ++i) {
      v[i] += x[i] * q[2];
      for (int j = 0; j < 3; ++j) M[i][j] += x[i] * x[j];
    }
  }
  for (int i = 0; i < 3; ++i)  // Gaussian elimination, no pivoting needed (SPD)
    for (int j = i + 1; j < 3; ++j) {
      const double f = M[j][i] / M[i][i];
      v[j] -= f * v[i];
      for (int k = 0; k < 3; ++k) M[j][k] -= f * M[i][k];
    }
  std::array<double, 3> c{};
  for (int i = 2; i >= 0; --i) {
    double s = v[i];
    for (int k = i + 1; k < 3; ++k) s -= M[i][k] * c[k];
    c[i] = s / M[i][i];
  }
  return c;
}

struct BoxRun {
  std::array<double, 3> velocity;  // mean gas velocity inside / (A w): offset, cos (in phase), sin
  std::array<double, 3> dp;        // p(low row) - p(high row), Pa: offset, sin, cos
  double column, weight;           // rho A w^2 dy and rho g dy, Pa
  double mass_drift;               // relative change of the domain's gas mass
};

// The vibrated box over two periods (after 2 ms of start-up); plug_drag:
// the Darcy coefficient of a plug held fixed in the lab (0: none).
BoxRun vibrated_box(double plug_drag) {
  const double h = 0.25e-3, A = 0.9e-3, f = 55.0, w = 2 * M_PI * f, g = 9.81, depth = 1.1e-4;
  GasGrid<2> grid({39, 65}, {0.0, 0.0}, {39 * h, 65 * h}, {false, false}, depth);
  GasSettings s = gas_defaults();
  s.dt = 2e-5;
  s.gravity = {0.0, -g, 0.0};
  std::array<GasBoundary, 4> bc{};
  bc[2].type = bc[3].type = GasFace::Outflow;  // y lower / upper open, as in the scene
  GasSolver<2> gas(grid, s, bc, true);
  BodyMotion shake;
  shake.kind = BodyMotion::Kind::Sinusoidal;
  shake.direction = {0, 1, 0};
  shake.amplitude = A;
  shake.frequency = f;
  const Vec<2> centre{{0.75e-3 + 4.125e-3, 1.5e-3 + 6.6e-3}};
  std::vector<RigidBody<2>> bodies;
  bodies.emplace_back("box", std::shared_ptr<const SolidShape>(make_inverted(make_box({4.125e-3, 6.6e-3, 1.0}))),
                      shake, 0, centre, depth);
  ImmersedBoundary<2> ibm(grid, {39 * h, 65 * h}, 1);
  ibm.update(bodies);
  const std::vector<double> eps(grid.total, 1.0);
  gas.initialize(eps);
  // Faces 20-29 of both components (y 5-7.5 mm), across the whole width;
  // a plug at rest: S = B v_plug = 0.
  FaceFields<2> B, S;
  for (int a = 0; a < 2; ++a) {
    B[a].assign(grid.total, 0.0);
    S[a].assign(grid.total, 0.0);
    if (plug_drag > 0)
      for (int i = 0; i < 39; ++i)
        for (int j = 20; j < 30; ++j) B[a][grid.index({i, j})] = plug_drag;
  }
  const double m0 = gas.total_mass();

  // Inside the box at every phase, at least 3 cells from its walls (the
  // solid-fraction band is ~1 cell wide): x 1.5..8.25 mm, y 3.15..13.05 mm.
  const double xlo = 1.5e-3, xhi = 8.25e-3, ylo = 3.15e-3, yhi = 13.05e-3;
  const int jlo = static_cast<int>(std::ceil(ylo / h - 0.5)), jhi = static_cast<int>(std::floor(yhi / h - 0.5));
  const double dy = grid.cell_center(1, jhi) - grid.cell_center(1, jlo);
  std::vector<std::array<double, 3>> vel, dp;
  const long steps = std::lround(2.0 / f / s.dt) + 100;  // 2 ms of start-up + two periods
  double rho_mean = 0;
  for (long k = 1; k <= steps; ++k) {
    const double t = k * s.dt;
    bodies[0].set_time(t);
    ibm.update(bodies);
    GasStepInput<2> in = test::with_bodies(eps, ibm);
    in.drag_coefficient = &B;
    in.drag_source = &S;
    gas.step(in);
    if (t < 2e-3) continue;
    double usum = 0, plo = 0, phi = 0, rho = 0;
    int nu = 0, np = 0;
    for (int i = 0; i < 39; ++i) {
      const double x = grid.cell_center(0, i);
      if (x < xlo || x > xhi) continue;
      for (int j = jlo + 1; j <= jhi; ++j) {  // y-faces between the two rows
        usum += gas.fluid_velocity(1)[grid.index({i, j})];
        ++nu;
      }
      plo += gas.pressure()[grid.index({i, jlo})];
      phi += gas.pressure()[grid.index({i, jhi})];
      rho += gas.density()[grid.index({i, jlo})] + gas.density()[grid.index({i, jhi})];
      ++np;
    }
    vel.push_back({std::cos(w * t), std::sin(w * t), usum / nu / (A * w)});
    dp.push_back({std::sin(w * t), std::cos(w * t), (plo - phi) / np});
    rho_mean += rho / (2 * np);
  }
  rho_mean /= static_cast<double>(dp.size());
  const BoxRun r{fit3(vel), fit3(dp), rho_mean * A * w * w * dy, rho_mean * g * dy, gas.total_mass() / m0 - 1};
  std::printf("plug B = %g: mean gas velocity inside / box velocity: in phase %.5f, quadrature %+.5f, offset %+.5f\n",
              plug_drag, r.velocity[1], r.velocity[2], r.velocity[0]);
  std::printf("  p(%.2f mm) - p(%.2f mm): %.4f Pa + %.4f Pa sin(wt) + %.4f Pa cos(wt); rigid column: %.4f - %.4f sin(wt);"
              " domain gas mass drift %.3e\n",
              1e3 * grid.cell_center(1, jlo), 1e3 * grid.cell_center(1, jhi), r.dp[0], r.dp[1], r.dp[2], r.weight,
              r.column, r.mass_drift);
  return r;
}

}  // namespace

TEST_CASE("a closed immersed box carries its gas: no leak, rigid-column pressure", "[ibm]") {
  const BoxRun r = vibrated_box(0.0);
  const auto& cv = r.velocity;
  const auto& cp = r.dp;
  const double column = r.column, weight = r.weight;
  // Measured: in phase 1.00004, quadrature 0.00000, offset 0.00000; the
  // inertia term 1.2228 Pa against 1.2231 Pa, the weight 0.1116 Pa exactly,
  // the out-of-phase pressure 0.0042 Pa.
  // (1) A leak through the top or bottom wall of q times the box's swept
  // flux shows as 1 - q in phase. Tolerance 0.2 %: the SIMPLE tolerance
  // (1e-6 of a cell's mass per step) and the start-up (the box starts at
  // full speed, Eq. 33, and rings in the box's acoustic modes) stay below
  // 1e-4 here; 0.2 % is 50 x the measured error and far below anything
  // that would change the air pumped through the bed in case 3 (without
  // the virtual force the gas would stay behind: in phase ~0).
  CHECK(cv[1] == Approx(1.0).margin(2e-3));
  CHECK(std::abs(cv[2]) < 2e-3);
  CHECK(std::abs(cv[0]) < 2e-3);
  // (2) The inertia term to 0.5 %, the out-of-phase part below 1 % of it
  // (the ringing, measured 0.34 %), the weight to 0.005 Pa (4 %).
  CHECK(-cp[1] == Approx(column).epsilon(0.005));
  CHECK(std::abs(cp[2]) < 0.01 * column);
  CHECK(cp[0] == Approx(weight).margin(0.005));
}

TEST_CASE("a box moving around a fixed porous plug pumps its whole swept flux through it", "[ibm]") {
  const double B = 5e5, L = 2.5e-3, A = 0.9e-3, w = 2 * M_PI * 55.0;
  const BoxRun r = vibrated_box(B);
  const double darcy = B * L * A * w;  // 388.8 Pa
  // Measured: 388.52 Pa in phase with the box velocity (0.07 % low), 4.09 Pa
  // in phase with its acceleration (the rigid column's -1.22 Pa plus the
  // compression of the gas on either side of the plug, ~1.4 % of the drop,
  // in quadrature by nature). Tolerance 0.5 %: what bypasses the plug
  // through the walls lowers the in-phase drop one for one.
  CHECK(r.dp[2] == Approx(darcy).epsilon(0.005));
  CHECK(std::abs(r.dp[1]) < 0.03 * darcy);
  // The moving diffuse walls with 389 Pa across the plug exchange a little
  // gas with the solid outside the box: the domain's mass rises by 1.1e-4
  // over the two periods here (the interior's mean pressure by ~290 Pa/s;
  // in scenes/vibrated_bed_air.toml the gas mass fell by 0.12 % over the
  // first 0.4 s and then stayed; without the plug, -9e-7). A guard at 5e-4.
  CHECK(std::abs(r.mass_drift) < 5e-4);
}
