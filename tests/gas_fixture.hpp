#pragma once
// Small gas set-ups for the tests: a box of gas with given boundaries.
#include <array>
#include <vector>

#include "ibdem/gas/gas_solver.hpp"
#include "ibdem/ibm/immersed_boundary.hpp"
#include "ibdem/scene/loader.hpp"

namespace ibdem::test {

template <int D>
struct GasBox {
  std::array<int, D> n{};
  std::array<double, D> lo{}, hi{};
  std::array<bool, D> periodic{};
  std::array<GasBoundary, 2 * D> bc{};
  GasSettings s = gas_defaults();
  double depth = 1e-3;

  GasGrid<D> grid() const { return GasGrid<D>(n, lo, hi, periodic, depth); }
  GasSolver<D> make(double eps = 1.0) const {
    GasSolver<D> g(grid(), s, bc);
    std::vector<double> e(g.grid().total, eps);
    g.initialize(e);
    return g;
  }
};

// The inputs of a gas step with bodies and no particles.
template <int D>
GasStepInput<D> with_bodies(const std::vector<double>& eps, const ImmersedBoundary<D>& ibm) {
  return {&eps, nullptr, nullptr, &ibm.face_alpha(), &ibm.face_object_velocity()};
}

// Largest |u_x - exact(y)| over the x-faces of a channel periodic in x.
template <class F>
double channel_error(const GasSolver<2>& g, F&& exact) {
  double err = 0;
  const auto& gr = g.grid();
  for (int j = 0; j < gr.n[1]; ++j)
    for (int i = 0; i < gr.n[0]; ++i) {
      const double y = gr.cell_center(1, j);
      err = std::max(err, std::abs(g.velocity(0)[gr.index({i, j})] - exact(y)));
    }
  return err;
}

}  // namespace ibdem::test
