// The DEM engine: Eqs. 1-2 integrated by velocity Verlet (the paper's
// second-order central difference), contact forces of Eqs. 34-36 with
// Hertz-Mindlin springs.
#include "ibdem/dem/dem_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "ibdem/dem/contact/law.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

template <int D>
DemSolver<D>::DemSolver(Particles<D> particles, MaterialTable materials, Box box, std::vector<FlatWall> walls,
                        int wall_material, Vec<D> gravity, DemSettings settings)
    : p_(std::move(particles)), mat_(std::move(materials)), box_(box), walls_(std::move(walls)),
      wall_material_(wall_material), g_(gravity), s_(settings) {
  double rmax = 0;
  for (double r : p_.radius) rmax = std::max(rmax, r);
  nl_.configure(box_, rmax, s_.skin, p_.size());
  wall_hist_.assign(walls_.size(), std::vector<contact::TangentialHistory<D>>(p_.size(), {Vec<D>::zero(), 0.0}));
  scratch_.resize(std::max(1, s_.threads));
  rebuild();
  compute_forces();
}

template <int D>
void DemSolver<D>::rebuild() {
  const auto t0 = Clock::now();
  std::vector<std::uint32_t> old_offset = std::move(nl_.offset), old_partner = std::move(nl_.partner);
  std::vector<contact::TangentialHistory<D>> old_hist = std::move(hist_);
  std::vector<std::int64_t> old_id = p_.id;

  if (s_.sort_interval > 0 && nl_.builds() % s_.sort_interval == 0) {
    const std::vector<std::uint32_t> order = nl_.cell_order(p_);
    p_.permute(order);
    for (auto& wh : wall_hist_) Particles<D>::permute_field(wh, order);
    for (auto& bh : body_hist_) Particles<D>::permute_field(bh, order);
    if (!f_ext_.empty()) Particles<D>::permute_field(f_ext_, order);
  }
  nl_.build(p_);
  index_of_id_.assign(p_.size(), 0);
  for (std::size_t i = 0; i < p_.size(); ++i) index_of_id_[p_.id[i]] = static_cast<std::uint32_t>(i);
  hist_.assign(nl_.pair_count(), {Vec<D>::zero(), 0.0});
  if (!old_offset.empty()) transfer_history(old_offset, old_partner, old_hist, old_id);
  find_body_candidates();
  tm_.neighbor += seconds_since(t0);
}

template <int D>
void DemSolver<D>::attach_bodies(std::vector<RigidBody<D>>* bodies, const PeriodicFrame<D>& frame) {
  bodies_ = bodies;
  frame_ = frame;
  const std::size_t nb = bodies ? bodies->size() : 0;
  body_hist_.assign(nb, std::vector<contact::TangentialHistory<D>>(p_.size(), {Vec<D>::zero(), 0.0}));
  for (auto& sc : scratch_) {
    sc.body_f.assign(nb, Vec<D>::zero());
    sc.body_t.assign(nb, spin_zero<D>());
  }
  find_body_candidates();
  compute_forces();
}

namespace {
// A scalar that changes with a body's rotation: the angle in 2-D, the
// rotation matrix's first column in 3-D (its change bounds the rotation angle).
template <int D>
double rotation_signature(const RigidBody<D>& b) {
  if constexpr (D == 2) return b.angle();
  else return b.rotation()[0] + 2 * b.rotation()[3] + 4 * b.rotation()[6];
}
}  // namespace

template <int D>
void DemSolver<D>::find_body_candidates() {
  if (!bodies_) return;
  const std::size_t nb = bodies_->size();
  body_cand_.assign(nb, {});
  body_cand_pos_.resize(nb);
  body_cand_angle_.resize(nb);
  const double skin = nl_.skin();
  for (std::size_t b = 0; b < nb; ++b) {
    const RigidBody<D>& body = (*bodies_)[b];
    for (std::uint32_t i = 0; i < p_.size(); ++i) {
      const Vec<D> y = frame_.image_of(body, p_.x[i]);
      if (body.distance(y, nullptr) - p_.radius[i] < skin) body_cand_[b].push_back(i);
    }
    body_cand_pos_[b] = body.center();
    body_cand_angle_[b] = rotation_signature(body);
  }
}

template <int D>
bool DemSolver<D>::bodies_moved_far() const {
  if (!bodies_) return false;
  for (std::size_t b = 0; b < bodies_->size(); ++b) {
    const RigidBody<D>& body = (*bodies_)[b];
    if (!body.moves()) continue;
    // Surface travel bound: translation plus rotation angle times the reach.
    const double travel = norm(body.center() - body_cand_pos_[b]) +
                          std::abs(rotation_signature(body) - body_cand_angle_[b]) * body.reach();
    if (travel > 0.5 * nl_.skin()) return true;
  }
  return false;
}

