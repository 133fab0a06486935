// `--set KEY=VALUE` scene overrides and `ibdem study` (docs/accuracy.md):
// the override rules, splitting of --vary lists, the refined-run rule, and a
// real study of a Hertz bounce whose metric has a closed form, run through
// the binary as a user would.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "csv_data.hpp"
#include "ibdem/app/study.hpp"
#include "ibdem/scene/loader.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem_command.hpp"

namespace fs = std::filesystem;
using namespace ibdem;

namespace {

const std::string kScene = R"([scene]
name = "override_test"
dimensions = 2
end_time = 1e-3

[domain]
lower = [0.0, 0.0]
upper = [0.01, 0.01]
gravity = [0.0, -9.81]
wall_material = "steel"

[materials.glass]
density = 2500.0
youngs_modulus = 8.7e9
poisson_ratio = 0.3

[materials.steel]
density = 7900.0
youngs_modulus = 210e9
poisson_ratio = 0.29

[[contacts]]
pair = ["glass", "steel"]
friction = 0.3

[[contacts]]
pair = ["glass", "glass"]
friction = 0.3

[[particles]]
material = "glass"
count = 10
diameter = 1e-3

[gas]
cells = [10, 10]

[[bodies]]
name = "ball"
material = "steel"
shape = { type = "sphere", radius = 1e-3 }
position = [0.005, 0.005]
)";

Scene load(const std::vector<std::string>& ov) { return load_scene_text(kScene, "override_test.toml", ov); }

// The message of the InputError the overrides give ("" if none).
std::string error_of(const std::vector<std::string>& ov) {
  try {
    load(ov);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kHertz = IBDEM_SOURCE_DIR "/scenes/studies/hertz_bounce.toml";

}  // namespace

TEST_CASE("--set overrides change the parsed scene before validation", "[unit][study]") {
  const Scene base = load({});
  CHECK(base.dem.rayleigh_fraction == 0.2);
  const Scene s = load({"dem.rayleigh_fraction=0.1", "gas.cells=[40,60]", "bodies.0.shape.radius=2e-3",
                        "contacts.1.damping=0.05", "render.color_by=speed", "scene.end_time=2e-3"});
  CHECK(s.dem.rayleigh_fraction == 0.1);
  REQUIRE(s.gas);
  CHECK(s.gas->cells == std::vector<int>{40, 60});
  CHECK(s.bodies.at(0).radius == 2e-3);
  CHECK(s.contacts.at(1).params.damping == 0.05);
  CHECK(s.resolved_toml.find("color_by = 'speed'") != std::string::npos);  // a bare word is a string
  CHECK(s.end_time == 2e-3);
  // An element of an array of values, and a table the file does not have.
  const Scene e = load({"gas.cells.1=30", "output.interval=0.0"});
  CHECK(e.gas->cells == std::vector<int>{10, 30});
  CHECK(e.output.interval == 0.0);
  // The resolved scene records the overrides and holds their values.
  CHECK(s.overrides.size() == 6);
  CHECK(s.resolved_toml.find("# --set dem.rayleigh_fraction=0.1\n") != std::string::npos);
  CHECK(s.resolved_toml.find("rayleigh_fraction = 0.1") != std::string::npos);
}

TEST_CASE("a bad --set key or value is an input error naming the option", "[unit][study]") {
  struct Case {
    std::string ov;
    std::vector<std::string> fragments;
  };
  const Case cases[] = {
      {"dem.rayleigh_fraksion=0.1", {"--set dem.rayleigh_fraksion=0.1", "not a known key", "rayleigh_fraction"}},
      {"dem.rayleigh_fraction=abc", {"--set dem.rayleigh_fraction=abc", "wrong type", "number"}},
      {"dem.rayleigh_fraction=2", {"--set dem.rayleigh_fraction=2", "out of range", "(0, 1]"}},
      {"gas.cells=[40]", {"--set gas.cells=[40]", "needs 2 cell counts"}},
      {"gas.cells=[40,", {"--set gas.cells=[40,", "not a TOML value"}},
      {"bodies.1.shape.radius=1e-3", {"--set bodies.1.shape.radius=1e-3", "1 entry", "index 1 does not exist"}},
      {"bodies.ball.radius=1e-3", {"--set bodies.ball.radius=1e-3", "must be an index"}},
      {"scene.0=1", {"--set scene.0=1", "scene is a table, not an array"}},
      {"scene.end_time.x=1", {"--set scene.end_time.x=1", "scene.end_time is a number"}},
      {"dem.skin.x=1", {"--set dem.skin.x=1", "[dem] skin", "wrong type"}},
      {"rayleigh_fraction", {"--set rayleigh_fraction", "expected KEY=VALUE"}},
      {"dem..skin=1", {"--set dem..skin=1", "joined by dots"}},
      {"dem.skin=", {"--set dem.skin=", "no value"}},
      {"wrong.key=1", {"--set wrong.key=1", "unknown table or key 'wrong'"}},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of({c.ov});
    INFO(c.ov << " -> " << msg);
    CHECK(msg.find("override_test.toml") != std::string::npos);
    for (const auto& f : c.fragments) CHECK(msg.find(f) != std::string::npos);
  }
}

TEST_CASE("ibdem run and check take --set; a bad one exits 2", "[unit][study]") {
  fs::create_directories("study_test");
  const CommandResult ok = run_ibdem("check " + kHertz + " --set dem.rayleigh_fraction=0.1 --set probes.0.interval=2e-4");
  INFO(ok.out);
  CHECK(ok.code == 0);
  const CommandResult bad = run_ibdem("check " + kHertz + " --set dem.rayleigh_fraction=1.5");
  INFO(bad.out);
  CHECK(bad.code == 2);
  CHECK(bad.out.find("--set dem.rayleigh_fraction=1.5") != std::string::npos);
  fs::remove_all("study_test/run");
  const CommandResult run = run_ibdem("run " + kHertz + " --set dem.rayleigh_fraction=0.3 --out study_test/run --quiet --threads 1");
  INFO(run.out);
  CHECK(run.code == 0);
  std::ifstream in("study_test/run/scene.resolved.toml");
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str().find("# --set dem.rayleigh_fraction=0.3") != std::string::npos);
  CHECK(text.str().find("rayleigh_fraction = 0.3\n") != std::string::npos);  // shortest round-trip form
  CHECK(run_ibdem("run " + kHertz + " --set --out study_test/x").code == 2);
}

