#pragma once
// Builds small DEM systems directly (no scene file) for the tests.
#include <vector>

#include "ibdem/dem/dem_solver.hpp"
#include "ibdem/dem/material_table.hpp"
#include "ibdem/scene/scene.hpp"

namespace ibdem::test {

inline MaterialSpec material(double E, double nu, double rho) { return {"m", rho, E, nu}; }

// One particle material (index 0) and one wall material (index 1).
inline MaterialTable two_materials(const MaterialSpec& particle, const MaterialSpec& wall, double friction,
                                   double damping) {
  std::vector<PairProps> p(4);
  p[0] = pair_props(particle, particle, friction, damping);
  p[1] = p[2] = pair_props(particle, wall, friction, damping);
  p[3] = pair_props(wall, wall, friction, damping);
  return MaterialTable(2, p);
}

inline Box box3(double lo, double hi, bool periodic = false) {
  Box b;
  b.lower = {lo, lo, lo};
  b.upper = {hi, hi, hi};
  b.periodic = {periodic, periodic, periodic};
  return b;
}

}  // namespace ibdem::test
