// The DEM engine: Eqs. 1-2 integrated by velocity Verlet (the paper's
// second-order central difference), contact forces of Eqs. 34-36 from the
// scene's contact law (contact/contact_law.hpp), rolling resistance where a
// pair has it. Particle-particle, particle-wall and particle-body contacts
// take one path (contact_response.hpp); they differ only in how the
// contact is found and where the reaction goes.
#include "ibdem/dem/dem_solver.hpp"

#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include "contact_response.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/mpi_env.hpp"

namespace ibdem {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

template <int D>
DemSolver<D>::DemSolver(Particles<D> particles, MaterialTable materials, Box box, std::vector<FlatWall> walls,
                        Vec<D> gravity, const DemSettings& settings, DemRun run, MPI_Comm comm,
                        const SlabSplit* split)
    : p_(std::move(particles)), mat_(std::move(materials)), box_(box), walls_(std::move(walls)),
      g_(gravity), s_(settings), run_(run), max_overlap_limit_(settings.max_overlap) {
  rolling_ = mat_.any_rolling();
  int ranks = 1;
  if (split) MPI_Comm_size(comm, &ranks);
  if (ranks > 1) {
    take_slab(comm, *split);
  } else {
    double rmax = 0;
    for (double r : p_.radius) rmax = std::max(rmax, r);
    nl_.configure(box_, rmax, run_.skin, p_.size());
  }
  walls_c_.resize(walls_.size());
  for (auto& w : walls_c_) w.assign(p_.size(), rolling_);
  wall_loads_.assign(walls_.size(), {});
  scratch_.resize(std::max(1, run_.threads));
  for (auto& sc : scratch_) sc.wall_f.assign(walls_.size(), Vec<D>::zero());
  rebuild();
  compute_forces();
}

template <int D>
void DemSolver<D>::rebuild() {
  const auto t0 = Clock::now();
  std::vector<std::uint32_t> old_offset = std::move(nl_.offset), old_partner = std::move(nl_.partner);
  ContactStore<D> old = std::move(pairs_);
  std::vector<std::int64_t> old_id = p_.id;
  std::vector<PairRecord<D>> arrived;
  if (halo_) migrate(old_offset, old_partner, old, arrived);  // ghosts dropped, owned ones exchanged

  if (s_.sort_interval > 0 && nl_.builds() % s_.sort_interval == 0) {
    const std::vector<std::uint32_t> order = nl_.cell_order(p_);
    p_.permute(order);
    for (auto& w : walls_c_) w.permute(order);
    for (auto& b : bodies_c_) b.permute(order);
    if (!f_ext_.empty()) Particles<D>::permute_field(f_ext_, order);
  }
  if (halo_) {  // ghosts after the owned particles; their contact rows unused
    halo_->build_ghosts(p_, n_own_);
    if (ext_) grow_to(f_ext_, p_.size(), Vec<D>::zero());  // ghosts: their owner steps them
    for (auto* stores : {&walls_c_, &bodies_c_})
      for (auto& w : *stores) {
        grow_to(w.hist, p_.size(), {Vec<D>::zero(), 0.0});
        if (rolling_) grow_to(w.roll, p_.size(), spin_zero<D>());
      }
  }
  nl_.build(p_);
  if (halo_) {
    nl_.keep_owned_first(n_own_);
    index_of_id_.assign(n_total_, kNone);
  } else {
    index_of_id_.assign(p_.size(), 0);
  }
  for (std::size_t i = 0; i < p_.size(); ++i) index_of_id_[p_.id[i]] = static_cast<std::uint32_t>(i);
  pairs_.assign(nl_.pair_count(), rolling_);
  if (!old_offset.empty()) transfer_history(old_offset, old_partner, old, old_id);
  apply_records(arrived);
  find_body_candidates();
  split_work();
  tm_.neighbor += seconds_since(t0);
}

// The owned particles that left this rank's slab go to their neighbour
// with their wall contacts and the history of every active pair they are
// in (seen from them); ghosts are dropped, to be sent afresh.
template <int D>
void DemSolver<D>::migrate(const std::vector<std::uint32_t>& old_offset, const std::vector<std::uint32_t>& old_partner,
                           const ContactStore<D>& old, std::vector<PairRecord<D>>& arrived) {
  const std::vector<std::uint32_t> leave = halo_->leaving(p_, n_own_);
  std::vector<PairRecord<D>> out;
  if (!leave.empty() && !old_offset.empty()) {
    std::vector<char> is_leaving(p_.size(), 0);
    for (std::uint32_t i : leave) is_leaving[i] = 1;
    for (std::size_t i = 0; i + 1 < old_offset.size(); ++i)
      for (std::uint32_t k = old_offset[i]; k < old_offset[i + 1]; ++k) {
        const auto& h = old.hist[k];
        if (h.radius <= 0.0) continue;
        const std::uint32_t j = old_partner[k];
        const Spin<D> roll = rolling_ ? old.roll[k] : spin_zero<D>();
        if (is_leaving[i]) out.push_back({p_.id[i], p_.id[j], h, roll});
        if (is_leaving[j]) out.push_back({p_.id[j], p_.id[i], {-h.force, h.radius}, -roll});
      }
  }
  std::vector<ContactStore<D>*> stores;
  for (auto& w : walls_c_) stores.push_back(&w);
  for (auto& b : bodies_c_) stores.push_back(&b);
  ContactStore<D> ext;  // the held drag travels as one more per-particle row
  if (ext_) {
    ext.hist.resize(n_own_);
    for (std::size_t i = 0; i < n_own_; ++i) ext.hist[i] = {f_ext_[i], 0.0};
    stores.push_back(&ext);
  }
  n_own_ = halo_->migrate(p_, n_own_, leave, stores, out, arrived);
  if (ext_) {
    f_ext_.resize(n_own_);
    for (std::size_t i = 0; i < n_own_; ++i) f_ext_[i] = ext.hist[i].force;
  }
}

template <int D>
void DemSolver<D>::hold_external_force() {
  ext_ = true;
  f_ext_.resize(p_.size(), Vec<D>::zero());  // a checkpoint's rows stay
}

// Pair histories that came with migrating particles, into the new list.
template <int D>
void DemSolver<D>::apply_records(const std::vector<PairRecord<D>>& records) {
  const std::size_t n_own = owned();
  auto find = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {
    if (a >= n_own) return -1;  // ghosts list nothing
    for (std::uint32_t k = nl_.offset[a]; k < nl_.offset[a + 1]; ++k)
      if (nl_.partner[k] == b) return k;
    return -1;
  };
  for (const auto& r : records) {
    const std::uint32_t a = index_of_id_[r.a], b = index_of_id_[r.b];
    if (a == kNone || b == kNone) continue;
    if (std::int64_t q = find(a, b); q >= 0) {
      pairs_.hist[q] = r.h;
      if (rolling_) pairs_.roll[q] = r.roll;
    } else if ((q = find(b, a)) >= 0) {
      pairs_.hist[q] = {-r.h.force, r.h.radius};
      if (rolling_) pairs_.roll[q] = -r.roll;
    }
  }
}

template <int D>
void DemSolver<D>::take_slab(MPI_Comm comm, const SlabSplit& split) {
  // p_ is the whole set, or (handed out by rank 0) this slab's part already.
  double rmax = 0;
  for (double r : p_.radius) rmax = std::max(rmax, r);
  MPI_Allreduce(MPI_IN_PLACE, &rmax, 1, MPI_DOUBLE, MPI_MAX, comm);
  halo_ = std::make_unique<ParticleHalo<D>>(comm, split, 2 * rmax + run_.skin);
  p_.keep(halo_->owned_of(p_));  // the whole set's memory goes back
  malloc_trim(0);                // to the system, too (glibc keeps freed heap otherwise)
  n_own_ = p_.size();
  std::uint64_t own = n_own_, all = 0;
  MPI_Allreduce(&own, &all, 1, MPI_UINT64_T, MPI_SUM, comm);
  n_total_ = all;
  nl_ = NeighborList<D>();
  nl_.configure(halo_->local_box(box_, run_.skin), rmax, run_.skin, 2 * n_own_);
}

template <int D>
void DemSolver<D>::distribute(MPI_Comm comm, const SlabSplit& split) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size == 1) return;
  take_slab(comm, split);
  // A fresh start on the slab: as the constructor's, no history yet.
  for (auto& w : walls_c_) {
    w = {};
    w.assign(n_own_, rolling_);
  }
  pairs_ = {};
  for (auto& sc : scratch_) sc.deferred = {};
  index_of_id_ = {};
  rebuild();
  compute_forces();
}

