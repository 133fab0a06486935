// The gas step (procedure steps 4-8), set-up and boundary ghosts. The
// momentum terms are in momentum_terms.cpp, the pressure correction in
// pressure_correction.cpp.
#include "ibdem/gas/gas_solver.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gas_internal.hpp"
#include "ibdem/ibm/solid_fraction.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

template <int D>
GasSolver<D>::GasSolver(std::shared_ptr<const GasGhostExchange<D>> slab, GasSettings settings,
                        std::array<GasBoundary, 2 * D> bc, bool bodies)
    : GasSolver(slab->local(), [&] {
        settings.linear_ranks.local_rows = slab->divided();
        return settings;
      }(), bc, bodies, slab) {}

template <int D>
GasSolver<D>::GasSolver(GasGrid<D> grid, GasSettings settings, std::array<GasBoundary, 2 * D> bc, bool bodies)
    : GasSolver(std::move(grid), std::move(settings), bc, bodies, nullptr) {}

template <int D>
GasSolver<D> GasSolver<D>::output_mirror(GasGrid<D> whole, GasSettings settings, std::array<GasBoundary, 2 * D> bc,
                                         bool bodies) {
  settings.linear_ranks = {};
  return GasSolver(std::move(whole), std::move(settings), bc, bodies, nullptr, false);
}

template <int D>
GasSolver<D>::GasSolver(GasGrid<D> grid, GasSettings settings, std::array<GasBoundary, 2 * D> bc, bool bodies,
                        std::shared_ptr<const GasGhostExchange<D>> slab, bool systems)
    : g_(std::move(grid)), s_(std::move(settings)), bc_(bc), bodies_(bodies) {
  if (slab && slab->divided()) slab_ = std::move(slab);
  nd_ = slab_ ? slab_->whole().n : g_.n;
  if (slab_) {
    const int ax = slab_->axis();
    cut_lo_[ax] = slab_->cut_below();
    cut_hi_[ax] = slab_->cut_above();
  }
  domain_cells_ = 1;
  for (int a = 0; a < D; ++a) domain_cells_ *= nd_[a];
  k_ = s_.molar_mass / (kGasConstant * s_.temperature);  // Eq. 12
  rho0_ = k_ * s_.pressure;
  for (int a = 0; a < D; ++a) {
    if (g_.periodic[a]) bc_[2 * a].type = bc_[2 * a + 1].type = GasFace::Periodic;
    if (!g_.periodic[a] && nd_[a] < 2)
      throw InputError("[gas] cells: a non-periodic axis needs at least 2 cells");
  }
  const std::size_t T = g_.total;
  // fprime_ and uf_ exist only with bodies.
  for (auto* f : {&p_, &rho_, &eps_, &eps_old_, &mass_, &mass_old_, &resid_, &pstar_, &dp_, &dp0_, &zero_}) f->assign(T, 0.0);
  for (int a = 0; a < D; ++a) {
    for (auto* f : {&u_[a], &G_[a], &Gn_[a], &H_[a], &gradp_[a], &divtau_[a], &dfac_[a]}) f->assign(T, 0.0);
    if (bodies_)
      for (auto* f : {&fprime_[a], &uf_[a]}) f->assign(T, 0.0);
  }
  cells_ = g_.interior();
  make_solved_faces();
  // The pressure correction's unknowns: the domain's cells (this rank's
  // share of them, its cells in storage order, when divided).
  StructBox<D> box;
  for (int a = 0; a < D; ++a) {
    box.hi[a] = nd_[a] - 1;
    box.periodic[a] = g_.periodic[a];
  }
  const std::size_t N = cells_.size();
  pwarm_.assign(N, 0.0);
  if (!systems) {  // an output mirror: the state's fields, not a step's scratch
    for (auto* f : {&zero_, &dp_, &dp0_}) std::vector<double>().swap(*f);
    return;
  }
  pcoef_.assign(N * StructSystem<D>::kSlots, 0.0);
  prhs_.assign(N, 0.0);
  psol_.assign(N, 0.0);
  psys_ = make_struct_system<D>(s_.linear_solver, box, s_.threads, SystemKind::General, s_.linear_ranks);
  if (s_.implicit_viscous) make_viscous_systems();
}

