// Bad scene input: each class of mistake gives exit code 2 and a message
// naming the file, the line, the key and what would be right. Runs the
// real binary, as a user would.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ibdem_command.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBase = R"([scene]
name = "t"
dimensions = 2
end_time = 1e-5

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
count = 20
diameter = 100e-6
)";

std::string write_scene(const std::string& name, const std::string& text) {
  fs::create_directories("scene_errors");
  const std::string path = "scene_errors/" + name + ".toml";
  std::ofstream(path) << text;
  return path;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

// Checks exit code 2 and that the message holds every fragment.
void expect_error(const std::string& name, const std::string& text, std::initializer_list<std::string> fragments,
                  const std::string& command = "check") {
  const std::string path = write_scene(name, text);
  // A run gets a folder of its own (a folder holding an earlier run is refused).
  std::string out;
  if (command == "run") {
    out = " --out scene_errors/run_" + name;
    fs::remove_all("scene_errors/run_" + name);
  }
  const CommandResult r = run_ibdem(command + " " + path + out);
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK(r.out.find(path) != std::string::npos);
  for (const auto& f : fragments) CHECK(r.out.find(f) != std::string::npos);
}

}  // namespace

TEST_CASE("a valid scene checks and runs", "[unit][scene]") {
  const std::string path = write_scene("valid", kBase);
  const CommandResult c = run_ibdem("check " + path);
  INFO(c.out);
  CHECK(c.code == 0);
  fs::remove_all("scene_errors/valid_run");
  const CommandResult r = run_ibdem("run " + path + " --out scene_errors/valid_run --quiet --threads 1");
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK(fs::exists("scene_errors/valid_run/report.json"));
  CHECK(fs::exists("scene_errors/valid_run/scene.resolved.toml"));
}

TEST_CASE("unknown key: named with its line and the known keys", "[unit][scene]") {
  expect_error("unknown_key", replace(kBase, "density = 2500.0", "density = 2500.0\ndensty = 1.0"),
               {":14:", "densty", "not a known key", "youngs_modulus"});
  expect_error("unknown_table", kBase + "\n[solver]\nx = 1\n", {"unknown table or key 'solver'"});
}

TEST_CASE("wrong type", "[unit][scene]") {
  expect_error("wrong_type", replace(kBase, "count = 20", "count = \"twenty\""),
               {":24:", "count", "wrong type", "integer"});
  expect_error("wrong_type_bool", replace(kBase, "diameter = 100e-6", "diameter = 100e-6\nsettle = 1"),
               {"settle", "true or false"});
}

TEST_CASE("value out of range", "[unit][scene]") {
  expect_error("range_density", replace(kBase, "density = 2500.0", "density = -2500.0"),
               {":13:", "density", "out of range", "> 0 kg/m^3"});
  expect_error("range_poisson", replace(kBase, "poisson_ratio = 0.3", "poisson_ratio = 0.7"),
               {"poisson_ratio", "out of range"});
  expect_error("range_dimensions", replace(kBase, "dimensions = 2", "dimensions = 4"), {"dimensions", "in [2, 3]"});
  expect_error("range_upper", replace(kBase, "upper = [0.002, 0.002]", "upper = [0.002, -0.002]"),
               {"upper y must be above lower y"});
  expect_error("axes_count", replace(kBase, "gravity = [0.0, -9.81]", "gravity = [0.0, -9.81, 0.0]"),
               {"gravity", "exactly 2 numbers"});
}

TEST_CASE("missing file", "[unit][scene]") {
  expect_error("missing_file", replace(kBase, "count = 20\ndiameter = 100e-6", "file = \"no_such.csv\""),
               {"file", "file not found", "no_such.csv"});
  const CommandResult r = run_ibdem("check scene_errors/does_not_exist.toml");
  CHECK(r.code == 2);
  CHECK(r.out.find("does_not_exist.toml") != std::string::npos);
}

TEST_CASE("contacts missing for a material pair", "[unit][scene]") {
  const std::string two = replace(kBase, "wall_material = \"glass\"", "wall_material = \"steel\"") +
                          "\n[materials.steel]\ndensity = 7900.0\nyoungs_modulus = 210e9\npoisson_ratio = 0.29\n";
  expect_error("missing_pair", two, {"no [[contacts]] entry", "\"glass\", \"steel\"", "friction = ..."});
}

