// The per-particle contact sums written to frames ([output] fields,
// docs/outputs.md): a column of two spheres at rest on the floor. Each is
// in equilibrium, so its contact forces sum to minus its weight; the lower
// touches the floor and the upper sphere (2 contacts), the upper only the
// lower (1). Tolerance: the column is placed touching and damped to rest for 10 ms (the
// residual speed leaves ~1e-9 of the weight).
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "dem_fixture.hpp"
#include "ibdem/scene/loader.hpp"

using namespace ibdem;

TEST_CASE("contact force sums balance the weight of a column at rest; coordination numbers", "[unit][dem]") {
  const MaterialSpec glass = test::material(8.7e9, 0.3, 2500);
  const double r = 1e-4, g = 9.81;
  Particles<3> p;
  p.add({{1e-3, 1e-3, r}}, Vec<3>::zero(), spin_zero<3>(), r, glass.density, 0, 0);
  p.add({{1e-3, 1e-3, 3 * r}}, Vec<3>::zero(), spin_zero<3>(), r, glass.density, 0, 1);
  p.add({{1.5e-3, 1.5e-3, 1.5e-3}}, Vec<3>::zero(), spin_zero<3>(), r, glass.density, 0, 2);  // in free flight throughout
  DemSettings ds = dem_defaults();
  DemRun ds_run;
  ds_run.dt = 2e-8;
  ds_run.skin = 0.3 * r;
  auto dem = std::make_unique<DemSolver<3>>(std::move(p), test::two_materials(glass, glass, 0.3, 0.5), test::box3(0, 2e-3),
                                            std::vector<FlatWall>{{2, -1, 0.0, 1}}, Vec<3>{{0, 0, -g}}, ds, ds_run);
  for (int k = 0; k < 500000; ++k) dem->step();  // 10 ms: the free sphere falls 0.5 mm
  const auto& q = dem->particles();
  const auto fc = dem->contact_force_sum();
  const auto z = dem->coordination_numbers();
  for (std::size_t i = 0; i < q.size(); ++i) {
    const auto id = q.id[i];
    INFO("particle id " << id);
    if (id == 2) {
      CHECK(z[i] == 0);
      CHECK(norm(fc[i]) == 0.0);
      continue;
    }
    const double w = q.mass[i] * g;
    CHECK(fc[i][2] == Approx(w).epsilon(1e-6));
    CHECK(std::abs(fc[i][0]) < 1e-9 * w);
    CHECK(std::abs(fc[i][1]) < 1e-9 * w);
    CHECK(z[i] == (id == 0 ? 2 : 1));
  }
  CHECK(dem->active_contacts() == 2);
}
