// The contact sub-models on their own: Hertz, damping, Mindlin.
#include <catch2/catch.hpp>

#include "ibdem/dem/contact/law.hpp"

using namespace ibdem;

TEST_CASE("Hertz force and tangent stiffness", "[unit][contact]") {
  const double e = 5e9, r = 1e-3, d = 1e-6;
  const auto h = contact::hertz(d, r, e);
  CHECK(h.force == Approx(4.0 / 3.0 * e * std::sqrt(r) * std::pow(d, 1.5)));
  // K_n = dF/dd, by a central difference.
  const double dd = 1e-10;
  const double k = (contact::hertz(d + dd, r, e).force - contact::hertz(d - dd, r, e).force) / (2 * dd);
  CHECK(h.stiffness == Approx(k).epsilon(1e-6));
  CHECK(h.radius == Approx(std::sqrt(r * d)));
}

TEST_CASE("Mindlin: elastic below the Coulomb limit, capped at it", "[unit][contact]") {
  const Vec<3> n{{0, 0, 1}};
  contact::TangentialHistory<3> h{Vec<3>::zero(), 0.0};
  const double a = 1e-5, g = 3e9, mu = 0.3, fn = 1.0;
  auto r = contact::mindlin<3>(h, n, Vec<3>{{1e-9, 0, 0}}, a, g, mu, fn);
  CHECK_FALSE(r.sliding);
  CHECK(r.elastic[0] == Approx(-8 * g * a * 1e-9));
  r = contact::mindlin<3>(h, n, Vec<3>{{1e-3, 0, 0}}, a, g, mu, fn);
  CHECK(r.sliding);
  CHECK(norm(r.elastic) == Approx(mu * fn));
}

TEST_CASE("Mindlin history is rotated into the new contact plane", "[unit][contact]") {
  contact::TangentialHistory<3> h{{{1.0, 0, 0}}, 1e-5};
  const double c = std::cos(0.1), s = std::sin(0.1);
  const Vec<3> n{{s, 0, c}};  // the normal tilted in the x-z plane
  auto r = contact::mindlin<3>(h, n, Vec<3>::zero(), 1e-5, 3e9, 10.0, 1.0);
  CHECK(dot(r.elastic, n) == Approx(0.0).margin(1e-12));
  CHECK(norm(r.elastic) == Approx(1.0));
  // Unloading: the stored force shrinks with the contact radius.
  r = contact::mindlin<3>(h, Vec<3>{{0, 0, 1}}, Vec<3>::zero(), 0.5e-5, 3e9, 10.0, 1.0);
  CHECK(norm(r.elastic) == Approx(0.5));
}

TEST_CASE("damping of Eqs. 34-35", "[unit][contact]") {
  CHECK(contact::damping_coefficient(0.1, 2.0, 8.0) == Approx(2 * 0.1 * 4.0));
}
