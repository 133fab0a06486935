#pragma once
// Builds small DEM systems directly (no scene file) for the tests.
#include <cmath>
#include <vector>

#include "ibdem/dem/dem_solver.hpp"
#include "ibdem/dem/time_step.hpp"
#include "ibdem/dem/material_table.hpp"
#include "ibdem/scene/loader.hpp"
#include "ibdem/scene/scene.hpp"

namespace ibdem::test {

inline MaterialSpec material(double E, double nu, double rho) { return {"m", rho, E, nu}; }

// One particle material (index 0) and one wall material (index 1).
inline MaterialTable two_materials(const MaterialSpec& particle, const MaterialSpec& wall, double friction,
                                   double damping, double rolling_friction = 0, double normal_stiffness = 0) {
  std::vector<PairProps> p(4);
  const ContactParams c{friction, damping, rolling_friction, normal_stiffness};
  p[0] = pair_props(particle, particle, c);
  p[1] = p[2] = pair_props(particle, wall, c);
  p[3] = pair_props(wall, wall, c);
  return MaterialTable(2, p);
}

inline Box box3(double lo, double hi, bool periodic = false) {
  Box b;
  b.lower = {lo, lo, lo};
  b.upper = {hi, hi, hi};
  b.periodic = {periodic, periodic, periodic};
  return b;
}

// A glass sphere of radius R on a steel floor (normal along the last axis,
// gravity g down it) at its static Hertz overlap, moving at v0 along x
// with spin w0 about the rolling axis (3-D: y, positive for rolling in +x;
// 2-D: z, negative for rolling in +x); dt a tenth of the Rayleigh step.
template <int D>
DemSolver<D> sphere_on_floor(double R, double g, double mu, double damping, double mu_r, double v0, double w0) {
  const MaterialSpec glass = material(8.7e9, 0.3, 2500), steel = material(210e9, 0.29, 7900);
  const double mass = glass.density * 4.0 / 3.0 * M_PI * R * R * R;
  const PairProps pw = pair_props(glass, steel, ContactParams{mu, damping, mu_r});
  const double d_eq = std::pow(3 * mass * g / (4 * pw.e_star * std::sqrt(R)), 2.0 / 3.0);
  Particles<D> p;
  Vec<D> x = Vec<D>::zero(), v = Vec<D>::zero(), grav = Vec<D>::zero();
  x[D - 1] = R - d_eq;
  v[0] = v0;
  grav[D - 1] = -g;
  Spin<D> w = spin_zero<D>();
  if constexpr (D == 3) w[1] = w0; else w = -w0;
  p.add(x, v, w, R, glass.density, 0, 0);
  Box box;
  box.upper = {1.0, 1.0, 1.0};
  box.lower = {-1.0, -1.0, 0.0};
  const DemRun run{0.1 * rayleigh_time_step(R, glass.density, glass.youngs_modulus, glass.poisson_ratio), 0.2 * R, 1};
  return DemSolver<D>(std::move(p), two_materials(glass, steel, mu, damping, mu_r), box, {{D - 1, -1, 0.0, 1}}, grav,
                      dem_defaults(), run);
}

}  // namespace ibdem::test
