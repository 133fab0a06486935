#pragma once
// The solid fraction of a cell from the signed distance of its centre to
// the body surface (Yuki et al., the paper's Eqs. 25-27).
#include <cmath>

#include "ibdem/util/vec.hpp"

namespace ibdem {

// alpha = 0.5 (1 - tanh(Delta / (sigma lambda d_cell)))       Eq. 25
// lambda = |n_x| + |n_y| + |n_z|                              Eq. 26
// sigma = 0.05 (1 - lambda^2) + 0.3                           Eq. 27
// Delta > 0 in the fluid; n the outward unit normal.
inline double solid_fraction(double delta, const Vec<3>& n, double d_cell) {
  const double lambda = std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2]);
  const double sigma = 0.05 * (1 - lambda * lambda) + 0.3;
  return 0.5 * (1 - std::tanh(delta / (sigma * lambda * d_cell)));
}

// Beyond this many cell sizes from the surface alpha is 0 or 1 to 1e-16
// (tanh(x) = 1 - 2e-16 at x = 18.4, and sigma lambda <= 0.357, its maximum
// at lambda = 1.53): 18.4 * 0.357 = 6.57.
inline constexpr double kSolidFractionBand = 6.6;

// Eq. 20's real void fraction (eps_e - alpha) / (1 - alpha) takes alpha at
// most this, so that a cell a body all but fills does not divide by ~0
// (the coupling's and the gas's Eq. 16 alike).
inline constexpr double kRealVoidAlphaCap = 0.95;

}  // namespace ibdem
