#include "ibdem/coupling/gas_particle_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ibdem/ibm/solid_fraction.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/mpi_env.hpp"


namespace ibdem {

namespace {

// Sphere volume: in 2-D scenes the particles are spheres in a slab.
inline double sphere_volume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

}  // namespace

template <int D>
GasParticleCoupling<D>::GasParticleCoupling(const GasGrid<D>& grid, drag::DragModel drag, double eps_floor,
                                            void2d::Model void_2d, atbodies::Model at_bodies)
    : g_(grid), law_(drag), eps_floor_(eps_floor), hoomans_(D == 2 && void_2d == void2d::Model::Hoomans),
      cells_(grid.interior()), fluid_part_(at_bodies == atbodies::Model::Fluid) {
  eps_.assign(g_.total, 1.0);
  for (int a = 0; a < D; ++a) {
    B_[a].assign(g_.total, 0.0);
    S_[a].assign(g_.total, 0.0);
  }
}

template <int D>
const std::vector<double>& GasParticleCoupling<D>::void_fraction(const Particles<D>& p, std::size_t owned) {
  const std::size_t n = owned;
  cell_w_.resize(n);
  face_w_.resize(n);
  const bool fluid = fluid_part_ && alpha_;  // the weights kept out of solid (issue 21)
  if (fluid && !alpha_faces_) throw std::logic_error("GasParticleCoupling: the fluid part needs the faces' alpha too");
  std::vector<double> vp(g_.total, 0.0);
  if (slab_) {  // every stencil within the slab's ghost planes; decided on all ranks alike
    const int ax = slab_->axis();
    std::size_t bad = n;
    for (std::size_t i = 0; i < n && bad == n; ++i) {
      const double at = (p.x[i][ax] - g_.lower[ax]) / g_.h[ax] - g_.first[ax];
      if (!(at >= -1.5 && at <= g_.n[ax] + 1.5)) bad = i;
    }
    int any = bad < n;
    MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_INT, MPI_MAX, slab_->comm());
    if (any) {
      if (bad == n) throw RunError("a particle on another rank left the gas slab's ghost planes");
      const double at = (p.x[bad][ax] - g_.lower[ax]) / g_.h[ax] - g_.first[ax];
      throw RunError("particle id " + std::to_string(p.id[bad]) + " lies " + std::to_string(at) +
                     " cells from the start of its rank's gas slab of " + std::to_string(g_.n[ax]) +
                     " cells, beyond its ghost planes (a particle that left its slab between rebuilds?)");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    cell_w_[i] = grid_stencil(g_, p.x[i]);
    for (int a = 0; a < D; ++a) face_w_[i][a] = grid_stencil(g_, p.x[i], a);
    if (fluid) {
      weight_by_fluid(cell_w_[i], *alpha_);
      for (int a = 0; a < D; ++a) weight_by_fluid(face_w_[i][a], (*alpha_faces_)[a]);
    }
    const double r = p.radius[i];
    const double v = hoomans_ ? M_PI * r * r : sphere_volume(r);  // a disc's area, or the sphere's volume
    for (int c = 0; c < kCorners; ++c) vp[cell_w_[i].idx[c]] += cell_w_[i].w[c] * v;
  }
  combine(vp);  // the hat weights straddle rank borders
  const double vc = hoomans_ ? g_.cell_volume() / g_.depth : g_.cell_volume();  // a cell's area, or volume
  // With the fluid weights the particles fill the fluid part (1 - alpha)
  // V_cell: Eq. 20's real void fraction directly, and eps_e = alpha + (1 -
  // alpha) eps (Eq. 20 inverted); otherwise Eq. 14 over the whole cell.
  floored_ = 0;
  min_raw_ = 1;
  if (fluid) {
    eps_real_.assign(g_.total, 1.0);
    real_floored_ = 0;
  }
  for (std::size_t c : cells_) {
    const double al = fluid ? (*alpha_)[c] : 0.0;
    const double solid = vp[c] / (vc * (1 - std::min(al, kRealVoidAlphaCap)));
    const double er = hoomans_ ? void2d::hoomans(1 - solid) : 1 - solid;  // Hoomans et al. 1996, or Eqs. 14/20
    const double e = al + (1 - al) * er;
    min_raw_ = std::min(min_raw_, e);
    if (e < eps_floor_) ++floored_;
    if (!fluid) {
      eps_[c] = std::max(e, eps_floor_);
      continue;
    }
    if (er < eps_floor_) ++real_floored_;
    eps_real_[c] = std::clamp(er, eps_floor_, 1.0);
    eps_[c] = al + (1 - al) * eps_real_[c];
  }
  if (slab_) {
    slab_->fill(eps_);  // for the interpolation (deposit_drag) beside a cut
    if (fluid) slab_->fill(eps_real_);
    std::vector<double> c = {static_cast<double>(floored_), static_cast<double>(real_floored_)};
    sum_everywhere(slab_->comm(), c);
    floored_ = static_cast<std::size_t>(c[0]);
    real_floored_ = static_cast<std::size_t>(c[1]);
    MPI_Allreduce(MPI_IN_PLACE, &min_raw_, 1, MPI_DOUBLE, MPI_MIN, slab_->comm());
  }
  max_floored_ = std::max(max_floored_, floored_);
  if (fluid) max_real_floored_ = std::max(max_real_floored_, real_floored_);
  return eps_;
}

template <int D>
void GasParticleCoupling<D>::combine(std::vector<double>& f) const {
  if (slab_) {
    slab_->add_back(f);
    slab_->fill(f);
  } else if (comm_ != MPI_COMM_NULL) {
    sum_everywhere(comm_, f);
  }
}

template <int D>
void GasParticleCoupling<D>::deposit_drag(const Particles<D>& p, std::size_t owned, const GasSolver<D>& gas) {
  const std::size_t n = owned;
  beta_.resize(n);
  v_dep_.resize(n);
  const double mu = gas.settings().viscosity;
  // Eq. 20: the real void fraction (eps_e - alpha) / (1 - alpha) where a
  // body shares the cell; eps_e itself without bodies.
  const std::vector<double>* eps_ptr = &eps_;
  if (alpha_ && fluid_part_) {
    eps_ptr = &eps_real_;  // void_fraction() took it for the fluid part
  } else if (alpha_) {
    eps_real_.resize(g_.total);
    for (std::size_t c = 0; c < g_.total; ++c) {
      const double al = std::min((*alpha_)[c], kRealVoidAlphaCap);
      eps_real_[c] = (eps_[c] - al) / (1 - al);
    }
    real_floored_ = 0;
    for (std::size_t c : cells_)
      if (eps_real_[c] < eps_floor_) ++real_floored_;
    if (slab_) {
      std::vector<double> c = {static_cast<double>(real_floored_)};
      sum_everywhere(slab_->comm(), c);
      real_floored_ = static_cast<std::size_t>(c[0]);
    }
    max_real_floored_ = std::max(max_real_floored_, real_floored_);
    for (double& e : eps_real_) e = std::clamp(e, eps_floor_, 1.0);
    eps_ptr = &eps_real_;
  }
  const auto& eps = *eps_ptr;
  const auto& rho = gas.density();
  const int threads = gas.settings().threads;
  std::visit(
      [&](const auto& law) {  // the law resolved once per step, inlined in the loop
#pragma omp parallel for schedule(static) num_threads(threads)
        for (std::size_t i = 0; i < n; ++i) {
          const double e = cell_w_[i].gather(eps), r = cell_w_[i].gather(rho);
          Vec<D> slip;
          for (int a = 0; a < D; ++a) slip[a] = face_w_[i][a].gather(gas.fluid_velocity(a)) - p.v[i][a];
          beta_[i] = law.beta(r, mu, 2 * p.radius[i], e, norm(slip));  // Eq. 3's eps f_d = beta (u - v)
          v_dep_[i] = p.v[i];
        }
      },
      law_);
  const double inv_v = 1 / g_.cell_volume();
  for (int a = 0; a < D; ++a) {
    auto& B = B_[a];
    auto& S = S_[a];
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
    combine(B);
    combine(S);
  }
}

template <int D>
void GasParticleCoupling<D>::particle_forces(const Particles<D>& p, std::size_t owned, const GasSolver<D>& gas,
                                             std::vector<Vec<D>>& force) {
  const std::size_t n = owned;
  force.resize(p.size());
  std::fill(force.begin() + static_cast<std::ptrdiff_t>(n), force.end(), Vec<D>::zero());  // ghosts
  drag_.resize(n);
#pragma omp parallel for schedule(static) num_threads(gas.settings().threads)
  for (std::size_t i = 0; i < n; ++i) {
    const double vp = sphere_volume(p.radius[i]);
    for (int a = 0; a < D; ++a) {
      const auto& st = face_w_[i][a];
      const double u = st.gather(gas.fluid_velocity(a));  // u_f, Eq. 16
      drag_[i][a] = beta_[i] * (u - v_dep_[i][a]);  // eps f_d
      // Eq. 3: -v_p grad p + v_p div tau + eps f_d
      force[i][a] = vp * (-st.gather(gas.pressure_gradient(a)) + st.gather(gas.stress_divergence(a))) + drag_[i][a];
    }
  }
}

template <int D>
std::array<std::vector<double>, D> GasParticleCoupling<D>::gas_drag_field(const GasSolver<D>& gas) const {
  std::array<std::vector<double>, D> F;
  for (int a = 0; a < D; ++a) {
    F[a].assign(g_.total, 0.0);
    const auto& B = B_[a];
    const auto& S = S_[a];
    const auto& u = gas.fluid_velocity(a);  // the drag acts at u_f (Eq. 16)
    for (std::size_t f = 0; f < g_.total; ++f) F[a][f] = B[f] * u[f] - S[f];  // F*_fp, Eq. 11
  }
  return F;
}

template class GasParticleCoupling<2>;
template class GasParticleCoupling<3>;

}  // namespace ibdem