template <int D>
std::vector<WallLoad<Vec<D>>> DemSolver<D>::total_wall_loads() const {
  if (!halo_) return wall_loads_;
  std::vector<double> local, total(walls_.size() * 2 * D);
  for (const auto& l : wall_loads_)
    for (int k = 0; k < D; ++k) local.push_back(l.force[k]), local.push_back(l.impulse[k]);
  MPI_Allreduce(local.data(), total.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM, halo_->comm());
  std::vector<WallLoad<Vec<D>>> out(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w)
    for (int k = 0; k < D; ++k) out[w].force[k] = total[(w * D + k) * 2], out[w].impulse[k] = total[(w * D + k) * 2 + 1];
  return out;
}

template <int D>
void DemSolver<D>::split_work() {
  // A particle costs its integration and wall tests (~2 listed pairs) plus
  // its listed pairs; ranges are cut at equal shares of the total.
  const int nt = std::max(1, run_.threads);
  const std::size_t n = owned();
  split_.assign(nt + 1, static_cast<std::uint32_t>(n));
  split_[0] = 0;
  if (nt == 1 || n == 0) return;
  const double total = 2.0 * static_cast<double>(n) + static_cast<double>(nl_.pair_count());
  int t = 1;
  for (std::size_t i = 0; i < n && t < nt; ++i) {
    const double done = 2.0 * static_cast<double>(i + 1) + static_cast<double>(nl_.offset[i + 1]);
    while (t < nt && done >= total * t / nt) split_[t++] = static_cast<std::uint32_t>(i + 1);
  }
}