// Faces whose momentum is solved: interior faces (a face on a cut is the
// upper slab's), the periodic faces 0..n-1, and pressure-boundary faces.
template <int D>
void GasSolver<D>::make_solved_faces() {
  for (int a = 0; a < D; ++a) {
    for (std::size_t c : cells_) {
      const int i = g_.coords(c)[a];
      if (g_.periodic[a] || cut_lo_[a] || i > 0 || bc_[2 * a].type == GasFace::Pressure) solved_[a].push_back(c);
      if (!g_.periodic[a] && !cut_hi_[a] && i == g_.n[a] - 1 && bc_[2 * a + 1].type == GasFace::Pressure)
        solved_[a].push_back(c + g_.stride[a]);
    }
    std::sort(solved_[a].begin(), solved_[a].end());
  }
}

template <int D>
void GasSolver<D>::sum_ranks(double* v, int n) const {
  if (slab_) MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_SUM, s_.linear_ranks.comm);
}

template <int D>
double GasSolver<D>::max_ranks(double v) const {
  if (slab_) MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, s_.linear_ranks.comm);
  return v;
}

template <int D>
int GasSolver<D>::rank_of_max(double v) const {
  if (!slab_) return 0;
  struct {
    double v;
    int rank;
  } mine{std::isnan(v) ? HUGE_VAL : v, 0};
  MPI_Comm_rank(s_.linear_ranks.comm, &mine.rank);
  MPI_Allreduce(MPI_IN_PLACE, &mine, 1, MPI_DOUBLE_INT, MPI_MAXLOC, s_.linear_ranks.comm);
  return mine.rank;
}

// The faces of component a that are unknowns of the viscous predictor:
// the interior faces (1..n-1 along a walled axis, 0..n-1 along a periodic
// one) of every interior cell row.
template <int D>
void GasSolver<D>::make_viscous_systems() {
  for (int a = 0; a < D; ++a) {
    ViscousSystem& vs = visc_[a];
    StructBox<D> box;  // the domain's faces (domain indices)
    for (int b = 0; b < D; ++b) {
      box.lo[b] = b == a && !g_.periodic[a] ? 1 : 0;
      box.hi[b] = b == a && !g_.periodic[a] ? nd_[a] - 1 : nd_[b] - 1;
      box.periodic[b] = g_.periodic[b];
    }
    bool empty = false;
    for (int b = 0; b < D; ++b) empty = empty || box.hi[b] < box.lo[b];
    if (empty) continue;
    // This slab's share of them (slab indices; all of them undivided): the
    // faces of its cells, a face on a cut being the upper slab's. A
    // neighbour beyond the share's edge along a cut is on another rank (-2).
    StructBox<D> mine = box;
    for (int b = 0; b < D; ++b) {
      mine.lo[b] = std::max(box.lo[b], g_.first[b]) - g_.first[b];
      mine.hi[b] = std::min(box.hi[b], g_.first[b] + g_.n[b] - 1) - g_.first[b];
      mine.periodic[b] = wraps(b);
    }
    const std::size_t n = mine.size();
    vs.faces.resize(n);
    vs.neighbor.assign(n * 2 * D, -1);
    for (std::size_t q = 0; q < n; ++q) {
      const std::array<int, D> c = mine.coords(q);
      std::array<int, D> cell{};
      for (int b = 0; b < D; ++b) cell[b] = c[b] + mine.lo[b];
      vs.faces[q] = g_.index(cell);
      for (int b = 0; b < D; ++b)
        for (int side = 0; side < 2; ++side) {
          long nb = mine.neighbor(q, b, side ? 1 : -1);
          if (nb < 0 && cut(b, side) && cell[b] == (side ? mine.hi[b] : mine.lo[b])) nb = -2;
          vs.neighbor[q * 2 * D + 2 * b + side] = nb;
        }
    }
    if (slab_) vs.ustar.assign(g_.total, 0.0);
    for (auto* v : {&vs.rhs, &vs.u, &vs.diag_v, &vs.rhs_bc}) v->assign(n, 0.0);
    vs.coef.assign(n * StructSystem<D>::kSlots, 0.0);
    vs.sys = make_struct_system<D>(s_.linear_solver, box, s_.threads, SystemKind::DiagonallyDominant, s_.linear_ranks);
  }
}

template <int D>
GasSolver<D>::~GasSolver() = default;
template <int D>
GasSolver<D>::GasSolver(GasSolver&&) noexcept = default;
template <int D>
GasSolver<D>& GasSolver<D>::operator=(GasSolver&&) noexcept = default;

