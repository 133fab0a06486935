// A sphere launched sliding (no spin) on a plane with friction mu: Coulomb
// friction mu m g decelerates it and spins it up until it rolls, at
// v = 5/7 v0, after t = 2 v0 / (7 mu g) (solid sphere, I = 2/5 m R^2).
#include <catch2/catch.hpp>
#include <cmath>

#include "dem_fixture.hpp"

using namespace ibdem;

namespace {

template <int D>
void check_rolling(double mu, double v0) {
  const double R = 0.5e-3, g = 9.81;
  DemSolver<D> dem = test::sphere_on_floor<D>(R, g, mu, 0.3, 0.0, v0, 0.0);
  const double t_roll = 2 * v0 / (7 * mu * g);
  const long steps = static_cast<long>(1.5 * t_roll / dem.time_step());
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