// Particle-body contacts: Hertz-Mindlin (Eqs. 34-36) with the body's
// material, m* = m_i (a body far heavier than a particle, or driven), at
// the body's surface velocity at the contact point.
template <int D>
void DemSolver<D>::body_contacts(std::uint32_t lo, std::uint32_t hi, int tid, double& worst, std::int64_t& wi,
                                 std::int64_t& wj) {
  ThreadScratch& sc = scratch_[tid];
  const double dt = s_.dt;
  for (std::size_t b = 0; b < body_cand_.size(); ++b) {
    RigidBody<D>& body = (*bodies_)[b];
    auto& bh = body_hist_[b];
    Vec<D> fb = Vec<D>::zero();
    Spin<D> tb = spin_zero<D>();
    const auto& cand = body_cand_[b];
    for (auto it = std::lower_bound(cand.begin(), cand.end(), lo); it != cand.end() && *it < hi; ++it) {
      const std::uint32_t i = *it;
      const Vec<D> y = frame_.image_of(body, p_.x[i]);
      Vec<D> n;
      const double gap = body.distance(y, &n);
      const double ri = p_.radius[i];
      const double overlap = ri - gap;
      if (overlap <= 0.0) {
        if (bh[i].radius != 0.0) bh[i].radius = 0.0;
        continue;
      }
      const Vec<D> nrm = -n;  // from the particle towards the body
      const double li = ri - 0.5 * overlap;
      const Vec<D> xc = y + nrm * li;
      const Vec<D> v_rel = p_.v[i] + spin_cross(p_.w[i], nrm * li) - body.point_velocity(xc);
      const contact::Force<D> F = contact::evaluate<D>({nrm, overlap, v_rel}, {ri, p_.mass[i]},
                                                       mat_(p_.material[i], body.material()), bh[i], dt);
      p_.f[i] += F.on_i;
      p_.t[i] += cross(nrm, F.tangential) * li;
      fb -= F.on_i;
      tb += cross(xc - body.center(), -F.on_i);
      const double ratio = overlap / ri;
      if (ratio > worst) { worst = ratio; wi = i; wj = -1000 - static_cast<std::int64_t>(b); }
    }
    sc.body_f[b] = fb;
    sc.body_t[b] = tb;
  }
}

template <int D>
void DemSolver<D>::sum_body_forces(int nthreads) {
  if (!bodies_) return;
  for (std::size_t b = 0; b < bodies_->size(); ++b) {
    RigidBody<D>& body = (*bodies_)[b];
    body.contact_force = Vec<D>::zero();
    body.contact_torque = spin_zero<D>();
    for (int t = 0; t < nthreads; ++t) {
      body.contact_force += scratch_[t].body_f[b];
      body.contact_torque += scratch_[t].body_t[b];
    }
  }
}

// Contact history survives rebuilds: each active contact is found again in
// the new list by the ids of its particles (its orientation may flip).
template <int D>
void DemSolver<D>::transfer_history(const std::vector<std::uint32_t>& old_offset,
                                    const std::vector<std::uint32_t>& old_partner,
                                    const std::vector<contact::TangentialHistory<D>>& old_hist,
                                    const std::vector<std::int64_t>& old_id) {
  auto find = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {
    for (std::uint32_t k = nl_.offset[a]; k < nl_.offset[a + 1]; ++k)
      if (nl_.partner[k] == b) return k;
    return -1;
  };
  const std::size_t n_old = old_offset.size() - 1;
  for (std::size_t i = 0; i < n_old; ++i) {
    for (std::uint32_t k = old_offset[i]; k < old_offset[i + 1]; ++k) {
      const auto& h = old_hist[k];
      if (h.radius <= 0.0) continue;
      const std::uint32_t a = index_of_id_[old_id[i]], b = index_of_id_[old_id[old_partner[k]]];
      if (std::int64_t q = find(a, b); q >= 0) {
        hist_[q] = h;
      } else if ((q = find(b, a)) >= 0) {
        hist_[q] = {-h.force, h.radius};  // stored as the force on the first particle
      }
    }
  }
}

