#pragma once
// Beetstra, van der Hoef & Kuipers (2007, AIChE J 53:489), from lattice-
// Boltzmann simulations of random arrays of spheres, 0.1 <= phi <= 0.6 and
// Re up to 1000. With phi = 1 - eps and Re = eps rho d |u - v| / mu (the
// superficial slip):
//   F = 10 phi / eps^2 + eps^2 (1 + 1.5 sqrt(phi))
//     + 0.413 Re / (24 eps^2) (1 / eps + 3 phi eps + 8.4 Re^-0.343)
//                             / (1 + 10^(3 phi) Re^(-(1 + 4 phi) / 2))
// and the two-fluid coefficient beta_V = 18 mu phi eps F / d^2 (their
// Eq. 10), so per particle beta = 3 pi mu d eps F: eps f_d = beta (u - v)
// of Eq. 3, the pressure-gradient force separate. At phi = 0 this is an
// isolated sphere with C_D Re / 24 = 1 + 0.413 Re / 24 (1 + 8.4 Re^-0.343) / (1 + Re^-1/2).
#include <cmath>

namespace ibdem::drag {

struct Beetstra {
  static constexpr const char* name = "beetstra";
  static constexpr const char* help =
      "Beetstra, van der Hoef & Kuipers (2007): lattice-Boltzmann fit for random arrays, phi <= 0.6, Re <= 1000";
  static double normalized(double eps, double re) {  // F(phi, Re)
    const double phi = 1 - eps, e2 = eps * eps;
    double f = 10 * phi / e2 + e2 * (1 + 1.5 * std::sqrt(phi));
    if (re > 0)
      f += 0.413 * re / (24 * e2) * (1 / eps + 3 * phi * eps + 8.4 * std::pow(re, -0.343)) /
           (1 + std::pow(10.0, 3 * phi) * std::pow(re, -(1 + 4 * phi) / 2));
    return f;
  }
  static double beta(double rho, double mu, double d, double eps, double slip) {
    return 3 * M_PI * mu * d * eps * normalized(eps, eps * rho * d * slip / mu);
  }
};

}  // namespace ibdem::drag