template <int D>
void DemSolver<D>::attach_bodies(std::vector<RigidBody<D>>* bodies, const PeriodicFrame<D>& frame) {
  bodies_ = bodies;
  frame_ = frame;
  const std::size_t nb = bodies ? bodies->size() : 0;
  bodies_c_.resize(nb);
  for (auto& b : bodies_c_) b.assign(p_.size(), rolling_);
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
    for (std::uint32_t i = 0; i < owned(); ++i) {  // a ghost touches the body on its own rank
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

// Contact history survives rebuilds: each active contact is found again in
// the new list by the ids of its particles (its orientation may flip).
template <int D>
void DemSolver<D>::transfer_history(const std::vector<std::uint32_t>& old_offset,
                                    const std::vector<std::uint32_t>& old_partner, const ContactStore<D>& old,
                                    const std::vector<std::int64_t>& old_id) {
  auto find = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {
    for (std::uint32_t k = nl_.offset[a]; k < nl_.offset[a + 1]; ++k)
      if (nl_.partner[k] == b) return k;
    return -1;
  };
  const std::size_t n_old = old_offset.size() - 1;
  for (std::size_t i = 0; i < n_old; ++i) {
    for (std::uint32_t k = old_offset[i]; k < old_offset[i + 1]; ++k) {
      const auto& h = old.hist[k];
      if (h.radius <= 0.0) continue;
      const std::uint32_t a = index_of_id_[old_id[i]], b = index_of_id_[old_id[old_partner[k]]];
      if (a == kNone || b == kNone) continue;  // a partner no longer on this rank
      if (std::int64_t q = find(a, b); q >= 0) {
        pairs_.hist[q] = h;
        if (rolling_) pairs_.roll[q] = old.roll[k];
      } else if ((q = find(b, a)) >= 0) {  // stored as seen from the first particle
        pairs_.hist[q] = {-h.force, h.radius};
        if (rolling_) pairs_.roll[q] = -old.roll[k];
      }
    }
  }
}

// ---- the force loop --------------------------------------------------------

template <int D>
template <class Law, bool Rolling>
void DemSolver<D>::forces_range(const Law& law, std::uint32_t lo, std::uint32_t hi, ThreadScratch& sc) {
  const double dt = run_.dt;
  const bool has_ext = !f_ext_.empty();
  const std::size_t n_own = owned();  // partners from here on are ghosts: their owner adds the reaction
  auto& deferred = sc.deferred;
  deferred.clear();
  // Eq. 1: gravity and external (fluid) forces; only this thread writes
  // directly into its own range.
  for (std::uint32_t i = lo; i < hi; ++i) {
    p_.f[i] = g_ * p_.mass[i];
    if (has_ext) p_.f[i] += f_ext_[i];
    p_.t[i] = spin_zero<D>();
  }
  for (std::uint32_t i = lo; i < hi; ++i) {
    const Vec<D> xi = p_.x[i], vi = p_.v[i];
    const Spin<D> wi = p_.w[i];
    const double ri = p_.radius[i], mi = p_.mass[i];
    const int mati = p_.material[i];
    Vec<D> fi = Vec<D>::zero();
    Spin<D> ti = spin_zero<D>();
    for (std::uint32_t k = nl_.offset[i]; k < nl_.offset[i + 1]; ++k) {
      const std::uint32_t j = nl_.partner[k];
      const Vec<D> d = p_.x[j] + nl_.image_shift(nl_.shift[k]) - xi;
      const double r2 = dot(d, d), rj = p_.radius[j], sum = ri + rj;
      auto& h = pairs_.hist[k];
      if (r2 >= sum * sum) {
        if (h.radius != 0.0) h.radius = 0.0;
        continue;
      }
      const double inv_r = 1.0 / std::sqrt(r2), mj = p_.mass[j];
      const double overlap = sum - r2 * inv_r;
      const Vec<D> nrm = d * inv_r;
      const double li = ri - 0.5 * overlap, lj = rj - 0.5 * overlap;
      const Vec<D> v_rel = (vi + spin_cross(wi, nrm * li)) - (p_.v[j] + spin_cross(p_.w[j], nrm * (-lj)));
      Touch<D> c{nrm, overlap, li, lj, v_rel, {ri * rj / sum, mi * mj / (mi + mj)}};
      if constexpr (Rolling) {
        c.w_rel = wi - p_.w[j];
        c.i_eff = 1 / (1 / (1 / p_.inv_inertia[i] + mi * ri * ri) + 1 / (1 / p_.inv_inertia[j] + mj * rj * rj));
      }
      const Response<D> r =
          respond<Law, Rolling>(law, c, mat_(mati, p_.material[j]), h, Rolling ? &pairs_.roll[k] : nullptr, dt);
      fi += r.force;
      ti += r.torque_i;
      if (j >= lo && j < hi) {
        p_.f[j] -= r.force;
        p_.t[j] += r.torque_j;
      } else if (j < n_own) {
        deferred.push_back({j, -r.force, r.torque_j});
      }
      sc.note(overlap / std::min(ri, rj), i, {PartnerKind::Particle, j});
    }
    p_.f[i] += fi;
    p_.t[i] += ti;
  }
  wall_contacts<Law, Rolling>(law, lo, hi, sc);
  if (bodies_) body_contacts<Law, Rolling>(law, lo, hi, sc);
}

// Flat domain walls: m* = m (Eq. 36 with an infinite wall mass).
template <int D>
template <class Law, bool Rolling>
void DemSolver<D>::wall_contacts(const Law& law, std::uint32_t lo, std::uint32_t hi, ThreadScratch& sc) {
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const FlatWall& wall = walls_[w];
    auto& store = walls_c_[w];
    Vec<D> nrm = Vec<D>::zero(), uw;
    nrm[wall.axis] = wall.side < 0 ? -1.0 : 1.0;
    for (int a = 0; a < D; ++a) uw[a] = wall.velocity[a];
    const bool moving = dot(uw, uw) > 0;
    Vec<D> fw = Vec<D>::zero();
    for (std::uint32_t i = lo; i < hi; ++i) {
      const double gap = wall.side < 0 ? p_.x[i][wall.axis] - wall.coordinate : wall.coordinate - p_.x[i][wall.axis];
      const double ri = p_.radius[i];
      const double overlap = ri - gap;
      auto& h = store.hist[i];
      if (overlap <= 0.0) {
        if (h.radius != 0.0) h.radius = 0.0;
        continue;
      }
      const double li = ri - 0.5 * overlap;
      Touch<D> c{nrm, overlap, li, 0.0, p_.v[i] + spin_cross(p_.w[i], nrm * li), {ri, p_.mass[i]}};
      if (moving) c.v_rel -= uw;  // the wall's in-plane motion
      if constexpr (Rolling) {
        c.w_rel = p_.w[i];
        c.i_eff = 1 / p_.inv_inertia[i] + p_.mass[i] * ri * ri;
      }
      const Response<D> r = respond<Law, Rolling>(law, c, mat_(p_.material[i], wall.material), h,
                                                  Rolling ? &store.roll[i] : nullptr, run_.dt);
      p_.f[i] += r.force;
      p_.t[i] += r.torque_i;
      fw -= r.force;
      sc.note(overlap / ri, i, {PartnerKind::Wall, static_cast<std::uint32_t>(w)});
    }
    sc.wall_f[w] = fw;
  }
}

// Particle-body contacts: the law with the body's material, m* = m_i (a
// body far heavier than a particle, or driven), at the body's surface
// velocity at the contact point.
template <int D>
template <class Law, bool Rolling>
void DemSolver<D>::body_contacts(const Law& law, std::uint32_t lo, std::uint32_t hi, ThreadScratch& sc) {
  for (std::size_t b = 0; b < body_cand_.size(); ++b) {
    RigidBody<D>& body = (*bodies_)[b];
    auto& store = bodies_c_[b];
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
      auto& h = store.hist[i];
      if (overlap <= 0.0) {
        if (h.radius != 0.0) h.radius = 0.0;
        continue;
      }
      const Vec<D> nrm = -n;  // from the particle towards the body
      const double li = ri - 0.5 * overlap;
      const Vec<D> xc = y + nrm * li;
      Touch<D> c{nrm, overlap, li, 0.0, p_.v[i] + spin_cross(p_.w[i], nrm * li) - body.point_velocity(xc),
                 {ri, p_.mass[i]}};
      if constexpr (Rolling) {
        c.w_rel = p_.w[i] - body.angular_velocity();
        c.i_eff = 1 / p_.inv_inertia[i] + p_.mass[i] * ri * ri;
      }
      const Response<D> r = respond<Law, Rolling>(law, c, mat_(p_.material[i], body.material()), h,
                                                  Rolling ? &store.roll[i] : nullptr, run_.dt);
      p_.f[i] += r.force;
      p_.t[i] += r.torque_i;
      fb -= r.force;
      tb += cross(xc - body.center(), -r.force);
      if constexpr (Rolling) tb -= r.rolling;
      sc.note(overlap / ri, i, {PartnerKind::Body, static_cast<std::uint32_t>(b)});
    }
    sc.body_f[b] = fb;
    sc.body_t[b] = tb;
  }
}