template <int D>
void DemSolver<D>::forces_range(std::uint32_t lo, std::uint32_t hi, int tid) {
  const double dt = s_.dt;
  const bool has_ext = !f_ext_.empty();
  ThreadScratch& sc = scratch_[tid];
  auto& deferred = sc.deferred;
  deferred.clear();
  // Eq. 1: gravity and external (fluid) forces; only this thread writes
  // directly into its own range.
  for (std::uint32_t i = lo; i < hi; ++i) {
    p_.f[i] = g_ * p_.mass[i];
    if (has_ext) p_.f[i] += f_ext_[i];
    p_.t[i] = spin_zero<D>();
  }
  double my_worst = 0;
  std::int64_t wi = -1, wj = -1;
  for (std::uint32_t i = lo; i < hi; ++i) {
    const Vec<D> xi = p_.x[i], vi = p_.v[i];
    const Spin<D> wi_ = p_.w[i];
    const double ri = p_.radius[i], mi = p_.mass[i];
    const int mati = p_.material[i];
    Vec<D> fi = Vec<D>::zero();
    Spin<D> ti = spin_zero<D>();
    for (std::uint32_t k = nl_.offset[i]; k < nl_.offset[i + 1]; ++k) {
      const std::uint32_t j = nl_.partner[k];
      const Vec<D> d = p_.x[j] + nl_.shift_of(nl_.shift[k]) - xi;
      const double r2 = dot(d, d), rj = p_.radius[j], sum = ri + rj;
      if (r2 >= sum * sum) {
        if (hist_[k].radius != 0.0) hist_[k].radius = 0.0;
        continue;
      }
      const double inv_r = 1.0 / std::sqrt(r2), mj = p_.mass[j];
      const double overlap = sum - r2 * inv_r;
      const Vec<D> nrm = d * inv_r;
      const double li = ri - 0.5 * overlap, lj = rj - 0.5 * overlap;
      const Vec<D> v_rel = (vi + spin_cross(wi_, nrm * li)) - (p_.v[j] + spin_cross(p_.w[j], nrm * (-lj)));
      const contact::Force<D> F = contact::evaluate<D>({nrm, overlap, v_rel}, {ri * rj / sum, mi * mj / (mi + mj)},
                                                       mat_(mati, p_.material[j]), hist_[k], dt);
      const auto tn = cross(nrm, F.tangential);
      fi += F.on_i;
      ti += tn * li;
      if (j >= lo && j < hi) {
        p_.f[j] -= F.on_i;
        p_.t[j] += tn * lj;
      } else {
        deferred.push_back({j, -F.on_i, tn * lj});
      }
      const double ratio = overlap / std::min(ri, rj);
      if (ratio > my_worst) { my_worst = ratio; wi = i; wj = j; }
    }
    p_.f[i] += fi;
    p_.t[i] += ti;
  }
  // Flat domain walls: m* = m (Eq. 36 with an infinite wall mass).
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const FlatWall& wall = walls_[w];
    auto& wh = wall_hist_[w];
    for (std::uint32_t i = lo; i < hi; ++i) {
      const double gap = wall.side < 0 ? p_.x[i][wall.axis] - wall.coordinate : wall.coordinate - p_.x[i][wall.axis];
      const double ri = p_.radius[i];
      const double overlap = ri - gap;
      if (overlap <= 0.0) {
        if (wh[i].radius != 0.0) wh[i].radius = 0.0;
        continue;
      }
      Vec<D> nrm = Vec<D>::zero();
      nrm[wall.axis] = wall.side < 0 ? -1.0 : 1.0;
      const double li = ri - 0.5 * overlap;
      const Vec<D> v_rel = p_.v[i] + spin_cross(p_.w[i], nrm * li);
      const contact::Force<D> F = contact::evaluate<D>({nrm, overlap, v_rel}, {ri, p_.mass[i]},
                                                       mat_(p_.material[i], wall_material_), wh[i], dt);
      p_.f[i] += F.on_i;
      p_.t[i] += cross(nrm, F.tangential) * li;
      const double ratio = overlap / ri;
      if (ratio > my_worst) { my_worst = ratio; wi = i; wj = -1 - static_cast<std::int64_t>(w); }
    }
  }
  if (bodies_) body_contacts(lo, hi, tid, my_worst, wi, wj);
  sc.worst = my_worst;
  sc.worst_i = wi;
  sc.worst_j = wj;
}

template <int D>
void DemSolver<D>::apply_deferred(std::uint32_t lo, std::uint32_t hi, int nthreads) {
  for (int t = 0; t < nthreads; ++t)
    for (const auto& d : scratch_[t].deferred)
      if (d.j >= lo && d.j < hi) {
        p_.f[d.j] += d.f;
        p_.t[d.j] += d.t;
      }
}

