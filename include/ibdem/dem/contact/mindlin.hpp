#pragma once
// Mindlin-Deresiewicz tangential force, incremental no-slip form:
// dF_t = K_t d(delta_t), K_t = 8 G* a (Mindlin 1949), with the Coulomb limit
// |F_t| <= mu F_n. On unloading (a shrinking) the stored force is scaled by
// a_new / a_old so it vanishes with the contact area (Di Renzo & Di Maio
// 2005; Thornton et al. 2011). The stored force is kept in the current
// contact plane: rotated with the normal, its magnitude preserved.
#include "ibdem/util/vec.hpp"

namespace ibdem::contact {

template <int D>
struct TangentialHistory {
  Vec<D> force;   // elastic tangential force on particle i
  double radius;  // contact radius at the last step; 0 = no contact
};

template <int D>
struct TangentialResult {
  Vec<D> elastic;  // the updated elastic force (stored in the history)
  bool sliding;    // true if the Coulomb limit was reached
};

// A stored tangential force kept in the contact plane of the new normal n,
// with its magnitude (the contact has rotated as a whole).
template <int D>
[[gnu::always_inline]] inline Vec<D> rotate_into_plane(Vec<D> ft, const Vec<D>& n) {
  const double old2 = dot(ft, ft);
  ft -= n * dot(n, ft);
  const double new2 = dot(ft, ft);
  if (new2 > 0.0) ft *= std::sqrt(old2 / new2);
  return ft;
}

// n: unit normal from i to j; disp: tangential relative displacement of i
// at the contact point over this step (v_t dt); a: contact radius now.
template <int D>
[[gnu::always_inline]] inline TangentialResult<D> mindlin(const TangentialHistory<D>& h, const Vec<D>& n, const Vec<D>& disp,
                                   double a, double g_star, double friction, double normal_force) {
  Vec<D> ft = h.force;
  if (h.radius > 0.0) {
    ft = rotate_into_plane(ft, n);
    if (a < h.radius) ft *= a / h.radius;  // unloading
  } else {
    ft = Vec<D>::zero();
  }
  ft -= disp * (8.0 * g_star * a);  // K_t = 8 G* a
  const double limit = friction * normal_force;
  const double mag2 = dot(ft, ft);
  if (mag2 > limit * limit) {
    ft *= limit / std::sqrt(mag2);
    return {ft, true};
  }
  return {ft, false};
}

}  // namespace ibdem::contact