TEST_CASE("particles inserted outside the domain", "[unit][scene]") {
  expect_error("insert_outside",
               kBase + "insert = { lower = [0.0, 0.0], upper = [0.003, 0.001] }\n",
               {"insert", "leaves the domain along x"});
  // A particle file with a particle outside.
  fs::create_directories("scene_errors");
  std::ofstream("scene_errors/outside.csv") << "x,y,vx,vy,diameter\n0.001,0.001,0,0,1e-4\n0.005,0.001,0,0,1e-4\n";
  expect_error("file_outside", replace(kBase, "count = 20\ndiameter = 100e-6", "file = \"outside.csv\""),
               {"particle 2", "outside the domain"}, "run");
}

// The particle file's reader (app/insertion.cpp): what a spreadsheet or a
// script writes is read (a header, comments, CRLF, blanks before a number,
// a plus sign, a trailing comma), and a bad row is refused naming the
// file, its line and the column, exit 2, by check as by run.
TEST_CASE("a particle file: what is read, and a bad row refused by line and column", "[unit][scene]") {
  fs::create_directories("scene_errors");
  const std::string scene = replace(kBase, "count = 20\ndiameter = 100e-6", "file = \"rows.csv\"");
  std::ofstream("scene_errors/rows.csv") << "# two glass beads\r\nx,y,vx,vy,diameter\r\n 0.0005,+0.0005,0,0,1e-4\r\n"
                                            "0.0015,0.0005,0,-0.01,.0001,\r\n";
  const std::string path = write_scene("rows", scene);
  const CommandResult ok = run_ibdem("check " + path);
  INFO(ok.out);
  CHECK(ok.code == 0);
  CHECK(ok.out.find("2 particles") != std::string::npos);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"x,y,vx,vy,diameter\n0.0005,0.0005,0,0,1e-4,7\n", "rows.csv:2: 6 columns; a 2-D scene expects 5"},
      {"x,y,vx,vy,diam\n0.0005,0.0005,0,0,1e-4\n", "rows.csv:1: header is \"x,y,vx,vy,diam\""},
      {"0.0005,0.0005,0,0,-1e-4\n", "rows.csv:1: diameter -1e-4 must be > 0 m"},
      {"0.0005,0.0005,0,nan,1e-4\n", "rows.csv:1: column 4 \"nan\" is not a finite number"},
      {"0.0005,0.0005,0,+-1,1e-4\n", "rows.csv:1: column 4 \"+-1\" is not a finite number"},
      {"0.0005,0.0005,0,0,1e-4 \n", "rows.csv:1: column 5 \"1e-4 \" is not a finite number"},
      {"# nothing\n", "rows.csv: the particle file holds no particles"},
  };
  for (const auto& [rows, message] : bad) {
    std::ofstream("scene_errors/rows.csv") << rows;
    for (const std::string command : {"check", "run"}) {
      fs::remove_all("scene_errors/run_rows");
      const CommandResult r =
          run_ibdem(command + " " + path + (command == "run" ? " --out scene_errors/run_rows --quiet" : ""));
      INFO(command << ": " << r.out);
      CHECK(r.code == 2);
      CHECK(r.out.find(message) != std::string::npos);
    }
  }
}

TEST_CASE("a time step above the Rayleigh step is refused with the limit", "[unit][scene]") {
  expect_error("dt_too_large", kBase + "\n[dem]\ntime_step = 1e-6\n",
               {"time_step = 1e-06 s is above the Rayleigh time step", "Use time_step <="});
  expect_error("dt_too_large_run", kBase + "\n[dem]\ntime_step = 1e-6\n", {"Rayleigh"}, "run");
}

