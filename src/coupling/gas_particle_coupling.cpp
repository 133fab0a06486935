#include "ibdem/coupling/gas_particle_coupling.hpp"

#include <algorithm>
#include <cmath>

#include "ibdem/coupling/drag/di_felice.hpp"

namespace ibdem {

namespace {

// Sphere volume: in 2-D scenes the particles are spheres in a slab.
inline double sphere_volume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

}  // namespace

template <int D>
GasParticleCoupling<D>::GasParticleCoupling(const GasGrid<D>& grid, double eps_floor)
    : g_(grid), eps_floor_(eps_floor) {
  eps_.assign(g_.total, 1.0);
}

// Hat weights on the grid of points lower + (j + shift) h along each axis
// (shift 0.5: cell centres, 0: faces); indices outside [lo, hi] are folded
// onto the nearest end, periodic axes wrap.
template <int D>
typename GasParticleCoupling<D>::Stencil GasParticleCoupling<D>::cell_stencil(const Vec<D>& x) const {
  std::array<std::array<int, 2>, D> j{};
  std::array<std::array<double, 2>, D> w{};
  for (int b = 0; b < D; ++b) {
    const double s = (x[b] - g_.lower[b]) / g_.h[b] - 0.5;
    const double j0 = std::floor(s);
    const double t = s - j0;
    const int n = g_.n[b];
    for (int k = 0; k < 2; ++k) {
      int jj = static_cast<int>(j0) + k;
      jj = g_.periodic[b] ? ((jj % n) + n) % n : std::clamp(jj, 0, n - 1);
      j[b][k] = jj;
      w[b][k] = k ? t : 1 - t;
    }
  }
  Stencil st;
  for (int c = 0; c < kCorners; ++c) {
    std::array<int, D> i{};
    double wc = 1;
    for (int b = 0; b < D; ++b) {
      const int k = (c >> b) & 1;
      i[b] = j[b][k];
      wc *= w[b][k];
    }
    st.idx[c] = g_.index(i);
    st.w[c] = wc;
  }
  return st;
}

template <int D>
typename GasParticleCoupling<D>::Stencil GasParticleCoupling<D>::face_stencil(const Vec<D>& x, int a) const {
  std::array<std::array<int, 2>, D> j{};
  std::array<std::array<double, 2>, D> w{};
  for (int b = 0; b < D; ++b) {
    const double s = (x[b] - g_.lower[b]) / g_.h[b] - (b == a ? 0.0 : 0.5);
    const double j0 = std::floor(s);
    const double t = s - j0;
    const int n = g_.n[b];
    for (int k = 0; k < 2; ++k) {
      int jj = static_cast<int>(j0) + k;
      if (g_.periodic[b])
        jj = ((jj % n) + n) % n;
      else if (b == a)
        jj = std::clamp(jj, 1, n - 1);  // the solved faces of component a
      else
        jj = std::clamp(jj, 0, n - 1);
      j[b][k] = jj;
      w[b][k] = k ? t : 1 - t;
    }
  }
  Stencil st;
  for (int c = 0; c < kCorners; ++c) {
    std::array<int, D> i{};
    double wc = 1;
    for (int b = 0; b < D; ++b) {
      const int k = (c >> b) & 1;
      i[b] = j[b][k];
      wc *= w[b][k];
    }
    st.idx[c] = g_.index(i);
    st.w[c] = wc;
  }
  return st;
}

template <int D>
const std::vector<double>& GasParticleCoupling<D>::void_fraction(const Particles<D>& p) {
  const std::size_t n = p.size();
  cell_w_.resize(n);
  face_w_.resize(n);
  std::vector<double> vp(g_.total, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_w_[i] = cell_stencil(p.x[i]);
    for (int a = 0; a < D; ++a) face_w_[i][a] = face_stencil(p.x[i], a);
    const double v = sphere_volume(p.radius[i]);
    for (int c = 0; c < kCorners; ++c) vp[cell_w_[i].idx[c]] += cell_w_[i].w[c] * v;
  }
  const double vc = g_.cell_volume();
  floored_ = 0;
  min_raw_ = 1;
  for (std::size_t c : g_.interior()) {
    const double e = 1 - vp[c] / vc;  // Eq. 14
    min_raw_ = std::min(min_raw_, e);
    if (e < eps_floor_) ++floored_;
    eps_[c] = std::max(e, eps_floor_);
  }
  return eps_;
}

template <int D>
void GasParticleCoupling<D>::deposit_drag(const Particles<D>& p, GasSolver<D>& gas) {
  const std::size_t n = p.size();
  beta_.resize(n);
  v_dep_.resize(n);
  const double mu = gas.settings().viscosity;
  const auto& eps = gas.void_fraction();  // eps = eps_e without bodies (Eq. 20)
  const auto& rho = gas.density();
#pragma omp parallel for schedule(static) num_threads(gas.settings().threads)
  for (std::size_t i = 0; i < n; ++i) {
    const double e = gather(cell_w_[i], eps), r = gather(cell_w_[i], rho);
    Vec<D> slip;
    for (int a = 0; a < D; ++a) slip[a] = gather(face_w_[i][a], gas.velocity(a)) - p.v[i][a];
    beta_[i] = drag::DiFelice::beta(r, mu, 2 * p.radius[i], e, norm(slip));  // Eqs. 3, 5
    v_dep_[i] = p.v[i];
  }
  const double inv_v = 1 / g_.cell_volume();
  for (int a = 0; a < D; ++a) {
    auto& B = gas.drag_coefficient()[a];
    auto& S = gas.drag_source()[a];
    std::fill(B.begin(), B.end(), 0.0);
    std::fill(S.begin(), S.end(), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& st = face_w_[i][a];
      for (int c = 0; c < kCorners; ++c) {
        const double wb = st.w[c] * beta_[i] * inv_v;  // Eq. 11 with the particle's weight
        B[st.idx[c]] += wb;
        S[st.idx[c]] += wb * v_dep_[i][a];
      }
    }
  }
}

template <int D>
void GasParticleCoupling<D>::particle_forces(const Particles<D>& p, const GasSolver<D>& gas,
                                             std::vector<Vec<D>>& force) {
  const std::size_t n = p.size();
  force.resize(n);
  drag_.resize(n);
#pragma omp parallel for schedule(static) num_threads(gas.settings().threads)
  for (std::size_t i = 0; i < n; ++i) {
    const double vp = sphere_volume(p.radius[i]);
    for (int a = 0; a < D; ++a) {
      const auto& st = face_w_[i][a];
      const double u = gather(st, gas.velocity(a));
      drag_[i][a] = beta_[i] * (u - v_dep_[i][a]);  // eps f_d
      // Eq. 3: -v_p grad p + v_p div tau + eps f_d
      force[i][a] = vp * (-gather(st, gas.pressure_gradient(a)) + gather(st, gas.stress_divergence(a))) + drag_[i][a];
    }
  }
}

template <int D>
std::array<std::vector<double>, D> GasParticleCoupling<D>::gas_drag_field(const GasSolver<D>& gas) const {
  std::array<std::vector<double>, D> F;
  for (int a = 0; a < D; ++a) {
    F[a].assign(g_.total, 0.0);
    const auto& B = gas.drag_coefficient()[a];
    const auto& S = gas.drag_source()[a];
    const auto& u = gas.velocity(a);
    for (std::size_t f = 0; f < g_.total; ++f) F[a][f] = B[f] * u[f] - S[f];  // F*_fp, Eq. 11
  }
  return F;
}

template class GasParticleCoupling<2>;
template class GasParticleCoupling<3>;

}  // namespace ibdem
