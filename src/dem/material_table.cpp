#include "ibdem/dem/material_table.hpp"

#include <cmath>

namespace ibdem {

PairProps pair_props(const MaterialSpec& a, const MaterialSpec& b, double friction, double damping) {
  PairProps p;
  p.e_star = 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                    (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  const double ga = a.youngs_modulus / (2 * (1 + a.poisson_ratio));
  const double gb = b.youngs_modulus / (2 * (1 + b.poisson_ratio));
  p.g_star = 1.0 / ((2 - a.poisson_ratio) / ga + (2 - b.poisson_ratio) / gb);
  p.kt_kn_sqrt = std::sqrt(4.0 * p.g_star / p.e_star);
  p.friction = friction;
  p.damping = damping;
  return p;
}

MaterialTable::MaterialTable(const Scene& s) : n_(static_cast<int>(s.materials.size())) {
  props_.resize(static_cast<std::size_t>(n_) * n_);
  for (int a = 0; a < n_; ++a)
    for (int b = 0; b < n_; ++b)
      if (const ContactSpec* c = s.contact(a, b))
        props_[a * n_ + b] = pair_props(s.materials[a], s.materials[b], c->friction, c->damping);
}

}  // namespace ibdem
