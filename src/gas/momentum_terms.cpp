// Step 4 of the procedure: the explicit momentum terms H of Eq. 22 at the
// solved faces, from the state at step n:
//   H = -div(eps_e rho u u) + eps_e div tau            (gravity and the
// pressure are added with p* in predict_fluxes, the particle force by the
// coupling's B and S).
//
// Convection: finite volumes on the staggered momentum cell, the face
// value of the transported velocity from a TVD scheme with the van Leer
// limiter (van Leer 1974). It is bounded (no new extrema, so a jet into a
// packed bed cannot ring), second order where the flow is smooth, and has
// no Peclet-number switch to first order as the hybrid scheme has: at the
// paper's cells (200 um, 0.05-1 m/s) the cell Peclet number is 1-10,
// where hybrid would be pure upwind.
//
// Diffusion: the full Newtonian stress of Eq. 4 with constant viscosities,
//   div tau = mu lap u + (mu_b + mu/3) grad(div u),
// central differences (second order); with [gas] viscous = "implicit" only
// its cross terms here, the rest at the predicted velocity
// (viscous_predictor.cpp).
#include <algorithm>
#include <cmath>

#include "gas_internal.hpp"

namespace ibdem {

namespace {

// Value at the face between q1 and q2, carried by the flux F (q0 is
// upstream of q1, q3 downstream of q2): TVD with the van Leer limiter.
inline double tvd_face(double F, double q0, double q1, double q2, double q3) {
  double up, down, upup;
  if (F >= 0) {
    up = q1; down = q2; upup = q0;
  } else {
    up = q2; down = q1; upup = q3;
  }
  const double jump = down - up;
  if (jump == 0) return up;
  const double r = (up - upup) / jump;
  const double psi = (r + std::abs(r)) / (1 + std::abs(r));  // van Leer
  return up + 0.5 * psi * jump;
}

}  // namespace

template <int D>
void GasSolver<D>::momentum_terms() {
  const double mu = s_.viscosity, lambda = s_.bulk_viscosity + mu / 3;
  const bool implicit = s_.implicit_viscous;
  for (int a = 0; a < D; ++a) {
    const std::ptrdiff_t sa = g_.stride[a];
    const double ha = g_.h[a];
    const auto& faces = solved_[a];
    const auto& ua = u_[a];
    const std::ptrdiff_t nf = static_cast<std::ptrdiff_t>(faces.size());
#pragma omp parallel for schedule(static) num_threads(s_.threads)
    for (std::ptrdiff_t q = 0; q < nf; ++q) {
      const std::size_t f = faces[q];
      if (!g_.periodic[a]) {
        const int i = domain_index(a, g_.coords(f)[a]);
        if (i == 0 || i == nd_[a]) continue;  // pressure-boundary face: below
      }
      double conv = 0, lap = 0;
      for (int b = 0; b < D; ++b) {
        const std::ptrdiff_t sb = g_.stride[b];
        const double hb = g_.h[b];
        double Fp, Fm;
        if (b == a) {
          Fp = 0.5 * (Gn_[a][f] + Gn_[a][f + sa]);
          Fm = 0.5 * (Gn_[a][f - sa] + Gn_[a][f]);
        } else {
          Fp = 0.5 * (Gn_[b][f + sb] + Gn_[b][f - sa + sb]);
          Fm = 0.5 * (Gn_[b][f] + Gn_[b][f - sa]);
        }
        const double up = tvd_face(Fp, ua[f - sb], ua[f], ua[f + sb], ua[f + 2 * sb]);
        const double um = tvd_face(Fm, ua[f - 2 * sb], ua[f - sb], ua[f], ua[f + sb]);
        conv -= (Fp * up - Fm * um) / hb;
        lap += (ua[f + sb] - 2 * ua[f] + ua[f - sb]) / (hb * hb);
      }
      // grad(div u) across the face from the two cells it separates
      double div_hi = 0, div_lo = 0;
      for (int b = 0; b < D; ++b) {
        const std::ptrdiff_t sb = g_.stride[b];
        div_hi += (u_[b][f + sb] - u_[b][f]) / g_.h[b];
        div_lo += (u_[b][f - sa + sb] - u_[b][f - sa]) / g_.h[b];
      }
      const double ef = 0.5 * (eps_[f - sa] + eps_[f]);
      if (implicit) {  // the cross terms only: the rest comes from implicit_viscous()
        const double own = (ua[f + sa] - 2 * ua[f] + ua[f - sa]) / (ha * ha);
        const double cross = lambda * ((div_hi - div_lo) / ha - own);
        divtau_[a][f] = cross;
        H_[a][f] = conv + ef * cross;
        continue;
      }
      const double divtau = mu * lap + lambda * (div_hi - div_lo) / ha;  // Eq. 4
      divtau_[a][f] = divtau;
      H_[a][f] = conv + ef * divtau;  // Eq. 22 (eps_e div tau)
    }
  }
  if (implicit) implicit_viscous();
  // Pressure-boundary faces take the momentum terms of the face inside
  // them (zero gradient): only their pressure gradient is their own.
  for (int a = 0; a < D; ++a) {
    const std::ptrdiff_t sa = g_.stride[a];
    if (!g_.periodic[a])
      for (std::size_t f : solved_[a]) {
        const int i = domain_index(a, g_.coords(f)[a]);
        if (i == 0 || i == nd_[a]) {
          const std::size_t in = i == 0 ? f + sa : f - sa;
          H_[a][f] = H_[a][in];
          divtau_[a][f] = divtau_[a][in];
        }
      }
  }
}

template void GasSolver<2>::momentum_terms();
template void GasSolver<3>::momentum_terms();

}  // namespace ibdem
