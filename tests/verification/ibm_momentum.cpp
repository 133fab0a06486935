// Momentum balance of the immersed boundary: the virtual force f' acts on
// the gas (Eqs. 21, 24) and, integrated with the opposite sign, on the body
// (Eqs. 28-29), so gas plus body momentum changes only by the external
// force. A fully periodic box (no walls, no gravity on the gas) has no
// other external force: the discrete convection, stress and pressure terms
// telescope to zero, so the balance must hold to round-off.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "gas_fixture.hpp"
#include "ibdem/ibm/immersed_boundary.hpp"

using namespace ibdem;

namespace {
template <int D>
Vec<D> gas_momentum(const GasSolver<D>& gas) {
  Vec<D> P = Vec<D>::zero();
  for (int a = 0; a < D; ++a)
    for (std::size_t f : gas.solved_faces(a)) P[a] += gas.mass_flux(a)[f] * gas.grid().cell_volume();
  return P;
}
}  // namespace

TEST_CASE("gas plus free body momentum changes by the external force alone", "[ibm]") {
  const double L = 8e-3, h = L / 40, depth = 1e-3;
  GasGrid<2> grid({40, 40}, {0.0, 0.0}, {L, L}, {true, true}, depth);
  GasSettings s = gas_defaults();
  s.dt = 2e-5;
  s.tolerance = 1e-9;
  s.max_iterations = 30;
  std::array<GasBoundary, 4> bc{};
  GasSolver<2> gas(grid, s, bc, true);
  BodyMotion m;
  m.kind = BodyMotion::Kind::Free;
  m.density = 50.0;  // 40 x the gas: the explicit exchange is stable
  std::vector<RigidBody<2>> bodies;
  bodies.emplace_back("disc", std::shared_ptr<const SolidShape>(make_cylinder(1e-3, {{0, 0, 1}}, 0)), m, 0,
                      Vec<2>{{0.37 * L, 0.52 * L}}, depth);
  ImmersedBoundary<2> ibm(grid, {L, L}, 1);
  ibm.update(bodies);
  gas.initialize(std::vector<double>(grid.total, 1.0));
  RigidBody<2>& b = bodies[0];
  const Vec<2> F_ext{{3e-5, -1.5e-5}};  // N, on the body for the first half
  const Vec<2> P0 = gas_momentum(gas) + b.momentum();
  Vec<2> impulse = Vec<2>::zero();
  const int steps = 400;
  double scale = 0;
  for (int k = 0; k < steps; ++k) {
    const Vec<2> F = k < steps / 2 ? F_ext : Vec<2>::zero();
    ibm.update(bodies);  // alpha, U_obj at the body's pose
    gas.step(test::with_bodies(std::vector<double>(grid.total, 1.0), ibm));
    ibm.collect_forces(bodies, gas);  // - int f' dV (Eq. 28)
    b.integrate(s.dt, b.gas_force + F, b.gas_torque);
    impulse += F * s.dt;
    scale = std::max(scale, norm(b.momentum()));
  }
  const Vec<2> P1 = gas_momentum(gas) + b.momentum();
  const Vec<2> err = P1 - P0 - impulse;
  std::printf("body momentum %.3e kg m/s, gas %.3e; balance error %.2e %.2e (relative %.1e)\n", norm(b.momentum()),
              norm(gas_momentum(gas)), err[0], err[1], norm(err) / scale);
  // The body moved and the gas took momentum from it.
  CHECK(norm(b.center() - Vec<2>{{0.37 * L, 0.52 * L}}) > 0.1 * h);
  CHECK(norm(gas_momentum(gas)) > 0.01 * norm(impulse));
  // Round-off: 400 steps of sums over 1600 faces, each ~1e-16 relative.
  CHECK(norm(err) < 1e-11 * scale);
}