template <int D>
void GasSolver<D>::initialize(const std::vector<double>& eps_e) {
  // Hydrostatic start (discrete, so that the gas at rest stays at rest):
  // p_i - p_{i-1} = g h (rho_i + rho_{i-1}) / 2 along each walled axis,
  // with p = `pressure` in the top cell.
  for (std::size_t c : cells_) {
    const auto i = g_.coords(c);
    double p = s_.pressure;
    for (int a = 0; a < D; ++a) {
      const double gk = s_.gravity[a] * g_.h[a] * k_ / 2;
      if (g_.periodic[a] || gk == 0) continue;
      const double r = (1 + gk) / (1 - gk);  // p_i / p_{i-1}
      const int ia = domain_index(a, i[a]);
      const int from_top = gk < 0 ? ia - (nd_[a] - 1) : ia;
      p *= std::pow(r, from_top);
    }
    p_[c] = p;
    eps_[c] = eps_e[c];
  }
  fill_cell_ghosts(eps_, false);
  eps_old_ = eps_;
  fill_cell_ghosts(p_, true);
  for (std::size_t k = 0; k < p_.size(); ++k) rho_[k] = k_ * p_[k];
  for (std::size_t c : cells_) mass_[c] = eps_[c] * rho_[c];
  mass_old_ = mass_;
  for (int a = 0; a < D; ++a) std::fill(G_[a].begin(), G_[a].end(), 0.0);
  apply_flux_boundaries(G_);
  pstar_ = p_;
  finish_step(false);
  steps_ = 0;
  initialized_ = true;
}

template <int D>
double GasSolver<D>::total_mass() const {
  double m = 0;
  for (std::size_t c : cells_) m += mass_[c];
  sum_ranks(&m, 1);
  return m * g_.cell_volume();
}

// ---- boundary ghosts -------------------------------------------------------

template <int D>
double GasSolver<D>::ramp_fraction(double ramp_time) const {
  if (ramp_time <= 0) return 1.0;
  const double t = initialized_ ? (steps_ + 1) * s_.dt : 0.0;  // the end of the step being computed; initialize() sees 0
  return std::min(1.0, t / ramp_time);
}

template <int D>
double GasSolver<D>::boundary_pressure(const GasBoundary& bc) const {
  return s_.pressure + (bc.pressure - s_.pressure) * ramp_fraction(bc.ramp_time);
}

template <int D>
void GasSolver<D>::fill_cell_ghosts(std::vector<double>& f, bool pressure_bc, const std::vector<double>* base) const {
  constexpr int G = GasGrid<D>::kGhost;
  for (int b = 0; b < D; ++b) {
    const int n = g_.n[b];
    for (int side = 0; side < 2; ++side) {
      if (cut(b, side)) continue;  // fill_slab below
      const GasBoundary& bc = bc_[2 * b + side];
      for (int k = 1; k <= G; ++k) {
        const int ghost = side == 0 ? -k : n - 1 + k;
        int src;
        if (g_.periodic[b])
          src = side == 0 ? n - k : k - 1;
        else
          src = side == 0 ? k - 1 : n - k;  // mirror
        const bool fixed_p = pressure_bc && bc.type == GasFace::Pressure;
        const double pb = fixed_p ? boundary_pressure(bc) : 0.0;
        detail::for_each_in_plane(g_, b, ghost, [&](std::size_t idx) {
          const std::size_t s = idx + (src - ghost) * g_.stride[b];
          f[idx] = fixed_p ? (base ? (*base)[idx] : 2 * pb) - f[s] : f[s];
        });
      }
    }
  }
  fill_slab(f);
}

template <int D>
void GasSolver<D>::wrap_ghost_planes(std::vector<double>& f) const {
  constexpr int G = GasGrid<D>::kGhost;
  for (int b = 0; b < D; ++b) {
    if (!wraps(b)) continue;
    const int n = g_.n[b];
    const std::ptrdiff_t sb = g_.stride[b];
    for (int k = 1; k <= G; ++k) {
      detail::for_each_in_plane(g_, b, -k, [&](std::size_t idx) { f[idx] = f[idx + n * sb]; });
      detail::for_each_in_plane(g_, b, n - 1 + k, [&](std::size_t idx) { f[idx] = f[idx - n * sb]; });
    }
  }
  fill_slab(f);
}

