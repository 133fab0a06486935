// Walls that differ by face ([domain.walls.<face>]), through the real
// binary: a material per face (two spheres sliding on two faces of one
// scene) and a velocity per face (a bead layer dragged by a sliding wall,
// the wall probe's impulse against the beads' momentum).
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "csv_data.hpp"
#include "ibdem_command.hpp"
#include "test_files.hpp"

using ibdem::test::num;

namespace {

const std::string kDir = std::string(IBDEM_TEST_DATA) + "/verification/walls/";

std::string run_scene(const std::string& scene, const std::string& name) {
  const std::string out = ibdem::test::fresh_dir("wall_faces", name);
  const CommandResult r = run_ibdem("run " + kDir + scene + " --out " + out + " --threads 2");
  INFO(r.out);
  REQUIRE(r.code == 0);
  return out;
}

}  // namespace

TEST_CASE("a sphere sliding on a frictionless face keeps its speed and never spins; on a face with friction it rolls at 5/7 v0",
          "[verification][dem][walls]") {
  // Sphere 0 slides along x on z_lower (glass-smooth: friction 0), sphere 1
  // on y_lower (glass-rough: friction 0.3), each pressed on its face by
  // g/sqrt(2); both launched at v0 = 0.1 m/s without spin.
  const std::string out = run_scene("two_faces.toml", "two_faces");
  const double v0 = 0.1, R = 0.5e-3, mu = 0.3, g_n = 9.81 / std::sqrt(2.0);
  const double t_roll = 2 * v0 / (7 * mu * g_n);  // sliding ends (solid sphere, I = 2/5 m R^2)
  int late = 0;
  for (const auto& r : ibdem::test::read_csv(out + "/probes/spheres.csv")) {
    const double t = num(r, "t");
    if (num(r, "id") == 0) {
      // No tangential force at all: v_x exact to round-off, no spin.
      CHECK(std::abs(num(r, "vx") - v0) <= 1e-12 * v0);
      CHECK(num(r, "wx") == 0.0);
      CHECK(num(r, "wy") == 0.0);
      CHECK(num(r, "wz") == 0.0);
    } else if (t > 3 * t_roll) {
      // Sphere 1 also slides down y_lower (g/sqrt(2) along -z) and the
      // friction is shared between the two slip directions, so sliding in x
      // lasts longer than t_roll (measured: w_z R within 3 % of -v_x at
      // 2 t_roll, within 0.2 % at 3 t_roll). 1 %: the bound of the
      // single-face test (verification_rolling); rolling along x on
      // y_lower: v_x + w_z R = 0.
      ++late;
      CHECK(num(r, "vx") == Approx(5.0 / 7.0 * v0).epsilon(0.01));
      CHECK(num(r, "wz") == Approx(-num(r, "vx") / R).epsilon(0.01));
    }
  }
  CHECK(late > 10);
}

TEST_CASE("a bead layer under a sliding wall moves with the wall, and the wall's load is the beads' momentum",
          "[verification][dem][walls]") {
  // 200 beads (d = 1 mm) pressed by gravity (+z) onto z_upper, sliding at
  // U = 0.05 m/s along x; x and y periodic, so the wall is the only thing
  // that pushes the beads along x.
  const std::string out = run_scene("sheared_layer.toml", "sheared_layer");
  const double U = 0.05, d = 1e-3, top = 0.012, mass = 2500 * M_PI / 6 * d * d * d;
  const int n = 200;
  std::map<double, std::vector<ibdem::test::Row>> beads;
  for (auto& r : ibdem::test::read_csv(out + "/probes/beads.csv")) beads[num(r, "t")].push_back(r);
  const auto wall = ibdem::test::read_csv(out + "/probes/wall.csv");
  REQUIRE(wall.size() == beads.size());
  std::size_t k = 0;
  double top_speed = 0;
  for (const auto& [t, rows] : beads) {
    REQUIRE(rows.size() == static_cast<std::size_t>(n));
    const auto& w = wall[k++];
    REQUIRE(num(w, "t") == Approx(t).margin(1e-12));
    // Newton's third law over the run: what the wall gave (minus its
    // impulse, the time integral of the force on it) is all the beads'
    // x-momentum, to round-off (velocity Verlet: both sums h (F^n + F^n+1)).
    double p = 0, top_sum = 0;
    int top_n = 0;
    for (const auto& r : rows) {
      p += mass * num(r, "vx");
      if (num(r, "z") > top - 0.6 * d) {  // touching the wall (overlap small against 0.1 d)
        top_sum += num(r, "vx");
        ++top_n;
      }
    }
    INFO("t = " << t << ": momentum " << p << ", impulse " << num(w, "impulse_x"));
    CHECK(p == Approx(-num(w, "impulse_x")).epsilon(1e-9).margin(1e-18));
    if (top_n) top_speed = top_sum / top_n;
  }
  // The weight rests on the wall at the end: force_z = n m g (2 %: the
  // layer still rattles a little), and the top layer moves with the wall
  // (1 %: the beads' sliding has stopped; measured 0.99992 U).
  const auto& last = wall.back();
  CHECK(num(last, "force_z") == Approx(n * mass * 9.81).epsilon(0.02));
  CHECK(top_speed == Approx(U).epsilon(0.01));
  CHECK(-num(last, "impulse_x") == Approx(n * mass * U).epsilon(0.01));
}
