#pragma once
// What a contact law is given and gives back (contact_law.hpp).
#include "ibdem/dem/material_table.hpp"
#include "ibdem/util/vec.hpp"

namespace ibdem::contact {

template <int D>
struct Kinematics {
  Vec<D> n;        // unit normal from i to j (towards the wall or body)
  double overlap;  // > 0
  Vec<D> v_rel;    // velocity of i's contact point relative to j's
};

struct PairMass {
  double r_eff;  // 1/R* = 1/R1 + 1/R2 (R* = R1 on a wall or body)
  double m_eff;  // 1/m* = 1/m1 + 1/m2 (Eq. 36; m* = m1 on a wall or body)
};

template <int D>
struct Force {
  Vec<D> on_i;        // total force on i (j gets minus it)
  Vec<D> tangential;  // tangential part of on_i, for the torques
  double stiffness;   // the law's normal tangent stiffness K_n (rolling resistance)
  double normal;      // the elastic normal force (rolling resistance's limit)
};

}  // namespace ibdem::contact
