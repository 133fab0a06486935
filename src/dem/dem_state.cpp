// The DEM's part of a checkpoint (dem_solver.hpp save_state/load_state).
// Everything that decides the next step is stored as it is in memory, so a
// resumed run takes the same neighbor-list rebuilds and sums the forces in
// the same order: bit-identical with the same thread count.
#include <string>

#include "ibdem/dem/dem_solver.hpp"

namespace ibdem {

namespace {
// Every particle field with its checkpoint name (P: Particles<D>, const or not).
template <typename P, typename F>
void for_each_field(P& p, F&& f) {
  f("x", p.x); f("v", p.v); f("f", p.f); f("w", p.w); f("t", p.t);
  f("radius", p.radius); f("mass", p.mass); f("inv_mass", p.inv_mass); f("inv_inertia", p.inv_inertia);
  f("material", p.material); f("band", p.band); f("id", p.id);
}

template <int D>
void particles_io(StateWriter& w, const Particles<D>& p) {
  for_each_field(p, [&](const char* name, const auto& a) { w.array(std::string("dem/particles/") + name, a); });
}
}  // namespace

template <int D>
void load_particles(const StateReader& r, Particles<D>& p) {
  std::vector<std::int64_t> ids;
  r.array("dem/particles/id", ids);
  const std::size_t n = ids.size();
  p.resize(n);
  for_each_field(p, [&](const char* name, auto& a) { r.array(std::string("dem/particles/") + name, a, n); });
  for (std::size_t i = 0; i < n; ++i)
    if (p.id[i] < 0 || static_cast<std::size_t>(p.id[i]) >= n) r.fail("dem/particles/id holds an id out of range");
}

template <int D>
void DemSolver<D>::save_state(StateWriter& w) const {
  particles_io(w, p_);
  w.integer("dem/steps", static_cast<std::int64_t>(steps_));
  w.array("dem/neighbor/offset", nl_.offset);
  w.array("dem/neighbor/partner", nl_.partner);
  w.array("dem/neighbor/shift", nl_.shift);
  w.array("dem/neighbor/build_positions", nl_.build_positions());
  w.integer("dem/neighbor/builds", nl_.builds());
  w.array("dem/history/pairs", hist_);
  for (std::size_t k = 0; k < wall_hist_.size(); ++k) w.array("dem/history/wall_" + std::to_string(k), wall_hist_[k]);
  for (std::size_t b = 0; b < body_hist_.size(); ++b) {
    const std::string at = "dem/bodies/" + std::to_string(b) + "/";
    w.array(at + "history", body_hist_[b]);
    w.array(at + "candidates", body_cand_[b]);
  }
  w.array("dem/bodies/search_position", body_cand_pos_);
  w.array("dem/bodies/search_rotation", body_cand_angle_);
  w.array("dem/external_force", f_ext_);
}

template <int D>
void DemSolver<D>::load_state(const StateReader& r) {
  const std::size_t n = p_.size();
  Particles<D> p;
  load_particles(r, p);
  if (p.size() != n) r.fail("the checkpoint holds " + std::to_string(p.size()) + " particles, this solver " + std::to_string(n));
  p_ = std::move(p);
  steps_ = static_cast<std::uint64_t>(r.integer("dem/steps"));
  r.array("dem/neighbor/offset", nl_.offset, n + 1);
  r.array("dem/neighbor/partner", nl_.partner);
  r.array("dem/neighbor/shift", nl_.shift, nl_.partner.size());
  if (nl_.offset.back() != nl_.partner.size()) r.fail("dem/neighbor/offset does not match the partner list");
  for (auto j : nl_.partner)
    if (j >= n) r.fail("dem/neighbor/partner holds a particle out of range");
  std::vector<Vec<D>> xb;
  r.array("dem/neighbor/build_positions", xb, n);
  nl_.restore(std::move(xb), static_cast<int>(r.integer("dem/neighbor/builds")));
  r.array("dem/history/pairs", hist_, nl_.partner.size());
  for (std::size_t k = 0; k < wall_hist_.size(); ++k)
    r.array("dem/history/wall_" + std::to_string(k), wall_hist_[k], n);
  for (std::size_t b = 0; b < body_hist_.size(); ++b) {
    const std::string at = "dem/bodies/" + std::to_string(b) + "/";
    r.array(at + "history", body_hist_[b], n);
    r.array(at + "candidates", body_cand_[b]);
    for (auto i : body_cand_[b])
      if (i >= n) r.fail(at + "candidates holds a particle out of range");
  }
  r.array("dem/bodies/search_position", body_cand_pos_, body_hist_.size());
  r.array("dem/bodies/search_rotation", body_cand_angle_, body_hist_.size());
  r.array("dem/external_force", f_ext_);
  if (!f_ext_.empty() && f_ext_.size() != n) r.fail("dem/external_force does not match the particle count");
  index_of_id_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) index_of_id_[p_.id[i]] = static_cast<std::uint32_t>(i);
}

template void load_particles<2>(const StateReader&, Particles<2>&);
template void load_particles<3>(const StateReader&, Particles<3>&);
template void DemSolver<2>::save_state(StateWriter&) const;
template void DemSolver<3>::save_state(StateWriter&) const;
template void DemSolver<2>::load_state(const StateReader&);
template void DemSolver<3>::load_state(const StateReader&);

}  // namespace ibdem