template <int D>
void GasSolver<D>::wrap_particle_fields() {
  for (int a = 0; a < D; ++a) {
    wrap_ghost_planes(gradp_[a]);
    wrap_ghost_planes(divtau_[a]);
    if (bodies_) wrap_ghost_planes(uf_[a]);
  }
}

template <int D>
void GasSolver<D>::rescale_blend() {
  rescale_ = false;
  if (!bodies_ || !s_.implicit_viscous) return;
  double inv_h2 = 0;
  for (int a = 0; a < D; ++a) inv_h2 += 1 / (g_.h[a] * g_.h[a]);
  const double r = s_.dt / viscous_diffusion_limit(s_.viscosity, s_.bulk_viscosity, rho0_, inv_h2);
  if (!(r > 1)) return;
  rescale_ = true;
  for (int a = 0; a < D; ++a) {
    const auto& al = alpha(a);
    auto& out = alpha_eff_[a];
    out.resize(al.size());
    for (std::size_t k = 0; k < al.size(); ++k) out[k] = al[k] * r / (1 - al[k] + al[k] * r);
  }
}

template <int D>
void GasSolver<D>::interstitial_drag() {
  interstitial_ = bodies_ && s_.interstitial_at_bodies && in_.drag_coefficient && in_.drag_source;
  if (!interstitial_) return;
  for (int a = 0; a < D; ++a) {
    const std::ptrdiff_t sa = g_.stride[a];
    const auto &B0 = (*in_.drag_coefficient)[a], &S0 = (*in_.drag_source)[a];
    const auto &al = alpha(a), &bl = blend(a), &U = uobj(a);
    auto &c = ufc_[a], &e = ufo_[a], &Bi = Bi_[a], &Si = Si_[a];
    c.assign(g_.total, 1.0);
    e.assign(g_.total, 0.0);
    Bi = B0;
    Si = S0;
    for (std::size_t f : solved_[a]) {
      const double ef = 0.5 * (eps_[f - sa] + eps_[f]);
      const double ag = std::min(al[f], kRealVoidAlphaCap);  // as the coupling's Eq. 20
      const double fluid = (1 - ag) * std::clamp((ef - ag) / (1 - ag), s_.void_floor, 1.0);  // eps_e - alpha, floored
      // Eq. 16 with u = G / (eps_e rho) = (1 - alpha) u* + alpha U (Eq. 21):
      // u_f = (eps_e u - alpha U) / (eps_e - alpha) = c u* + e.
      c[f] = ef * (1 - bl[f]) / fluid;
      e[f] = (ef * bl[f] - ag) * U[f] / fluid;
      Bi[f] = B0[f] * c[f];
      Si[f] = S0[f] - B0[f] * e[f];
    }
  }
}

template <int D>
void GasSolver<D>::fill_velocity_ghosts(std::array<std::vector<double>, D>& u) const {
  constexpr int G = GasGrid<D>::kGhost;
  for (int a = 0; a < D; ++a) {
    auto& f = u[a];
    for (int b = 0; b < D; ++b) {
      const int n = g_.n[b];
      const std::ptrdiff_t sb = g_.stride[b];
      for (int side = 0; side < 2; ++side) {
        if (cut(b, side)) continue;  // fill_slab below
        const GasBoundary& bc = bc_[2 * b + side];
        if (b == a) {
          // Normal component: faces 0..n are real; ghosts -1, -2 and n+1.
          const int last = side == 0 ? G : G - 1;
          for (int k = 1; k <= last; ++k) {
            const int ghost = side == 0 ? -k : n + k;
            const int bface = side == 0 ? 0 : n;
            detail::for_each_in_plane(g_, b, ghost, [&](std::size_t idx) {
              if (g_.periodic[b]) {
                f[idx] = f[idx + (side == 0 ? n : -n) * sb];
                return;
              }
              const std::size_t fb = idx + (bface - ghost) * sb;
              const std::size_t mirror = idx + 2 * (bface - ghost) * sb;
              f[idx] = bc.fixed_flux() ? 2 * f[fb] - f[mirror] : f[fb];
            });
          }
          if (wraps(b) && side == 1)
            detail::for_each_in_plane(g_, b, n, [&](std::size_t idx) { f[idx] = f[idx - n * sb]; });
        } else {
          // Tangential component: ghost cells mirror the interior about the face.
          const double uw = bc.type == GasFace::Wall ? bc.wall_velocity[a] : 0.0;
          for (int k = 1; k <= G; ++k) {
            const int ghost = side == 0 ? -k : n - 1 + k;
            int src = g_.periodic[b] ? (side == 0 ? n - k : k - 1) : (side == 0 ? k - 1 : n - k);
            detail::for_each_in_plane(g_, b, ghost, [&](std::size_t idx) {
              const double v = f[idx + (src - ghost) * sb];
              switch (bc.type) {
                case GasFace::Periodic: f[idx] = v; break;
                case GasFace::Wall: f[idx] = 2 * uw - v; break;      // u = u_wall on the face
                case GasFace::MassInflow: f[idx] = -v; break;        // no tangential inflow
                case GasFace::Slip: f[idx] = v; break;               // zero shear
                case GasFace::Outflow:
                case GasFace::Pressure:                              // zero gradient
                  f[idx] = f[idx + ((side == 0 ? 0 : n - 1) - ghost) * sb];
                  break;
              }
            });
          }
        }
      }
    }
    fill_slab(f);
  }
}

