// The drag laws of the table ([gas] drag) against closed forms written out
// here independently of the code: each law's isolated-sphere limit (its
// standard drag curve), Gidaspow's Ergun branch giving Ergun's pressure
// drop, Beetstra's Stokes limit in a bed; and the table, the schema and the
// scene reference listing the same laws.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <string>

#include "ibdem/coupling/drag/drag_law.hpp"
#include "ibdem/scene/schema.hpp"
#include "test_files.hpp"

using namespace ibdem;

namespace {

constexpr double rho = 1.2, mu = 1.8e-5, d = 100e-6;

// Drag force on an isolated sphere at slip w from its drag coefficient.
double drag_force(double cd, double w) { return 0.5 * cd * rho * M_PI * d * d / 4 * w * w; }
double reynolds(double w) { return rho * d * w / mu; }

}  // namespace

TEST_CASE("each drag law's isolated-sphere limit is its standard drag curve", "[unit][drag]") {
  // eps = 1 (an isolated sphere; Beetstra's sqrt(phi) term is not smooth
  // there, so no nearby value stands in); 1e-9 relative: the laws and these
  // curves are the same formulas, rearranged.
  const double eps = 1.0;
  for (double w : {1e-6, 1e-3, 0.05, 0.5, 2.0, 30.0}) {
    const double re = reynolds(w);
    INFO("slip " << w << " m/s, Re " << re);
    // Di Felice (1994): C_D = (0.63 + 4.8 / sqrt(Re))^2 (Dallavalle).
    const double cd_df = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
    CHECK(drag::DiFelice::beta(rho, mu, d, eps, w) * w == Approx(drag_force(cd_df, w)).epsilon(1e-9));
    // Wen & Yu at eps = 1: Schiller & Naumann (1933), C_D = 24/Re (1 + 0.15 Re^0.687), 0.44 above Re 1000.
    const double cd_sn = re < 1000 ? 24 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
    CHECK(drag::Gidaspow::beta(rho, mu, d, eps, w) * w == Approx(drag_force(cd_sn, w)).epsilon(1e-9));
    // Beetstra et al. (2007) at phi = 0: C_D Re / 24 = 1 + 0.413 Re / 24 (1 + 8.4 Re^-0.343) / (1 + Re^-0.5).
    const double cd_b = 24 / re * (1 + 0.413 * re / 24 * (1 + 8.4 * std::pow(re, -0.343)) / (1 + std::pow(re, -0.5)));
    CHECK(drag::Beetstra::beta(rho, mu, d, eps, w) * w == Approx(drag_force(cd_b, w)).epsilon(1e-9));
  }
}

TEST_CASE("Gidaspow's dense branch gives Ergun's pressure drop through a packed bed", "[unit][drag]") {
  // A fixed bed at superficial velocity U: the gas momentum balance
  // -dP/dx eps = n beta U / eps (n particles per volume, interstitial slip
  // U / eps) must be Ergun (1952):
  //   dP/L = 150 mu U (1 - eps)^2 / (eps^3 d^2) + 1.75 rho U^2 (1 - eps) / (eps^3 d).
  for (double eps : {0.36, 0.4, 0.45, 0.6, 0.79})
    for (double U : {0.001, 0.05, 0.5}) {
      const double n = (1 - eps) / (M_PI * d * d * d / 6);
      const double dpdl = n * drag::Gidaspow::beta(rho, mu, d, eps, U / eps) * (U / eps) / eps;
      const double ergun = 150 * mu * U * (1 - eps) * (1 - eps) / (eps * eps * eps * d * d) +
                           1.75 * rho * U * U * (1 - eps) / (eps * eps * eps * d);
      INFO("eps " << eps << ", U " << U);
      CHECK(dpdl == Approx(ergun).epsilon(1e-12));
    }
}

TEST_CASE("Beetstra's creeping-flow limit in a bed is its published F(phi, 0)", "[unit][drag]") {
  // Re -> 0: F = 10 phi / (1 - phi)^2 + (1 - phi)^2 (1 + 1.5 sqrt(phi)) (van der Hoef
  // et al. 2005, whose Stokes-flow data Beetstra et al. 2007 extend), and
  // beta = 3 pi mu d eps F per particle (the two-fluid beta_V = 18 mu phi eps F / d^2).
  for (double phi : {0.1, 0.3, 0.5, 0.6}) {
    const double eps = 1 - phi;
    const double f = 10 * phi / (eps * eps) + eps * eps * (1 + 1.5 * std::sqrt(phi));
    const double beta_v = 18 * mu * phi * eps * f / (d * d);
    INFO("phi " << phi);
    CHECK(drag::Beetstra::beta(rho, mu, d, eps, 0.0) == Approx(beta_v * M_PI * d * d * d / 6 / phi).epsilon(1e-12));
  }
}

TEST_CASE("every drag law is positive and finite over the range a bed visits", "[unit][drag]") {
  for (const auto& row : drag::drag_laws())
    for (double eps = 0.05; eps <= 1.0; eps += 0.05)
      for (double w : {0.0, 1e-9, 1e-3, 0.1, 1.0, 10.0, 100.0}) {
        const double b = drag::beta(row.model, rho, mu, d, eps, w);
        INFO(row.name << " eps " << eps << " slip " << w);
        CHECK(std::isfinite(b));
        CHECK(b > 0);
      }
}

TEST_CASE("the drag table, the schema and the scene reference list the same laws", "[unit][drag][docs]") {
  const schema::Key* k = schema::table("gas").find("drag");
  REQUIRE(k != nullptr);
  std::set<std::string> names;
  const std::string ref = test::slurp(IBDEM_SOURCE_DIR "/docs/scene-reference.md");
  const std::string arch = test::slurp(IBDEM_SOURCE_DIR "/docs/architecture.md");
  REQUIRE(k->choices.size() == drag::drag_laws().size());
  for (std::size_t i = 0; i < drag::drag_laws().size(); ++i) {
    const auto& row = drag::drag_laws()[i];
    CHECK(k->choices[i] == row.name);
    CHECK(std::string(drag::name_of(row.model)) == row.name);
    CHECK(drag::find_drag_law(row.name) == &row);
    CHECK(names.insert(row.name).second);  // unique
    CHECK(ref.find("`\"" + std::string(row.name) + "\"`: " + row.help) != std::string::npos);
    CHECK(arch.find("`" + std::string(row.name) + "`") != std::string::npos);
  }
  CHECK(drag::find_drag_law("stokes") == nullptr);
}