template <int D>
void DemSolver<D>::forces_range(std::uint32_t lo, std::uint32_t hi, int tid) {
  ThreadScratch& sc = scratch_[tid];
  sc.worst = 0;
  std::visit(
      [&](const auto& law) {  // the law and the rolling switch resolved once per force evaluation
        using Law = std::decay_t<decltype(law)>;
        if (rolling_) forces_range<Law, true>(law, lo, hi, sc);
        else forces_range<Law, false>(law, lo, hi, sc);
      },
      s_.contact_model);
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
  if (!halo_) return;
  // Every rank's particles push the body: the sums over the ranks, the same
  // bits on every rank, so that a free body moves alike everywhere.
  constexpr int w = D + static_cast<int>(sizeof(Spin<D>) / sizeof(double));
  std::vector<double> loads;
  loads.reserve(bodies_->size() * w);
  for (const RigidBody<D>& body : *bodies_) {
    const auto* f = reinterpret_cast<const double*>(&body.contact_force);
    const auto* t = reinterpret_cast<const double*>(&body.contact_torque);
    loads.insert(loads.end(), f, f + D);
    loads.insert(loads.end(), t, t + w - D);
  }
  sum_everywhere(halo_->comm(), loads);
  for (std::size_t b = 0; b < bodies_->size(); ++b) {
    RigidBody<D>& body = (*bodies_)[b];
    std::memcpy(&body.contact_force, loads.data() + b * w, D * sizeof(double));
    std::memcpy(&body.contact_torque, loads.data() + b * w + D, (w - D) * sizeof(double));
  }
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
  const int nth = std::max(1, run_.threads);
  if (nth == 1) {
    forces_range(0, static_cast<std::uint32_t>(owned()), 0);
  } else {
#pragma omp parallel num_threads(nth)
    {
      const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
      const std::uint32_t lo = split_[tid], hi = split_[tid + 1];
      forces_range(lo, hi, tid);
#pragma omp barrier
      apply_deferred(lo, hi, nt);
    }
  }
  finish_step(nth);
  tm_.contacts += seconds_since(t0);
}

