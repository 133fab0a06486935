// Chung & Ooi (2011) tests 1-3: elastic normal impacts against the Hertz
// values, and the restitution the damping of Eqs. 34-36 gives.
#include <catch2/catch.hpp>
#include <cmath>

#include "csv_data.hpp"
#include "dem_fixture.hpp"
#include "ibdem/scene/loader.hpp"

using namespace ibdem;

namespace {

// Hertz contact duration (docs/reference-data.md): t_c = 2.868 (m*^2 / (R* E*^2 v))^0.2.
double hertz_contact_time(double m_eff, double r_eff, double e_star, double v) {
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * v), 0.2);
}

struct Impact {
  double f_max = 0, d_max = 0, t_c = 0, restitution = 0;
};

// Runs one normal impact: two equal spheres (each at v towards the other)
// or one sphere on a rigid wall. No gravity.
Impact run_impact(bool on_wall, double R, double v, const MaterialSpec& m, double damping, double dt) {
  const MaterialSpec rigid = test::material(1e30, 0.0, 1.0);  // E* -> the sphere's alone
  const double gap = 1e-3 * R;
  Particles<3> p;
  const Box box = test::box3(-10 * R, 10 * R);
  std::vector<FlatWall> walls;
  if (on_wall) {
    walls.push_back({2, -1, 0.0, 1});
    p.add({{0, 0, R + gap}}, {{0, 0, -v}}, Vec<3>::zero(), R, m.density, 0, 0);
  } else {
    p.add({{0, 0, -R - gap / 2}}, {{0, 0, v}}, Vec<3>::zero(), R, m.density, 0, 0);
    p.add({{0, 0, R + gap / 2}}, {{0, 0, -v}}, Vec<3>::zero(), R, m.density, 0, 1);
  }
  DemSettings s = dem_defaults();
  DemRun s_run;
  s_run.dt = dt;
  s_run.skin = 0.2 * R;
  s.max_overlap = 0.5;
  DemSolver<3> dem(std::move(p), test::two_materials(m, rigid, 0.0, damping), box, walls, Vec<3>::zero(), s, s_run);
  Impact out;
  auto overlap = [&]() {
    const auto& q = dem.particles();
    return on_wall ? R - q.x[0][2] : 2 * R - std::abs(q.x[dem.index_of(1)][2] - q.x[dem.index_of(0)][2]);
  };
  double prev = overlap(), t = 0, t_in = -1, t_out = -1;
  for (long step = 0; step < 100000000 && t_out < 0; ++step) {
    dem.step();
    t += dt;
    const double d = overlap();
    if (prev <= 0 && d > 0) t_in = t - dt * d / (d - prev);  // linear interpolation of the crossing
    if (prev > 0 && d <= 0) t_out = t - dt * d / (d - prev);
    if (d > 0) {
      out.d_max = std::max(out.d_max, d);
      out.f_max = std::max(out.f_max, std::abs(dem.particles().f[0][2]));
    }
    prev = d;
  }
  out.t_c = t_out - t_in;
  const auto& q = dem.particles();
  out.restitution = std::abs(q.v[dem.index_of(0)][2]) / v;
  return out;
}

