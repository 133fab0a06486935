// Numerical stability on stiff and extreme cases (issue 7; docs/accuracy.md
// "Stability"). Each case runs the real binary and asserts either bounded,
// finite results or a refusal / stop with a message that names the limit.
// Cases covered elsewhere: particles at 10 m/s against a thin moving plate
// (unit_body_contact "fast particles never enter a thin moving plate"); a
// body moving more than a cell per gas step (regression_scene_errors "body input
// that cannot run is refused", gas_body_travel_*).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "csv_data.hpp"
#include "ibdem_command.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;

namespace {

using ibdem::test::slurp;

std::string dir_for(const std::string& name) {
  const std::string d = ibdem::test::fresh_dir("stability", name);
  std::filesystem::create_directories(d);
  return d;
}

constexpr double kPi = 3.14159265358979323846;

using ibdem::test::report_number;

// Writes SCENE into its own folder and runs `ibdem <cmd>` on it.
CommandResult run_scene_text(const std::string& name, const std::string& scene, const std::string& cmd = "run",
                             std::string* out_dir = nullptr) {
  const std::string d = dir_for(name);
  std::ofstream(fs::path(d) / "scene.toml") << scene;
  if (out_dir) *out_dir = d + "/out";
  const std::string args = cmd == "run" ? " --out " + d + "/out --quiet --threads 1" : "";
  return run_ibdem(cmd + " " + d + "/scene.toml" + args);
}

const std::string kGlass = R"(
[materials.glass]
density = 2500.0
youngs_modulus = 8.7e9
poisson_ratio = 0.3

[[contacts]]
pair = ["glass", "glass"]
friction = 0.3
damping = 0.05
)";

}  // namespace

TEST_CASE("steel-stiff particles at the automatic step stay bounded", "[stability]") {
  // 300 steel particles (E = 210 GPa) thrown down at 1 m/s into a 3 mm box:
  // kinetic energy can only fall below what was put in (damping 0.05, no
  // energy source), so any growth is a numerical instability.
  const std::string scene = R"([scene]
name = "steel"
dimensions = 2
end_time = 4e-3
seed = 3

[domain]
lower = [0.0, 0.0]
upper = [0.003, 0.003]
gravity = [0.0, -9.81]
wall_material = "steel"

[materials.steel]
density = 7900.0
youngs_modulus = 210e9
poisson_ratio = 0.29

[[contacts]]
pair = ["steel", "steel"]
friction = 0.3
damping = 0.05

[[particles]]
material = "steel"
count = 300
diameter = 100e-6
velocity = [0.0, -1.0]
)";
  std::string out;
  const auto r = run_scene_text("steel", scene, "run", &out);
  INFO(r.out);
  REQUIRE(r.code == 0);
  const std::string rep = slurp(fs::path(out) / "report.json");
  const double m = 7900.0 * 4.0 / 3.0 * kPi * std::pow(50e-6, 3);
  const double e_in = 300 * m * (0.5 * 1.0 * 1.0 + 9.81 * 0.003);  // upper bound of KE + PE at t = 0
  const double ke = report_number(rep, "kinetic_energy_final");
  CHECK(std::isfinite(ke));
  CHECK(ke < e_in);
  CHECK(report_number(rep, "dem_time_step") > 0);
}

TEST_CASE("a DEM step twice the Rayleigh step is refused with the limit", "[stability]") {
  const std::string base = std::string(R"([scene]
name = "rayleigh"
dimensions = 2
end_time = 1e-4

[domain]
lower = [0.0, 0.0]
upper = [0.002, 0.002]
gravity = [0.0, -9.81]
wall_material = "glass"
)") + kGlass + R"(
[[particles]]
material = "glass"
count = 20
diameter = 100e-6
)";
  const auto check = run_scene_text("rayleigh_check", base, "check");
  REQUIRE(check.code == 0);
  std::smatch m;
  REQUIRE(std::regex_search(check.out, m, std::regex(R"(dem_rayleigh\s+limit ([0-9.eE+-]+))")));
  const double t_r = std::stod(m[1]);
  std::ostringstream twice;
  twice.precision(17);
  twice << base << "\n[dem]\ntime_step = " << 2 * t_r << "\n";
  for (const char* cmd : {"check", "run"}) {
    const auto r = run_scene_text(std::string("rayleigh_") + cmd, twice.str(), cmd);
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(r.out.find("Rayleigh") != std::string::npos);
    CHECK(r.out.find("time_step") != std::string::npos);
  }
}

