// Implicit viscous diffusion ([gas] viscous = "implicit", docs/gas.md): the
// part of eps_e div tau that limits an explicit step, mu lap u_a +
// (mu_b + mu/3) d^2 u_a / dx_a^2 of each component, is evaluated at a
// predicted velocity u* instead of u^n. u* solves, at every face of the
// component (backward Euler, the rest of Eq. 21 as in the SIMPLE loop):
//
//   eps rho (u* - u^n) / dt + B u* - eps V(u*) = C + eps X(u^n) + S + eps rho g - eps grad p^n
//
// with V the implicit operator above, X the cross terms (mu_b + mu/3)
// d/dx_a d u_b / dx_b (b != a) kept explicit, C the convection, B and S
// the particles' drag. Where a body covers the face, the row blends into
// u* = U_obj with its solid fraction (Eq. 21). The momentum terms of the
// SIMPLE loop then hold eps V(u*) + eps X(u^n): still the divergence of a
// stress, so momentum is conserved as before, and first order in time as
// the explicit terms of Eq. 21 are.
#include <algorithm>
#include <cmath>

#include "gas_internal.hpp"

namespace ibdem {

template <int D>
void GasSolver<D>::implicit_viscous() {
  constexpr int kSlots = StructSystem<D>::kSlots;
  const double mu = s_.viscosity, lambda = s_.bulk_viscosity + mu / 3, dt = s_.dt;
  for (int a = 0; a < D; ++a) {
    ViscousSystem& vs = visc_[a];
    if (!vs.sys) continue;  // no interior faces of this component
    const std::ptrdiff_t sa = g_.stride[a];
    const auto &Ba = B(a), &Sa = S(a);
    const double drive = a == s_.drive_axis ? drive_dpdx_ : 0.0;
    const std::size_t nf = vs.faces.size();
#pragma omp parallel for schedule(static) num_threads(s_.threads)
    for (std::size_t q = 0; q < nf; ++q) {
      const std::size_t f = vs.faces[q];
      const auto i = g_.coords(f);
      const double ef = 0.5 * (eps_[f - sa] + eps_[f]);
      const double mf = ef * 0.5 * k_ * (p_[f - sa] + p_[f]);  // eps_e rho at the face (Eq. 12)
      double* row = &vs.coef[q * kSlots];
      double diag = mf / dt + Ba[f], rhs_bc = 0, diag_v = 0;
      for (int b = 0; b < D; ++b) {
        const double c = ef * (mu + (b == a ? lambda : 0.0)) / (g_.h[b] * g_.h[b]);
        for (int side = 0; side < 2; ++side) {
          double& off = row[1 + 2 * b + side];
          off = -c;
          diag_v += c;
          const int ib = domain_index(b, i[b]);  // edges are the domain's, not a cut's
          const bool edge = !g_.periodic[b] && (b == a ? (side == 0 ? ib == 1 : ib == nd_[a] - 1)
                                                       : (side == 0 ? ib == 0 : ib == nd_[b] - 1));
          if (!edge) continue;
          off = 0;
          const GasBoundary& bc = bc_[2 * b + side];
          if (b == a) {  // the boundary face itself: its flux is given, or copies the inner one
            const std::size_t fb = side == 0 ? f - sa : f + sa;
            if (bc.fixed_flux()) rhs_bc += c * u_[a][fb];
            else diag_v -= c;
          } else {  // the ghost cell beyond the face's neighbour (fill_velocity_ghosts)
            const bool mirror = bc.type == GasFace::Wall || bc.type == GasFace::MassInflow;
            diag_v += mirror ? c : -c;  // u_ghost = 2 u_wall - u, or u_ghost = u
            if (bc.type == GasFace::Wall) rhs_bc += 2 * c * bc.wall_velocity[a];
          }
        }
      }
      row[0] = diag + diag_v;
      vs.diag_v[q] = diag_v;
      vs.rhs_bc[q] = rhs_bc;
      double rhs = Gn_[a][f] / dt + H_[a][f] + Sa[f] + mf * s_.gravity[a] -
                   ef * ((p_[f] - p_[f - sa]) / g_.h[a] + drive) + rhs_bc;
      if (bodies_) {  // Eq. 21: the body's share of the face moves with it
        const double al = blend(a)[f];
        for (int s = 0; s < kSlots; ++s) row[s] *= 1 - al;
        row[0] += al * mf / dt;
        rhs = (1 - al) * rhs + al * mf / dt * uobj(a)[f];
      }
      vs.rhs[q] = rhs;
      vs.u[q] = u_[a][f];  // the first guess: u^n
    }
    // The residual is mostly eps rho u / dt: relative to it, 1e-3 of the
    // SIMPLE tolerance is a velocity error that far below the one the
    // continuity residual allows (and 1e-13 at most, near round-off).
    const double rel = std::clamp(1e-3 * s_.tolerance, 1e-13, 1e-8);
    stats_.viscous_iterations += vs.sys->solve(vs.coef, vs.rhs, vs.u, rel, 0.0, true);
    if (slab_) {  // the neighbours across a cut: u* of the next slab
      for (std::size_t q = 0; q < nf; ++q) vs.ustar[vs.faces[q]] = vs.u[q];
      fill_slab(vs.ustar);
    }
    // eps V(u*) with the same stencil and boundary rules, added to H and div tau.
    for (std::size_t q = 0; q < nf; ++q) {
      const std::size_t f = vs.faces[q];
      const double ef = 0.5 * (eps_[f - sa] + eps_[f]);
      double ev = vs.rhs_bc[q] - vs.diag_v[q] * vs.u[q];
      for (int b = 0; b < D; ++b)
        for (int side = 0; side < 2; ++side) {
          const long nb = vs.neighbor[q * 2 * D + 2 * b + side];
          if (nb == -1) continue;  // beyond the domain's edge
          const double un = nb >= 0 ? vs.u[nb] : vs.ustar[f + (side ? 1 : -1) * g_.stride[b]];
          ev += ef * (mu + (b == a ? lambda : 0.0)) / (g_.h[b] * g_.h[b]) * un;
        }
      H_[a][f] += ev;
      divtau_[a][f] += ev / ef;
    }
  }
}

template void GasSolver<2>::implicit_viscous();
template void GasSolver<3>::implicit_viscous();

}  // namespace ibdem
