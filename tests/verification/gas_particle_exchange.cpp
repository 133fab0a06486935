// Conservation across the coupling (no DEM: the particles move on a
// prescribed path, so only the gas and the coupling are under test).
//  - Momentum: the drag on all particles equals minus the drag force field
//    on the gas (F*_fp of Eq. 11, summed over the faces times the cell
//    volume), to round-off: the same weights interpolate and spread.
//  - Mass: a closed box of gas with particles moving through it keeps its
//    total mass to 1e-12 relative over 10^4 gas steps (the figure;
//    each cell's mass is advanced with the fluxes through its faces, so the
//    sum changes only by round-off, about 1e-16 per step and cell).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "gas_fixture.hpp"
#include "ibdem/coupling/gas_particle_coupling.hpp"
#include "random_bed.hpp"

using namespace ibdem;

namespace {

template <int D>
test::GasBox<D> closed_box(std::array<int, D> n, double L) {
  test::GasBox<D> b;
  b.n = n;
  for (int a = 0; a < D; ++a) {
    b.lo[a] = 0;
    b.hi[a] = L * n[a] / n[0];
  }
  b.s.gravity = {0, -9.81, 0};
  b.s.dt = 2e-5;
  b.s.tolerance = 1e-8;
  b.depth = 1e-4;
  return b;
}

// Particles swirl on circles about their start (velocity consistent with the path).
template <int D>
void move(Particles<D>& p, const std::vector<Vec<D>>& x0, double t, double r, double omega) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double ph = omega * t + 0.7 * static_cast<double>(i);
    p.x[i] = x0[i];
    p.x[i][0] += r * std::cos(ph);
    p.x[i][1] += r * std::sin(ph);
    p.v[i] = Vec<D>::zero();
    p.v[i][0] = -r * omega * std::sin(ph);
    p.v[i][1] = r * omega * std::cos(ph);
  }
}

// One coupled gas step with the particles where they are now.
template <int D>
void coupled_step(const Particles<D>& p, GasParticleCoupling<D>& cpl, GasSolver<D>& gas, std::vector<Vec<D>>& f) {
  const auto& eps = cpl.void_fraction(p, p.size());
  cpl.deposit_drag(p, p.size(), gas);
  gas.step({&eps});
  cpl.particle_forces(p, p.size(), gas, f);
}

template <int D>
void exchange_case(std::array<int, D> n, std::size_t count, bool periodic_x) {
  auto b = closed_box<D>(n, 0.004);
  b.periodic[0] = periodic_x;
  Box box;
  for (int a = 0; a < D; ++a) {
    box.lower[a] = b.lo[a] + 2e-4;
    box.upper[a] = b.hi[a] - 2e-4;
  }
  auto p = test::random_particles<D>(box, count, 40e-6, 60e-6, 0.05, 3);
  std::vector<Vec<D>> x0 = p.x;
  GasSolver<D> gas(b.grid(), b.s, b.bc);
  GasParticleCoupling<D> cpl(gas.grid(), drag::DiFelice{});
  gas.initialize(cpl.void_fraction(p, p.size()));
  std::vector<Vec<D>> f;
  double worst = 0;
  for (int k = 1; k <= 50; ++k) {
    move(p, x0, k * b.s.dt, 3e-4, 400.0);
    coupled_step(p, cpl, gas, f);
    const auto F = cpl.gas_drag_field(gas);
    for (int a = 0; a < D; ++a) {
      double on_particles = 0, on_gas = 0, scale = 0;
      for (const auto& d : cpl.particle_drag()) {
        on_particles += d[a];
        scale += std::abs(d[a]);
      }
      for (double v : F[a]) on_gas -= v * gas.grid().cell_volume();
      worst = std::max(worst, std::abs(on_particles + on_gas) / scale);
    }
  }
  std::printf("%d-D, %zu particles: largest |sum drag on particles + sum drag on gas| / sum |drag| = %.2e\n", D, count,
              worst);
  CHECK(worst < 1e-12);  // round-off of sums of O(count) terms
}

}  // namespace

TEST_CASE("drag on the particles is minus the drag on the gas", "[gas][coupling][verification]") {
  exchange_case<2>({16, 16}, 200, false);
  exchange_case<2>({16, 16}, 200, true);
  exchange_case<3>({8, 8, 8}, 300, false);
}

TEST_CASE("a closed box of gas with moving particles keeps its mass", "[gas][coupling][verification]") {
  auto b = closed_box<2>({16, 16}, 0.004);
  Box box;
  for (int a = 0; a < 2; ++a) {
    box.lower[a] = 4e-4;
    box.upper[a] = 36e-4;
  }
  auto p = test::random_particles<2>(box, 300, 40e-6, 60e-6, 0.0, 5);
  std::vector<Vec<2>> x0 = p.x;
  GasSolver<2> gas(b.grid(), b.s, b.bc);
  GasParticleCoupling<2> cpl(gas.grid(), drag::DiFelice{});
  gas.initialize(cpl.void_fraction(p, p.size()));
  const double m0 = gas.total_mass();
  std::vector<Vec<2>> f;
  double worst = 0, umax = 0;
  for (int k = 1; k <= 10000; ++k) {
    move(p, x0, k * b.s.dt, 3e-4, 200.0);
    coupled_step(p, cpl, gas, f);
    worst = std::max(worst, std::abs(gas.total_mass() - m0) / m0);
  }
  for (int a = 0; a < 2; ++a)
    for (std::size_t c : gas.interior_cells()) umax = std::max(umax, std::abs(gas.velocity(a)[c]));
  std::printf("closed box, 300 moving particles, 10^4 gas steps: largest relative mass change %.2e (gas speed up to %.3f m/s)\n",
              worst, umax);
  CHECK(umax > 1e-3);  // the particles really stir the gas
  CHECK(worst < 1e-12);
}