TEST_CASE("gas input that cannot run is refused", "[unit][scene][gas]") {
  const std::string gas = kBase + "\n[gas]\ncells = [4, 4]\n";
  // gas time step above the viscous-diffusion limit of 0.5 mm cells (about
  // 6e-3 s): a hard limit of the explicit viscous terms (the default);
  // with the implicit ones the particles' drag relaxation refuses it.
  const std::string gas_explicit = gas + "viscous = \"explicit\"\n";
  expect_error("gas_dt_viscous", gas_explicit + "time_step = 0.1\n",
               {"[gas] time_step", "gas_viscous_diffusion", "lower it below", "viscous = \"implicit\""}, "run");
  expect_error("gas_dt_check", gas_explicit + "time_step = 0.1\n", {"gas_viscous_diffusion", "REFUSED"});
  expect_error("gas_dt_implicit", gas + "viscous = \"implicit\"\ntime_step = 0.1\n", {"[gas] time_step", "gas_drag_relaxation_glass"}, "run");
  // A gas step of 1e300 s: once taken as one DEM step (the step ratio
  // overflowed its integer), now refused.
  const std::string base3 = replace(replace(replace(replace(kBase, "dimensions = 2", "dimensions = 3"),
                                                    "lower = [0.0, 0.0]", "lower = [0.0, 0.0, 0.0]"),
                                            "upper = [0.002, 0.002]", "upper = [0.002, 0.002, 0.002]"),
                                    "gravity = [0.0, -9.81]", "gravity = [0.0, 0.0, -9.81]");
  expect_error("gas_void_2d_in_3d", base3 + "\n[gas]\ncells = [4, 4, 4]\nvoid_fraction_2d = \"hoomans\"\n",
               {"void_fraction_2d", "applies only to 2-D scenes"});
  expect_error("gas_dt_absurd", gas + "time_step = 1e300\n", {"[gas] time_step = 1e+300 s", "at most 1e9"});
  expect_error("gas_cells_count", kBase + "\n[gas]\ncells = [4, 4, 4]\n", {"[gas]", "cells", "2 cell counts"});
  expect_error("gas_cells_one", kBase + "\n[gas]\ncells = [1, 4]\n", {"cells", "at least 2 cells"}, "run");
  expect_error("gas_wall_normal",
               gas + "[gas.boundaries]\ny_upper = { type = \"wall\", wall_velocity = [0.0, 0.1] }\n",
               {"wall_velocity", "tangential"});
  expect_error("gas_periodic_face", replace(gas, "wall_material", "periodic = [\"x\"]\nwall_material") +
                                        "[gas.boundaries]\nx_lower = { type = \"outflow\" }\n",
               {"x_lower", "periodic"});
  // An axis periodic for the particles that the gas enters and leaves (issue 21): both faces, neither a wall.
  const std::string through = replace(gas, "wall_material", "periodic = [\"x\"]\nwall_material");
  expect_error("gas_periodic_wall", through + "[gas.boundaries]\nx_lower = { type = \"mass_inflow\", velocity = 0.1 }\n"
                                              "x_upper = { type = \"wall\" }\n",
               {"x_upper", "type", "periodic for the particles", "the gas must pass it too"});
  expect_error("gas_periodic_drive", through + "[gas.boundaries]\nx_lower = { type = \"mass_inflow\", velocity = 0.1 }\n"
                                               "x_upper = { type = \"outflow\" }\n[gas.drive]\naxis = \"x\"\n"
                                               "superficial_velocity = 0.1\n",
               {"[gas.drive]", "axis", "enters and leaves"});
  {
    const std::string path = write_scene("gas_periodic_through", through + "[gas.boundaries]\n"
                                         "x_lower = { type = \"mass_inflow\", velocity = 0.1 }\n"
                                         "x_upper = { type = \"pressure\", pressure = 101325.0 }\n");
    const CommandResult r = run_ibdem("check " + path);
    INFO(r.out);
    CHECK(r.code == 0);
  }
  expect_error("gas_inflow_key", gas + "[gas.boundaries]\ny_lower = { type = \"outflow\", velocity = 0.1 }\n",
               {"velocity"});
  expect_error("gas_probe_outside", gas + "[[probes]]\nname = \"p\"\ntype = \"gas_point\"\npoint = [0.5, 0.001]\n",
               {"point", "outside the domain"}, "run");
}

