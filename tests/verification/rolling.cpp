// A sphere launched sliding (no spin) on a plane with friction mu: Coulomb
// friction mu m g decelerates it and spins it up until it rolls, at
// v = 5/7 v0, after t = 2 v0 / (7 mu g) (solid sphere, I = 2/5 m R^2).
#include <catch2/catch.hpp>
#include <cmath>

#include "dem_fixture.hpp"
#include "ibdem/dem/time_step.hpp"

using namespace ibdem;

namespace {

template <int D>
void check_rolling(double mu, double v0) {
  const double R = 0.5e-3, g = 9.81;
  const MaterialSpec glass = test::material(8.7e9, 0.3, 2500);
  const MaterialSpec steel = test::material(210e9, 0.29, 7900);
  const double mass = glass.density * 4.0 / 3.0 * M_PI * R * R * R;
  // Start at the static Hertz overlap so there is no bounce.
  const PairProps pw = pair_props(glass, steel, mu, 0.3);
  const double d_eq = std::pow(3 * mass * g / (4 * pw.e_star * std::sqrt(R)), 2.0 / 3.0);
  Particles<D> p;
  Vec<D> x = Vec<D>::zero(), v = Vec<D>::zero(), grav = Vec<D>::zero();
  x[D - 1] = R - d_eq;
  v[0] = v0;
  grav[D - 1] = -g;
  p.add(x, v, spin_zero<D>(), R, glass.density, 0, 0);
  Box box;
  box.upper = {1.0, 1.0, 1.0};
  box.lower = {-1.0, -1.0, 0.0};
  box.periodic = {false, false, false};
  std::vector<FlatWall> walls = {{D - 1, -1, 0.0}};
  DemSettings s;
  s.dt = 0.1 * rayleigh_time_step(R, glass.density, glass.youngs_modulus, glass.poisson_ratio);
  s.skin = 0.2 * R;
  DemSolver<D> dem(std::move(p), test::two_materials(glass, steel, mu, 0.3), box, walls, 1, grav, s);
  const double t_roll = 2 * v0 / (7 * mu * g);
  const long steps = static_cast<long>(1.5 * t_roll / s.dt);
  for (long k = 0; k < steps; ++k) dem.step();
  const auto& q = dem.particles();
  double spin;
  if constexpr (D == 3) spin = q.w[0][1]; else spin = q.w[0];
  const double v_end = q.v[0][0];
  INFO("D = " << D << ", mu = " << mu << ": v = " << v_end << ", 5/7 v0 = " << 5.0 / 7.0 * v0);
  // 1 %: the bound.
  CHECK(v_end == Approx(5.0 / 7.0 * v0).epsilon(0.01));
  // Rolling without slip: v = -w R (3-D: spin about y; 2-D: about z, positive anticlockwise).
  const double w_roll = D == 3 ? v_end / R : -v_end / R;
  CHECK(spin == Approx(w_roll).epsilon(0.01));
}

}  // namespace

TEST_CASE("sliding sphere rolls at 5/7 of its initial speed (3-D)", "[verification][dem]") {
  check_rolling<3>(0.3, 0.1);
  check_rolling<3>(0.1, 0.05);
}

TEST_CASE("sliding sphere rolls at 5/7 of its initial speed (2-D)", "[verification][dem]") {
  check_rolling<2>(0.3, 0.1);
}
