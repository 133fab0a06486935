// Gas through a packed bed below U_mf (3-D, 1 mm glass, pluviated,
// periodic sides, mass inflow at the bottom, outflow at the top). The bed
// stays packed; its pressure gradient, measured between two cell layers
// inside the bed, is compared at the layers' own mean void fraction with
// closed forms written out here, independently of the code:
//  - Di Felice drag: the gas momentum balance -dP/L eps = n beta (U / eps)
//    with beta = (pi d / 8) mu eps^(1 - chi) (0.63 sqrt(Re) + 4.8)^2 (Eqs. 3,
//    5; Re = rho d U / mu at the superficial U), within 3 %: the void
//    fraction varies within and between the layers, and the closed form is
//    taken at their mean;
//  - Gidaspow drag: Ergun (1952) itself, dP/L = 150 mu U (1 - eps)^2 /
//    (eps^3 d^2) + 1.75 rho U^2 (1 - eps) / (eps^3 d), within 2 % (the
//    issue's figure; Ergun's dependence on eps is weaker than Di Felice's
//    eps^(-chi), so the layers' spread costs less).
// Ergun is printed beside Di Felice too: the two correlations differ by up
// to 20 % between eps = 0.36 and 0.45. Above U_mf (the bed's weight per
// area) is validation_fluidization's.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ibdem/app/simulation.hpp"
#include "ibdem/scene/loader.hpp"

using namespace ibdem;

namespace {

constexpr double d = 1e-3, rho_p = 2500, mu = 1.8e-5, W = 0.010, Hd = 0.030, h = 0.002;

Scene bed_scene(double U, double end_time, const std::string& drag) {
  std::ostringstream t;
  t << "[scene]\nname = \"packed_bed\"\ndimensions = 3\nend_time = " << end_time << "\n"
    << "[domain]\nlower = [0.0, 0.0, 0.0]\nupper = [" << W << ", " << Hd << ", " << W << "]\n"
    << "periodic = [\"x\", \"z\"]\ngravity = [0.0, -9.81, 0.0]\nwall_material = \"glass\"\n"
    << "[materials.glass]\ndensity = " << rho_p << "\nyoungs_modulus = 8.7e9\npoisson_ratio = 0.3\n"
    << "[[contacts]]\npair = [\"glass\", \"glass\"]\nfriction = 0.1\ndamping = 0.1\n"
    << "[[particles]]\nmaterial = \"glass\"\ncount = 1150\ndiameter = " << d << "\nsettle = true\n"
    << "[dem]\ntime_step = \"auto\"\nrayleigh_fraction = 0.3\n"
    << "[gas]\ncells = [5, 15, 5]\ntime_step = 1e-4\ndrag = \"" << drag << "\"\n"
    << "[gas.boundaries]\ny_lower = { type = \"mass_inflow\", velocity = " << U << " }\n"
    << "y_upper = { type = \"outflow\" }\n";
  return load_scene_text(t.str(), "packed_bed.toml");
}

// Mean over the cells of layer j (along y) of a cell field.
double layer_mean(const GasSolver<3>& g, const std::vector<double>& f, int j) {
  double s = 0;
  int n = 0;
  for (std::size_t c : g.interior_cells())
    if (g.grid().coords(c)[1] == j) {
      s += f[c];
      ++n;
    }
  return s / n;
}

// dP/L of a fixed bed at superficial velocity U and void fraction eps.
double di_felice_closed_form(double U, double eps, double rho) {
  const double re = rho * d * U / mu;
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * std::pow(1.5 - std::log10(re), 2));
  const double beta = M_PI * d / 8 * mu * std::pow(eps, 1 - chi) * std::pow(0.63 * std::sqrt(re) + 4.8, 2);
  const double n = 6 * (1 - eps) / (M_PI * d * d * d);
  return n * beta * (U / eps) / eps;
}
double ergun(double U, double eps, double rho) {
  return 150 * mu * U * (1 - eps) * (1 - eps) / (eps * eps * eps * d * d) +
         1.75 * rho * U * U * (1 - eps) / (eps * eps * eps * d);
}

}  // namespace

TEST_CASE("pressure gradient through a packed bed", "[gas][coupling][verification]") {
  for (const auto& [drag, U] : {std::pair<std::string, double>{"di_felice", 0.05}, {"di_felice", 0.15},
                                {"gidaspow", 0.05}, {"gidaspow", 0.15}}) {  // 0.1 and 0.3 U_mf (Wen & Yu: 0.54 m/s)
    Scene s = bed_scene(U, 0.01, drag);
    Simulation<3> sim(s, 2);
    double top0 = 0;
    for (const auto& x : sim.dem().particles().x) top0 = std::max(top0, x[1]);
    const auto steps = static_cast<std::uint64_t>(s.end_time / sim.dem_time_step());
    std::uint64_t done = 0;
    while (done < steps) done += static_cast<std::uint64_t>(sim.advance());
    const auto& g = *sim.gas();
    // Bed top: the highest particle.
    double top = 0;
    for (const auto& x : sim.dem().particles().x) top = std::max(top, x[1]);
    // Layers 1 and 3 (centres at 3 and 7 mm) lie inside a bed of ~9 mm.
    REQUIRE(top > 8e-3);
    const double dpdl = (layer_mean(g, g.pressure(), 1) - layer_mean(g, g.pressure(), 3)) / (2 * h);
    const double eps = (0.5 * layer_mean(g, g.void_fraction(), 1) + layer_mean(g, g.void_fraction(), 2) +
                        0.5 * layer_mean(g, g.void_fraction(), 3)) /
                       2;
    const double rho = g.initial_density();
    const double df = di_felice_closed_form(U, eps, rho), er = ergun(U, eps, rho);
    std::printf(
        "packed bed, %s drag, U = %.2f m/s: top %.2f -> %.2f mm, eps %.4f, dP/L %.1f Pa/m; Di Felice closed form %.1f "
        "(ratio %.3f), Ergun %.1f (ratio %.3f)\n",
        drag.c_str(), U, top0 * 1e3, top * 1e3, eps, dpdl, df, dpdl / df, er, dpdl / er);
    INFO(drag << " at U = " << U);
    CHECK(std::abs(top - top0) < 0.25 * d);  // the bed stays packed
    if (drag == "di_felice") CHECK(dpdl == Approx(df).epsilon(0.03));
    if (drag == "gidaspow") CHECK(dpdl == Approx(er).epsilon(0.02));
  }
}
