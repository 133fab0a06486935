#pragma once
// The paper's contact law: Hertz normal force, Mindlin-Deresiewicz
// tangential force, damping of Eqs. 34-36 ([dem] contact_model = "hertz_mindlin").
#include <algorithm>
#include <cmath>

#include "ibdem/dem/contact/contact_types.hpp"
#include "ibdem/dem/contact/damping.hpp"
#include "ibdem/dem/contact/hertz.hpp"
#include "ibdem/dem/contact/mindlin.hpp"

namespace ibdem::contact {

struct HertzMindlin {
  static constexpr const char* name = "hertz_mindlin";
  static constexpr const char* limit_tag = "hertz";  // report.json stability: dem_hertz_<a>_<b>
  static constexpr const char* help =
      "Hertz normal, Mindlin-Deresiewicz tangential with Coulomb's limit, damping of Eqs. 34-36 (the paper)";

  template <int D>
  [[gnu::always_inline]] static Force<D> evaluate(const Kinematics<D>& k, const PairMass& pm, const PairProps& p,
                                                  TangentialHistory<D>& h, double dt) {
    const HertzState hz = hertz(k.overlap, pm.r_eff, p.e_star);
    const double vn = dot(k.v_rel, k.n);  // > 0: approaching
    const double cn = damping_coefficient(p.damping, pm.m_eff, hz.stiffness);  // Eq. 34
    const double fn = std::max(0.0, hz.force + cn * vn);  // total normal force, never attractive
    const Vec<D> vt = k.v_rel - k.n * vn;
    const TangentialResult<D> tr = mindlin(h, k.n, vt * dt, hz.radius, p.g_star, p.friction, hz.force);
    h.force = tr.elastic;
    h.radius = hz.radius;
    Vec<D> ft = tr.elastic;
    // Eq. 35 with K_t = 8 G* a: the same sqrt(m*) as Eq. 34, scaled by sqrt(K_t / K_n).
    if (!tr.sliding) ft -= vt * (cn * p.kt_kn_sqrt);
    return {ft - k.n * fn, ft, hz.stiffness, hz.force};
  }

  // K_n = dF_n/dd = 2 E* a.
  static double normal_stiffness(double overlap, const PairMass& pm, const PairProps& p) {
    return 2 * p.e_star * std::sqrt(pm.r_eff * overlap);
  }

  // Stored elastic energy: Hertz 8/15 E* sqrt(R*) d^2.5 (= 2/5 F d), Mindlin |F_t|^2 / (2 K_t).
  template <int D>
  static double energy(double overlap, const PairMass& pm, const PairProps& p, const TangentialHistory<D>& h) {
    double e = 8.0 / 15.0 * p.e_star * std::sqrt(pm.r_eff) * std::pow(overlap, 2.5);
    if (h.radius > 0) e += dot(h.force, h.force) / (2 * 8 * p.g_star * h.radius);
    return e;
  }

  // Duration of an elastic impact at `speed` (Johnson 1985): t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5).
  static double contact_time(const PairMass& pm, const PairProps& p, double speed) {
    return 2.868 * std::pow(pm.m_eff * pm.m_eff / (pm.r_eff * p.e_star * p.e_star * speed), 0.2);
  }
};

}  // namespace ibdem::contact
