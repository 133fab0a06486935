// Particle-body contact: the same Hertz-Mindlin law as a domain wall, at
// the body's surface velocity, from the body's signed distance.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "dem_fixture.hpp"
#include "ibdem/scene/loader.hpp"
#include "ibdem/dem/dem_solver.hpp"

using namespace ibdem;

namespace {
const MaterialSpec kSteel = test::material(210e9, 0.29, 7900);
// Rayleigh time step / 5 of a steel sphere of radius r (Li et al. 2005).
double steel_step(double r) {
  const double G = kSteel.youngs_modulus / (2 * (1 + kSteel.poisson_ratio));
  return 0.2 * M_PI * r * std::sqrt(kSteel.density / G) / (0.1631 * kSteel.poisson_ratio + 0.8766);
}
}  // namespace

TEST_CASE("a fixed body's flat face acts exactly as a domain wall", "[ibm][dem]") {
  // Two copies of one oblique, spinning impact: on the domain wall y = 0,
  // and on the top face of a fixed box body whose face lies at y = 0.
  const double r = 1e-3;
  auto make = [&](bool with_body, std::vector<RigidBody<3>>& bodies) {
    Particles<3> p;
    p.add({{0.01, 1.5 * r, 0.01}}, {{0.3, -2.0, 0.1}}, {{5, 0, 20}}, r, kSteel.density, 0, 0);
    DemSettings ds = dem_defaults();
    DemRun ds_run;
    ds_run.dt = steel_step(r);
    ds_run.skin = 0.3 * r;
    std::vector<FlatWall> walls;
    if (!with_body) walls.push_back({1, -1, 0.0, 1});
    Box box = test::box3(-0.02, 0.04);
    auto dem = std::make_unique<DemSolver<3>>(std::move(p), test::two_materials(kSteel, kSteel, 0.3, 0.2), box, walls,
                                              Vec<3>{{0, -9.81, 0}}, ds, ds_run);
    if (with_body) {
      bodies.emplace_back("slab", std::shared_ptr<const SolidShape>(make_box({{0.02, 0.005, 0.02}})), BodyMotion{}, 1,
                          Vec<3>{{0.01, -0.005, 0.01}}, 1.0);
      dem->attach_bodies(&bodies, PeriodicFrame<3>{});
    }
    return dem;
  };
  std::vector<RigidBody<3>> none, slab;
  auto a = make(false, none);
  auto b = make(true, slab);
  for (int k = 0; k < 4000; ++k) {
    a->step();
    b->step();
  }
  const auto &pa = a->particles(), &pb = b->particles();
  double dx = 0, dv = 0, dw = 0;
  for (int k = 0; k < 3; ++k) {
    dx = std::max(dx, std::abs(pa.x[0][k] - pb.x[0][k]));
    dv = std::max(dv, std::abs(pa.v[0][k] - pb.v[0][k]));
    dw = std::max(dw, std::abs(pa.w[0][k] - pb.w[0][k]));
  }
  std::printf("wall vs body face after the bounce: |dx| %.1e m, |dv| %.1e m/s, |dw| %.1e rad/s; v_y %.4f m/s\n", dx, dv,
              dw, pa.v[0][1]);
  CHECK(pa.v[0][1] > 0.5);  // it bounced
  CHECK(dx < 1e-12);
  CHECK(dv < 1e-9);
  CHECK(dw < 1e-6);
  // The reaction: the body felt minus the particle's contact impulse.
  CHECK(slab[0].contact_force[1] == 0.0);  // contact over by now
}

TEST_CASE("fast particles never enter a thin moving plate", "[ibm][dem]") {
  // 2-D: a steel plate as thick as a particle diameter oscillating at
  // 3.1 m/s peak; steel particles fired at it at 10 m/s from both sides.
  const double r = 0.25e-3;
  Particles<2> p;
  int id = 0;
  for (int side : {-1, 1})
    for (int k = 0; k < 20; ++k) {
      const double y = -4.5e-3 + k * 0.47e-3;
      p.add({{side * (3e-3 + 0.3e-3 * (k % 3)), y}}, {{-side * 10.0, 0.4 * (k % 5 - 2)}}, 0.0, r, kSteel.density, 0,
            id++);
    }
  DemSettings ds = dem_defaults();
  DemRun ds_run;
  ds_run.dt = steel_step(r);
  ds_run.skin = 0.3 * r;
  Box box;
  box.lower = {-0.01, -0.01, 0};
  box.upper = {0.01, 0.01, 0};
  DemSolver<2> dem(std::move(p), test::two_materials(kSteel, kSteel, 0.3, 0.1), box,
                   {{0, -1, -0.01, 1}, {0, 1, 0.01, 1}, {1, -1, -0.01, 1}, {1, 1, 0.01, 1}}, Vec<2>::zero(), ds, ds_run);
  BodyMotion m;
  m.kind = BodyMotion::Kind::Sinusoidal;
  m.direction = {{1, 0, 0}};
  m.amplitude = 1e-3;
  m.frequency = 500;  // peak speed 2 pi f A = 3.14 m/s
  std::vector<RigidBody<2>> bodies;
  bodies.emplace_back("plate", std::shared_ptr<const SolidShape>(make_box({{r, 5e-3, 1}})), m, 1, Vec<2>::zero(), 1.0);
  dem.attach_bodies(&bodies, PeriodicFrame<2>{});
  std::vector<int> side(dem.particles().size());
  for (std::size_t i = 0; i < side.size(); ++i) side[dem.particles().id[i]] = dem.particles().x[i][0] < 0 ? -1 : 1;
  double min_gap = 1e300, max_ratio = 0;
  int crossed = 0;
  const long steps = std::lround(2e-3 / ds_run.dt);  // one period of the plate, both volleys hit it
  long contacts = 0;
  for (long k = 1; k <= steps; ++k) {
    bodies[0].set_time(k * ds_run.dt);
    dem.step();
    const auto& q = dem.particles();
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double gap = bodies[0].distance(q.x[i], nullptr);
      min_gap = std::min(min_gap, gap);
      if (gap < q.radius[i]) ++contacts;
      const double rel = q.x[i][0] - bodies[0].center()[0];
      if (std::abs(q.x[i][1]) < 5e-3 && rel * side[q.id[i]] < 0) ++crossed;
    }
    max_ratio = std::max(max_ratio, dem.max_overlap_ratio());
  }
  std::printf("thin moving plate: %ld particle-steps in contact, smallest centre distance %.3f r, largest overlap "
              "%.4f r, crossings %d\n", contacts, min_gap / r, max_ratio, crossed);
  CHECK(contacts > 0);
  CHECK(crossed == 0);
  CHECK(min_gap > 0.5 * r);   // no centre inside, or even near, the solid
  CHECK(max_ratio < 0.1);     // the default [dem] max_overlap
}
