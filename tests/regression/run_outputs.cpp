// What `ibdem run` writes (interface.md "What a run writes"): report.json
// with every documented field, the probes' CSV files, the resolved scene;
// and SIGTERM: exit 130 with status "interrupted".
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

const std::string kScene = R"([scene]
name = "outputs"
dimensions = 2
end_time = 2e-3
seed = 3

[domain]
lower = [0.0, 0.0]
upper = [0.004, 0.004]
periodic = ["x"]
gravity = [0.0, -9.81]
wall_material = "glass"

[materials.glass]
density = 2500.0
youngs_modulus = 8.7e9
poisson_ratio = 0.3

[materials.bronze]
density = 8900.0
youngs_modulus = 110e9
poisson_ratio = 0.3

[[contacts]]
pair = ["glass", "glass"]
friction = 0.3
damping = 0.05

[[contacts]]
pair = ["glass", "bronze"]
friction = 0.3
damping = 0.05

[[contacts]]
pair = ["bronze", "bronze"]
friction = 0.3
damping = 0.05

[[particles]]
material = "glass"
count = 100
diameter = { mean = 200e-6, std = 10e-6 }
insert = { lower = [0.0, 0.0], upper = [0.004, 0.002] }

[[particles]]
material = "bronze"
count = 50
diameter = 200e-6
insert = { lower = [0.0, 0.002], upper = [0.004, 0.004] }
velocity = [0.05, 0.0]

[output]
interval = 0.0
checkpoint_interval = 0.0

[[probes]]
name = "heights"
type = "relative_height"
materials = ["bronze", "glass"]
interval = 1e-4

[[probes]]
name = "speeds"
type = "velocity_histogram"
component = "x"
bin_width = 0.01
from = 0.0
interval = 1e-4

[[probes]]
name = "one"
type = "trace"
ids = [0, 120]
interval = 0.0
)";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("report.json, probes and the resolved scene", "[unit][run]") {
  fs::create_directories("run_outputs");
  std::ofstream("run_outputs/scene.toml") << kScene;
  const std::string cmd = std::string(IBDEM_BINARY) + " run run_outputs/scene.toml --out run_outputs/out --quiet --overwrite > run_outputs/log.txt 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string r = slurp("run_outputs/out/report.json");
  for (const char* key : {"scene", "status", "sim_time", "wall_seconds", "dem_steps", "gas_steps", "dem_time_step",
                          "gas_time_step", "particles", "cells", "particle_steps_per_second", "gas_mass_drift",
                          "timings", "warnings", "stability", "probes"})
  {
    std::ostringstream quoted;
    quoted << '"' << key << "\":";
    CHECK(r.find(quoted.str()) != std::string::npos);
  }
  CHECK(r.find("\"status\": \"completed\"") != std::string::npos);
  CHECK(r.find("\"particles\": 150") != std::string::npos);
  CHECK(r.find("\"gas_mass_drift\": null") != std::string::npos);
  // No gas, no bodies: no gas, coupling or ibm timings.
  CHECK(r.find("\"gas\":") == std::string::npos);
  CHECK(r.find("\"coupling\":") == std::string::npos);
  CHECK(r.find("\"ibm\":") == std::string::npos);
  CHECK(r.find("\"dh_final\":") != std::string::npos);
  CHECK(r.find("\"x_final_id120\":") != std::string::npos);

  // relative_height: the bronze starts on top, so dh > 0 throughout.
  std::ifstream h("run_outputs/out/probes/heights.csv");
  std::string line;
  std::getline(h, line);
  CHECK(line == "t,dh");
  int rows = 0;
  while (std::getline(h, line)) {
    ++rows;
    CHECK(std::stod(line.substr(line.find(',') + 1)) > 0);
  }
  CHECK(rows == 21);  // t = 0, 1e-4, ..., 2e-3

  // velocity_histogram: fractions sum to one.
  std::ifstream v("run_outputs/out/probes/speeds.csv");
  std::getline(v, line);
  CHECK(line == "bin_lower,bin_upper,fraction");
  double sum = 0;
  while (std::getline(v, line)) sum += std::stod(line.substr(line.rfind(',') + 1));
  CHECK(sum == Approx(1.0).epsilon(1e-9));

  std::ifstream t("run_outputs/out/probes/one.csv");
  std::getline(t, line);
  CHECK(line == "t,id,x,y,vx,vy,wx,wy,wz");
  const std::string resolved = slurp("run_outputs/out/scene.resolved.toml");
  CHECK(resolved.find("rayleigh_fraction = 0.2") != std::string::npos);  // a default, filled in
}

