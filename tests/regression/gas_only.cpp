// Gas-only scenes (no [[particles]]): the shipped cylinder in cross-flow
// (scenes/cylinder_crossflow_2d.toml) runs through the real binary, builds
// no DEM, takes its step from the gas alone, writes its probes and frames,
// renders, and gives the drag coefficient at Re 20 and 100 and the
// Strouhal number of the vortex street at Re 100 against the literature
// (tests/verification/data/cylinder_re20_re100.csv).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "csv_data.hpp"
#include "ibdem_command.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kD = 2e-3, kU = 0.3, kDepth = 1e-3;
const double kRho = 101325.0 * 0.0288 / (8.314472 * 293.0);  // Eq. 12 at the scene's defaults
const std::string kScene = std::string(IBDEM_SOURCE_DIR) + "/scenes/cylinder_crossflow_2d.toml";

double report_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return NAN;
  return std::stod(json.substr(json.find(':', at) + 1));
}

struct Band {
  double low, high;
};
Band band(const std::string& quantity) {
  for (const auto& r : ibdem::test::read_csv(std::string(IBDEM_TEST_DATA) + "/verification/data/cylinder_re20_re100.csv"))
    if (r.at("quantity") == quantity) return {ibdem::test::num(r, "low"), ibdem::test::num(r, "high")};
  throw std::runtime_error("no reference for " + quantity);
}

struct Forces {
  std::vector<double> t, cd, cl;
};
Forces forces(const std::string& dir) {
  Forces f;
  const double q = 0.5 * kRho * kU * kU * kD * kDepth;
  for (const auto& r : ibdem::test::read_csv(dir + "/probes/cylinder.csv")) {
    f.t.push_back(ibdem::test::num(r, "t"));
    f.cd.push_back(ibdem::test::num(r, "force_gas_x") / q);
    f.cl.push_back(ibdem::test::num(r, "force_gas_y") / q);
  }
  return f;
}

}  // namespace

TEST_CASE("a cylinder in cross-flow with no particles: C_D at Re 20 and 100, St at Re 100", "[gas][ibm][scene]") {
  // What the run must show, and its tolerances: it completes, builds no
  // DEM and reports C_D and St. The accuracy of C_D at this resolution is
  // not the point (validation_cylinder_re40 judges it at D/h = 10): the
  // diffuse surface at D/h = 8 and the 5 % blockage of the slip walls both
  // raise it above the unbounded literature (measured +26 % at Re 100,
  // docs/gas.md), so C_D is checked to lie above the band's low end and
  // below 1.35 x its high end (a broken force sum or a wrong q would land
  // far outside), and to fall from Re 20 to Re 100 as the drag curve does.
  // St is insensitive to both (Williamson 1996): within 6 % of the band.
  static double cd20 = 0;
  SECTION("Re 20: steady, symmetric wake") {
    const std::string out = ibdem::test::fresh_dir("gas_only", "re20");
    const CommandResult r = run_ibdem("run " + kScene + " --out " + out +
                                      " --set gas.viscosity=3.595e-5 --end-time 0.2 --quiet --threads 2");
    INFO(r.out);
    REQUIRE(r.code == 0);
    const std::string rep = ibdem::test::slurp(fs::path(out) / "report.json");
    CHECK(report_number(rep, "particles") == 0);  // no DEM built
    CHECK(report_number(rep, "neighbor_builds") == 0);
    CHECK(report_number(rep, "dem_time_step") == Approx(1.25e-4));  // the step is the gas step
    CHECK(report_number(rep, "unconverged_steps") == 0);
    const Forces f = forces(out);
    REQUIRE(f.t.size() > 100);
    const double cd = f.cd.back();
    // steady: the last 10 D/U change C_D by under 0.5 %
    const std::size_t back = static_cast<std::size_t>(std::lround(10 * kD / kU / (f.t[1] - f.t[0])));
    REQUIRE(f.t.size() > back);
    const double change = std::abs(cd - f.cd[f.cd.size() - 1 - back]) / cd;
    std::printf("Re 20: C_D %.4f (change over the last 10 D/U %.2e), C_L %.2e\n", cd, change, f.cl.back());
    const Band b = band("cd_re20");
    CHECK(change < 5e-3);
    CHECK(cd > b.low);
    CHECK(cd < 1.35 * b.high);
    CHECK(std::abs(f.cl.back()) < 0.05 * cd);
    cd20 = cd;  // the 0.05 D offset leaves the steady wake nearly symmetric
  }
  SECTION("Re 100: the vortex street") {
    const std::string out = ibdem::test::fresh_dir("gas_only", "re100");
    const CommandResult r = run_ibdem("run " + kScene + " --out " + out + " --end-time 0.6 --quiet --threads 2");
    INFO(r.out);
    REQUIRE(r.code == 0);
    const Forces f = forces(out);
    // Shedding periods from the upward zero crossings of C_L over the last
    // half of the run (the street is established by then: t U / D > 45;
    // the lift amplitude is steady from t = 0.4 s in the 1 s run).
    const double t_half = 0.5 * f.t.back();
    std::vector<double> ups;
    double cd_sum = 0, cl_max = 0;
    int n = 0;
    for (std::size_t k = 1; k < f.t.size(); ++k) {
      if (f.t[k] < t_half) continue;
      if (f.cl[k - 1] < 0 && f.cl[k] >= 0)
        ups.push_back(f.t[k - 1] + (f.t[k] - f.t[k - 1]) * (-f.cl[k - 1]) / (f.cl[k] - f.cl[k - 1]));
      cl_max = std::max(cl_max, std::abs(f.cl[k]));
    }
    REQUIRE(ups.size() >= 4);
    // mean C_D over whole periods
    for (std::size_t k = 0; k < f.t.size(); ++k)
      if (f.t[k] >= ups.front() && f.t[k] < ups.back()) {
        cd_sum += f.cd[k];
        ++n;
      }
    const double period = (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
    const double st = kD / (kU * period), cd = cd_sum / n;
    std::printf("Re 100: mean C_D %.4f, C_L amplitude %.3f, St %.4f over %zu periods\n", cd, cl_max, st, ups.size() - 1);
    const Band bc = band("cd_re100"), bs = band("st_re100");
    CHECK(cl_max > 0.1);  // it sheds (C_L amplitude ~0.3 in the literature)
    CHECK(cd > bc.low);
    CHECK(cd < 1.35 * bc.high);
    if (cd20 > 0) CHECK(cd < cd20);
    CHECK(st > 0.94 * bs.low);
    CHECK(st < 1.06 * bs.high);
    // Frames of the gas only, and a render of the last one.
    CHECK(fs::exists(fs::path(out) / "series.pvd"));
    const CommandResult rr = run_ibdem("render " + out + " --field speed --width 320 --height 240");
    INFO(rr.out);
    CHECK(rr.code == 0);
    bool png = false;
    for (const auto& e : fs::directory_iterator(fs::path(out) / "renders")) png = png || e.path().extension() == ".png";
    CHECK(png);
  }
}