template <int D>
void GasSolver<D>::apply_flux_boundaries(std::array<std::vector<double>, D>& G) const {
  for (int a = 0; a < D; ++a) {
    const int n = g_.n[a];
    const std::ptrdiff_t sa = g_.stride[a];
    if (g_.periodic[a]) {
      if (!wraps(a)) continue;  // divided: fill_slab below
      // Every component wraps along a periodic axis (face n is face 0).
      for (int c = 0; c < D; ++c)
        for (int ghost : {-2, -1, n, n + 1}) {
          const std::ptrdiff_t shift = (ghost < 0 ? n : -n) * sa;
          detail::for_each_in_plane(g_, a, ghost, [&](std::size_t idx) { G[c][idx] = G[c][idx + shift]; });
        }
      continue;
    }
    for (int side = 0; side < 2; ++side) {
      if (cut(a, side)) continue;
      const GasBoundary& bc = bc_[2 * a + side];
      const int face = side == 0 ? 0 : n;
      const double inward = side == 0 ? 1.0 : -1.0;
      const double ramp = ramp_fraction(bc.ramp_time);
      detail::for_each_in_plane(g_, a, face, [&](std::size_t idx) {
        switch (bc.type) {
          case GasFace::Wall:
          case GasFace::Slip: G[a][idx] = 0; break;
          case GasFace::MassInflow:  // through the gas's part of the face (Eq. 21 with a fixed body)
            G[a][idx] = inward * rho0_ * bc.velocity * ramp * (in_.solid_fraction ? 1 - alpha(a)[idx] : 1.0);
            break;
          case GasFace::Outflow: G[a][idx] = G[a][idx + (side == 0 ? sa : -sa)]; break;
          default: break;  // Pressure: solved
        }
      });
    }
  }
  for (int c = 0; c < D; ++c) fill_slab(G[c]);
}

// ---- the step --------------------------------------------------------------

template <int D>
const GasStepStats& GasSolver<D>::step(const GasStepInput<D>& in) {
  using Clock = std::chrono::steady_clock;
  if (!in.void_fraction) throw std::logic_error("GasSolver::step: no void fraction");
  if (!psys_) throw std::logic_error("GasSolver::step: an output mirror does not step");
  if (bodies_ != (in.solid_fraction != nullptr) || (in.solid_fraction != nullptr) != (in.object_velocity != nullptr))
    throw std::logic_error("GasSolver::step: body inputs must match the solver's construction");
  in_ = in;
  rescale_blend();
  interstitial_ = false;
  const std::vector<double>& eps_e = *in.void_fraction;
  stats_ = {};
  eps_old_ = eps_;
  mass_old_ = mass_;
  for (std::size_t c : cells_) eps_[c] = eps_e[c];
  fill_cell_ghosts(eps_, false);
  interstitial_drag();
  for (int a = 0; a < D; ++a) Gn_[a] = G_[a];

  auto t0 = Clock::now();
  momentum_terms();  // 4. H^n of Eq. 22
  update_drive();
  tm_.momentum += std::chrono::duration<double>(Clock::now() - t0).count();

  pstar_ = p_;
  fill_cell_ghosts(pstar_, true);
  // dp = p* - p^n: 0 inside; in the ghosts of a fixed-pressure face, what a
  // boundary pressure that moved since p^n's ghosts were set adds.
  for (std::size_t k = 0; k < dp_.size(); ++k) dp0_[k] = dp_[k] = pstar_[k] - p_[k];
  for (int it = 0;; ++it) {
    t0 = Clock::now();
    predict_fluxes();                    // 4. G* from p* (Eq. A6)
    stats_.residual = continuity_residual();  // 8. Eq. A1
    tm_.update += std::chrono::duration<double>(Clock::now() - t0).count();
    // At least one correction: the pressure must be implicit, or sound
    // waves (c dt / h of order 1-10 here) grow from round-off.
    if ((it > 0 && stats_.residual <= s_.tolerance) || it >= s_.max_iterations) break;
    stats_.linear_iterations += correct_pressure();  // 5-6. Eq. A10, p = p* + p'
    ++stats_.iterations;
  }
  if (!(stats_.residual <= s_.divergence_residual)) report_divergence();
  t0 = Clock::now();
  finish_step(true);  // 7, 9. the new state
  tm_.update += std::chrono::duration<double>(Clock::now() - t0).count();
  ++steps_;
  in_ = {};  // the inputs belong to the caller
  check_finite();
  return stats_;
}