TEST_CASE("--vary lists split at top-level commas", "[unit][study]") {
  using V = std::vector<std::string>;
  CHECK(split_study_values("0.4,0.2,0.1") == V{"0.4", "0.2", "0.1"});
  CHECK(split_study_values("[20,30],[40,60]") == V{"[20,30]", "[40,60]"});
  CHECK(split_study_values("[20, 30], [40, 60]") == V{"[20, 30]", "[40, 60]"});
  CHECK(split_study_values("\"a,b\",c") == V{"\"a,b\"", "c"});
  CHECK(split_study_values("{ type = \"sphere\", radius = 1 },{ type = \"box\" }").size() == 2);
  CHECK(split_study_values("1e-6") == V{"1e-6"});
  CHECK_THROWS_AS(split_study_values("0.4,,0.1"), InputError);
  CHECK_THROWS_AS(split_study_values("[20,30],[40,60"), InputError);
  CHECK_THROWS_AS(split_study_values("0.4,"), InputError);
  CHECK(value_slug("[20,30]") == "20x30");
  CHECK(value_slug("1e-6") == "1e-6");
  CHECK(value_slug("\"auto\"") == "auto");
}

TEST_CASE("the most refined run: larger counts, smaller steps, or as told", "[unit][study]") {
  using V = std::vector<std::string>;
  CHECK(refinement_direction("gas.cells") == 1);
  CHECK(refinement_direction("bodies.0.segments") == 1);
  CHECK(refinement_direction("dem.rayleigh_fraction") == -1);
  CHECK(refinement_direction("gas.time_step") == -1);
  CHECK(refinement_direction("gas.tolerance") == -1);
  CHECK(refinement_direction("dem.skin") == -1);
  CHECK(refinement_direction("scene.seed") == 0);
  CHECK(finest_value("dem.rayleigh_fraction", V{"0.4", "0.1", "0.2"}, "") == 1);
  CHECK(finest_value("gas.time_step", V{"1e-6", "2e-6"}, "") == 0);
  CHECK(finest_value("gas.cells", V{"[20,30]", "[80,120]", "[40,60]"}, "") == 1);
  CHECK(finest_value("scene.seed", V{"1", "2", "3"}, "last") == 2);
  CHECK(finest_value("scene.seed", V{"1", "2", "3"}, "first") == 0);
  CHECK_THROWS_AS(finest_value("scene.seed", V{"1", "2"}, ""), InputError);
  CHECK_THROWS_AS(finest_value("gas.cells", V{"[20,30]", "\"x\""}, ""), InputError);
  // h: 1/n for counts, the mean over the axes that change; the value otherwise.
  CHECK(*study_h("gas.cells", "[40,60]", V{"[20,30]", "[40,60]"}) == Approx(0.5 * (1.0 / 40 + 1.0 / 60)));
  CHECK(*study_h("gas.cells", "[4,32]", V{"[4,16]", "[4,32]"}) == Approx(1.0 / 32));
  CHECK(*study_h("bodies.0.segments", "64", V{"32", "64"}) == Approx(1.0 / 64));
  CHECK(*study_h("dem.rayleigh_fraction", "0.05", V{"0.1", "0.05"}) == 0.05);
  CHECK(!study_h("scene.name", "\"a\"", V{"\"a\"", "\"b\""}));
  // The fits: an exact power law gives its exponent.
  CHECK(*log_log_slope({1, 2, 4, 8}, {3, 0.75, 0.1875, 0.046875}) == Approx(-2.0));
  CHECK(!log_log_slope({1}, {1}));
  CHECK(!log_log_slope({1, 2}, {0, 0}));
}

