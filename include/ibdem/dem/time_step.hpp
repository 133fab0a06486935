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

// Hertz contact duration of an elastic impact at speed v (Johnson 1985):
// t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5).
inline double hertz_contact_time(double m_eff, double r_eff, double e_star, double speed) {
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * speed), 0.2);
}

}  // namespace ibdem