TEST_CASE("the contact model and its pair parameters must agree", "[unit][scene]") {
  expect_error("hooke_no_stiffness", kBase + "\n[dem]\ncontact_model = \"hooke\"\n",
               {"[[contacts]] #1", "\"glass\", \"glass\"", "normal_stiffness", "hooke"});
  expect_error("stiffness_with_hertz", replace(kBase, "damping = 0.05", "damping = 0.05\nnormal_stiffness = 1e4"),
               {"normal_stiffness applies only to", "hooke"});
  expect_error("unknown_model", kBase + "\n[dem]\ncontact_model = \"jkr\"\n",
               {"contact_model", "\"hertz_mindlin\"", "\"hooke\""});
  expect_error("rolling_negative", replace(kBase, "damping = 0.05", "damping = 0.05\nrolling_friction = -0.1"),
               {"rolling_friction", "out of range"});
  const std::string hooke = replace(kBase, "damping = 0.05", "damping = 0.05\nnormal_stiffness = 1e4") +
                            "\n[dem]\ncontact_model = \"hooke\"\n";
  const std::string path = write_scene("hooke_ok", hooke);
  const CommandResult c = run_ibdem("check " + path);
  INFO(c.out);
  CHECK(c.code == 0);
  CHECK(c.out.find("dem_hooke_glass_glass") != std::string::npos);  // the law's own contact-time limit
}

TEST_CASE("invalid TOML and missing required keys", "[unit][scene]") {
  expect_error("bad_toml", replace(kBase, "end_time = 1e-5", "end_time = = 1e-5"), {":4:", "not valid TOML"});
  expect_error("missing_key", replace(kBase, "end_time = 1e-5\n", ""), {"[scene]", "missing required key 'end_time'"});
  expect_error("too_dense", replace(kBase, "count = 20", "count = 2000"), {"could place only", "of 2000"}, "run");
}

TEST_CASE("command-line errors exit with 2", "[unit][cli]") {
  CHECK(run_ibdem("frobnicate").code == 2);
  CHECK(run_ibdem("run").code == 2);
  const std::string path = write_scene("cli", kBase);
  CHECK(run_ibdem("run " + path + " --threads zero").code == 2);
  CHECK(run_ibdem("run " + path + " --bogus").code == 2);
  const CommandResult v = run_ibdem("--version");
  CHECK(v.code == 0);
  CHECK(v.out.find("VTK 9.1") != std::string::npos);
  CHECK(run_ibdem("--help").code == 0);
  CHECK(run_ibdem("--help-scene").out.find("youngs_modulus") != std::string::npos);
}

TEST_CASE("docs/scene-reference.md is the schema as ibdem prints it", "[unit][scene][docs]") {
  std::ifstream in(IBDEM_SOURCE_DIR "/docs/scene-reference.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const CommandResult r = run_ibdem("--help-scene");
  INFO("regenerate with: build/ibdem --help-scene > docs/scene-reference.md");
  CHECK(r.out == doc.str());
}

TEST_CASE("body input that cannot run is refused", "[unit][scene][ibm]") {
  const std::string tube = kBase + R"(
[[bodies]]
name = "tube"
material = "glass"
shape = { type = "cylinder", radius = 0.3e-3 }
position = [0.001, 0.001]
)";
  expect_error("body_probe_unknown", tube + "\n[[probes]]\nname = \"b\"\ntype = \"body\"\nbody = \"tub\"\n",
               {"body", "no [[bodies]] table is named \"tub\"", "tube"});
  expect_error("body_rotating_2d_axis",
               replace(tube, "position = [0.001, 0.001]",
                       "position = [0.001, 0.001]\nmotion = { type = \"rotating\", axis = [1.0, 0.0, 0.0], angular_velocity = 5.0 }"),
               {"axis", "rotates bodies about z"});
  expect_error("body_free_container",
               replace(tube, "position = [0.001, 0.001]",
                       "position = [0.001, 0.001]\ninvert = true\nmotion = { type = \"free\", density = 7900.0 }"),
               {"motion", "cannot move freely"});
  expect_error("body_stl_open",
               replace(tube, "shape = { type = \"cylinder\", radius = 0.3e-3 }",
                       "surface = \"" IBDEM_TEST_DATA "/data/geometry/cube_open.stl\""),
               {"[[bodies]] \"tube\"", "cube_open.stl", "not closed", "border edges"});
  expect_error("body_stl_missing",
               replace(tube, "shape = { type = \"cylinder\", radius = 0.3e-3 }", "surface = \"no_such.stl\""),
               {"surface", "file not found"});
  // A body whose surface jumps more than a cell per gas step (hard limit).
  expect_error("body_too_fast",
               replace(tube + "\n[gas]\ncells = [10, 10]\ntime_step = 1e-4\n", "position = [0.001, 0.001]",
                       "position = [0.001, 0.001]\nmotion = { type = \"sinusoidal\", direction = [1.0, 0.0], "
                       "amplitude = 1e-4, frequency = 10000.0 }"),
               {"[gas] time_step", "gas_body_travel_tube", "lower it below"});
}

