// Fluidization of the paper's bed [validation: ctest -L validation].
//
// 1. Minimum fluidization (tests/validation/umf_ramp_2d.toml): the inflow
//    rises slowly from 0 to 25 mm/s over 0.2 s. While the bed is packed,
//    dP grows linearly with U; fluidized, it levels off at the bed's weight
//    per area W/A (buoyancy removed). U_mf is where the packed line reaches
//    W/A.
//    - Held at 25 mm/s, the time-mean dP must equal W/A within 3 % (the
//      issue's figure).
//    - U_mf must agree within 10 % with the U_mf the implemented drag law
//      predicts for the bed's own packed void fraction (measured on the
//      first gas frame: the mean eps_e of the cells inside the bed), i.e.
//      the U at which Di Felice drag (Eqs. 3, 5) carries the bed's weight.
//      10 %: the void fraction is not uniform (denser at the bottom, looser
//      at the surface) and the packed branch is fitted by least squares.
//    - It is compared with Wen & Yu (1966), 8.24 mm/s for these particles
//      (docs/reference-data.md), and the ratio printed: Wen & Yu is a 3-D
//      correlation (eps_mf near 0.38-0.40), while this 2-D slab bed packs
//      at eps_e near 0.44, where U_mf by Di Felice is about twice as high.
//    The same ramp under [gas] void_fraction_2d = "hoomans" (issue 21):
//    the same two checks at that model's packed eps_e.
// 2. The paper's bed (scenes/fluidized_bed_2d.toml, 50 mm/s, 10,000
//    particles) must bubble: at mid-bed height the void fraction swings
//    between the emulsion (below 0.6) and bubbles (above 0.8).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkXMLImageDataReader.h>

#include "csv_data.hpp"
#include "ibdem/coupling/drag/di_felice.hpp"

using namespace ibdem;
namespace fs = std::filesystem;

namespace {

void run(const std::string& scene, const std::string& out, const std::string& extra = "") {
  const std::string cmd = std::string(IBDEM_BINARY) + " run " + scene + " --out " + out + " --quiet " + extra + " > " +
                          out + ".log 2>&1";
  fs::create_directories(fs::path(out).parent_path());
  fs::remove_all(out);
  REQUIRE(std::system(cmd.c_str()) == 0);
}

// Mean void fraction of the cells whose centres lie between y0 and y1.
double mean_void_fraction(const std::string& vti, double y0, double y1) {
  vtkNew<vtkXMLImageDataReader> r;
  r->SetFileName(vti.c_str());
  r->Update();
  vtkImageData* img = r->GetOutput();
  vtkDataArray* eps = img->GetCellData()->GetArray("void_fraction");
  REQUIRE(eps);
  double sum = 0;
  int n = 0;
  for (vtkIdType c = 0; c < img->GetNumberOfCells(); ++c) {
    double b[6];
    img->GetCellBounds(c, b);
    const double y = 0.5 * (b[2] + b[3]);
    if (y > y0 && y < y1) {
      sum += eps->GetTuple1(c);
      ++n;
    }
  }
  REQUIRE(n > 0);
  return sum / n;
}

// U at which the Di Felice drag (Eqs. 3, 5) on a bed of void fraction eps
// carries its buoyant weight: n beta(U/eps) (U/eps) / eps = (1 - eps) (rho_p - rho_f) g.
double di_felice_umf(double eps, double d, double rho_p, double rho_f, double mu) {
  const double n = 6 * (1 - eps) / (M_PI * d * d * d);
  const double weight = (1 - eps) * (rho_p - rho_f) * 9.81;
  double lo = 0, hi = 1;
  for (int k = 0; k < 200; ++k) {
    const double U = 0.5 * (lo + hi), slip = U / eps;
    (n * drag::DiFelice::beta(rho_f, mu, d, eps, slip) * slip / eps < weight ? lo : hi) = U;
  }
  return 0.5 * (lo + hi);
}


// The ramp of part 1 under one 2-D void fraction model ([gas]
// void_fraction_2d, docs/gas.md), run into validation/<out>.
// With `plateau_is_weight`, the fluidized plateau must carry the weight
// (the slab model: eps_e + the spheres' volume fraction = 1 in every cell).
void umf_ramp(const std::string& model, const std::string& out, bool plateau_is_weight) {
  run(std::string(IBDEM_TEST_DATA) + "/validation/umf_ramp_2d.toml", out, "--set gas.void_fraction_2d=" + model);
  const auto rows = test::read_csv(out + "/probes/bed_dp.csv");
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
  // The packed bed: cells between 1 mm and 6 mm (the bed is about 8 mm high).
  const double eps = mean_void_fraction(out + "/frames/gas_000000.vti", 1e-3, 6e-3);
  const double Umf_df = di_felice_umf(eps, 100e-6, 2500, rho_f, 1.8e-5);
  std::printf("void_fraction_2d = %s: weight per area %.2f Pa; packed slope %.1f Pa/(m/s); U_mf %.2f mm/s; packed eps_e %.4f -> Di Felice "
              "U_mf %.2f mm/s (ratio %.3f); Wen & Yu 8.24 mm/s (ratio %.2f); plateau at 25 mm/s %.2f Pa (%.4f of "
              "W/A)\n",
              model.c_str(), WA, slope, Umf * 1e3, eps, Umf_df * 1e3, Umf / Umf_df, Umf / 8.24e-3, plateau, plateau / WA);
  if (plateau_is_weight) CHECK(plateau == Approx(WA).epsilon(0.03));
  CHECK(Umf == Approx(Umf_df).epsilon(0.10));
}

}  // namespace

TEST_CASE("minimum fluidization and the fluidized plateau", "[validation][gas]") {
  umf_ramp("slab", "validation/umf_ramp_2d", true);
}

// The same bed with the void fraction from the discs' area fraction turned
// 3-D (Hoomans et al. 1996): the packed bed's eps_e is lower than the
// slab's 0.44 (measured 0.340), so U_mf falls (measured 4.76 mm/s, 0.58 of
// Wen & Yu's 8.24; Di Felice at 0.340: 4.76, ratio 1.001): U_mf against
// Di Felice at this eps_e, 10 %. The plateau is printed, not checked: the
// gas's eps_e (Eq. 19's eps_e grad p) no longer complements the volume of
// the spheres whose pressure force Eq. 3 takes (V_p grad p), so a column
// at rest carries W / <eps_e + phi_spheres>, not W (measured 1.052 W/A at
// 25 mm/s; docs/gas.md).
TEST_CASE("minimum fluidization under the Hoomans 2-D void fraction", "[validation][gas]") {
  umf_ramp("hoomans", "validation/umf_ramp_2d_hoomans", false);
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