template <int D>
void DemSolver<D>::compute_forces() {
  const auto t0 = Clock::now();
  const std::size_t n = p_.size();
  const int nth = std::max(1, s_.threads);
#pragma omp parallel num_threads(nth) if (nth > 1)
  {
    const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
    const auto lo = static_cast<std::uint32_t>(n * tid / nt), hi = static_cast<std::uint32_t>(n * (tid + 1) / nt);
    forces_range(lo, hi, tid);
#pragma omp barrier
    apply_deferred(lo, hi, nt);
  }
  finish_overlap(nth);
  sum_body_forces(nth);
  tm_.contacts += seconds_since(t0);
}

template <int D>
void DemSolver<D>::finish_overlap(int nth) {
  max_overlap_ = 0;
  for (int t = 0; t < nth; ++t)
    if (scratch_[t].worst > max_overlap_) {
      max_overlap_ = scratch_[t].worst;
      worst_pair_[0] = scratch_[t].worst_i;
      worst_pair_[1] = scratch_[t].worst_j;
    }
}

// One velocity-Verlet step in one parallel region: each thread owns a
// contiguous (cell-sorted) range of particles for the kicks, the drift and
// the forces; barriers only where a thread reads another's particles.
template <int D>
void DemSolver<D>::step() {
  const double dt = s_.dt, h = 0.5 * dt;
  const std::size_t n = p_.size();
  const int nth = std::max(1, s_.threads);
  bool rebuilt = false;
  double t_rebuild = 0;
  const auto t0 = Clock::now();
#pragma omp parallel num_threads(nth) if (nth > 1)
  {
    const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
    const auto lo = static_cast<std::uint32_t>(n * tid / nt), hi = static_cast<std::uint32_t>(n * (tid + 1) / nt);
    ThreadScratch& sc = scratch_[tid];
    // First half kick and drift; the displacement since the last build.
    const auto& xb = nl_.build_positions();
    double disp2 = 0;
    for (std::uint32_t i = lo; i < hi; ++i) {
      p_.v[i] += p_.f[i] * (h * p_.inv_mass[i]);
      p_.w[i] += p_.t[i] * (h * p_.inv_inertia[i]);
      p_.x[i] += p_.v[i] * dt;
      const Vec<D> d = p_.x[i] - xb[i];
      disp2 = std::max(disp2, dot(d, d));
    }
    sc.max_disp2 = disp2;
    Clock::time_point t_drift, t_forces;
    if (tid == 0) t_drift = Clock::now();
#pragma omp barrier
#pragma omp single
    {
      double m = 0;
      for (int t = 0; t < nt; ++t) m = std::max(m, scratch_[t].max_disp2);
      if (m > 0.25 * nl_.skin() * nl_.skin()) {
        const auto tr = Clock::now();
        rebuild();
        rebuilt = true;
        t_rebuild = seconds_since(tr);
      } else if (bodies_moved_far()) {
        const auto tr = Clock::now();
        find_body_candidates();
        rebuilt = true;
        t_rebuild = seconds_since(tr);
        tm_.neighbor += t_rebuild;
      }
    }  // implicit barrier
    forces_range(lo, hi, tid);
#pragma omp barrier
    apply_deferred(lo, hi, nt);
    if (tid == 0) t_forces = Clock::now();
    // Second half kick; a cheap sum that is non-finite if anything is.
    double check = 0;
    for (std::uint32_t i = lo; i < hi; ++i) {
      p_.v[i] += p_.f[i] * (h * p_.inv_mass[i]);
      p_.w[i] += p_.t[i] * (h * p_.inv_inertia[i]);
      check += p_.v[i][0] + p_.x[i][D - 1];
    }
    sc.check = check;
    if (tid == 0) {  // phase times as seen by thread 0
      const double drift = std::chrono::duration<double>(t_drift - t0).count();
      const double forces = std::chrono::duration<double>(t_forces - t_drift).count();
      tm_.integration += drift + std::chrono::duration<double>(Clock::now() - t_forces).count();
      tm_.contacts += forces;
    }
  }
  if (rebuilt) tm_.contacts -= t_rebuild;
  finish_overlap(nth);
  sum_body_forces(nth);
  double check = 0;
  for (int t = 0; t < nth; ++t) check += scratch_[t].check;
  ++steps_;
  if (!std::isfinite(check) || max_overlap_ > s_.max_overlap) check_state();
}

