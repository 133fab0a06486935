#pragma once
// Rolling resistance: the elastic-plastic spring-dashpot model of Ai, Chen,
// Rotter & Ooi (2011, Powder Technol. 206:269-282, model C), on top of any
// contact law, for pairs with [[contacts]] rolling_friction = mu_r > 0:
//   M_k <- M_k - k_r w_r dt,  |M_k| <= mu_r R* F_n   (a spring with a plastic limit)
//   k_r = 2.25 k_n mu_r^2 R*^2                        (their Eq. 15; k_n the law's K_n)
//   M_d = -2 beta sqrt(I_r k_r) w_r below the limit, 0 at it (their f = 0, with the
//         pair's damping beta as eta_r), 1/I_r = 1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2)
// with w_r the relative rolling velocity w_i - w_j in the contact plane
// (twisting is not resisted). The torque on i is M_k + M_d, on j minus it.
// Rolling at the limit, a sphere on a plane decelerates at 5/7 mu_r g; at
// rest the spring holds it without creep.
#include <cmath>

#include "ibdem/dem/material_table.hpp"
#include "ibdem/util/vec.hpp"

namespace ibdem::contact {

// h: the spring torque M_k of this contact (updated). Returns the torque on i.
template <int D>
inline Spin<D> rolling_torque(Spin<D>& h, const Vec<D>& n, const Spin<D>& w_rel, double k_n, double f_n, double r_eff,
                              double i_eff, const PairProps& p, double dt) {
  Spin<D> wr = w_rel;
  if constexpr (D == 3) {
    wr -= n * dot(n, wr);  // rolling part: the component in the contact plane
    const double old2 = dot(h, h);  // keep the stored torque in the new contact plane, with its size
    h -= n * dot(n, h);
    const double new2 = dot(h, h);
    if (new2 > 0) h *= std::sqrt(old2 / new2);
  }
  const double kr = 2.25 * k_n * p.rolling_friction * p.rolling_friction * r_eff * r_eff;
  h -= wr * (kr * dt);
  const double limit = p.rolling_friction * r_eff * f_n, m2 = spin_dot(h, h);
  if (m2 > limit * limit) {
    h *= limit / std::sqrt(m2);
    return h;
  }
  return h - wr * (2 * p.damping * std::sqrt(i_eff * kr));
}

}  // namespace ibdem::contact