// The worst overlap of the evaluation and the bodies' contact forces.
template <int D>
void DemSolver<D>::finish_step(int nth) {
  max_overlap_ = 0;
  for (int t = 0; t < nth; ++t)
    if (scratch_[t].worst > max_overlap_) {
      max_overlap_ = scratch_[t].worst;
      worst_i_ = scratch_[t].worst_i;
      worst_with_ = scratch_[t].worst_with;
    }
  sum_body_forces(nth);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    Vec<D> f = Vec<D>::zero();
    for (int t = 0; t < nth; ++t) f += scratch_[t].wall_f[w];
    wall_loads_[w].force = f;
  }
}

// One velocity-Verlet step: each thread owns a contiguous (cell-sorted)
// range of particles for the kicks, the drift and the forces; barriers only
// where a thread reads another's particles. One thread runs it inline,
// with no parallel region at all (small scenes pay no thread hand-off).
template <int D>
void DemSolver<D>::step() {
  const double dt = run_.dt, h = 0.5 * dt;
  const int nth = std::max(1, run_.threads);
  bool rebuilt = false;
  double t_rebuild = 0;
  const auto t0 = Clock::now();
  auto body = [&](int tid, int nt) {
    ThreadScratch& sc = scratch_[tid];
    // First half kick and drift; the displacement since the last build.
    std::uint32_t lo = split_[tid], hi = split_[tid + 1];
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
    auto once = [&] {
      double m = 0;
      for (int t = 0; t < nt; ++t) m = std::max(m, scratch_[t].max_disp2);
      if (halo_) m = halo_->max(m);  // every rank rebuilds at once
      if (m > 0.25 * nl_.skin() * nl_.skin()) {
        const auto tr = Clock::now();
        rebuild();
        rebuilt = true;
        t_rebuild = seconds_since(tr);
      } else {
        if (bodies_moved_far()) {
          const auto tr = Clock::now();
          find_body_candidates();
          rebuilt = true;
          t_rebuild = seconds_since(tr);
          tm_.neighbor += t_rebuild;
        }
        if (halo_) halo_->update_ghosts(p_, n_own_);  // the neighbours' drifted particles
      }
    };
    if (nt == 1) {
      once();
    } else {
#pragma omp barrier
#pragma omp master
      once();  // on the main thread: MPI is initialised MPI_THREAD_FUNNELED
#pragma omp barrier
    }
    lo = split_[tid];  // a rebuild re-sorts and re-splits
    hi = split_[tid + 1];
    forces_range(lo, hi, tid);
    if (nt > 1) {
#pragma omp barrier
      apply_deferred(lo, hi, nt);
    }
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
  };
  if (nth == 1) {
    body(0, 1);
  } else {
#pragma omp parallel num_threads(nth)
    body(omp_get_thread_num(), omp_get_num_threads());
  }
  if (rebuilt) tm_.contacts -= t_rebuild;
  for (auto& l : wall_loads_) l.impulse += l.force * h;  // velocity Verlet: h (F^n + F^n+1) per step
  finish_step(nth);
  for (auto& l : wall_loads_) l.impulse += l.force * h;
  double check = 0;
  for (int t = 0; t < nth; ++t) check += scratch_[t].check;
  ++steps_;
  const bool bad = !std::isfinite(check) || max_overlap_ > max_overlap_limit_;
  if (halo_ && halo_->max(bad ? 1.0 : 0.0) > 0 && !bad)  // every rank stops together
    throw RunError("stopped at DEM step " + std::to_string(steps_) + ": another MPI rank's particles went wrong (its "
                   "message says where)");
  if (bad) check_state();
}