// Says where the state went wrong; called only once it has.
template <int D>
void DemSolver<D>::check_state() const {
  std::ostringstream m;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    bool ok = true;
    for (int k = 0; k < D; ++k) ok &= std::isfinite(p_.x[i][k]) && std::isfinite(p_.v[i][k]) && std::isfinite(p_.f[i][k]);
    if (!ok) {
      m << "particle id " << p_.id[i] << " has a non-finite position, velocity or force at DEM step " << steps_
        << "; likely cause: a time step too large for the contact stiffness, or a non-finite external force";
      throw RunError(m.str());
    }
  }
  if (max_overlap_ > s_.max_overlap) {
    m << "overlap of " << max_overlap_ << " of the smaller radius between particle id " << p_.id[worst_pair_[0]];
    if (worst_pair_[1] >= 0)
      m << " and particle id " << p_.id[worst_pair_[1]];
    else if (worst_pair_[1] <= -1000)
      m << " and body " << (*bodies_)[-1000 - worst_pair_[1]].name();
    else
      m << " and domain wall " << (-1 - worst_pair_[1]);
    m << " at DEM step " << steps_ << " (limit [dem] max_overlap = " << s_.max_overlap
      << "); likely cause: impact speeds too high for the time step, or particles created overlapping";
    throw RunError(m.str());
  }
}

template <int D>
std::size_t DemSolver<D>::active_contacts() const {
  std::size_t c = 0;
  for (const auto& h : hist_) c += h.radius > 0;
  for (const auto& wh : wall_hist_)
    for (const auto& h : wh) c += h.radius > 0;
  for (const auto& bh : body_hist_)
    for (const auto& h : bh) c += h.radius > 0;
  return c;
}

template <int D>
std::vector<Vec<D>> DemSolver<D>::contact_force_sum() const {
  // Eq. 1's force less gravity and the fluid force: what the contacts give.
  std::vector<Vec<D>> f(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) {
    f[i] = p_.f[i] - g_ * p_.mass[i];
    if (!f_ext_.empty()) f[i] -= f_ext_[i];
  }
  return f;
}

template <int D>
std::vector<int> DemSolver<D>::coordination_numbers() const {
  std::vector<int> z(p_.size(), 0);
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::uint32_t k = nl_.offset[i]; k < nl_.offset[i + 1]; ++k)
      if (hist_[k].radius > 0) {
        ++z[i];
        ++z[nl_.partner[k]];
      }
  for (const auto& wh : wall_hist_)
    for (std::size_t i = 0; i < wh.size(); ++i) z[i] += wh[i].radius > 0;
  for (const auto& bh : body_hist_)
    for (std::size_t i = 0; i < bh.size(); ++i) z[i] += bh[i].radius > 0;
  return z;
}

template <int D>
double DemSolver<D>::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    e += 0.5 * p_.mass[i] * dot(p_.v[i], p_.v[i]) + 0.5 / p_.inv_inertia[i] * spin_dot(p_.w[i], p_.w[i]);
  return e;
}

template <int D>
double DemSolver<D>::elastic_energy() const {
  // Hertz: U = 8/15 E* sqrt(R*) d^2.5 (= 2/5 F d); Mindlin: |F_t|^2 / (2 K_t).
  double e = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    for (std::uint32_t k = nl_.offset[i]; k < nl_.offset[i + 1]; ++k) {
      const std::uint32_t j = nl_.partner[k];
      const Vec<D> d = p_.x[j] + nl_.shift_of(nl_.shift[k]) - p_.x[i];
      const double sum = p_.radius[i] + p_.radius[j], r = norm(d);
      if (r >= sum) continue;
      const PairProps& pp = mat_(p_.material[i], p_.material[j]);
      const double reff = p_.radius[i] * p_.radius[j] / sum, ov = sum - r;
      e += 8.0 / 15.0 * pp.e_star * std::sqrt(reff) * std::pow(ov, 2.5);
      if (hist_[k].radius > 0) e += dot(hist_[k].force, hist_[k].force) / (2 * 8 * pp.g_star * hist_[k].radius);
    }
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const FlatWall& wall = walls_[w];
      const double gap = wall.side < 0 ? p_.x[i][wall.axis] - wall.coordinate : wall.coordinate - p_.x[i][wall.axis];
      const double ov = p_.radius[i] - gap;
      if (ov <= 0) continue;
      const PairProps& pp = mat_(p_.material[i], wall_material_);
      e += 8.0 / 15.0 * pp.e_star * std::sqrt(p_.radius[i]) * std::pow(ov, 2.5);
    }
  }
  return e;
}

template class DemSolver<2>;
template class DemSolver<3>;

}  // namespace ibdem
