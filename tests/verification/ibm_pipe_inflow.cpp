// Gas entering an immersed pipe through an inflow face on an axis that is
// periodic for the particles and the bodies (issue 21, item 1: the paper's
// conveying, "the gas is injected at a constant mass flow rate at the
// lefthand side"). The box of ibm_pipe_flow.cpp (an inverted cylinder of
// R = 5 h along x, three cells of solid each side), 16 cells long; x_lower
// a mass inflow at U, x_upper a fixed pressure; the body repeats along x
// (ImmersedBoundary's `periodic`), the gas does not. Steady state after
// 4 R^2 / nu.
//
// Checks: (1) the inflow enters the gas side of its face only: its mass
// flow is rho_0 U times the face's gas-side area (sum of 1 - alpha h^2),
// and at steady state the gas gains mass at less than 1e-4 of that rate
// (measured 7e-6: the gas in the solid around the pipe still filling
// through the diffuse surface). Before the inflow was weighted by 1 - alpha
// (measured with that build) it put 3.23x this flow through the face, most
// of it into the solid, where no face lets it out: the mass grew at 1.11x
// the gas-side inflow rate and the pipe's dp/dx came out 2.12x the drive's;
// (2) the developed pressure gradient over the downstream half equals the
// gradient [gas.drive] holds for the same superficial velocity in a
// periodic box of the same cross-section (the same diffuse surface, so the
// same first-order error against Hagen-Poiseuille), within 1 %: the
// entrance length at Re = 0.1 is about 0.6 R, the half starts 8 cells in.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "gas_fixture.hpp"
#include "ibdem/ibm/immersed_boundary.hpp"

using namespace ibdem;

namespace {

constexpr double kR = 1e-3, kU = 0.05, kMu = 1e-3;
constexpr int kPerRadius = 5;

struct Pipe {
  double h = kR / kPerRadius;
  int nyz = 2 * kPerRadius + 6;
  double half = 0.5 * nyz * h;
  GasSettings s = gas_defaults();
  double rho = 0;
  Pipe() {
    s.viscosity = kMu;
    s.tolerance = 1e-9;
    s.max_iterations = 30;
    rho = s.molar_mass * s.pressure / (GasSolver<3>::kGasConstant * s.temperature);
    s.dt = 0.5 * h * h / (2 * 4.0 / 3.0 * kMu / rho * 3);  // half the explicit viscous limit in 3-D
  }
  long steps() const { return std::lround(4 * kR * kR / (kMu / rho) / s.dt); }
  std::vector<RigidBody<3>> body(int nx) const {
    std::vector<RigidBody<3>> b;
    b.emplace_back("pipe", std::shared_ptr<const SolidShape>(make_inverted(make_cylinder(kR, {{1, 0, 0}}, 0))),
                   BodyMotion{}, 0, Vec<3>{{0.5 * nx * h, 0.0, 0.0}}, 1.0);
    return b;
  }
};

// Mean dp/dx over cell centres i0..i1 of the gas side (cells with alpha < 0.5).
double gradient(const GasSolver<3>& gas, const ImmersedBoundary<3>& ibm, int i0, int i1) {
  const GasGrid<3>& g = gas.grid();
  double p0 = 0, p1 = 0;
  int n0 = 0, n1 = 0;
  for (std::size_t k : g.interior()) {
    if (ibm.cell_alpha()[k] >= 0.5) continue;
    const int i = g.coords(k)[0];
    if (i == i0) p0 += gas.pressure()[k], ++n0;
    if (i == i1) p1 += gas.pressure()[k], ++n1;
  }
  return (p1 / n1 - p0 / n0) / ((i1 - i0) * g.h[0]);
}

}  // namespace

TEST_CASE("gas enters an immersed pipe through an inflow face on a particle-periodic axis", "[ibm][gas]") {
  const Pipe P;
  const std::array<bool, 3> body_periodic{true, false, false};
  // The inflow pipe: gas not periodic along x, the body is.
  const int nx = 16;
  GasGrid<3> grid({nx, P.nyz, P.nyz}, {0.0, -P.half, -P.half}, {nx * P.h, P.half, P.half}, {false, false, false}, 1.0);
  std::array<GasBoundary, 6> bc{};
  bc[0].type = GasFace::MassInflow;
  bc[0].velocity = kU;
  bc[1].type = GasFace::Pressure;
  bc[1].pressure = P.s.pressure;
  GasSolver<3> gas(grid, P.s, bc, true);
  const auto bodies = P.body(nx);
  ImmersedBoundary<3> ibm(grid, {nx * P.h, P.half, P.half}, 1, &body_periodic);
  ibm.update(bodies);
  gas.initialize(std::vector<double>(grid.total, 1.0));
  const std::vector<double> eps(grid.total, 1.0);
  const long steps = P.steps();
  for (long k = 0; k < steps; ++k) gas.step(test::with_bodies(eps, ibm));

  // (1) The inflow face's mass flow, and how fast the gas still gains mass.
  const auto& alpha = ibm.face_alpha()[0];
  double open = 0, inflow = 0;
  for (int j = 0; j < P.nyz; ++j)
    for (int l = 0; l < P.nyz; ++l) {
      const std::size_t f = grid.index({0, j, l});
      inflow += gas.mass_flux(0)[f] * P.h * P.h;
      open += (1 - alpha[f]) * P.h * P.h;
    }
  const double target = P.rho * kU * open;  // kg/s through the gas side
  const double m0 = gas.total_mass();
  gas.step(test::with_bodies(eps, ibm));
  const double gain = (gas.total_mass() - m0) / P.s.dt / target;
  const double share = open / (P.nyz * P.nyz * P.h * P.h);

  // (2) The same pipe, periodic, under [gas.drive].
  GasSettings sd = P.s;
  sd.drive_axis = 0;
  sd.drive_velocity = kU;
  const int nd = 4;
  GasGrid<3> pgrid({nd, P.nyz, P.nyz}, {0.0, -P.half, -P.half}, {nd * P.h, P.half, P.half}, {true, false, false}, 1.0);
  GasSolver<3> driven(pgrid, sd, std::array<GasBoundary, 6>{}, true);
  const auto pbodies = P.body(nd);
  ImmersedBoundary<3> pibm(pgrid, {nd * P.h, P.half, P.half}, 1);
  pibm.update(pbodies);
  driven.initialize(std::vector<double>(pgrid.total, 1.0));
  const std::vector<double> peps(pgrid.total, 1.0);
  for (long k = 0; k < steps; ++k) driven.step(test::with_bodies(peps, pibm));
  const double dpdx_in = gradient(gas, ibm, nx / 2, nx - 2), dpdx_drive = driven.drive_gradient();
  const double exact = -8 * kMu * kU / (kR * kR);
  std::printf("inflow pipe, R/h = %d, %d cells long, %ld steps: gas-side share of the inflow face %.4f; "
              "inflow %.12g of rho_0 U x gas-side area; the gas gains mass at %.2e of it\n",
              kPerRadius, nx, steps, share, inflow / target, gain);
  std::printf("dp/dx downstream %.6g Pa/m, under the drive %.6g Pa/m (ratio %.5f); Hagen-Poiseuille %.6g\n", dpdx_in,
              dpdx_drive, dpdx_in / dpdx_drive, exact);
  CHECK(share < 0.6);  // the inflow face is mostly solid: the weighting matters here
  CHECK(inflow / target == Approx(1.0).epsilon(1e-12));
  CHECK(std::abs(gain) < 1e-4);
  CHECK(dpdx_in / dpdx_drive == Approx(1.0).margin(0.01));
}
