// Solid fraction and object velocity on the staggered grid (Eqs. 15, 17,
// 25-27) and the bodies' share of the virtual force (Eqs. 28-29).
#include "ibdem/ibm/immersed_boundary.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "ibdem/ibm/solid_fraction.hpp"

namespace ibdem {

template <int D>
ImmersedBoundary<D>::ImmersedBoundary(const GasGrid<D>& grid, std::array<double, D> domain_upper, int threads,
                                      const std::array<bool, D>* periodic)
    : g_(grid), threads_(threads) {
  double v = 1;
  for (int a = 0; a < D; ++a) {
    frame_.periodic[a] = periodic ? (*periodic)[a] : g_.periodic[a];
    frame_.lower[a] = g_.lower[a];
    frame_.length[a] = domain_upper[a] - g_.lower[a];
    v *= g_.h[a];
  }
  d_cell_ = std::pow(v, 1.0 / D);
  cell_alpha_.assign(g_.total, 0.0);
  for (int a = 0; a < D; ++a) {
    owner_[a].assign(g_.total, -1);
    alpha_[a].assign(g_.total, 0.0);
    uobj_[a].assign(g_.total, 0.0);
  }
}

template <int D>
double ImmersedBoundary<D>::distance(const std::vector<RigidBody<D>>& bodies, const Vec<D>& x_in, Vec<D>* n,
                                     int* owner, Which which) const {
  const Vec<D> x = frame_.wrap(x_in);  // periodic axes: into the domain
  const double band = kSolidFractionBand * d_cell_;
  double best = 1e300;
  int who = -1;
  Vec<D> bn = Vec<D>::zero();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const RigidBody<D>& body = bodies[b];
    if ((which == Which::Fixed && body.moves()) || (which == Which::Moving && !body.moves())) continue;
    Vec<D> lo, hi;
    body.world_bounds(lo, hi);
    auto near_box = [&](const Vec<D>& y) {
      for (int a = 0; a < D; ++a)
        if (y[a] < lo[a] - band || y[a] > hi[a] + band) return false;
      return true;
    };
    auto consider = [&](const Vec<D>& y) {
      Vec<D> nn;
      const double d = body.distance(y, n ? &nn : nullptr);
      if (d < best) {
        best = d;
        who = static_cast<int>(b);
        if (n) bn = nn;
      }
    };
    if (!body.shape().bounded()) {  // a container or an infinite cylinder: no images, no pruning
      consider(x);
      continue;
    }
    // A bounded body and its periodic images (the nearest of each axis),
    // about the centre of its box (a CAD file's origin may lie far from it).
    const Vec<D> c = body.image_center();
    const Vec<D> r = frame_.delta(x, c);
    const Vec<D> y = c + r;
    if (near_box(y)) consider(y);
    for (int a = 0; a < D; ++a) {  // the image across the nearer periodic boundary
      if (!frame_.periodic[a]) continue;
      Vec<D> z = y;
      z[a] += r[a] > 0 ? -frame_.length[a] : frame_.length[a];
      if (near_box(z)) consider(z);
    }
  }
  if (n) *n = bn;
  if (owner) *owner = who;
  return best;
}

template <int D>
void ImmersedBoundary<D>::evaluate(const std::vector<RigidBody<D>>& bodies, const Vec<D>& x, int comp, double& alpha,
                                   double& uobj, int& owner, Which which) const {
  Vec<D> n;
  const double d = distance(bodies, x, &n, &owner, which);
  if (owner < 0 || d > kSolidFractionBand * d_cell_) {
    alpha = 0;
    uobj = 0;
    owner = -1;
    return;
  }
  Vec<3> n3{{0, 0, 0}};
  for (int a = 0; a < D; ++a) n3[a] = n[a];
  if (norm(n3) == 0) n3[0] = 1;  // deep inside a container: alpha = 1 either way
  alpha = solid_fraction(d, n3, d_cell_);  // Eqs. 25-27
  if (comp < 0) return;
  const RigidBody<D>& body = bodies[owner];
  const Vec<D> c = body.shape().bounded() ? body.image_center() : body.center();  // images about it
  if (!body.rotates() || alpha >= 1.0 - 1e-12) {
    uobj = body.point_velocity(c + frame_.delta(x, c))[comp];
    return;
  }
  // Eq. 17: the mean of v + w x r over the solid part of the face's
  // control volume, from 3^D sub-points with a sub-cell indicator.
  constexpr int S = 3;
  double wsum = 0, usum = 0;
  for (int q = 0; q < (D == 2 ? S * S : S * S * S); ++q) {
    Vec<D> y = x;
    int qq = q;
    for (int a = 0; a < D; ++a) {
      y[a] += ((qq % S) + 0.5 - 0.5 * S) * g_.h[a] / S;
      qq /= S;
    }
    const double hs = d_cell_ / S;
    const double w = std::clamp(0.5 - distance(bodies, y, nullptr, nullptr, which) / hs, 0.0, 1.0);
    wsum += w;
    usum += w * body.point_velocity(c + frame_.delta(y, c))[comp];
  }
  uobj = wsum > 0 ? usum / wsum : body.point_velocity(c + frame_.delta(x, c))[comp];
}

