#include "ibdem/dem/material_table.hpp"

#include <cmath>

namespace ibdem {

PairProps pair_props(const MaterialSpec& a, const MaterialSpec& b, const ContactParams& c) {
  PairProps p;
  p.e_star = 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                    (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  const double ga = a.youngs_modulus / (2 * (1 + a.poisson_ratio));
  const double gb = b.youngs_modulus / (2 * (1 + b.poisson_ratio));
  p.g_star = 1.0 / ((2 - a.poisson_ratio) / ga + (2 - b.poisson_ratio) / gb);
  p.kt_kn = 4.0 * p.g_star / p.e_star;  // 8 G* a / (2 E* a)
  p.kt_kn_sqrt = std::sqrt(p.kt_kn);
  p.friction = c.friction;
  p.damping = c.damping;
  p.rolling_friction = c.rolling_friction;
  p.stiffness = c.normal_stiffness;
  return p;
}

}  // namespace ibdem
