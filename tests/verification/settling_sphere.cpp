// A single sphere settling in still air (3-D column, periodic sides, walls
// at top and bottom), the whole coupled procedure through a scene file.
// Its slip velocity (its own velocity minus the gas velocity interpolated
// at it) must reach the terminal velocity of the drag law's isolated-sphere
// limit within 1 %: Di Felice at eps = 1 (docs/reference-data.md: glass
// 100 um 2500 kg/m3 -> 0.511 m/s, bronze 110 um 8900 kg/m3 -> 1.61 m/s);
// Gidaspow (Wen & Yu at eps = 1: Schiller & Naumann 1933) and Beetstra et
// al. (2007) at phi = 0, their terminal velocities solved here from the
// published drag curves (with buoyancy). The tolerance is the issue's; the
// model error left at the end of the run is below 0.4 % (start at 0.8 v_t,
// run 4 relaxation times v_t / g), the pressure-gradient (buoyancy) term of
// Eq. 3 shifts v_t by rho_f / rho_p < 0.05 %.
// The absolute settling velocity also depends on the cell size: the
// particle drags the gas of its cell along. It is printed for two grids.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ibdem/app/simulation.hpp"
#include "ibdem/gas/stencil.hpp"
#include "ibdem/scene/loader.hpp"

using namespace ibdem;

namespace {

struct Settling {
  double slip, velocity, gas_at_particle;
};

Settling settle(const std::string& material, double density, double youngs, double d, double vt, double cell,
                double height, double gas_dt, const std::string& drag = "di_felice") {
  const double width = 8e-3;
  const int nx = static_cast<int>(std::lround(width / cell)), ny = static_cast<int>(std::lround(height / cell));
  const double tau = vt / 9.81;
  std::ostringstream t;
  t << "[scene]\nname = \"settling\"\ndimensions = 3\nend_time = " << 4 * tau << "\n"
    << "[domain]\nlower = [0.0, 0.0, 0.0]\nupper = [" << width << ", " << height << ", " << width << "]\n"
    << "periodic = [\"x\", \"z\"]\ngravity = [0.0, -9.81, 0.0]\nwall_material = \"" << material << "\"\n"
    << "[materials." << material << "]\ndensity = " << density << "\nyoungs_modulus = " << youngs
    << "\npoisson_ratio = 0.3\n"
    << "[[contacts]]\npair = [\"" << material << "\", \"" << material << "\"]\nfriction = 0.3\ndamping = 0.05\n"
    << "[[particles]]\nmaterial = \"" << material << "\"\ncount = 1\ndiameter = " << d << "\n"
    << "insert = { lower = [0.0039, " << height - 0.004 << ", 0.0039], upper = [0.0041, " << height - 0.0037
    << ", 0.0041] }\nvelocity = [0.0, " << -0.8 * vt << ", 0.0]\n"
    << "[dem]\ntime_step = 8e-8\n"
    << "[gas]\ncells = [" << nx << ", " << ny << ", " << nx << "]\ntime_step = " << gas_dt << "\ndrag = \"" << drag
    << "\"\n";
  Scene s = load_scene_text(t.str(), "settling.toml");
  Simulation<3> sim(s, 1);
  const auto steps = static_cast<std::uint64_t>(s.end_time / sim.dem_time_step());
  std::uint64_t done = 0;
  while (done < steps) done += static_cast<std::uint64_t>(sim.advance());
  const auto& p = sim.dem().particles();
  const auto& gas = *sim.gas();
  const double ug = grid_stencil(gas.grid(), p.x[0], 1).gather(gas.velocity(1));
  return {ug - p.v[0][1], -p.v[0][1], -ug};
}

// Terminal slip of a sphere of diameter d and density rho_p in air at rest
// (rho = 101325 x 0.0288 / (8.314472 x 293), mu = 1.8e-5) for a drag curve
// C_D(Re): (rho_p - rho) V g = C_D rho (pi d^2 / 4) v^2 / 2, by bisection.
template <typename Cd>
double terminal_slip(double d, double rho_p, Cd cd) {
  const double rho = 101325 * 0.0288 / (8.314472 * 293), mu = 1.8e-5;
  const double weight = (rho_p - rho) * M_PI * d * d * d / 6 * 9.81;
  double lo = 1e-6, hi = 100;
  for (int k = 0; k < 200; ++k) {
    const double v = 0.5 * (lo + hi), re = rho * d * v / mu;
    (0.5 * cd(re) * rho * M_PI * d * d / 4 * v * v > weight ? hi : lo) = v;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST_CASE("a glass sphere settles at its Di Felice terminal slip", "[gas][coupling][verification]") {
  for (double cell : {2e-3, 1e-3}) {
    const Settling r = settle("glass", 2500, 8.7e9, 100e-6, 0.511, cell, 0.16, 2e-4);
    std::printf("glass 100 um, cells %.1f mm: slip %.4f m/s (0.511), settling velocity %.4f m/s, gas dragged down at "
                "%.2e m/s\n", cell * 1e3, r.slip, r.velocity, r.gas_at_particle);
    CHECK(r.slip == Approx(0.511).epsilon(0.01));
  }
}

TEST_CASE("a bronze sphere settles at its Di Felice terminal slip", "[gas][coupling][verification]") {
  const Settling r = settle("bronze", 8900, 1.1e11, 110e-6, 1.61, 2e-3, 1.1, 5e-4);
  std::printf("bronze 110 um, cells 2.0 mm: slip %.4f m/s (1.61), settling velocity %.4f m/s, gas dragged down at "
              "%.2e m/s\n", r.slip, r.velocity, r.gas_at_particle);
  CHECK(r.slip == Approx(1.61).epsilon(0.01));
}

TEST_CASE("a glass sphere settles at the Gidaspow and Beetstra isolated-sphere terminal slips",
          "[gas][coupling][verification]") {
  // Schiller & Naumann (1933): C_D = 24 / Re (1 + 0.15 Re^0.687) (Re < 1000).
  const double vt_sn = terminal_slip(100e-6, 2500, [](double re) { return 24 / re * (1 + 0.15 * std::pow(re, 0.687)); });
  // Beetstra et al. (2007) at phi = 0: C_D Re / 24 = 1 + 0.413 Re / 24 (1 + 8.4 Re^-0.343) / (1 + Re^-1/2).
  const double vt_b = terminal_slip(100e-6, 2500, [](double re) {
    return 24 / re * (1 + 0.413 * re / 24 * (1 + 8.4 * std::pow(re, -0.343)) / (1 + std::pow(re, -0.5)));
  });
  for (const auto& [law, vt] : {std::pair<std::string, double>{"gidaspow", vt_sn}, {"beetstra", vt_b}}) {
    const Settling r = settle("glass", 2500, 8.7e9, 100e-6, vt, 2e-3, 0.16, 2e-4, law);
    std::printf("glass 100 um, %s drag, cells 2.0 mm: slip %.4f m/s (%.4f), settling velocity %.4f m/s\n", law.c_str(),
                r.slip, vt, r.velocity);
    INFO(law);
    CHECK(r.slip == Approx(vt).epsilon(0.01));
  }
}
