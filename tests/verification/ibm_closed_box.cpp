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
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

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

}  // namespace

TEST_CASE("a closed immersed box carries its gas: no leak, rigid-column pressure", "[ibm]") {
  const double h = 0.25e-3, A = 0.9e-3, f = 55.0, w = 2 * M_PI * f, g = 9.81, depth = 1.1e-4;
  GasGrid<2> grid({39, 65}, {0.0, 0.0}, {39 * h, 65 * h}, {false, false}, depth);
  GasSettings s;
  s.dt = 2e-5;
  s.gravity = {0.0, -g, 0.0};
  std::array<GasBoundary, 4> bc{};
  bc[2].type = bc[3].type = GasFace::Outflow;  // y lower / upper open, as in the scene
  GasSolver<2> gas(grid, s, bc);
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
  ibm.update(bodies, gas);
  const std::vector<double> eps(grid.total, 1.0);
  gas.initialize(eps);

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
    ibm.update(bodies, gas);
    gas.step(eps);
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
  const auto cv = fit3(vel);
  const auto cp = fit3(dp);
  const double column = rho_mean * A * w * w * dy, weight = rho_mean * g * dy;
  std::printf("mean gas velocity inside / box velocity: in phase %.5f, quadrature %+.5f, offset %+.5f\n", cv[1],
              cv[2], cv[0]);
  std::printf("p(%.2f mm) - p(%.2f mm): %.4f Pa + %.4f Pa sin(wt) + %.4f Pa cos(wt); rigid column: %.4f - %.4f sin(wt)\n",
              1e3 * grid.cell_center(1, jlo), 1e3 * grid.cell_center(1, jhi), cp[0], cp[1], cp[2], weight, column);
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
