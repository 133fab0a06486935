#pragma once
// The contact law of the paper: Hertz normal force, Mindlin-Deresiewicz
// tangential force, damping of Eqs. 34-36, composed for one contact.
#include <algorithm>

#include "ibdem/dem/contact/damping.hpp"
#include "ibdem/dem/contact/hertz.hpp"
#include "ibdem/dem/contact/mindlin.hpp"
#include "ibdem/dem/material_table.hpp"

namespace ibdem::contact {

template <int D>
struct Kinematics {
  Vec<D> n;        // unit normal from i to j (towards the wall for a wall)
  double overlap;  // > 0
  Vec<D> v_rel;    // velocity of i's contact point relative to j's
};

struct PairMass {
  double r_eff;  // 1/R* = 1/R1 + 1/R2
  double m_eff;  // 1/m* = 1/m1 + 1/m2 (Eq. 36)
};

template <int D>
struct Force {
  Vec<D> on_i;        // total force on i (j gets minus it)
  Vec<D> tangential;  // tangential part of on_i, for the torques
};

template <int D>
[[gnu::always_inline]] inline Force<D> evaluate(const Kinematics<D>& k, const PairMass& pm, const PairProps& p,
                         TangentialHistory<D>& h, double dt) {
  const HertzState hz = hertz(k.overlap, pm.r_eff, p.e_star);
  const double vn = dot(k.v_rel, k.n);  // > 0: approaching
  const double cn = damping_coefficient(p.damping, pm.m_eff, hz.stiffness);  // Eq. 34
  // Total normal force, never attractive.
  const double fn = std::max(0.0, hz.force + cn * vn);
  const Vec<D> vt = k.v_rel - k.n * vn;
  const TangentialResult<D> tr = mindlin(h, k.n, vt * dt, hz.radius, p.g_star, p.friction, hz.force);
  h.force = tr.elastic;
  h.radius = hz.radius;
  Vec<D> ft = tr.elastic;
  // Eq. 35 with K_t = 8 G* a: the same sqrt(m*) as Eq. 34, scaled by sqrt(K_t / K_n).
  if (!tr.sliding) ft -= vt * (cn * p.kt_kn_sqrt);
  return {ft - k.n * fn, ft};
}

}  // namespace ibdem::contact
