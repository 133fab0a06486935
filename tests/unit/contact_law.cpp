// The contact sub-models on their own: Hertz, damping, Mindlin, Hooke;
// the contact-law table against the schema and the docs.
#include <catch2/catch.hpp>
#include <cmath>

#include "ibdem/dem/contact/contact_law.hpp"
#include "ibdem/scene/schema.hpp"
#include "test_files.hpp"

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

TEST_CASE("the contact-law table, the schema and the docs list the same laws", "[unit][contact][docs]") {
  const schema::Key* k = schema::table("dem").find("contact_model");
  REQUIRE(k != nullptr);
  const std::string ref = test::slurp(IBDEM_SOURCE_DIR "/docs/scene-reference.md");
  const std::string arch = test::slurp(IBDEM_SOURCE_DIR "/docs/architecture.md");
  REQUIRE(k->choices.size() == contact::contact_laws().size());
  for (std::size_t i = 0; i < contact::contact_laws().size(); ++i) {
    const auto& row = contact::contact_laws()[i];
    CHECK(k->choices[i] == row.name);
    CHECK(std::string(contact::name_of(row.model)) == row.name);
    CHECK(contact::find_contact_law(row.name) == &row);
    CHECK(ref.find("`\"" + std::string(row.name) + "\"`: " + row.help) != std::string::npos);
    CHECK(arch.find("`" + std::string(row.name) + "`") != std::string::npos);
  }
  CHECK(k->default_ == "\"hertz_mindlin\"");
}

TEST_CASE("Hooke: force k_n d, tangential spring 4 G*/E* k_n, Coulomb's limit", "[unit][contact]") {
  PairProps p = pair_props({"m", 2500, 8.7e9, 0.3}, {"m", 2500, 8.7e9, 0.3}, ContactParams{0.3, 0.0, 0.0, 1e4});
  contact::TangentialHistory<3> h{Vec<3>::zero(), 0.0};
  const contact::PairMass pm{0.5e-3, 1e-6};
  // Normal only: F = -k d n (on i, pushed away from j).
  auto f = contact::Hooke::evaluate<3>({{{0, 0, 1}}, 1e-6, Vec<3>::zero()}, pm, p, h, 1e-7);
  CHECK(f.on_i[2] == Approx(-1e4 * 1e-6));
  CHECK(f.stiffness == 1e4);
  CHECK(h.radius > 0);
  // A tangential step v_t dt loads the spring by k_t v_t dt, k_t = 4 G*/E* k_n.
  h = {Vec<3>::zero(), 0.0};
  f = contact::Hooke::evaluate<3>({{{0, 0, 1}}, 1e-6, {{1e-3, 0, 0}}}, pm, p, h, 1e-7);
  CHECK(h.force[0] == Approx(-4 * p.g_star / p.e_star * 1e4 * 1e-3 * 1e-7));
  // Sliding: capped at mu F_n.
  h = {Vec<3>::zero(), 0.0};
  f = contact::Hooke::evaluate<3>({{{0, 0, 1}}, 1e-6, {{10.0, 0, 0}}}, pm, p, h, 1e-3);
  CHECK(norm(h.force) == Approx(0.3 * 1e-2));
  CHECK(contact::Hooke::contact_time(pm, p, 1.0) == Approx(M_PI * std::sqrt(1e-6 / 1e4)));
}
