// Fluidization of the paper's bed [validation: ctest -L validation].
//
// 1. Minimum fluidization (tests/validation/umf_ramp_2d.toml): the inflow
//    rises slowly from 0 to 25 mm/s over 0.2 s. While the bed is packed,
//    dP grows linearly with U; fluidized, it levels off at the bed's weight
//    per area W/A (buoyancy removed). U_mf is where the packed line reaches
//    W/A. Compared with Wen & Yu (1966), U_mf = 8.24 mm/s for these
//    particles (docs/reference-data.md); printed, and checked within 50 %
//    (Wen & Yu is a 3-D correlation with its own eps_mf; this bed is a
//    2-D slab with eps_e near 0.5, where Di Felice drag is about 25 %
//    below Ergun's, so a larger U_mf is expected).
//    Held at 25 mm/s (3 U_mf), the time-mean dP must equal W/A within 3 %
//    (the figure).
// 2. The paper's bed (scenes/fluidized_bed_2d.toml, 50 mm/s, 10,000
//    particles) must bubble: at mid-bed height the void fraction swings
//    between the emulsion (below 0.6) and bubbles (above 0.8).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "csv_data.hpp"

using namespace ibdem;
namespace fs = std::filesystem;

namespace {

void run(const std::string& scene, const std::string& out, const std::string& extra = "") {
  const std::string cmd = std::string(IBDEM_BINARY) + " run " + scene + " --out " + out + " --quiet " + extra + " > " +
                          out + ".log 2>&1";
  fs::create_directories(fs::path(out).parent_path());
  REQUIRE(std::system(cmd.c_str()) == 0);
}

}  // namespace

TEST_CASE("minimum fluidization and the fluidized plateau", "[validation][gas]") {
  run(std::string(IBDEM_TEST_DATA) + "/validation/umf_ramp_2d.toml", "validation/umf_ramp_2d");
  const auto rows = test::read_csv("validation/umf_ramp_2d/probes/bed_dp.csv");
  // Weight per area of the 2,500 particles (2-D slab: width 3 mm x depth 100 um), buoyancy removed.
  const double m = 2500 * 2500.0 * M_PI / 6 * 1e-12, rho_f = 1.2;
  const double WA = m * 9.81 * (1 - rho_f / 2500.0) / (0.003 * 100e-6);
  const double gas_head = rho_f * 9.81 * (0.0179 - 0.0001);  // hydrostatic gas between the planes
  const double U_end = 0.025, t_ramp = 0.2;
  // Packed branch: least-squares slope through the origin of dP(U) for dP < 0.5 W/A.
  double su2 = 0, sup = 0, plateau = 0;
  int n_plateau = 0;
  for (const auto& r : rows) {
    const double t = test::num(r, "t"), dp = test::num(r, "dp") - gas_head;
    const double U = U_end * std::min(1.0, t / t_ramp);
    if (t > 0.005 && dp < 0.5 * WA && t < t_ramp) {
      su2 += U * U;
      sup += U * dp;
    }
    if (t >= 0.22) {
      plateau += dp;
      ++n_plateau;
    }
  }
  REQUIRE(su2 > 0);
  REQUIRE(n_plateau > 10);
  const double slope = sup / su2, Umf = WA / slope;
  plateau /= n_plateau;
  std::printf("weight per area %.2f Pa; packed slope %.1f Pa/(m/s); U_mf %.2f mm/s (Wen & Yu 8.24 mm/s, ratio %.2f); "
              "plateau at 25 mm/s %.2f Pa (%.4f of W/A)\n",
              WA, slope, Umf * 1e3, Umf / 8.24e-3, plateau, plateau / WA);
  CHECK(plateau == Approx(WA).epsilon(0.03));
  CHECK(Umf == Approx(8.24e-3).epsilon(0.5));
}

TEST_CASE("the paper's bed bubbles", "[validation][gas]") {
  run(std::string(IBDEM_SOURCE_DIR) + "/scenes/fluidized_bed_2d.toml", "validation/fluidized_bed_2d",
      "--end-time 0.15");
  double lo = 1, hi = 0;
  for (const char* probe : {"void_left", "void_centre", "void_right"}) {
    for (const auto& r : test::read_csv(std::string("validation/fluidized_bed_2d/probes/") + probe + ".csv")) {
      if (test::num(r, "t") < 0.05) continue;  // start-up: the bed lifts as a whole first
      lo = std::min(lo, test::num(r, "void_fraction"));
      hi = std::max(hi, test::num(r, "void_fraction"));
    }
  }
  std::printf("mid-bed void fraction between %.3f and %.3f after t = 0.05 s\n", lo, hi);
  CHECK(lo < 0.6);
  CHECK(hi > 0.8);
}