TEST_CASE("a bed packed to eps = 0.3 keeps the drag finite", "[stability][gas]") {
  // 2-D hexagonal packing of 100 um discs in a slab of depth 0.864 d:
  // eps = 1 - (pi d^3 / 6) / (sqrt(3)/2 d^2 * depth) = 0.30. Gas forced
  // through it at 0.3 m/s (36 U_mf): the drag is large but finite, the bed
  // lifts off without any non-finite value.
  const std::string d = dir_for("packed");
  const double dp = 100e-6;
  {
    std::ofstream f(fs::path(d) / "bed.csv");
    f.precision(17);
    f << "x,y,vx,vy,diameter\n";
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 20; ++i)
        f << (i + 0.5 + 0.5 * (j % 2)) * dp * 1.0000001 << "," << (0.5 + j * std::sqrt(3.0) / 2) * dp * 1.0000001
          << ",0,0," << dp << "\n";
  }
  const std::string scene = std::string(R"([scene]
name = "packed"
dimensions = 2
end_time = 2e-3

[domain]
lower = [0.0, 0.0]
upper = [0.00205, 0.004]
periodic = ["x"]
gravity = [0.0, -9.81]
depth = 86.4e-6
wall_material = "glass"
)") + kGlass + R"(
[[particles]]
material = "glass"
file = "bed.csv"

[gas]
cells = [5, 10]
time_step = 1e-5

[gas.boundaries]
y_lower = { type = "mass_inflow", velocity = 0.3 }
y_upper = { type = "outflow" }

[[probes]]
name = "inside"
type = "gas_point"
point = [0.001, 0.0006]
interval = 1e-4
)";
  std::ofstream(fs::path(d) / "scene.toml") << scene;
  const auto r = run_ibdem("run " + d + "/scene.toml --out " + d + "/out --quiet --threads 1");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const auto rows = ibdem::test::read_csv(d + "/out/probes/inside.csv");
  REQUIRE(rows.size() > 10);
  // The case is what it says: the cell starts at eps = 0.3 (the gas
  // grid's averaging; within 0.05).
  CHECK(ibdem::test::num(rows[0], "void_fraction") == Approx(0.30).margin(0.05));
  for (const auto& row : rows) {
    CHECK(std::isfinite(ibdem::test::num(row, "p")));
    CHECK(std::isfinite(ibdem::test::num(row, "uy")));
  }
  const std::string rep = slurp(fs::path(d) / "out" / "report.json");
  // No bodies: no immersed boundary, nothing of it in the report.
  CHECK(rep.find("\"bodies\"") == std::string::npos);
  CHECK(rep.find("alpha") == std::string::npos);
  const double ke = report_number(rep, "kinetic_energy_final");
  CHECK(std::isfinite(ke));
  // No particle can outrun the interstitial gas by much: 240 particles at
  // most at 10 x U / eps.
  const double m = 2500.0 * kPi / 6 * dp * dp * dp;
  CHECK(ke < 240 * 0.5 * m * std::pow(10 * 0.3 / 0.3, 2));
}

