#pragma once
// DEM time-step limits.
#include <cmath>

namespace ibdem {

// Rayleigh time step (Li, Xu & Thornton 2005; Thornton 2015):
// T_R = pi R sqrt(rho / G) / (0.1631 v + 0.8766).
inline double rayleigh_time_step(double radius, double density, double youngs, double poisson) {
  const double g = youngs / (2.0 * (1.0 + poisson));
  return 3.14159265358979323846 * radius * std::sqrt(density / g) / (0.1631 * poisson + 0.8766);
}


}  // namespace ibdem
