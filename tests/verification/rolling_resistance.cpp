// Rolling resistance ([[contacts]] rolling_friction = mu_r; the elastic-
// plastic spring-dashpot of Ai et al. 2011, contact/rolling.hpp) on a
// sphere on a plane, in 3-D and 2-D:
//  - rolling without slip, the torque at its limit mu_r R F_n decelerates
//    the sphere at 5/7 mu_r g (m dv/dt = F_t, I dw/dt = -F_t R - mu_r R m g,
//    v = w R, I = 2/5 m R^2), within 2 % (the issue's figure; fitted over
//    the middle of the run, away from the start and the stop);
//  - it then comes to rest and stays there (the spring holds it: no creep,
//    no rocking that grows), as does a sphere put down at rest;
//  - the mechanical energy (kinetic + m g z + every spring's) never rises
//    by more than round-off while it rolls and stops;
//  - without sliding friction, a sphere spinning on the spot about a
//    horizontal axis stops at dw/dt = mu_r R m g / I = 2.5 mu_r g / R (2 %).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <vector>

#include "dem_fixture.hpp"

using namespace ibdem;

namespace {

constexpr double R = 0.5e-3, g = 9.81;

template <int D>
DemSolver<D> sphere_on_floor(double mu, double mu_r, double v0, double w0) {
  return test::sphere_on_floor<D>(R, g, mu, 0.3, mu_r, v0, w0);
}

template <int D>
double rolling_spin(const DemSolver<D>& dem) {
  if constexpr (D == 3) return dem.particles().w[0][1]; else return -dem.particles().w[0];
}

template <int D>
double energy(const DemSolver<D>& dem) {
  const auto& p = dem.particles();
  return dem.kinetic_energy() + p.mass[0] * g * p.x[0][D - 1] + dem.elastic_energy();
}

// Least-squares slope of y(t).
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double n = static_cast<double>(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    st += t[k];
    sy += y[k];
    stt += t[k] * t[k];
    sty += t[k] * y[k];
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

template <int D>
void check_rolling_resistance(double mu_r) {
  const double v0 = 0.05, decel = 5.0 / 7.0 * mu_r * g, t_stop = v0 / decel;
  DemSolver<D> dem = sphere_on_floor<D>(0.5, mu_r, v0, v0 / R);
  const double dt = dem.time_step();
  const long every = std::lround(1e-3 / dt);
  std::vector<double> t, v;
  double e_prev = energy(dem), worst_rise = 0;
  const double e0 = e_prev, ke0 = dem.kinetic_energy();
  long k = 0;
  for (; k * dt < 1.3 * t_stop; ++k) {
    dem.step();
    if (k % every == 0) {
      const double e = energy(dem);
      worst_rise = std::max(worst_rise, e - e_prev);
      e_prev = e;
      const double tk = k * dt;
      if (tk > 0.2 * t_stop && tk < 0.8 * t_stop) {
        t.push_back(tk);
        v.push_back(dem.particles().v[0][0]);
      }
    }
  }
  const auto& p = dem.particles();
  INFO("D = " << D << ", mu_r = " << mu_r);
  std::printf("D = %d, mu_r = %.2f: deceleration %.6f m/s^2 (5/7 mu_r g = %.6f), largest energy rise %.2e of %.3e J\n",
              D, mu_r, -slope(t, v), decel, worst_rise, e0);
  CHECK(-slope(t, v) == Approx(decel).epsilon(0.02));
  // At rest at the end: well below the speed it had (v0) and held there.
  const double x_stop = p.x[0][0];
  CHECK(std::abs(p.v[0][0]) < 1e-4 * v0);
  for (long j = 0; j < std::lround(0.02 / dt); ++j) dem.step();
  CHECK(std::abs(p.x[0][0] - x_stop) < 1e-9 * R);
  CHECK(std::abs(p.v[0][0]) < 1e-4 * v0);
  CHECK(std::abs(rolling_spin(dem)) * R < 1e-4 * v0);
  // Energy: every 1 ms sample at most round-off above the one before.
  CHECK(worst_rise <= 1e-12 * e0);
  CHECK(dem.kinetic_energy() < 1e-6 * ke0);  // and the kinetic energy is gone
}

template <int D>
void check_spin_stops(double mu_r) {
  const double w0 = 20.0, rate = 2.5 * mu_r * g / R, t_stop = w0 / rate;
  DemSolver<D> dem = sphere_on_floor<D>(0.0, mu_r, 0.0, w0);
  const double dt = dem.time_step();
  std::vector<double> t, w;
  long k = 0;
  for (; k * dt < 1.5 * t_stop; ++k) {
    dem.step();
    const double tk = k * dt;
    if (k % 100 == 0 && tk > 0.2 * t_stop && tk < 0.8 * t_stop) {
      t.push_back(tk);
      w.push_back(rolling_spin(dem));
    }
  }
  INFO("D = " << D << ", mu_r = " << mu_r);
  std::printf("D = %d, mu_r = %.2f: spin-down %.3f rad/s^2 (2.5 mu_r g / R = %.3f)\n", D, mu_r, -slope(t, w), rate);
  CHECK(-slope(t, w) == Approx(rate).epsilon(0.02));
  CHECK(std::abs(rolling_spin(dem)) < 1e-3 * w0);
  CHECK(std::abs(dem.particles().x[0][0]) < 1e-12);  // no friction: it never moves sideways
}

template <int D>
void check_rest(double mu_r) {
  DemSolver<D> dem = sphere_on_floor<D>(0.5, mu_r, 0.0, 0.0);
  const double dt = dem.time_step();
  for (long k = 0; k < std::lround(0.02 / dt); ++k) dem.step();
  const auto& p = dem.particles();
  INFO("D = " << D);
  CHECK(std::abs(p.x[0][0]) < 1e-15);
  CHECK(std::abs(p.v[0][0]) < 1e-12);
  CHECK(std::abs(rolling_spin(dem)) < 1e-9);
}

}  // namespace

TEST_CASE("a rolling sphere decelerates at 5/7 mu_r g and stays at rest (3-D)", "[verification][dem][rolling]") {
  check_rolling_resistance<3>(0.05);
  check_rolling_resistance<3>(0.2);
}

TEST_CASE("a rolling sphere decelerates at 5/7 mu_r g and stays at rest (2-D)", "[verification][dem][rolling]") {
  check_rolling_resistance<2>(0.05);
}

TEST_CASE("a sphere spinning in place stops at 2.5 mu_r g / R", "[verification][dem][rolling]") {
  check_spin_stops<3>(0.1);
  check_spin_stops<2>(0.1);
}

TEST_CASE("a sphere at rest on a plane with rolling resistance stays at rest", "[verification][dem][rolling]") {
  check_rest<3>(0.1);
  check_rest<2>(0.1);
}