// The real thing: one glass sphere hitting a steel wall at 1 m/s in vacuum,
// elastic, so the rebound velocity is exactly +1 m/s (energy conservation).
// Velocity Verlet is second order for smooth forces and symplectic: before
// and after the contact the energy is the kinetic one, so what is left of
// the error comes from where the contact starts and ends, where the Hertz
// force F = k d^1.5 has an unbounded second derivative. The envelope of the
// error then falls as dt^2.5; where in a step the contact ends scatters the
// single errors under it (up to 10x), and that moves a least-squares slope
// over four halvings of dt by a few tenths. Measured on the development
// machine: 2.40 over these five values (2.56 over 16 values from 0.4 to
// 0.0125, docs/accuracy.md). Band: 1.8 to 3.2, so a first-order scheme
// (slope ~1) fails and the expected 2.5 passes with its scatter.
TEST_CASE("ibdem study of a Hertz bounce: study.csv, study.png, observed order ~2.5", "[unit][study]") {
  fs::remove_all("study_test/hertz");
  const CommandResult r = run_ibdem("study " + kHertz +
                                    " --vary dem.rayleigh_fraction=0.4,0.2,0.1,0.05,0.025 --metric bounce.vy_final"
                                    " --reference 1 --threads 1 --out study_test/hertz");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(fs::exists("study_test/hertz/study.png"));
  CHECK(fs::exists("study_test/hertz/study.json"));
  CHECK(fs::exists("study_test/hertz/1_0.4/report.json"));
  CHECK(fs::exists("study_test/hertz/5_0.025/probes/bounce.csv"));
  const auto rows = test::read_csv("study_test/hertz/study.csv");
  REQUIRE(rows.size() == 5);
  for (const char* col : {"value", "metric", "error", "relative_error", "wall_seconds", "dem_steps", "gas_steps"})
    CHECK(rows[0].count(col) == 1);
  double prev_steps = 0;
  for (const auto& row : rows) {
    CHECK(row.at("status") == "completed");
    const double metric = test::num(row, "metric"), error = test::num(row, "error");
    CHECK(error == Approx(std::abs(metric - 1.0)).margin(1e-9));  // the CSV has 10 digits
    CHECK(test::num(row, "relative_error") == Approx(error).margin(1e-12));
    CHECK(error < 1e-3);
    CHECK(test::num(row, "wall_seconds") > 0);
    CHECK(test::num(row, "dem_steps") > 1.9 * prev_steps);  // dt halves each time
    CHECK(test::num(row, "gas_steps") == 0);
    prev_steps = test::num(row, "dem_steps");
  }
  CHECK(test::num(rows[4], "error") < test::num(rows[0], "error") / 100);
  // The printed order, and the same from the CSV.
  const auto at = r.out.find("error ~ h^");
  REQUIRE(at != std::string::npos);
  const double order = std::stod(r.out.substr(at + 10));
  std::vector<double> h, e;
  for (const auto& row : rows) h.push_back(test::num(row, "h")), e.push_back(test::num(row, "error"));
  CHECK(*log_log_slope(h, e) == Approx(order).epsilon(0.01));
  CHECK(order > 1.8);
  CHECK(order < 3.2);
  CHECK(r.out.find("against wall time: error ~ wall_seconds^-") != std::string::npos);
}