template <int D>
void GasSolver<D>::update_drive() {
  if (s_.drive_axis < 0) return;
  // The uniform pressure gradient that brings the mean mass flux along the
  // drive axis to rho_0 U in this step (the flux a momentum update without
  // it would give, minus the target, over what a unit gradient removes).
  // With immersed bodies the mean is over the gas side, each face weighted
  // by 1 - alpha (Eq. 21: the body's part of a face carries its own
  // velocity, not the gas's): U is the superficial velocity in a pipe, not
  // over the whole box around it.
  const int a = s_.drive_axis;
  const bool ibm = bodies_;
  const auto &Ba = B(a), &Sa = S(a);
  const double dt = s_.dt, ha = g_.h[a];
  const std::ptrdiff_t sa = g_.stride[a];
  double free_flux = 0, per_gradient = 0, open = 0;
  for (std::size_t f : solved_[a]) {
    const double ef = 0.5 * (eps_[f - sa] + eps_[f]);
    const double rf = 0.5 * (rho_[f - sa] + rho_[f]);
    const double d = 1 / (1 + dt * Ba[f] / (ef * rf));
    const double base = Gn_[a][f] + dt * (H_[a][f] + Sa[f] + ef * rf * s_.gravity[a]) -
                        dt * ef * (p_[f] - p_[f - sa]) / ha;
    const double w = ibm ? 1 - alpha(a)[f] : 1.0;
    free_flux += w * d * base;
    per_gradient += w * d * dt * ef;
    open += w;
  }
  double sums[3] = {free_flux, per_gradient, open};
  sum_ranks(sums, 3);
  free_flux = sums[0];
  per_gradient = sums[1];
  open = sums[2];
  // [gas.drive] ramp_time: U rises linearly from 0, as a mass inflow's ramp does.
  const double target = rho0_ * s_.drive_velocity * ramp_fraction(s_.drive_ramp_time) * open;
  drive_dpdx_ = open > 0 ? (free_flux - target) / per_gradient : 0.0;
}