TEST_CASE("SIGTERM stops a run with exit code 130 and status interrupted", "[unit][run]") {
  fs::create_directories("run_outputs");
  const std::size_t at = kScene.find("end_time = 2e-3");
  const std::string scene = kScene.substr(0, at) + "end_time = 100.0" + kScene.substr(at + 15);
  std::ofstream("run_outputs/long.toml") << scene;
  const pid_t pid = fork();
  if (pid == 0) {
    freopen("run_outputs/long_log.txt", "w", stdout);
    execl(IBDEM_BINARY, IBDEM_BINARY, "run", "run_outputs/long.toml", "--out", "run_outputs/long", "--quiet", "--overwrite",
          static_cast<char*>(nullptr));
    _exit(99);
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const std::string r = slurp("run_outputs/long/report.json");
  CHECK(r.find("\"status\": \"interrupted\"") != std::string::npos);
}

TEST_CASE("a scene with gas: report fields, gas probes, gas_steps.csv, gas frames", "[unit][run][gas]") {
  fs::create_directories("run_outputs");
  std::ofstream("run_outputs/gas.toml") << R"([scene]
name = "gas"
dimensions = 2
end_time = 1e-3

[domain]
lower = [0.0, 0.0]
upper = [0.002, 0.002]
gravity = [0.0, -9.81]
wall_material = "glass"

[materials.glass]
density = 2500.0
youngs_modulus = 8.7e9
poisson_ratio = 0.3

[[contacts]]
pair = ["glass", "glass"]
friction = 0.3
damping = 0.05

[[particles]]
material = "glass"
count = 50
diameter = 100e-6
velocity = [0.0, -0.2]

[gas]
cells = [6, 6]
time_step = 5e-5

[output]
interval = 5e-4

[[probes]]
name = "point"
type = "gas_point"
point = [0.001, 0.0005]
interval = 1e-4

[[probes]]
name = "dp"
type = "pressure_drop"
axis = "y"
from = 0.0002
to = 0.0018
interval = 1e-4

[[probes]]
name = "mass"
type = "gas_mass"
interval = 1e-4
)";
  const std::string cmd = std::string(IBDEM_BINARY) +
                          " run run_outputs/gas.toml --out run_outputs/gas --quiet --overwrite > run_outputs/gas_log.txt 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string r = slurp("run_outputs/gas/report.json");
  CHECK(r.find("\"gas_steps\": 20") != std::string::npos);  // 1 ms / 5e-5 s
  CHECK(r.find("\"cells\": 36") != std::string::npos);
  CHECK(r.find("\"gas_time_step\": null") == std::string::npos);
  CHECK(r.find("\"gas_mass_drift\": null") == std::string::npos);  // closed box: a number
  for (const char* key : {"\"gas\":", "\"coupling\":", "\"gas_phases\":", "\"simple_iterations_mean\":",
                          "\"gas_viscous_diffusion\"", "\"gas_drag_relaxation_glass\"", "\"mass_final\":",
                          "\"p_final\":", "\"dp_mean\":", "\"mass_final\":"})
    CHECK(r.find(key) != std::string::npos);
  CHECK(r.find("\"ibm\":") == std::string::npos);  // no bodies: no IBM
  // The drift itself: a closed box keeps its gas.
  const auto at = r.find("\"gas_mass_drift\": ") + std::strlen("\"gas_mass_drift\": ");
  CHECK(std::abs(std::stod(r.substr(at))) < 1e-12);

  std::ifstream point("run_outputs/gas/probes/point.csv");
  std::string line;
  std::getline(point, line);
  CHECK(line == "t,p,rho,ux,uy,void_fraction");
  int rows = 0;
  while (std::getline(point, line)) ++rows;
  CHECK(rows == 11);
  std::ifstream dp("run_outputs/gas/probes/dp.csv");
  std::getline(dp, line);
  CHECK(line == "t,dp");
  std::getline(dp, line);
  // At rest, hydrostatic: dp = rho g (to - from) ~ 1.2 * 9.81 * 1.6e-3 = 0.0188 Pa.
  CHECK(std::stod(line.substr(line.find(',') + 1)) == Approx(1.2 * 9.81 * 1.6e-3).epsilon(0.02));
  std::ifstream steps("run_outputs/gas/gas_steps.csv");
  std::getline(steps, line);
  CHECK(line == "t,simple_iterations,residual,linear_iterations,cfl,viscous_iterations");
  rows = 0;
  while (std::getline(steps, line)) ++rows;
  CHECK(rows == 20);
  CHECK(fs::exists("run_outputs/gas/frames/gas_000002.vti"));
  CHECK(slurp("run_outputs/gas/series.pvd").find("group=\"gas\"") != std::string::npos);
}

