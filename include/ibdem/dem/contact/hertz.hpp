#pragma once
// Hertz normal contact (Hertz 1882; Johnson 1985, ch. 4).
#include <cmath>

namespace ibdem::contact {

struct HertzState {
  double force;      // elastic normal force F_n = 4/3 E* sqrt(R*) d^1.5
  double stiffness;  // tangent stiffness K_n = dF_n/dd = 2 E* a
  double radius;     // contact radius a = sqrt(R* d)
};

inline HertzState hertz(double overlap, double r_eff, double e_star) {
  const double a = std::sqrt(r_eff * overlap);
  return {4.0 / 3.0 * e_star * a * overlap, 2.0 * e_star * a, a};
}

}  // namespace ibdem::contact
