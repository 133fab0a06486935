#pragma once
// Gidaspow (1994) drag as MFiX (drag_type = "GIDASPOW") and CFDEMcoupling
// (GidaspowDrag) define it: Ergun (1952) below eps = 0.8, Wen & Yu (1966)
// above. Per unit mixture volume, with w = |u - v| the interstitial slip:
//   eps < 0.8:  beta_V = 150 (1 - eps)^2 mu / (eps d^2) + 1.75 (1 - eps) rho w / d
//   eps >= 0.8: beta_V = 3/4 C_D eps (1 - eps) rho w eps^-2.65 / d,
//               C_D = 24 / Re (1 + 0.15 Re^0.687) (Re < 1000), 0.44 above;
//               Re = eps rho d w / mu
// and per particle (1 - eps) / V_p of them share it: beta = beta_V V_p / (1 - eps),
// the drag eps f_d = beta (u - v) of Eq. 3 (the pressure-gradient force
// -V_p grad p is separate, as in the two-fluid models these come from).
// At eps -> 1, Wen & Yu is Schiller & Naumann's isolated sphere.
#include <cmath>

namespace ibdem::drag {

struct Gidaspow {
  static constexpr const char* name = "gidaspow";
  static constexpr const char* help =
      "Gidaspow (1994) as in MFiX and CFDEM: Ergun below eps 0.8, Wen & Yu (Schiller-Naumann x eps^-2.65) above";
  static constexpr double kSwitch = 0.8;
  static double beta(double rho, double mu, double d, double eps, double slip) {
    const double vp = M_PI * d * d * d / 6;
    if (eps < kSwitch)  // Ergun (1952)
      return vp * (150 * (1 - eps) * mu / (eps * d * d) + 1.75 * rho * slip / d);
    const double re = eps * rho * d * slip / mu;
    if (re < 1000)  // Wen & Yu (1966) with Schiller & Naumann's C_D Re = 24 (1 + 0.15 Re^0.687)
      return 3 * M_PI * mu * d * std::pow(eps, -2.65) * (1 + 0.15 * std::pow(re, 0.687));
    return (M_PI * d * d / 8) * 0.44 * rho * slip * std::pow(eps, -1.65);
  }
};

}  // namespace ibdem::drag