// Says where the state went wrong; called only once it has.
template <int D>
void DemSolver<D>::check_state() const {
  std::ostringstream m;
  for (std::size_t i = 0; i < owned(); ++i) {
    bool ok = true;
    for (int k = 0; k < D; ++k) ok &= std::isfinite(p_.x[i][k]) && std::isfinite(p_.v[i][k]) && std::isfinite(p_.f[i][k]);
    if (!ok) {
      m << "particle id " << p_.id[i] << " has a non-finite position, velocity or force at DEM step " << steps_
        << "; likely cause: a time step too large for the contact stiffness, or a non-finite external force";
      throw RunError(m.str());
    }
  }
  if (max_overlap_ > max_overlap_limit_) {
    m << "overlap of " << max_overlap_ << " of the smaller radius between particle id " << p_.id[worst_i_];
    switch (worst_with_.kind) {
      case PartnerKind::Particle: m << " and particle id " << p_.id[worst_with_.index]; break;
      case PartnerKind::Wall: m << " and domain wall " << worst_with_.index; break;
      case PartnerKind::Body: m << " and body " << (*bodies_)[worst_with_.index].name(); break;
    }
    m << " at DEM step " << steps_ << " (limit [dem] max_overlap = " << max_overlap_limit_
      << "); likely cause: impact speeds too high for the time step, or particles created overlapping";
    throw RunError(m.str());
  }
}

