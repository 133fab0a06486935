#pragma once
// Di Felice (1994) drag, Eq. 5 of the paper, with the void-fraction
// factor of Eq. 3 folded in. What is implemented, explicitly:
//
//   eps f_d = beta (u - v),  beta = 1/2 C_D rho (pi d^2 / 4) eps^(2 - chi) |u - v|
//
// i.e. Eq. 5 (eps^2 eps^-(chi+1) = eps^(1-chi)) times the eps of Eq. 3,
// which is Di Felice's total drag f_0 eps^-chi on a particle (f_0 the
// drag of an unhindered particle at the superficial slip eps |u - v|).
//   Re = rho d eps |u - v| / mu
//   C_D = (0.63 + 4.8 / sqrt(Re))^2
//   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)
// Written as beta = (pi d / 8) mu eps^(1 - chi) (0.63 sqrt(Re) + 4.8)^2,
// which is finite at Re = 0 (the Stokes-like limit, chi = 3.7).
#include <cmath>

namespace ibdem::drag {

struct DiFelice {
  static constexpr const char* name = "di_felice";
  static constexpr const char* help =
      "Di Felice (1994), the paper's Eq. 5: Dallavalle's C_D at the superficial slip, times eps^-chi";
  static double reynolds(double rho, double d, double eps, double slip, double mu) { return rho * d * eps * slip / mu; }
  static double drag_coefficient(double re) {  // C_D, Di Felice (1994)
    const double a = 0.63 + 4.8 / std::sqrt(re);
    return a * a;
  }
  static double chi(double re) {  // exponent of the void-fraction function
    if (re <= 0) return 3.7;
    const double l = 1.5 - std::log10(re);
    return 3.7 - 0.65 * std::exp(-0.5 * l * l);
  }
  // beta of the header comment: kg/s per particle; slip = |u - v| (interstitial).
  static double beta(double rho, double mu, double d, double eps, double slip) {
    const double re = reynolds(rho, d, eps, slip, mu);
    const double a = 0.63 * std::sqrt(re) + 4.8;
    return (M_PI * d / 8) * mu * std::pow(eps, 1 - chi(re)) * a * a;
  }
};

}  // namespace ibdem::drag
