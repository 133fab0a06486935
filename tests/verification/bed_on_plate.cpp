// A packed bed resting on an immersed plate against the same bed on a
// domain wall (issue 21, item 3). The support is impermeable, so the gas is
// driven along it: a 2-D bed of 100 um glass spheres fills a channel 4 mm
// long (periodic for particles and gas) between its support and a ceiling
// at the bed's top, and [gas.drive] holds a superficial 5 mm/s along it;
// the bed's pressure gradient (report.json gas.drive_pressure_gradient,
// the Di Felice drag of every particle) is what the support's treatment
// changes. The bed is settled once (a tall box, then cut at its top); the
// same positions then rest on
//  - the wall: the domain's lower face at y = 0;
//  - the plate: an immersed box filling -1 mm < y < 0 (5 cells), the
//    domain's lower face 1 mm below it;
// same cell size (0.2 mm = 2 d), same rows of cells over the bed. The
// plate's gas side is its diffuse surface (Eqs. 25-27); the drive holds the
// flux over the gas side (faces weighted by 1 - alpha).
// Checks: with coupling_at_bodies = "fluid" the two gradients agree within
// 2 % (the issue's figure); "cell" (0.4's weights, the particles' volume
// spread into the plate) is reported beside it.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ibdem/io/checkpoint_file.hpp"
#include "ibdem/util/vec.hpp"
#include "ibdem_command.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;

namespace {

const char* kCommon = R"([materials.glass]
density = 2500.0
youngs_modulus = 8.7e9
poisson_ratio = 0.3

[[contacts]]
pair = ["glass", "glass"]
friction = 0.3
damping = 0.05

[dem]
time_step = "auto"
rayleigh_fraction = 0.2
)";

struct Bed {
  std::vector<double> x, y, d;
  double top = 0;
};

Bed read_bed(const fs::path& checkpoint) {
  const ibdem::CheckpointReader f(checkpoint.string());
  std::vector<ibdem::Vec<2>> x;
  std::vector<double> r;
  f.array("dem/particles/x", x);
  f.array("dem/particles/radius", r);
  Bed b;
  for (std::size_t i = 0; i < r.size(); ++i) {
    b.x.push_back(x[i][0]);
    b.y.push_back(x[i][1]);
    b.d.push_back(2 * r[i]);
    b.top = std::max(b.top, x[i][1] + r[i]);
  }
  return b;
}

}  // namespace

TEST_CASE("a packed bed on an immersed plate has the pressure gradient of the bed on a domain wall", "[gas][ibm][coupling]") {
  const fs::path dir = ibdem::test::fresh_dir("bed_on_plate", "runs");
  fs::create_directories(dir);
  // 1. Settle 700 spheres in a tall box.
  std::ofstream(dir / "settle.toml") << R"([scene]
name = "settle"
dimensions = 2
end_time = 1e-6
seed = 3

[domain]
lower = [0.0, 0.0]
upper = [0.004, 0.005]
periodic = ["x"]
gravity = [0.0, -9.81]
depth = 100e-6
wall_material = "glass"

)" << kCommon << R"(
[[particles]]
material = "glass"
count = 700
diameter = 100e-6
insert = { lower = [0.0, 0.0], upper = [0.004, 0.005] }
settle = true
)";
  auto r = run_ibdem("run " + (dir / "settle.toml").string() + " --out " + (dir / "settled").string() + " --quiet");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const Bed bed = read_bed(dir / "settled" / "checkpoint.h5");
  {
    std::ofstream csv(dir / "bed.csv");
    csv.precision(17);
    csv << "x,y,vx,vy,diameter\n";
    for (std::size_t i = 0; i < bed.x.size(); ++i) csv << bed.x[i] << "," << bed.y[i] << ",0,0," << bed.d[i] << "\n";
  }
  // 2. The channel: ceiling at the bed's top, rounded up to whole cells.
  const double h = 2e-4;
  const int rows = static_cast<int>(std::ceil(bed.top / h - 1e-9));
  const double H = rows * h, plate = 5 * h;
  auto scene = [&](const std::string& name, bool on_plate, const std::string& coupling) {
    std::ostringstream s;
    s.precision(17);
    s << "[scene]\nname = \"" << name << "\"\ndimensions = 2\nend_time = 1e-3\nseed = 3\n\n[domain]\n"
      << "lower = [0.0, " << (on_plate ? -plate : 0.0) << "]\nupper = [0.004, " << H << "]\n"
      << "periodic = [\"x\"]\ngravity = [0.0, -9.81]\ndepth = 100e-6\nwall_material = \"glass\"\n\n"
      << kCommon << "\n[[particles]]\nmaterial = \"glass\"\nfile = \"" << (dir / "bed.csv").string()
      << "\"\n\n[gas]\ncells = [20, " << (on_plate ? rows + 5 : rows) << "]\ntime_step = 2e-5\n"
      << "coupling_at_bodies = \"" << coupling << "\"\n\n[gas.drive]\naxis = \"x\"\nsuperficial_velocity = 0.005\n";
    if (on_plate)
      s << "\n[[bodies]]\nname = \"plate\"\nmaterial = \"glass\"\nshape = { type = \"box\", half_extents = [0.004, "
        << plate / 2 << ", 1e-3] }\nposition = [0.002, " << -plate / 2 << "]\nmotion = \"fixed\"\n";
    const fs::path p = dir / (name + ".toml");
    std::ofstream(p) << s.str();
    auto res = run_ibdem("run " + p.string() + " --out " + (dir / name).string() + " --quiet");
    INFO(res.out);
    REQUIRE(res.code == 0);
    return ibdem::test::report_number(ibdem::test::slurp(dir / name / "report.json"), "drive_pressure_gradient");
  };
  const double wall = scene("wall", false, "fluid");
  const double on_plate = scene("plate", true, "fluid");
  const double on_plate_cell = scene("plate_cell", true, "cell");
  std::printf("%zu spheres, bed top %.4g mm, channel %d cells high: dp/dx on the wall %.6g Pa/m, on the plate %.6g "
              "(ratio %.4f), on the plate with whole-cell weights %.6g (ratio %.4f)\n",
              bed.x.size(), bed.top * 1e3, rows, wall, on_plate, on_plate / wall, on_plate_cell, on_plate_cell / wall);
  CHECK(wall < 0);
  CHECK(on_plate / wall == Approx(1.0).margin(0.02));
}