// Reference restitution of the damped Hertz law, integrated here with RK4,
// independently of the DEM code:
//   m x'' = -(k x^1.5 + 2 beta sqrt(m K(x)) x'),  k = 4/3 E* sqrt(R), K = 2 E* sqrt(R x) = 1.5 k x^0.5
//         = -(k x^1.5 + 2 beta sqrt(1.5 m k) x^0.25 x'),  never attractive.
// Scaling x and t shows the restitution depends on beta alone: take m = k = v0 = 1.
double reference_restitution(double beta) {
  auto acc = [&](double x, double u) {
    if (x <= 0) return 0.0;
    return -std::max(0.0, std::pow(x, 1.5) + 2 * beta * std::sqrt(1.5) * std::pow(x, 0.25) * u);
  };
  double x = 0, u = 1, h = 1e-5;
  x = 1e-12;
  while (x > 0) {
    const double k1x = u, k1u = acc(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = acc(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = acc(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = acc(x + h * k3x, u + h * k3u);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    u += h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
  }
  return -u;
}

}  // namespace

// Tolerance 1 %: the issue's bound. The step is t_c / 2000, so the
// discretisation error of the extrema and duration is far below it.
TEST_CASE("Chung & Ooi tests 1-3: elastic normal impact matches Hertz", "[verification][dem]") {
  for (const auto& row : test::read_csv(IBDEM_TEST_DATA "/verification/data/chung_ooi_2011.csv")) {
    const int test_no = std::stoi(row.at("test"));
    const double R = test::num(row, "R"), v = test::num(row, "v");
    const MaterialSpec m = test::material(test::num(row, "E"), test::num(row, "nu"), test::num(row, "rho"));
    const bool on_wall = test_no != 1;
    // Closed-form Hertz values (reference-data.md), recomputed.
    const double e_star = on_wall ? m.youngs_modulus / (1 - m.poisson_ratio * m.poisson_ratio)
                                  : m.youngs_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
    const double r_eff = on_wall ? R : R / 2;
    const double mass = m.density * 4.0 / 3.0 * M_PI * R * R * R;
    const double m_eff = on_wall ? mass : mass / 2;
    const double v_rel = on_wall ? v : 2 * v;
    const double d_max = std::pow(15 * m_eff * v_rel * v_rel / (16 * e_star * std::sqrt(r_eff)), 0.4);
    const double f_max = 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(d_max, 1.5);
    const double t_c = hertz_contact_time(m_eff, r_eff, e_star, v_rel);

    const Impact got = run_impact(on_wall, R, v, m, 0.0, t_c / 2000);
    INFO("test " << test_no << " " << row.at("material"));
    CHECK(got.f_max == Approx(f_max).epsilon(0.01));
    CHECK(got.d_max == Approx(d_max).epsilon(0.01));
    CHECK(got.t_c == Approx(t_c).epsilon(0.01));
    CHECK(got.restitution == Approx(1.0).epsilon(0.001));
    // The literature's tabulated (rounded) numbers, same tolerance.
    CHECK(got.f_max == Approx(test::num(row, "F_max")).epsilon(0.01));
    if (!row.at("d_max").empty()) CHECK(got.d_max == Approx(test::num(row, "d_max")).epsilon(0.01));
    CHECK(got.t_c == Approx(test::num(row, "t_c")).epsilon(0.01));
  }
}

// The restitution set by beta: the DEM impact against the reference ODE,
// within 1 % (the issue's bound; the two differ only by the time step).
TEST_CASE("Chung & Ooi test 3: restitution as set by the damping", "[verification][dem]") {
  const double R = 0.0025, v = 3.9;
  const MaterialSpec m = test::material(380e9, 0.23, 4000);
  const double mass = m.density * 4.0 / 3.0 * M_PI * R * R * R;
  const double e_star = m.youngs_modulus / (1 - m.poisson_ratio * m.poisson_ratio);
  const double t_c = hertz_contact_time(mass, R, e_star, v);
  for (double beta : {0.01, 0.03128, 0.05, 0.1, 0.2, 0.3}) {
    const double e_ref = reference_restitution(beta);
    const Impact got = run_impact(true, R, v, m, beta, t_c / 2000);
    INFO("beta " << beta << ": e = " << got.restitution << ", reference " << e_ref);
    CHECK(got.restitution == Approx(e_ref).epsilon(0.01));
    CHECK(got.restitution < 1.0);
  }
  // bench/README: beta = 0.03128 gives e = 0.9 with the Hertz tangent stiffness.
  CHECK(reference_restitution(0.03128) == Approx(0.9).epsilon(0.002));
  // Independence of the impact speed (damping proportional to sqrt(K_n)).
  const Impact slow = run_impact(true, R, 0.39, m, 0.1, hertz_contact_time(mass, R, e_star, 0.39) / 2000);
  CHECK(slow.restitution == Approx(reference_restitution(0.1)).epsilon(0.01));
}