TEST_CASE("a scene with bodies: body probes, annulus, residence, body frames, report", "[unit][run][ibm]") {
  fs::create_directories("run_outputs");
  std::ofstream("run_outputs/bodies.toml") << R"([scene]
name = "bodies"
dimensions = 2
end_time = 2e-3

[domain]
lower = [0.0, 0.0]
upper = [0.004, 0.004]
periodic = ["x"]
gravity = [0.0, -9.81]
depth = 200e-6
wall_material = "glass"

[materials.glass]
density = 2500.0
youngs_modulus = 8.7e9
poisson_ratio = 0.3

[materials.steel]
density = 7900.0
youngs_modulus = 210e9
poisson_ratio = 0.29

[[contacts]]
pair = ["glass", "glass"]
friction = 0.3
damping = 0.05

[[contacts]]
pair = ["glass", "steel"]
friction = 0.3
damping = 0.05

[[particles]]
material = "glass"
count = 120
diameter = 200e-6
insert = { lower = [0.0, 0.0], upper = [0.004, 0.004] }
velocity = [0.0, -0.3]

[gas]
cells = [20, 20]
time_step = 5e-5

[gas.boundaries]
y_lower = { type = "mass_inflow", velocity = 0.05 }
y_upper = { type = "outflow" }

[[bodies]]
name = "tube"
material = "steel"
shape = { type = "cylinder", radius = 0.6e-3, axis = [0.0, 0.0, 1.0], length = 0.0 }
position = [0.002, 0.0015]
motion = { type = "sinusoidal", direction = [1.0, 0.0], amplitude = 0.2e-3, frequency = 250.0 }

[output]
interval = 1e-3

[[probes]]
name = "tube"
type = "body"
body = "tube"
interval = 2e-4

[[probes]]
name = "annulus"
type = "annulus_void_fraction"
body = "tube"
thickness = 0.4e-3
split = "left_right"
interval = 2e-4

[[probes]]
name = "residence"
type = "residence_index"
body = "tube"
thickness = 0.4e-3
interval = 0.0
)";
  const std::string cmd = std::string(IBDEM_BINARY) +
                          " run run_outputs/bodies.toml --out run_outputs/bodies --quiet --overwrite > run_outputs/bodies_log.txt 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string r = slurp("run_outputs/bodies/report.json");
  for (const char* key : {"\"bodies\": [", "\"force_gas\":", "\"force_contact\":", "\"I\":", "\"t_mean\":",
                          "\"left_mean\":", "\"right_mean\":", "\"dem_hertz_glass_steel_body_tube\"",
                          "\"gas_body_travel_tube\""})
    CHECK(r.find(key) != std::string::npos);
  std::ifstream body("run_outputs/bodies/probes/tube.csv");
  std::string line;
  std::getline(body, line);
  CHECK(line == "t,x,y,vx,vy,omega_z,force_gas_x,force_gas_y,force_contact_x,force_contact_y,torque_gas_z,torque_contact_z");
  // The tube follows x = x0 + A sin(2 pi f t) (Eq. 30) in the probe.
  int rows = 0;
  double worst = 0;
  while (std::getline(body, line)) {
    std::stringstream ss(line);
    double t, x;
    char comma;
    ss >> t >> comma >> x;
    worst = std::max(worst, std::abs(x - (0.002 + 0.2e-3 * std::sin(2 * M_PI * 250.0 * t))));
    ++rows;
  }
  CHECK(rows == 11);
  CHECK(worst < 1e-12);
  std::ifstream an("run_outputs/bodies/probes/annulus.csv");
  std::getline(an, line);
  CHECK(line == "t,left,right,body_x,body_y");
  // Body sections in the series for ParaView.
  CHECK(fs::exists("run_outputs/bodies/frames/bodies_000000.vtp"));
  CHECK(fs::exists("run_outputs/bodies/frames/bodies_000002.vtp"));
  CHECK(slurp("run_outputs/bodies/series.pvd").find("bodies_000002.vtp") != std::string::npos);
}

