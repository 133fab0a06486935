// An elastic bed (no damping, no friction) conserves kinetic plus elastic
// energy: over 10^5 velocity-Verlet steps, no secular drift beyond 1e-4 of
// the kinetic energy.
#include <catch2/catch.hpp>

#include "dem_fixture.hpp"
#include "ibdem/scene/loader.hpp"
#include "ibdem/dem/time_step.hpp"
#include "random_bed.hpp"

using namespace ibdem;

TEST_CASE("elastic bed of 1000 particles: no secular energy drift", "[verification][dem]") {
  const MaterialSpec glass = test::material(8.7e9, 0.3, 2500);
  Box box = test::box3(0.0, 1.6e-3, true);
  // Solid fraction about 0.25, so that contacts are frequent.
  Particles<3> p = test::random_particles<3>(box, 1000, 45e-6, 55e-6, 0.5, 42);
  DemSettings s = dem_defaults();
  DemRun s_run;
  s_run.dt = 0.2 * rayleigh_time_step(45e-6, glass.density, glass.youngs_modulus, glass.poisson_ratio);
  s_run.skin = 0.3 * 45e-6;
  s.max_overlap = 0.5;
  DemSolver<3> dem(std::move(p), test::two_materials(glass, glass, 0.0, 0.0), box, {}, Vec<3>::zero(), s, s_run);
  const double ke0 = dem.kinetic_energy();
  const long steps = 100000, window = 2000;
  double e_start = 0, e_end = 0;
  std::size_t contacts_seen = 0;
  for (long k = 0; k < steps; ++k) {
    dem.step();
    if (k < window || k >= steps - window) {
      const double e = dem.kinetic_energy() + dem.elastic_energy();
      (k < window ? e_start : e_end) += e / window;
    }
    if (k % 1000 == 0) contacts_seen += dem.active_contacts();
  }
  const double drift = std::abs(e_end - e_start) / ke0;
  INFO("relative drift " << drift << " over " << steps << " steps; contacts sampled " << contacts_seen);
  CHECK(contacts_seen > 100);  // the particles really collide
  CHECK(drift < 1e-4);
}
