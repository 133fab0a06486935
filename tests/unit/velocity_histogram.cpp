// The velocity_histogram probe on velocities whose time averages are known:
// ten particles, particle k moving at v_x = 0.01 k + 0.003 + 0.02 t (t in
// s) and v_y = 0.04, sampled at t = 0, 0.5, 1 (averages 0.01 k + 0.013);
// a sample outside [from, to] is ignored. With bins of 0.02 m/s the
// averages 0.013 ... 0.103 fall 1, 2, 2, 2, 2, 1 into six bins from 0; the speed
// |v| component bins sqrt(v_x^2 + v_y^2) averaged the same way.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "csv_data.hpp"
#include "ibdem/probes/probe.hpp"

using namespace ibdem;
namespace fs = std::filesystem;

namespace {

std::vector<std::vector<double>> histogram(int component) {
  Scene s;
  s.file = "histogram.toml";
  s.dimensions = 2;
  s.gravity = {0, -9.81, 0};
  ProbeSpec ps;
  ps.name = component < 0 ? "speed" : "vx";
  ps.kind = ProbeKind::VelocityHistogram;
  ps.component = component;
  ps.bin_width = 0.02;
  ps.from = 0;
  ps.to = 1;
  s.probes.push_back(ps);
  Particles<2> p;
  for (int k = 0; k < 10; ++k) p.add({{1e-3 * k, 0}}, Vec<2>::zero(), 0.0, 1e-4, 2500, 0, 9 - k);  // ids reversed
  auto probes = make_particle_probes<2>(s, p.size());
  REQUIRE(probes.size() == 1);
  fs::create_directories("histogram");
  probes[0]->open("histogram");
  for (double t : {0.0, 0.5, 1.0, 1.5}) {  // 1.5 s: after `to`, not counted
    for (int i = 0; i < 10; ++i) p.v[i] = {{0.01 * (9 - p.id[i]) + 0.003 + 0.02 * t, 0.04}};
    probes[0]->sample(t, ProbeInput<2>{p});
  }
  probes[0]->finish(1.5, ProbeInput<2>{p});
  std::vector<std::vector<double>> rows;
  for (const auto& r : test::read_csv("histogram/" + ps.name + ".csv"))
    rows.push_back({test::num(r, "bin_lower"), test::num(r, "bin_upper"), test::num(r, "fraction")});
  return rows;
}

}  // namespace

TEST_CASE("velocity histogram: time-averaged components binned as known", "[unit][probes]") {
  const auto rows = histogram(0);
  const double expected[] = {0.1, 0.2, 0.2, 0.2, 0.2, 0.1};
  REQUIRE(rows.size() == 6);
  for (std::size_t b = 0; b < rows.size(); ++b) {
    CHECK(rows[b][0] == Approx(0.02 * b).margin(1e-15));
    CHECK(rows[b][1] == Approx(0.02 * (b + 1)).margin(1e-15));
    CHECK(rows[b][2] == Approx(expected[b]).margin(1e-15));
  }
}

TEST_CASE("velocity histogram: the speed component averages |v|", "[unit][probes]") {
  // Averages of sqrt(vx^2 + 0.04^2) over the three samples, binned by 0.02.
  std::vector<int> count(10, 0);
  int lo_bin = 1000, hi_bin = -1;
  for (int k = 0; k < 10; ++k) {
    double a = 0;
    for (double t : {0.0, 0.5, 1.0}) a += std::hypot(0.01 * k + 0.003 + 0.02 * t, 0.04) / 3;
    const int b = static_cast<int>(std::floor(a / 0.02));
    ++count[b];
    lo_bin = std::min(lo_bin, b);
    hi_bin = std::max(hi_bin, b);
  }
  const auto rows = histogram(-1);
  REQUIRE(rows.size() == static_cast<std::size_t>(hi_bin - lo_bin + 1));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    CHECK(rows[r][0] == Approx(0.02 * (lo_bin + r)).margin(1e-15));
    CHECK(rows[r][2] == Approx(count[lo_bin + r] / 10.0).margin(1e-15));
  }
}
