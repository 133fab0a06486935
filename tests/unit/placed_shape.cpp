// [[bodies]] scale and rotation: a shape scaled by s and turned by R about
// its own origin has d(x) = s d0(R^T x / s), its normal turned by R, its
// volume s^3 V0 and its inertia s^5 R I0 R^T. A box is checked against the
// box of the placed half extents, whose distances and inertia are closed
// forms (I_xx = m (b^2 + c^2) / 3 for half extents a, b, c).
#include <catch2/catch.hpp>
#include <cmath>

#include "ibdem/geometry/solid_shape.hpp"

using namespace ibdem;

TEST_CASE("a box scaled by 2 and turned 90 degrees about z is the box of the placed half extents", "[unit][geometry]") {
  // Half extents (2, 1, 0.5) x 2 = (4, 2, 1), turned about z: (2, 4, 1).
  const auto placed = make_placed(make_box({{2, 1, 0.5}}), 2.0, {{0, 0, 1}}, 90.0);
  const auto ref = make_box({{2, 4, 1}});
  for (const Vec<3>& x : {Vec<3>{{0, 3.9, 0}}, Vec<3>{{2.1, 0, 0}}, Vec<3>{{1, 1, 1.5}}, Vec<3>{{-3, 5, -2}},
                          Vec<3>{{0.3, -0.2, 0.1}}}) {
    Vec<3> n, n0;
    CHECK(placed->distance(x, &n) == Approx(ref->distance(x, &n0)).margin(1e-12));
    for (int a = 0; a < 3; ++a) CHECK(n[a] == Approx(n0[a]).margin(1e-12));
  }
  CHECK(placed->lower()[0] == Approx(-2).margin(1e-12));
  CHECK(placed->upper()[1] == Approx(4).margin(1e-12));
  const MassProperties m = placed->mass_properties(), m0 = ref->mass_properties();
  CHECK(m.volume == Approx(64.0));
  CHECK(m.volume == Approx(m0.volume));
  for (int k = 0; k < 9; ++k) CHECK(m.inertia[k] == Approx(m0.inertia[k]).margin(1e-9 * m0.inertia[0]));
  CHECK(m.inertia[0] == Approx(64.0 * (16 + 1) / 3));  // I_xx = m (b^2 + c^2) / 3, b = 4, c = 1
}

TEST_CASE("a turn about a skew axis keeps distances, and scale 1 at 0 degrees is the shape itself", "[unit][geometry]") {
  // A finite cylinder along x turned 90 deg about y (x -> -z) is the same
  // cylinder along z (symmetric about its middle).
  const auto cyl = make_placed(make_cylinder(1.0, {{1, 0, 0}}, 4.0), 1.0, {{0, 1, 0}}, 90.0);
  const auto along_z = make_cylinder(1.0, {{0, 0, 1}}, 4.0);
  for (const Vec<3>& x : {Vec<3>{{0, 0, 2.5}}, Vec<3>{{1.5, 0, 0}}, Vec<3>{{0.2, 0.3, -1.9}}})
    CHECK(cyl->distance(x, nullptr) == Approx(along_z->distance(x, nullptr)).margin(1e-12));
  // A rotation about (1, 1, 1) by 120 deg maps x -> y -> z: a box (1, 2, 3) becomes (3, 1, 2).
  const auto perm = make_placed(make_box({{1, 2, 3}}), 1.0, {{1, 1, 1}}, 120.0);
  const auto permuted = make_box({{3, 1, 2}});
  for (const Vec<3>& x : {Vec<3>{{2.9, 0, 0}}, Vec<3>{{0, 1.2, 0}}, Vec<3>{{4, 4, 4}}})
    CHECK(perm->distance(x, nullptr) == Approx(permuted->distance(x, nullptr)).margin(1e-12));
  auto box = make_box({{1, 1, 1}});
  const SolidShape* raw = box.get();
  CHECK(make_placed(std::move(box), 1.0, {{0, 0, 1}}, 0.0).get() == raw);
}

#include "ibdem/geometry/mesh_shape.hpp"
#include "ibdem/ibm/periodic_images.hpp"

TEST_CASE("periodic images are taken about a body's box centre, not the file's origin", "[unit][geometry][ibm]") {
  // A 10 mm cube whose STL origin is its corner, in a domain periodic
  // along x with period 15 mm. A point inside it 9 mm from the origin is
  // more than half a period from the origin: the image about the origin
  // (-6 mm) lay outside the cube and a particle there passed through it.
  const auto cube = std::shared_ptr<const SolidShape>(
      make_stl_shape(std::string(IBDEM_TEST_DATA) + "/data/geometry/cube_ascii.stl", 1e-3));
  BodyMotion fixed;
  RigidBody<3> body("cube", cube, fixed, 0, Vec<3>{{0.0, 0.0, 0.0}}, 1.0);
  PeriodicFrame<3> frame;
  frame.periodic = {true, false, false};
  frame.lower = {{-0.0025, 0, 0}};
  frame.length = {{0.015, 0.02, 0.02}};
  const Vec<3> x{{0.009, 0.005, 0.005}};
  CHECK(body.distance(frame.image_of(body, x), nullptr) == Approx(-0.001).margin(1e-12));
  // And across the periodic boundary: 1 mm beyond the far face is 1 mm outside.
  const Vec<3> beyond{{0.011 - 0.015, 0.005, 0.005}};
  CHECK(body.distance(frame.image_of(body, beyond), nullptr) == Approx(0.001).margin(1e-12));
}