TEST_CASE("ibdem study against the most refined run", "[unit][study]") {
  fs::remove_all("study_test/finest");
  const CommandResult r = run_ibdem("study " + kHertz +
                                    " --vary dem.rayleigh_fraction=0.1,0.4,0.05 --metric bounce.vy_final"
                                    " --threads 1 --out study_test/finest");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const auto rows = test::read_csv("study_test/finest/study.csv");
  REQUIRE(rows.size() == 3);
  CHECK(rows[2].at("reference") == "1");
  CHECK(test::num(rows[2], "error") == 0);
  const double ref = test::num(rows[2], "metric");
  CHECK(test::num(rows[0], "error") == Approx(std::abs(test::num(rows[0], "metric") - ref)).margin(1e-9));
  CHECK(r.out.find("smallest rayleigh_fraction") != std::string::npos);
}

TEST_CASE("ibdem study: bad input exits 2, failed runs are reported", "[unit][study]") {
  struct Case {
    std::string args;
    std::vector<std::string> fragments;
  };
  const std::string base = "study " + kHertz + " --threads 1 --out study_test/bad ";
  const Case cases[] = {
      {"--vary dem.rayleigh_fraksion=0.2,0.1 --metric bounce.vy_final", {"--set dem.rayleigh_fraksion=0.2", "not a known key"}},
      {"--vary dem.rayleigh_fraction=0.2,5 --metric bounce.vy_final", {"value 2 (5)", "out of range"}},
      {"--vary dem.rayleigh_fraction=0.2 --metric bounce.vy_final", {"at least two values"}},
      {"--vary dem.rayleigh_fraction=0.2,0.1 --metric drop.dp_final", {"no probe named 'drop'", "bounce (trace)"}},
      {"--vary dem.rayleigh_fraction=0.2,0.1 --metric bounce.vy_last", {"no summary value 'vy_last'", "vy_final", "vy_mean"}},
      {"--vary dem.rayleigh_fraction=0.2,0.1 --metric bounce", {"expected PROBE.VALUE"}},
      {"--vary scene.seed=1,2 --metric bounce.vy_final", {"cannot tell", "--reference", "--finest"}},
      {"--vary dem.rayleigh_fraction=0.2,0.1", {"--metric PROBE.VALUE is required"}},
      {"--vary dem.rayleigh_fraction=0.2,0.1 --metric bounce.vy_final --finest middle", {"--finest middle"}},
  };
  for (const auto& c : cases) {
    const CommandResult r = run_ibdem(base + c.args);
    INFO(c.args << "\n" << r.out);
    CHECK(r.code == 2);
    for (const auto& f : c.fragments) CHECK(r.out.find(f) != std::string::npos);
  }
  // A time step above the Rayleigh limit is refused by its run: reported,
  // left out of the fit; all runs failing is exit 1.
  fs::remove_all("study_test/failed");
  const CommandResult some = run_ibdem("study " + kHertz +
                                       " --vary dem.time_step=1e-3,2e-7,1e-7 --metric bounce.vy_final --reference 1"
                                       " --threads 1 --out study_test/failed");
  INFO(some.out);
  CHECK(some.code == 0);
  const auto rows = test::read_csv("study_test/failed/study.csv");
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].at("status") == "refused");
  CHECK(rows[0].at("error").empty());
  CHECK(rows[1].at("status") == "completed");
  CHECK(some.out.find("least squares over 2 runs") != std::string::npos);
  const CommandResult all = run_ibdem("study " + kHertz +
                                      " --vary dem.time_step=1e-3,2e-3 --metric bounce.vy_final --reference 1"
                                      " --threads 1 --out study_test/all_failed");
  INFO(all.out);
  CHECK(all.code == 1);
  CHECK(all.out.find("every run failed") != std::string::npos);
}