template <int D>
void GasSolver<D>::predict_fluxes() {
  const double dt = s_.dt;
  const bool ibm = bodies_;
  for (int a = 0; a < D; ++a) {
    const std::ptrdiff_t sa = g_.stride[a];
    const auto &Ba = B(a), &Sa = S(a);
    const double ha = g_.h[a], ga = s_.gravity[a];
    const double drive = a == s_.drive_axis ? drive_dpdx_ : 0.0;
    const auto& faces = solved_[a];
    const std::ptrdiff_t nf = static_cast<std::ptrdiff_t>(faces.size());
#pragma omp parallel for schedule(static) num_threads(s_.threads)
    for (std::ptrdiff_t q = 0; q < nf; ++q) {
      const std::size_t f = faces[q];
      const double ef = 0.5 * (eps_[f - sa] + eps_[f]);
      const double rf = 0.5 * k_ * (pstar_[f - sa] + pstar_[f]);  // Eq. 12 at p*
      const double mf = ef * rf;
      const double d = 1 / (1 + dt * Ba[f] / mf);  // semi-implicit drag
      // Eq. A6 (momentum with the current pressure), gravity at p* so that
      // a gas at rest in hydrostatic balance stays at rest.
      const double base = Gn_[a][f] + dt * (H_[a][f] + Sa[f] + mf * ga) -
                          dt * ef * ((p_[f] - p_[f - sa] + (dp_[f] - dp_[f - sa])) / ha + drive);
      if (ibm) {
        // Eqs. 21 + 24: G^{n+1} = (1 - alpha) G* + alpha eps_e rho U_obj, with
        // G* = d base the flux without the body (its drag at u_f = G* / (eps_e rho)).
        // Eq. 16 inverted: u = (1 - alpha) u_f + alpha U_obj at the face, so
        // u_f = G* / (eps_e rho), with no division by eps_e - alpha; the
        // particles feel u_f, the gas its drag at u_f, and the virtual force
        // is f' = (G^{n+1} - G*) / dt = alpha eps_e rho (U_obj - u_f) / dt (Eq. 24).
        const double al = blend(a)[f], U = uobj(a)[f];
        const double gstar = d * base;
        G_[a][f] = (1 - al) * gstar + al * mf * U;
        uf_[a][f] = interstitial_ ? ufc_[a][f] * gstar / mf + ufo_[a][f] : gstar / mf;  // Eq. 16
        fprime_[a][f] = al * (mf * U - gstar) / dt;
        dfac_[a][f] = (1 - al) * d * ef * dt / ha;  // dG / d(p_L - p_U)
      } else {
        G_[a][f] = d * base;
        dfac_[a][f] = d * ef * dt / ha;
      }
    }
    if (wraps(a))  // face n is face 0
      detail::for_each_in_plane(g_, a, g_.n[a], [&](std::size_t idx) { dfac_[a][idx] = dfac_[a][idx - g_.n[a] * sa]; });
    else if (slab_ && a == slab_->axis())
      fill_slab(dfac_[a]);  // face n on a cut is the next slab's face 0
  }
  apply_flux_boundaries(G_);
}

template <int D>
double GasSolver<D>::continuity_residual() {
  const double dt = s_.dt;
  double worst = 0;
  const std::ptrdiff_t nc = static_cast<std::ptrdiff_t>(cells_.size());
#pragma omp parallel for schedule(static) reduction(max : worst) num_threads(s_.threads)
  for (std::ptrdiff_t q = 0; q < nc; ++q) {
    const std::size_t c = cells_[q];
    double div = 0;
    for (int a = 0; a < D; ++a) div += (G_[a][c + g_.stride[a]] - G_[a][c]) / g_.h[a];
    // Eq. A1 with Eq. A8: eps_e^{n+1} rho(p*) - (eps_e rho)^n + dt div G*
    const double r = (eps_[c] * k_ * p_[c] - mass_old_[c]) + eps_[c] * k_ * dp_[c] + dt * div;
    resid_[c] = r;
    worst = std::max(worst, std::abs(r) / mass_old_[c]);
  }
  return max_ranks(worst);
}