// ---- counters --------------------------------------------------------------

template <int D>
template <typename F>
void DemSolver<D>::for_each_contact(F&& f) const {
  for (std::uint32_t i = 0; i < owned(); ++i) {
    const double ri = p_.radius[i], mi = p_.mass[i];
    for (std::uint32_t k = nl_.offset[i]; k < nl_.offset[i + 1]; ++k) {
      const std::uint32_t j = nl_.partner[k];
      const Vec<D> d = p_.x[j] + nl_.image_shift(nl_.shift[k]) - p_.x[i];
      const double sum = ri + p_.radius[j], r = norm(d);
      if (r >= sum) continue;
      f(i, Partner{PartnerKind::Particle, j}, sum - r,
        contact::PairMass{ri * p_.radius[j] / sum, mi * p_.mass[j] / (mi + p_.mass[j])},
        mat_(p_.material[i], p_.material[j]), pairs_.hist[k], rolling_ ? &pairs_.roll[k] : nullptr);
    }
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const FlatWall& wall = walls_[w];
      const double gap = wall.side < 0 ? p_.x[i][wall.axis] - wall.coordinate : wall.coordinate - p_.x[i][wall.axis];
      if (ri - gap <= 0) continue;
      f(i, Partner{PartnerKind::Wall, static_cast<std::uint32_t>(w)}, ri - gap, contact::PairMass{ri, mi},
        mat_(p_.material[i], wall.material), walls_c_[w].hist[i], rolling_ ? &walls_c_[w].roll[i] : nullptr);
    }
    for (std::size_t b = 0; bodies_ && b < bodies_->size(); ++b) {
      const RigidBody<D>& body = (*bodies_)[b];
      const double gap = body.distance(frame_.image_of(body, p_.x[i]), nullptr);
      if (ri - gap <= 0) continue;
      f(i, Partner{PartnerKind::Body, static_cast<std::uint32_t>(b)}, ri - gap, contact::PairMass{ri, mi},
        mat_(p_.material[i], body.material()), bodies_c_[b].hist[i], rolling_ ? &bodies_c_[b].roll[i] : nullptr);
    }
  }
}

