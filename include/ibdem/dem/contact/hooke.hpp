#pragma once
// Linear spring-dashpot contact (Cundall & Strack 1979; LAMMPS/LIGGGHTS
// "hooke"): F_n = k_n d + c_n dd/dt, c_n = 2 beta sqrt(m* k_n) (Eq. 34's
// form), an incremental tangential spring k_t = (4 G* / E*) k_n (the ratio
// Mindlin's springs have, so both laws share the tangential-to-normal
// period) with Eq. 35's damping below Coulomb's limit mu F_n. k_n is the
// pair's [[contacts]] normal_stiffness ([dem] contact_model = "hooke").
#include <algorithm>
#include <cmath>

#include "ibdem/dem/contact/contact_types.hpp"
#include "ibdem/dem/contact/damping.hpp"
#include "ibdem/dem/contact/mindlin.hpp"

namespace ibdem::contact {

struct Hooke {
  static constexpr const char* name = "hooke";
  static constexpr const char* limit_tag = "hooke";
  static constexpr const char* help =
      "linear spring-dashpot (Cundall & Strack 1979): [[contacts]] normal_stiffness k_n, k_t = 4 G*/E* k_n, Coulomb's limit";

  template <int D>
  [[gnu::always_inline]] static Force<D> evaluate(const Kinematics<D>& k, const PairMass& pm, const PairProps& p,
                                                  TangentialHistory<D>& h, double dt) {
    const double fe = p.stiffness * k.overlap;
    const double vn = dot(k.v_rel, k.n);
    const double cn = damping_coefficient(p.damping, pm.m_eff, p.stiffness);
    const double fn = std::max(0.0, fe + cn * vn);
    const Vec<D> vt = k.v_rel - k.n * vn;
    Vec<D> ft = h.radius > 0 ? rotate_into_plane(h.force, k.n) : Vec<D>::zero();
    ft -= vt * (dt * p.kt_kn * p.stiffness);
    const double limit = p.friction * fe, mag2 = dot(ft, ft);
    const bool sliding = mag2 > limit * limit;
    if (sliding) ft *= limit / std::sqrt(mag2);
    h.force = ft;
    h.radius = k.overlap;  // > 0: in contact (no contact radius in a linear law)
    if (!sliding) ft -= vt * (cn * p.kt_kn_sqrt);
    return {ft - k.n * fn, ft, p.stiffness, fe};
  }

  static double normal_stiffness(double, const PairMass&, const PairProps& p) { return p.stiffness; }

  template <int D>
  static double energy(double overlap, const PairMass&, const PairProps& p, const TangentialHistory<D>& h) {
    double e = 0.5 * p.stiffness * overlap * overlap;
    if (h.radius > 0) e += dot(h.force, h.force) / (2 * p.kt_kn * p.stiffness);
    return e;
  }

  // Half the period of the undamped spring: t_c = pi sqrt(m* / k_n), whatever the speed.
  static double contact_time(const PairMass& pm, const PairProps& p, double) {
    return M_PI * std::sqrt(pm.m_eff / p.stiffness);
  }
};

}  // namespace ibdem::contact