template <int D>
void ImmersedBoundary<D>::update(const std::vector<RigidBody<D>>& bodies) {
  const bool moving = std::any_of(bodies.begin(), bodies.end(), [](const RigidBody<D>& b) { return b.moves(); });
  if (evaluated_ && !moving) return;
  const auto t0 = std::chrono::steady_clock::now();
  auto& A = alpha_;
  auto& U = uobj_;
  const std::ptrdiff_t T = static_cast<std::ptrdiff_t>(g_.total);
  // Bodies that never move are evaluated once into the fixed layer; each
  // update evaluates the moving ones and keeps, at each location, the body
  // with the larger alpha.
  const bool first = !evaluated_;
  if (first) {
    fixed_cell_.assign(g_.total, 0.0);
    for (int a = 0; a < D; ++a) {
      fixed_face_[a].assign(g_.total, 0.0);
      fixed_owner_[a].assign(g_.total, -1);
    }
  }
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::ptrdiff_t k = 0; k < T; ++k) {
    const auto i = g_.coords(static_cast<std::size_t>(k));
    Vec<D> xc;
    for (int a = 0; a < D; ++a) xc[a] = g_.cell_center(a, i[a]);
    double al, u;
    int who;
    if (first) {
      evaluate(bodies, xc, -1, al, u, who, Which::Fixed);
      fixed_cell_[k] = al;
      for (int a = 0; a < D; ++a) {
        Vec<D> xf = xc;
        xf[a] = g_.face_position(a, i[a]);
        evaluate(bodies, xf, a, al, u, who, Which::Fixed);
        fixed_face_[a][k] = al;
        fixed_owner_[a][k] = who;
      }
    }
    cell_alpha_[k] = fixed_cell_[k];
    for (int a = 0; a < D; ++a) {
      A[a][k] = fixed_face_[a][k];
      U[a][k] = 0.0;
      owner_[a][k] = fixed_owner_[a][k];
    }
    if (!moving) continue;
    evaluate(bodies, xc, -1, al, u, who, Which::Moving);
    cell_alpha_[k] = std::max(cell_alpha_[k], al);
    for (int a = 0; a < D; ++a) {
      Vec<D> xf = xc;
      xf[a] = g_.face_position(a, i[a]);
      evaluate(bodies, xf, a, al, u, who, Which::Moving);
      if (who >= 0 && al > A[a][k]) {
        A[a][k] = al;
        U[a][k] = u;
        owner_[a][k] = who;
      }
    }
  }
  evaluated_ = true;
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <int D>
void ImmersedBoundary<D>::collect_forces(std::vector<RigidBody<D>>& bodies, const GasSolver<D>& gas) const {
  for (auto& b : bodies) {
    b.gas_force = Vec<D>::zero();
    b.gas_torque = spin_zero<D>();
  }
  if (!gas.has_bodies()) return;
  const double V = g_.cell_volume();  // a face's control volume
  for (int a = 0; a < D; ++a) {
    const auto& fp = gas.virtual_force(a);
    for (std::size_t f : gas.solved_faces(a)) {
      const int who = owner_[a][f];
      if (who < 0 || fp[f] == 0) continue;
      RigidBody<D>& b = bodies[who];
      const auto i = g_.coords(f);
      Vec<D> x;
      for (int c = 0; c < D; ++c) x[c] = c == a ? g_.face_position(c, i[c]) : g_.cell_center(c, i[c]);
      Vec<D> F = Vec<D>::zero();
      F[a] = -fp[f] * V;  // Eq. 28: - int f' dV
      b.gas_force += F;
      const Vec<D> r = frame_.delta(x, b.center());
      b.gas_torque += cross(r, F);  // Eq. 29: - int r x f' dV
    }
  }
}

template class ImmersedBoundary<2>;
template class ImmersedBoundary<3>;

}  // namespace ibdem
