// A free body (Eqs. 28-29): a disc settling under gravity midway between
// two vertical walls, in creeping flow. Its velocity history must follow
// the force balance m dv/dt = m g + F_gas, start at g t, and end at the
// terminal velocity where Faxen's wall-corrected Stokes drag balances the
// weight: U = m g K / (4 pi mu), K = ln(l/a) + c0 + c2 (a/l)^2 + ...
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "csv_data.hpp"
#include "gas_fixture.hpp"
#include "ibdem/ibm/immersed_boundary.hpp"

using namespace ibdem;

TEST_CASE("a disc settling between walls reaches Faxen's terminal velocity", "[ibm]") {
  double K = 0;
  const double a = 1e-3, l = 4e-3;  // radius, half gap
  for (const auto& r : test::read_csv(IBDEM_TEST_DATA "/verification/data/faxen_cylinder_channel.csv")) {
    const double c = std::stod(r.at("coefficient"));
    const int p = std::stoi(r.at("term").substr(1));
    K += c * std::pow(a / l, p);
  }
  K += std::log(l / a);
  const int per_radius = 6;  // D / h = 12
  const double h = a / per_radius, depth = 1e-3;
  const int nx = static_cast<int>(std::lround(2 * l / h)), ny = 3 * nx;
  GasGrid<2> grid({nx, ny}, {0.0, 0.0}, {nx * h, ny * h}, {false, false}, depth);
  GasSettings s = gas_defaults();
  s.viscosity = 5e-3;  // a viscous gas: Re = rho U 2a / mu ~ 4e-3 (creeping flow)
  s.gravity = {0.0, -9.81, 0.0};
  const double rho_f = s.molar_mass * s.pressure / (GasSolver<2>::kGasConstant * s.temperature);
  s.dt = 0.6 * h * h * rho_f / (4 * 4.0 / 3.0 * s.viscosity);  // 0.6 of the explicit viscous limit
  s.tolerance = 1e-8;
  s.max_iterations = 30;
  s.threads = 2;
  std::array<GasBoundary, 4> bc{};  // walls all round
  GasSolver<2> gas(grid, s, bc, true);
  BodyMotion m;
  m.kind = BodyMotion::Kind::Free;
  m.density = 30.0;  // 25 x the gas: added mass 4 %
  std::vector<RigidBody<2>> bodies;
  bodies.emplace_back("disc", std::shared_ptr<const SolidShape>(make_cylinder(a, {{0, 0, 1}}, 0)), m, 0,
                      Vec<2>{{l, 0.75 * ny * h}}, depth);
  RigidBody<2>& b = bodies[0];
  ImmersedBoundary<2> ibm(grid, {nx * h, ny * h}, 2);
  ibm.update(bodies);
  gas.initialize(std::vector<double>(grid.total, 1.0));
  const double mass = b.mass(), weight = mass * 9.81;
  const double U_faxen = weight / depth * K / (4 * M_PI * s.viscosity);  // Stokes: F/(mu U L) = 4 pi / K
  // The disc's mass from the geometry (Eqs. 28-29 need it): pi a^2 depth rho.
  CHECK(mass == Approx(M_PI * a * a * depth * m.density).epsilon(2e-3));
  const double t_end = 8e-3;
  const long steps = std::lround(t_end / s.dt);
  const std::vector<double> eps(grid.total, 1.0);
  double v_prev = 0, worst_balance = 0, v_early = 0;
  for (long k = 1; k <= steps; ++k) {
    ibm.update(bodies);
    gas.step(test::with_bodies(eps, ibm));
    // Force balance over this step: the body's new velocity is the old one
    // plus (m g + F_gas) dt / m (Eq. 28), with F_gas from this gas step.
    ibm.collect_forces(bodies, gas);
    const Vec<2> F{{b.gas_force[0], b.gas_force[1] - weight}};
    b.integrate(s.dt, F, b.gas_torque);
    const double expect = v_prev + F[1] * s.dt / mass;
    worst_balance = std::max(worst_balance, std::abs(b.velocity()[1] - expect));
    v_prev = b.velocity()[1];
    if (k == 5) v_early = -b.velocity()[1] / (9.81 * k * s.dt);
  }
  const double U = -b.velocity()[1];
  std::printf("K = %.4f; terminal velocity %.5e m/s, Faxen %.5e m/s, ratio %.4f; early v/(g t) %.4f; "
              "Re %.1e; lateral drift %.2e m; %ld steps\n",
              K, U, U_faxen, U / U_faxen, v_early, rho_f * U * 2 * a / s.viscosity, b.center()[0] - l, steps);
  CHECK(worst_balance < 1e-12);
  // Starting from rest the gas barely resists: v = g t within the 4 % added mass.
  CHECK(v_early == Approx(1.0).margin(0.06));
  // Terminal velocity within 5 %: the diffuse interface (width ~0.3 h)
  // enlarges the disc by a few per cent of a at D / h = 12.
  CHECK(U / U_faxen == Approx(1.0).margin(0.05));
  // Midway between the walls it falls straight.
  CHECK(std::abs(b.center()[0] - l) < 1e-3 * a);
}