TEST_CASE("a vacuum scene with a moving body builds no gas", "[unit][run][ibm]") {
  fs::create_directories("run_outputs");
  std::ofstream("run_outputs/box.toml") << R"([scene]
name = "box"
dimensions = 2
end_time = 1e-3

[domain]
lower = [-0.003, -0.003]
upper = [0.003, 0.003]
gravity = [0.0, -9.81]
wall_material = "glass"

[materials.glass]
density = 2500.0
youngs_modulus = 8.7e9
poisson_ratio = 0.3

[[contacts]]
pair = ["glass", "glass"]
friction = 0.3
damping = 0.05

[[particles]]
material = "glass"
count = 60
diameter = 200e-6
insert = { lower = [-0.0015, -0.0015], upper = [0.0015, 0.0015] }

[[bodies]]
name = "box"
material = "glass"
shape = { type = "box", half_extents = [0.002, 0.002, 0.001] }
invert = true
position = [0.0, 0.0]
motion = { type = "sinusoidal", direction = [0.0, 1.0], amplitude = 0.2e-3, frequency = 55.0 }

[output]
interval = 0.0

[[probes]]
name = "box"
type = "body"
body = "box"
interval = 1e-4
)";
  const std::string cmd = std::string(IBDEM_BINARY) +
                          " run run_outputs/box.toml --out run_outputs/box --quiet --overwrite > run_outputs/box_log.txt 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string r = slurp("run_outputs/box/report.json");
  CHECK(r.find("\"gas_time_step\": null") != std::string::npos);
  CHECK(r.find("\"gas_phases\"") == std::string::npos);
  CHECK(r.find("\"bodies\": [") != std::string::npos);
  // The container holds the particles: none left it.
  CHECK(r.find("\"status\": \"completed\"") != std::string::npos);
}

// velocity_histogram's window [from, to]: particles falling freely in vacuum
// (no contact in 2 ms) have v_y = -g t, so each one's time average over the
// window is -g (from + to) / 2, exactly for evenly spaced samples. The
// samples fall on DEM steps, so their mean time may differ from the
// window's centre by up to one step: tolerance g * dt. Without `to` the
// window ends at end_time.
TEST_CASE("velocity_histogram averages over [from, to]", "[unit][run][probes]") {
  fs::create_directories("run_outputs");
  std::ofstream("run_outputs/fall.toml") << R"([scene]
name = "fall"
dimensions = 2
end_time = 2e-3
seed = 5

[domain]
lower = [0.0, 0.0]
upper = [0.02, 0.02]
gravity = [0.0, -9.81]
wall_material = "glass"

[materials.glass]
density = 2500.0
youngs_modulus = 8.7e9
poisson_ratio = 0.3

[[contacts]]
pair = ["glass", "glass"]
friction = 0.3
damping = 0.05

[[particles]]
material = "glass"
count = 5
diameter = 100e-6
insert = { lower = [0.002, 0.012], upper = [0.018, 0.018] }
settle = false

[output]
interval = 0.0
checkpoint_interval = 0.0

[[probes]]
name = "window"
type = "velocity_histogram"
component = "y"
bin_width = 1e-3
from = 0.5e-3
to = 1.5e-3
interval = 1e-4

[[probes]]
name = "to_the_end"
type = "velocity_histogram"
component = "y"
bin_width = 1e-3
from = 0.5e-3
interval = 1e-4
)";
  const std::string cmd = std::string(IBDEM_BINARY) +
                          " run run_outputs/fall.toml --out run_outputs/fall --quiet --overwrite > run_outputs/fall_log.txt 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string r = slurp("run_outputs/fall/report.json");
  // The first "key": value after `within` ("" = from the start).
  auto after = [&](const std::string& within, const std::string& key) {
    const auto at = within.empty() ? 0 : r.find("\"" + within + "\": {");
    REQUIRE(at != std::string::npos);
    const auto k = r.find("\"" + key + "\": ", at);
    REQUIRE(k != std::string::npos);
    return std::strtod(r.c_str() + k + key.size() + 4, nullptr);
  };
  const double g = 9.81, step = after("", "dem_time_step");
  REQUIRE(step > 0);
  CHECK(after("window", "mean") == Approx(-g * 1.0e-3).margin(g * step));
  CHECK(after("window", "samples") == 11);  // 0.5, 0.6, ..., 1.5 ms
  CHECK(after("to_the_end", "mean") == Approx(-g * 1.25e-3).margin(g * step));
  CHECK(after("to_the_end", "samples") == 16);  // 0.5 ... 2.0 ms
  // `to` not later than `from`: exit 2 naming the key.
  std::string bad = slurp("run_outputs/fall.toml");
  bad.replace(bad.find("to = 1.5e-3"), 11, "to = 0.4e-3");
  std::ofstream("run_outputs/fall_bad.toml") << bad;
  const std::string cmd2 = std::string(IBDEM_BINARY) + " check run_outputs/fall_bad.toml > run_outputs/fall_bad.txt 2>&1";
  CHECK(WEXITSTATUS(std::system(cmd2.c_str())) == 2);
  const std::string msg = slurp("run_outputs/fall_bad.txt");
  INFO(msg);
  CHECK(msg.find("to") != std::string::npos);
  CHECK(msg.find("must be later than from") != std::string::npos);
}
