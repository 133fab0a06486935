// The force computation gives the same result for any thread count, to
// round-off (the order of a few sums differs at the thread boundaries).
#include <catch2/catch.hpp>
#include <cmath>

#include "dem_fixture.hpp"
#include "ibdem/scene/loader.hpp"
#include "ibdem/dem/time_step.hpp"
#include "random_bed.hpp"

using namespace ibdem;

namespace {

template <int D>
Particles<D> run(int threads, long steps, Box box, Vec<D> g) {
  const MaterialSpec glass = test::material(8.7e9, 0.3, 2500);
  Particles<D> p = test::random_particles<D>(box, D == 3 ? 2000 : 1500, 40e-6, 60e-6, 0.3, 7);
  DemSettings s = dem_defaults();
  DemRun s_run;
  s_run.dt = 0.2 * rayleigh_time_step(40e-6, glass.density, glass.youngs_modulus, glass.poisson_ratio);
  s_run.skin = 0.3 * 40e-6;
  s_run.threads = threads;
  std::vector<FlatWall> walls;
  for (int k = 0; k < D; ++k)
    if (!box.periodic[k]) {
      walls.push_back({k, -1, box.lower[k], 1});
      walls.push_back({k, +1, box.upper[k], 1});
    }
  DemSolver<D> dem(std::move(p), test::two_materials(glass, glass, 0.3, 0.05), box, walls, g, s, s_run);
  for (long k = 0; k < steps; ++k) dem.step();
  // Back in id order for comparison.
  Particles<D> out = dem.particles();
  std::vector<std::uint32_t> order(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) order[out.id[i]] = static_cast<std::uint32_t>(i);
  out.permute(order);
  return out;
}

template <int D>
void compare(Box box, Vec<D> g) {
  const long steps = 3000;
  const Particles<D> a = run<D>(1, steps, box, g), b = run<D>(2, steps, box, g);
  double dx = 0, dv = 0, vmax = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    dx = std::max(dx, norm(a.x[i] - b.x[i]) / a.radius[i]);
    dv = std::max(dv, norm(a.v[i] - b.v[i]));
    vmax = std::max(vmax, norm(a.v[i]));
  }
  INFO("max |dx|/R = " << dx << ", max |dv|/v_max = " << dv / vmax);
  // Round-off after 3000 steps of a colliding system: far below 1e-9.
  CHECK(dx < 1e-9);
  CHECK(dv / vmax < 1e-9);
}

}  // namespace

TEST_CASE("1 and 2 threads agree to round-off (3-D, periodic)", "[verification][dem][threads]") {
  compare<3>(test::box3(0.0, 1.4e-3, true), Vec<3>::zero());
}

TEST_CASE("1 and 2 threads agree to round-off (2-D, walls, gravity)", "[verification][dem][threads]") {
  Box box;
  box.upper = {6e-3, 6e-3, 0};
  box.periodic = {true, false, false};
  compare<2>(box, Vec<2>{{0.0, -9.81}});
}