TEST_CASE("heavily overlapping initial particles relax without exploding", "[stability]") {
  // 60 particles from a file on a hexagonal lattice compressed to 75 % of
  // the diameter: overlaps of half a radius, whose stored Hertz energy would
  // fling them apart at tens of m/s. The run pushes them apart with capped
  // speeds before t = 0 and reports it.
  const std::string d = dir_for("overlap");
  const double dp = 100e-6, a = 0.75 * dp;
  {
    std::ofstream f(fs::path(d) / "cluster.csv");
    f.precision(17);
    f << "x,y,vx,vy,diameter\n";
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 10; ++i)
        f << 0.001 + i * a + (j % 2) * a / 2 << "," << 0.001 + j * a * std::sqrt(3.0) / 2 << ",0,0," << dp << "\n";
  }
  const std::string base = std::string(R"([scene]
name = "overlap"
dimensions = 2
end_time = 1e-3

[domain]
lower = [0.0, 0.0]
upper = [0.003, 0.003]
gravity = [0.0, 0.0]
wall_material = "glass"
)") + kGlass + R"(
[[particles]]
material = "glass"
file = "cluster.csv"
)";
  std::ofstream(fs::path(d) / "scene.toml") << base;
  const auto r = run_ibdem("run " + d + "/scene.toml --out " + d + "/out --quiet --threads 1");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const std::string rep = slurp(fs::path(d) / "out" / "report.json");
  CHECK(report_number(rep, "overlap_initial") == Approx(0.5).margin(0.01));
  CHECK(report_number(rep, "overlap_relaxed") <= 1e-3);
  CHECK(report_number(rep, "relax_steps") > 0);
  CHECK(rep.find("pushed apart") != std::string::npos);
  // Stored energy at the start: about 170 contacts of 0.53 E* sqrt(R*) delta^2.5
  // (E* = 4.8 GPa, R* = 25 um, delta = 25 um): ~7e-3 J. Released, it would
  // leave ~1e-3 J of motion; relaxed, 0.1 % overlaps hold 1e-7 of it.
  const double ke = report_number(rep, "kinetic_energy_final");
  CHECK(ke < 1e-9);
  SECTION("a pile that cannot be relaxed in time is refused") {
    const std::string d2 = dir_for("overlap_stuck");
    fs::copy_file(fs::path(d) / "cluster.csv", fs::path(d2) / "cluster.csv");
    std::ofstream(fs::path(d2) / "scene.toml") << base << "\n[dem]\nsettle_max_time = 1e-7\n";
    const auto s = run_ibdem("run " + d2 + "/scene.toml --out " + d2 + "/out --quiet --threads 1");
    INFO(s.out);
    CHECK(s.code == 2);
    CHECK(s.out.find("spread the particles") != std::string::npos);
  }
}

TEST_CASE("a gas column with a pressure ratio of 10 stays at rest", "[stability][gas]") {
  // Hydrostatic air under g = 1.95e7 m/s^2 over 10 mm: p_bottom / p_top =
  // exp(g H M / (R T)) = 10. The discrete balance of the initial state must
  // hold in the SIMPLE loop at a density ratio of 10: velocities stay at
  // round-off, every step converges, no mass is made or lost.
  const double g = std::log(10.0) * 8.314472 * 293.0 / 0.0288 / 0.01;
  std::ostringstream s;
  s.precision(17);
  s << R"([scene]
name = "column"
dimensions = 2
end_time = 2e-3

[domain]
lower = [0.0, 0.0]
upper = [0.001, 0.01]
periodic = ["x"]
gravity = [0.0, )"
    << -g << R"(]
depth = 1e-4
wall_material = "glass"
)" << kGlass
    << R"(
[gas]
cells = [4, 40]
time_step = 1e-5

[[probes]]
name = "bottom"
type = "gas_point"
point = [0.0005, 0.000125]
interval = 1e-4

