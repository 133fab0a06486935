// The linear spring-dashpot law ([dem] contact_model = "hooke") against
// the closed form of a damped linear oscillator: a sphere dropped at v0 on
// a wall, k_n the pair's normal_stiffness, c = 2 beta sqrt(m k_n):
//  - elastic (beta = 0): contact time pi sqrt(m / k_n), rebound at v0, the
//    largest overlap v0 sqrt(m / k_n);
//  - damped: delta(t) = v0 / w_d e^(-beta w t) sin(w_d t) (w = sqrt(k/m),
//    w_d = w sqrt(1 - beta^2)), the contact ending where the total force
//    k delta + c d(delta)/dt first reaches zero (the law never pulls): the
//    restitution is the speed there over v0, and the sphere then leaves
//    freely, the overlap closing after delta / speed more.
// 1 % on the times and speeds: 200 or more steps per contact leave an
// integration error near 1e-4; the bound is the kind of tolerance.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "dem_fixture.hpp"
#include "ibdem/scene/loader.hpp"

using namespace ibdem;

namespace {

struct Bounce {
  double contact_time, rebound, max_overlap;
};

Bounce drop(double k, double beta, double v0) {
  const double R = 1e-3;
  const MaterialSpec glass = test::material(8.7e9, 0.3, 2500);
  const double m = glass.density * 4.0 / 3.0 * M_PI * R * R * R;
  Particles<3> p;
  p.add({{0, 0, R * 1.0001}}, {{0, 0, -v0}}, spin_zero<3>(), R, glass.density, 0, 0);
  Box box;
  box.lower = {-1, -1, 0};
  box.upper = {1, 1, 1};
  DemSettings s = dem_defaults();
  s.contact_model = contact::Hooke{};
  s.max_overlap = 0.9;
  const double dt = M_PI * std::sqrt(m / k) / 2000;
  DemSolver<3> dem(std::move(p), test::two_materials(glass, glass, 0.3, beta, 0, k), box, {{2, -1, 0.0, 1}},
                   Vec<3>::zero(), s, DemRun{dt, 0.1 * R, 1});
  Bounce b{0, 0, 0};
  bool touched = false;
  for (long n = 0; n < 100000; ++n) {
    dem.step();
    const double overlap = R - dem.particles().x[0][2];
    const bool touching = dem.active_contacts() > 0;
    if (touching) {
      touched = true;
      b.contact_time += dt;
      b.max_overlap = std::max(b.max_overlap, overlap);
    } else if (touched) {
      break;
    }
  }
  b.rebound = dem.particles().v[0][2];
  return b;
}

}  // namespace

TEST_CASE("hooke: an elastic bounce lasts pi sqrt(m / k) and returns the speed", "[verification][dem][hooke]") {
  const double k = 2e4, v0 = 0.5, m = 2500 * 4.0 / 3.0 * M_PI * 1e-9;
  const Bounce b = drop(k, 0.0, v0);
  std::printf("hooke elastic: contact %.6e s (%.6e), rebound %.6f (%.6f), max overlap %.6e (%.6e)\n", b.contact_time,
              M_PI * std::sqrt(m / k), b.rebound, v0, b.max_overlap, v0 * std::sqrt(m / k));
  CHECK(b.contact_time == Approx(M_PI * std::sqrt(m / k)).epsilon(0.01));
  CHECK(b.rebound == Approx(v0).epsilon(0.01));
  CHECK(b.max_overlap == Approx(v0 * std::sqrt(m / k)).epsilon(0.01));
}

TEST_CASE("hooke: a damped bounce ends where the spring-dashpot force vanishes", "[verification][dem][hooke]") {
  const double k = 2e4, v0 = 0.5, m = 2500 * 4.0 / 3.0 * M_PI * 1e-9;
  for (double beta : {0.05, 0.2}) {
    const double w = std::sqrt(k / m), wd = w * std::sqrt(1 - beta * beta), c = 2 * beta * std::sqrt(m * k);
    auto delta = [&](double t) { return v0 / wd * std::exp(-beta * w * t) * std::sin(wd * t); };
    auto rate = [&](double t) {
      return v0 * std::exp(-beta * w * t) * (std::cos(wd * t) - beta * w / wd * std::sin(wd * t));
    };
    // The force k delta + c delta' is positive after impact and first vanishes before delta does.
    double lo = 0.5 * M_PI / wd, hi = M_PI / wd;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (k * delta(mid) + c * rate(mid) > 0 ? lo : hi) = mid;
    }
    const double t_free = 0.5 * (lo + hi), e = -rate(t_free) / v0;
    const double t_end = t_free + delta(t_free) / (e * v0);
    const Bounce b = drop(k, beta, v0);
    std::printf("hooke beta %.2f: contact %.6e s (%.6e), restitution %.6f (%.6f)\n", beta, b.contact_time, t_end,
                b.rebound / v0, e);
    INFO("beta " << beta);
    CHECK(b.contact_time == Approx(t_end).epsilon(0.01));
    CHECK(b.rebound / v0 == Approx(e).epsilon(0.01));
  }
}