template <int D>
void GasSolver<D>::finish_step(bool advance_mass) {
  const double dt = s_.dt;
  // Eq. A1 with the converged fluxes: every cell conserves its mass.
  for (std::size_t c : cells_) {
    double div = 0;
    for (int a = 0; a < D; ++a) div += (G_[a][c + g_.stride[a]] - G_[a][c]) / g_.h[a];
    if (advance_mass) mass_[c] = mass_old_[c] - dt * div;
    rho_[c] = mass_[c] / eps_[c];
    p_[c] = rho_[c] / k_;  // Eq. 12
  }
  fill_cell_ghosts(p_, true);
  for (std::size_t k = 0; k < p_.size(); ++k) rho_[k] = k_ * p_[k];
  // Velocities u = G / (eps_e rho) on the real faces.
  for (int a = 0; a < D; ++a) {
    const std::ptrdiff_t sa = g_.stride[a];
    const int n = g_.n[a];
    for (std::size_t c : cells_) {
      const auto i = g_.coords(c)[a];
      auto set = [&](std::size_t f) {
        const double mf = 0.25 * (eps_[f - sa] + eps_[f]) * (rho_[f - sa] + rho_[f]);
        u_[a][f] = G_[a][f] / mf;
      };
      set(c);
      if (i == n - 1) set(c + sa);
    }
  }
  fill_velocity_ghosts(u_);
  // Pressure gradient at the faces (Eq. 3's grad p), with the drive's.
  for (int a = 0; a < D; ++a) {
    const std::ptrdiff_t sa = g_.stride[a];
    const double drive = a == s_.drive_axis ? drive_dpdx_ : 0.0;
    for (std::size_t f : solved_[a]) gradp_[a][f] = (p_[f] - p_[f - sa]) / g_.h[a] + drive;
  }
  wrap_particle_fields();
  // Convective CFL number of the explicit terms.
  double worst = 0;
  std::size_t where = cells_[0];
  for (std::size_t c : cells_) {
    double cfl = 0;
    for (int a = 0; a < D; ++a)
      cfl += std::max(std::abs(u_[a][c]), std::abs(u_[a][c + g_.stride[a]])) * dt / g_.h[a];
    if (cfl > worst) {
      worst = cfl;
      where = c;
    }
  }
  const double mine = worst;
  worst = max_ranks(worst);
  stats_.max_cfl = worst;
  if (worst > 1.0 && steps_ > 0) {
    std::ostringstream m;
    m << "gas step " << steps_ + 1 << ": the convective CFL number reached " << worst << " in cell (";
    if (mine == worst) {
      const auto i = g_.coords(where);
      for (int a = 0; a < D; ++a) m << (a ? ", " : "") << domain_index(a, i[a]);
    } else {
      m << "on another rank";
    }
    m << "); the explicit momentum terms are unstable above 1: lower [gas] time_step below "
      << dt / worst << " s";
    throw RunError(m.str());
  }
}

template <int D>
void GasSolver<D>::report_divergence() const {
  std::size_t where = cells_.front();
  double worst = -1;
  for (std::size_t c : cells_) {
    const double r = std::abs(resid_[c]) / mass_old_[c];
    if (!(r <= worst)) {  // NaN wins
      worst = r;
      where = c;
      if (std::isnan(r)) break;
    }
  }
  std::ostringstream m;
  const auto i = g_.coords(where);
  const int owner = rank_of_max(worst);
  int me = 0;
  if (slab_) MPI_Comm_rank(s_.linear_ranks.comm, &me);
  m << "gas step " << steps_ + 1 << ": the SIMPLE loop did not converge (continuity residual " << stats_.residual
    << " after " << stats_.iterations << " pressure corrections, above [gas] divergence_residual = "
    << s_.divergence_residual << "); worst in cell (";
  if (owner == me) {
    for (int a = 0; a < D; ++a) m << (a ? ", " : "") << domain_index(a, i[a]);
    m << ") with p = " << p_[where] << " Pa, eps = " << eps_[where];
  } else {
    m << "on rank " << owner << ")";
  }
  m << ". Likely causes: a gas time step too large for the pressure waves or the drag (lower [gas] time_step), "
       "a body moving too far per step, or boundary pressures far apart; raising [gas] max_iterations helps only "
       "a slowly converging loop";
  throw RunError(m.str());
}

template <int D>
void GasSolver<D>::check_finite() const {
  std::size_t bad = 0;
  bool found = false;
  for (std::size_t c : cells_) {
    bool ok = std::isfinite(p_[c]) && p_[c] > 0;
    for (int a = 0; a < D; ++a) ok = ok && std::isfinite(u_[a][c]);
    if (!ok) {
      bad = c;
      found = true;
      break;
    }
  }
  if (!(max_ranks(found ? 1.0 : 0.0) > 0)) return;  // every rank decides alike
  std::ostringstream m;
  m << "gas step " << steps_ << ": non-finite or non-positive gas state in cell (";
  if (!found) {
    m << "on another rank)";
    throw RunError(m.str());
  }
  const auto i = g_.coords(bad);
  for (int a = 0; a < D; ++a) m << (a ? ", " : "") << domain_index(a, i[a]);
  m << "): p = " << p_[bad];
  for (int a = 0; a < D; ++a) m << ", u" << "xyz"[a] << " = " << u_[a][bad];
  throw RunError(m.str());
}

template <int D>
long GasSolver<D>::linear_fallbacks() const {
  long n = psys_ ? psys_->fallbacks() : 0;
  for (const auto& v : visc_)
    if (v.sys) n += v.sys->fallbacks();
  return n;
}

template class GasSolver<2>;
template class GasSolver<3>;

}  // namespace ibdem