[[probes]]
name = "top"
type = "gas_point"
point = [0.0005, 0.009875]
interval = 1e-4
)";
  std::string out;
  const auto r = run_scene_text("column", s.str(), "run", &out);
  INFO(r.out);
  REQUIRE(r.code == 0);
  const auto bottom = ibdem::test::read_csv(out + "/probes/bottom.csv");
  const auto top = ibdem::test::read_csv(out + "/probes/top.csv");
  REQUIRE(bottom.size() == top.size());
  // Cell centres are 39 cells apart: p ratio exp(g 39 h M / RT) = 10^(39/40).
  const double expected = std::pow(10.0, 39.0 / 40.0);
  // At rest to the SIMPLE tolerance: a relative mass residual of 1e-6 per
  // cell moves gas at up to tol h / dt = 2.5e-5 m/s; one step of free fall
  // would be g dt = 195 m/s.
  const double u_noise = 1e-6 * 0.01 / 40 / 1e-5;
  for (std::size_t k = 0; k < bottom.size(); ++k) {
    const double ratio = ibdem::test::num(bottom[k], "p") / ibdem::test::num(top[k], "p");
    CHECK(ratio == Approx(expected).epsilon(2e-3));  // the discrete balance is second order: (g h k)^2 ~ 3e-3
    CHECK(std::abs(ibdem::test::num(bottom[k], "uy")) < u_noise);
    CHECK(std::abs(ibdem::test::num(top[k], "uy")) < u_noise);
  }
  const std::string rep = slurp(fs::path(out) / "report.json");
  CHECK(report_number(rep, "unconverged_steps") == 0);
  CHECK(std::abs(report_number(rep, "gas_mass_drift")) < 1e-12);
}

TEST_CASE("a violent start stops at once with the cell and the fix", "[stability][gas]") {
  // 10 atm applied at once to one end of a 10 mm channel of air at 1 atm: the
  // expansion wave reaches hundreds of m/s and the explicit momentum terms
  // pass CFL 1. The run must stop with the cell and the step to use, not
  // continue with garbage.
  const std::string scene = std::string(R"([scene]
name = "shock"
dimensions = 2
end_time = 1e-4

[domain]
lower = [0.0, 0.0]
upper = [0.01, 0.0001]
gravity = [0.0, 0.0]
depth = 1e-4
wall_material = "glass"
)") + kGlass + R"(
[gas]
cells = [40, 8]
viscosity = 1.8e-4
time_step = 2e-7

[gas.boundaries]
x_lower = { type = "pressure", pressure = 1013250.0 }
x_upper = { type = "pressure", pressure = 101325.0 }
)";
  std::string out;
  const auto r = run_scene_text("shock", scene, "run", &out);
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK(r.out.find("convective CFL number") != std::string::npos);
  CHECK(r.out.find("in cell (") != std::string::npos);
  CHECK(r.out.find("lower [gas] time_step below") != std::string::npos);
  const std::string rep = slurp(fs::path(out) / "report.json");
  CHECK(rep.find("\"status\": \"failed\"") != std::string::npos);
}

TEST_CASE("a SIMPLE loop that cannot converge stops the run and keeps the last good checkpoint", "[stability][gas]") {
  // One pressure correction per step and a divergence threshold far below
  // what one correction reaches once the inflow ramps up: the run must stop
  // at the first such step, naming the cell, with the checkpoint from before.
  const std::string scene = std::string(R"([scene]
name = "diverge"
dimensions = 2
end_time = 4e-3
seed = 2

[domain]
lower = [0.0, 0.0]
upper = [0.003, 0.003]
periodic = ["x"]
gravity = [0.0, -9.81]
wall_material = "glass"
)") + kGlass + R"(
[[particles]]
material = "glass"
count = 100
diameter = 100e-6
insert = { lower = [0.0, 0.0], upper = [0.003, 0.001] }

[gas]
cells = [10, 10]
time_step = 2e-5
max_iterations = 1
tolerance = 1e-12
divergence_residual = 1e-9

[gas.boundaries]
y_lower = { type = "mass_inflow", velocity = 0.5, ramp_time = 4e-3 }
y_upper = { type = "outflow" }

[output]
interval = 0
checkpoint_interval = 2e-4
)";
  std::string out;
  const auto r = run_scene_text("diverge", scene, "run", &out);
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK(r.out.find("did not converge") != std::string::npos);
  CHECK(r.out.find("in cell (") != std::string::npos);
  const std::string rep = slurp(fs::path(out) / "report.json");
  CHECK(rep.find("the last good checkpoint") != std::string::npos);
  CHECK(fs::exists(fs::path(out) / "checkpoint.h5"));
}