TEST_CASE("a body entirely outside the domain is warned about", "[unit][scene]") {
  // The shipped cylinder placed in millimetres by mistake (16 m instead of
  // 16 mm): check passes (it is not an error) but says so, naming the axis;
  // where it belongs, and oscillating into the domain from outside, not.
  const std::string scene = std::string(IBDEM_SOURCE_DIR) + "/scenes/cylinder_crossflow_2d.toml";
  const CommandResult far = run_ibdem("check " + scene + " --set 'bodies.0.position=[16.0, 20.1]'");
  INFO(far.out);
  CHECK(far.code == 0);
  CHECK(far.out.find("\"cylinder\" lies entirely outside the domain along x") != std::string::npos);
  const CommandResult in = run_ibdem("check " + scene);
  CHECK(in.code == 0);
  CHECK(in.out.find("outside the domain") == std::string::npos);
  const CommandResult swing =
      run_ibdem("check " + scene + " --set 'bodies.0.position=[0.0625, 0.02]' --set "
                "'bodies.0.motion={type=\"sinusoidal\", direction=[1.0, 0.0], amplitude=0.004, frequency=1.0}'");
  INFO(swing.out);
  CHECK(swing.code == 0);
  CHECK(swing.out.find("outside the domain") == std::string::npos);
}

TEST_CASE("wall faces that cannot run are refused", "[unit][scene][walls]") {
  const std::string steel = "\n[materials.steel]\ndensity = 7900.0\nyoungs_modulus = 210e9\npoisson_ratio = 0.29\n";
  expect_error("walls_unknown_face", kBase + "\n[domain.walls.w_lower]\nmaterial = \"glass\"\n", {"w_lower", "x_lower"});
  expect_error("walls_2d_face", kBase + "\n[domain.walls.z_lower]\nmaterial = \"glass\"\n", {"z_lower", "2-D"});
  expect_error("walls_periodic_face",
               replace(kBase, "wall_material", "periodic = [\"x\"]\nwall_material") +
                   "\n[domain.walls.x_upper]\nmaterial = \"glass\"\n",
               {"x_upper", "periodic"});
  expect_error("walls_unknown_material", kBase + "\n[domain.walls.y_lower]\nmaterial = \"brass\"\n",
               {"[domain.walls.y_lower]", "brass", "no such material"});
  expect_error("walls_missing_pair", kBase + steel + "\n[domain.walls.y_lower]\nmaterial = \"steel\"\n",
               {"no [[contacts]] entry", "\"glass\", \"steel\""});
  expect_error("walls_normal_velocity", kBase + "\n[domain.walls.y_lower]\nvelocity = [0.1, 0.2]\n",
               {"velocity", "plane", "y component"});
  expect_error("walls_velocity_length", kBase + "\n[domain.walls.y_lower]\nvelocity = [0.1, 0.0, 0.0]\n", {"velocity"});
  expect_error("walls_no_material", replace(kBase, "wall_material = \"glass\"", "") +
                                        "\n[domain.walls.x_lower]\nmaterial = \"glass\"\n",
               {"no material for x_upper", "wall_material", "[domain.walls.x_upper]"});
  expect_error("walls_gas_mismatch",
               kBase + "\n[domain.walls.y_upper]\nvelocity = [0.1, 0.0]\n[gas]\ncells = [4, 4]\n"
                       "[gas.boundaries]\ny_upper = { type = \"wall\", wall_velocity = [0.2, 0.0] }\n",
               {"wall_velocity", "differs from [domain.walls.y_upper] velocity", "give it once"});
  expect_error("walls_probe_periodic",
               replace(kBase, "wall_material", "periodic = [\"x\"]\nwall_material") +
                   "\n[[probes]]\nname = \"w\"\ntype = \"wall\"\nface = \"x_lower\"\n",
               {"face", "periodic"});

  // Every face with its own material needs no wall_material; check lists them.
  std::string own = replace(kBase, "wall_material = \"glass\"", "") + steel +
                    "\n[[contacts]]\npair = [\"glass\", \"steel\"]\nfriction = 0.0\n";
  for (const char* f : {"x_lower", "x_upper", "y_lower"})
    own += std::string("\n[domain.walls.") + f + "]\nmaterial = \"glass\"\n";
  own += "\n[domain.walls.y_upper]\nmaterial = \"steel\"\nvelocity = [0.25, 0.0]\n";
  const CommandResult r = run_ibdem("check " + write_scene("walls_own", own));
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK(r.out.find("wall       y_upper: steel, moving at [0.25, 0] m/s") != std::string::npos);
  CHECK(r.out.find("wall       x_lower: glass, at rest") != std::string::npos);
  // The stability report takes the wall's speed on top of the impact speed.
  CHECK(r.out.find("glass-wall y_upper (steel) at") != std::string::npos);
}

