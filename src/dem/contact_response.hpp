#pragma once
// The one contact path (dem_solver.cpp): whatever the partner (a particle,
// a domain wall, a body), a contact is described by a Touch and answered by
// the scene's law (contact/contact_law.hpp) and, where the pair has it,
// the rolling resistance (contact/rolling.hpp).
#include "ibdem/dem/contact/contact_law.hpp"
#include "ibdem/dem/contact/rolling.hpp"

namespace ibdem {

template <int D>
struct Touch {
  Vec<D> n;           // unit normal from i to the partner
  double overlap;     // > 0
  double li, lj;      // centre-to-contact distances of i and of a particle partner (0 otherwise)
  Vec<D> v_rel;       // velocity of i's contact point relative to the partner's
  contact::PairMass pm;
  Spin<D> w_rel{};    // rolling only: angular velocity of i minus the partner's
  double i_eff = 0;   // rolling only: 1/I_r = 1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2)
};

template <int D>
struct Response {
  Vec<D> force;       // on i; the partner gets minus it
  Spin<D> torque_i;   // about i's centre
  Spin<D> torque_j;   // about a particle partner's centre
  Spin<D> rolling;    // the rolling-resistance part of torque_i (the partner gets minus it)
};

template <class Law, bool Rolling, int D>
[[gnu::always_inline]] inline Response<D> respond(const Law& law, const Touch<D>& c, const PairProps& pp,
                                                  contact::TangentialHistory<D>& h, Spin<D>* roll, double dt) {
  const contact::Force<D> F = law.evaluate(contact::Kinematics<D>{c.n, c.overlap, c.v_rel}, c.pm, pp, h, dt);
  const auto tn = cross(c.n, F.tangential);
  Response<D> r{F.on_i, tn * c.li, tn * c.lj, spin_zero<D>()};
  if constexpr (Rolling) {
    if (pp.rolling_friction > 0) {
      r.rolling = contact::rolling_torque<D>(*roll, c.n, c.w_rel, F.stiffness, F.normal, c.pm.r_eff, c.i_eff, pp, dt);
      r.torque_i += r.rolling;
      r.torque_j -= r.rolling;
    }
  }
  return r;
}

// The energy in a rolling spring: |M_k|^2 / (2 k_r), k_r at the current overlap.
template <int D, class Law>
double rolling_energy(const Law& law, double overlap, const contact::PairMass& pm, const PairProps& pp,
                      const Spin<D>& m) {
  const double kr = 2.25 * law.normal_stiffness(overlap, pm, pp) * pp.rolling_friction * pp.rolling_friction *
                    pm.r_eff * pm.r_eff;
  return kr > 0 ? spin_dot(m, m) / (2 * kr) : 0.0;
}

}  // namespace ibdem