template <int D>
std::size_t DemSolver<D>::active_contacts() const {
  std::size_t c = 0;
  const std::uint32_t n = static_cast<std::uint32_t>(owned());
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t k = nl_.offset[i]; k < nl_.offset[i + 1]; ++k)
      c += pairs_.hist[k].radius > 0 && pair_is_mine(i, nl_.partner[k]);
  for (const auto& w : walls_c_)
    for (std::uint32_t i = 0; i < n; ++i) c += w.hist[i].radius > 0;
  for (const auto& b : bodies_c_)
    for (const auto& h : b.hist) c += h.radius > 0;
  return c;
}

template <int D>
std::size_t DemSolver<D>::listed_pairs() const {
  if (!halo_) return nl_.pair_count();
  std::size_t c = 0;
  for (std::uint32_t i = 0; i < n_own_; ++i)
    for (std::uint32_t k = nl_.offset[i]; k < nl_.offset[i + 1]; ++k) c += pair_is_mine(i, nl_.partner[k]);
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
      if (pairs_.hist[k].radius > 0) {
        ++z[i];
        ++z[nl_.partner[k]];
      }
  for (const auto& w : walls_c_)
    for (std::size_t i = 0; i < w.hist.size(); ++i) z[i] += w.hist[i].radius > 0;
  for (const auto& b : bodies_c_)
    for (std::size_t i = 0; i < b.hist.size(); ++i) z[i] += b.hist[i].radius > 0;
  return z;
}

template <int D>
double DemSolver<D>::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < owned(); ++i)
    e += 0.5 * p_.mass[i] * dot(p_.v[i], p_.v[i]) + 0.5 / p_.inv_inertia[i] * spin_dot(p_.w[i], p_.w[i]);
  return e;
}

template <int D>
double DemSolver<D>::elastic_energy() const {
  double e = 0;
  std::visit(
      [&](const auto& law) {
        for_each_contact([&](std::uint32_t, Partner, double overlap, const contact::PairMass& pm, const PairProps& pp,
                             const contact::TangentialHistory<D>& h, const Spin<D>* roll) {
          e += law.energy(overlap, pm, pp, h);
          if (roll && pp.rolling_friction > 0) e += rolling_energy<D>(law, overlap, pm, pp, *roll);
        });
      },
      s_.contact_model);
  return e;
}

template class DemSolver<2>;
template class DemSolver<3>;

}  // namespace ibdem
