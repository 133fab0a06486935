// A pseudo-2-D bubbling bed between front and back plates 10 diameters
// apart (tests/validation/plates_bed.toml) [validation: ctest -L validation]:
// 2000 glass beads of 1 mm, periodic along x, gas at twice the bed's own
// U_mf, 2 s, time means over 0.3-2 s. Run once with frictionless plates
// and once with friction 0.3 on them.
//
// What carries the beads' weight W, time-averaged: the gas, the distributor
// (floor), the lid and the plates. The wall probes give the contact loads
// exactly (the impulse over the window), and a trace of every bead gives
// the bed's momentum change P over it, so the gas's share is
// W - loads + dP_z / (window A), exact to round-off.
// - Frictionless plates carry no load along the plates at all (exact zero).
// - The time-mean pressure drop from the distributor to the top (the
//   pressure_drop probe) equals the weight per area within 2 % (the
//   issue's figure) with frictionless plates.
// - It equals the gas's share, from the contact loads and the momentum,
//   within 6 %. The two are not the same thing here: the slugs fall back
//   onto the distributor, which carries about 5 % of the weight on time
//   average (measured 8.2 Pa of 160), and the probe's value at the
//   distributor, extrapolated linearly from the two lowest cell layers,
//   reads about 3-5 % above what the gas carries (+5 % on the packed branch
//   of the U_mf ramp: the packing is looser against the distributor).
//   Both are printed; docs/verification.md gives the figures.
// - Frictional plates: their load is reported, with the gas share's
//   difference against the frictionless run and its scatter (block means).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "csv_data.hpp"

namespace fs = std::filesystem;
using ibdem::test::num;
using ibdem::test::Row;

namespace {

constexpr double kD = 1e-3, kRhoP = 2500, kN = 2000, kArea = 0.016 * 0.010, kT0 = 0.3, kT1 = 2.0;
const double kRhoG = 101325.0 * 0.0288 / (8.314472 * 293.0);  // Eq. 12 at the scene's defaults
const double kWeight = kN * kRhoP * M_PI / 6 * kD * kD * kD * 9.81 * (1 - kRhoG / kRhoP) / kArea;  // Pa, buoyancy removed
const double kHead = kRhoG * 9.81 * 0.040;  // the gas column between the probe's planes

std::string run(const std::string& plates) {
  const std::string out = (fs::temp_directory_path() / ("ibdem_plates_bed_" + plates)).string();
  fs::remove_all(out);
  const std::string cmd = std::string(IBDEM_BINARY) + " run " + IBDEM_TEST_DATA + "/validation/plates_bed.toml --out " +
                          out + " --quiet --threads 2 --set 'domain.walls.y_lower.material=\"" + plates +
                          "\"' --set 'domain.walls.y_upper.material=\"" + plates + "\"' > " + out + ".log 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  return out;
}

// Mean vertical force per area the beads get from one wall over [kT0, kT1].
double load(const std::string& dir, const std::string& probe) {
  const auto rows = ibdem::test::read_csv(dir + "/probes/" + probe + ".csv");
  const Row* a = nullptr;
  for (const auto& r : rows)
    if (!a && num(r, "t") >= kT0 - 1e-9) a = &r;
  REQUIRE(a);
  const Row& b = rows.back();
  return -(num(b, "impulse_z") - num(*a, "impulse_z")) / (num(b, "t") - num(*a, "t")) / kArea;
}

struct Bed {
  double dp, dp_sem;        // probe, head removed; standard error from 6 block means
  double floor, lid, plates;
  double inertia;           // the beads' vertical momentum change over the window / (window A)
  double gas() const { return kWeight - floor - lid - plates + inertia; }
};

// Vertical momentum of all beads at the trace sample nearest t.
double momentum_z(const std::vector<Row>& trace, double t) {
  double best = INFINITY;
  for (const auto& r : trace) best = std::min(best, std::abs(num(r, "t") - t));
  double p = 0;
  int n = 0;
  for (const auto& r : trace)
    if (std::abs(num(r, "t") - t) == best) {
      p += kRhoP * M_PI / 6 * kD * kD * kD * num(r, "vz");
      ++n;
    }
  REQUIRE(n == kN);
  return p;
}

Bed measure(const std::string& dir) {
  Bed b{};
  const auto rows = ibdem::test::read_csv(dir + "/probes/bed_dp.csv");
  std::vector<double> blocks(6, 0.0), n(6, 0.0);
  for (const auto& r : rows) {
    const double t = num(r, "t");
    if (t < kT0 || t > kT1) continue;
    const int k = std::min(5, static_cast<int>((t - kT0) / (kT1 - kT0) * 6));
    blocks[k] += num(r, "dp") - kHead;
    n[k] += 1;
  }
  double mean = 0, var = 0;
  for (int k = 0; k < 6; ++k) mean += (blocks[k] /= n[k]) / 6;
  for (int k = 0; k < 6; ++k) var += (blocks[k] - mean) * (blocks[k] - mean) / 5;
  b.dp = mean;
  b.dp_sem = std::sqrt(var / 6);
  b.floor = load(dir, "floor");
  b.lid = load(dir, "lid");
  b.plates = load(dir, "plate_front") + load(dir, "plate_back");
  const auto trace = ibdem::test::read_csv(dir + "/probes/beads.csv");
  b.inertia = (momentum_z(trace, kT1) - momentum_z(trace, kT0)) / (kT1 - kT0) / kArea;
  std::printf("%s: W/A %.2f Pa; floor %.2f, lid %.2f, plates %.3f, bed momentum %.3f Pa; gas share %.2f Pa (%.4f W); "
              "probe dp %.2f +- %.2f Pa (%.4f W)\n",
              dir.c_str(), kWeight, b.floor, b.lid, b.plates, b.inertia, b.gas(), b.gas() / kWeight, b.dp, b.dp_sem,
              b.dp / kWeight);
  return b;
}

}  // namespace

TEST_CASE("a bed between frictionless plates at 2 U_mf: the gas carries its weight; frictional plates take a share",
          "[validation][walls][gas]") {
  const std::string smooth_dir = run("smooth");
  const Bed smooth = measure(smooth_dir);
  // Frictionless: no tangential force, so not a newton of vertical load.
  for (const char* p : {"plate_front", "plate_back"})
    for (const auto& r : ibdem::test::read_csv(smooth_dir + "/probes/" + p + ".csv")) {
      CHECK(num(r, "impulse_z") == 0.0);
      CHECK(num(r, "impulse_x") == 0.0);
    }
  CHECK(smooth.dp == Approx(kWeight).epsilon(0.02));
  CHECK(smooth.dp == Approx(smooth.gas()).epsilon(0.06));

  const Bed rough = measure(run("rough"));
  CHECK(rough.plates != 0.0);
  std::printf("frictional plates: their load %.3f Pa (%.2f %% of W); gas share %.2f against %.2f Pa frictionless (%+.2f %%); "
              "probe dp %+.2f +- %.2f Pa\n",
              rough.plates, 100 * rough.plates / kWeight, rough.gas(), smooth.gas(),
              100 * (rough.gas() - smooth.gas()) / kWeight, rough.dp - smooth.dp,
              std::hypot(rough.dp_sem, smooth.dp_sem));
  CHECK(rough.dp == Approx(rough.gas()).epsilon(0.06));
}