TEST_CASE("check refuses what run would refuse before settling", "[unit][scene]") {
  // An insertion that cannot fit: tried for real, as the run does.
  expect_error("insert_overfull", replace(kBase, "count = 20", "count = 5000"), {"could place only", "of 5000"});
  // A traced particle id beyond the count.
  expect_error("probe_id_beyond",
               kBase + "\n[[probes]]\nname = \"tr\"\ntype = \"trace\"\nids = [3, 20]\n", {"particle id 20", "0 to 19"});
  // Cells whose memory exceeds any machine of ours.
  expect_error("memory_estimate", kBase + "\n[gas]\ncells = [100000, 100000]\n", {"needs about", "GB", "this machine has"});
  // A body whose solid covers the domain.
  expect_error("body_fills_domain",
               kBase + "\n[[bodies]]\nname = \"slab\"\nmaterial = \"glass\"\nposition = [0.001, 0.001]\n"
                       "shape = { type = \"box\", half_extents = [0.01, 0.01, 0.01] }\n",
               {"\"slab\" fills the whole domain"});
  // The same refusals from run, before any settling.
  expect_error("probe_id_beyond_run",
               kBase + "\n[[probes]]\nname = \"tr\"\ntype = \"trace\"\nids = [3, 20]\n", {"particle id 20"}, "run");
}

TEST_CASE("bodies placed by scale and rotation; a surface in metres far larger than the domain is warned about",
          "[unit][scene][ibm]") {
  const std::string body = "\n[[bodies]]\nname = \"b\"\nmaterial = \"glass\"\nposition = [0.001, 0.0015]\n";
  const std::string box = "shape = { type = \"box\", half_extents = [1e-4, 5e-5, 1e-3] }\n";
  expect_error("rotation_zero_axis", kBase + body + box + "rotation = { axis = [0.0, 0.0, 0.0], angle = 30.0 }\n",
               {"rotation", "axis", "must not be zero"});
  expect_error("rotation_2d_x", kBase + body + box + "rotation = { axis = [1.0, 0.0, 0.0], angle = 30.0 }\n",
               {"axis", "turns bodies about z only"});
  expect_error("scale_negative", kBase + body + box + "scale = -2.0\n", {"scale"});
  const std::string ok = write_scene("placed", kBase + body + box + "scale = 2.0\nrotation = { angle = 90.0 }\n");
  const CommandResult r = run_ibdem("check " + ok);
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK(r.out.find("scaled by 2, turned 90 deg about (0, 0, 1)") != std::string::npos);
  // A 10 mm cube read in metres beside a 2 mm domain.
  const std::string cube = std::string(IBDEM_TEST_DATA) + "/data/geometry/cube_ascii.stl";
  const std::string big = write_scene("units_m", kBase + body + "surface = \"" + cube + "\"\n");
  const CommandResult w = run_ibdem("check " + big);
  INFO(w.out);
  CHECK(w.out.find("read in metres, spans 10 m") != std::string::npos);
  CHECK(w.out.find("units = \"mm\"") != std::string::npos);
  // A surface repaired at load is said so, with where and how much.
  const std::string holed = std::string(IBDEM_TEST_DATA) + "/data/geometry/sphere_holed.stl";
  // (r 10 mm scaled to 0.2 mm: inside the 2 mm domain)
  const std::string rep =
      write_scene("repaired", kBase + body + "surface = \"" + holed + "\"\nunits = \"mm\"\nscale = 0.02\n");
  const CommandResult h = run_ibdem("check " + rep);
  INFO(h.out);
  CHECK(h.code == 0);
  CHECK(h.out.find("warning: [[bodies]] \"b\" surface " + holed + ": repaired: 1 hole filled near") != std::string::npos);
}
