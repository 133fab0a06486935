#pragma once
// Contact damping of Eqs. 34-35: F_d = 2 beta sqrt(m* K) (d delta / dt),
// with K the tangent stiffness (normal or tangential) and 1/m* = 1/m1 + 1/m2
// (Eq. 36; m* = m for a wall).
#include <cmath>

namespace ibdem::contact {

inline double damping_coefficient(double beta, double m_eff, double stiffness) {
  return 2.0 * beta * std::sqrt(m_eff * stiffness);
}

}  // namespace ibdem::contact
