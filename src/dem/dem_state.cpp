// The DEM's part of a checkpoint (dem_solver.hpp save_state/load_state).
// Everything that decides the next step is stored as it is in memory, so a
// resumed run takes the same neighbor-list rebuilds and sums the forces in
// the same order: bit-identical with the same thread count.
#include <string>

#include "ibdem/dem/dem_solver.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {

template <int D>
void save_store(StateWriter& w, const std::string& at, const ContactStore<D>& c) {
  w.array(at + "history", c.hist);
  if (!c.roll.empty()) w.array(at + "rolling", c.roll);
}

template <int D>
void load_store(const StateReader& r, const std::string& at, ContactStore<D>& c, std::size_t n, bool rolling) {
  r.array(at + "history", c.hist, n);
  c.roll.clear();
  if (rolling) r.array(at + "rolling", c.roll, n);
}

}  // namespace

template <int D>
void load_particles(const StateReader& r, Particles<D>& p) {
  std::vector<std::int64_t> ids;
  r.array("dem/particles/id", ids);
  const std::size_t n = ids.size();
  p.resize(n);
  Particles<D>::for_each_field(
      p, [&](const ParticleField& f, auto& a) { r.array(std::string("dem/particles/") + f.name, a, n); });
  for (std::size_t i = 0; i < n; ++i)
    if (p.id[i] < 0 || static_cast<std::size_t>(p.id[i]) >= n) r.fail("dem/particles/id holds an id out of range");
}

template <int D>
void DemSolver<D>::save_state(StateWriter& w) const {
  if (halo_) throw RunError("checkpoints of particles divided between MPI ranks are not written yet (issue 19)");
  Particles<D>::for_each_field(
      p_, [&](const ParticleField& f, const auto& a) { w.array(std::string("dem/particles/") + f.name, a); });
  w.integer("dem/steps", static_cast<std::int64_t>(steps_));
  w.array("dem/neighbor/offset", nl_.offset);
  w.array("dem/neighbor/partner", nl_.partner);
  w.array("dem/neighbor/shift", nl_.shift);
  w.array("dem/neighbor/build_positions", nl_.build_positions());
  w.integer("dem/neighbor/builds", nl_.builds());
  save_store(w, "dem/contacts/pairs/", pairs_);
  for (std::size_t k = 0; k < walls_c_.size(); ++k) save_store(w, "dem/contacts/wall_" + std::to_string(k) + "/", walls_c_[k]);
  for (std::size_t b = 0; b < bodies_c_.size(); ++b) {
    const std::string at = "dem/bodies/" + std::to_string(b) + "/";
    save_store(w, at, bodies_c_[b]);
    w.array(at + "candidates", body_cand_[b]);
  }
  w.array("dem/bodies/search_position", body_cand_pos_);
  w.array("dem/bodies/search_rotation", body_cand_angle_);
  w.array("dem/external_force", f_ext_);
  std::vector<Vec<D>> wf, wi;
  for (const auto& l : wall_loads_) {
    wf.push_back(l.force);
    wi.push_back(l.impulse);
  }
  w.array("dem/walls/force", wf);
  w.array("dem/walls/impulse", wi);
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
  load_store(r, "dem/contacts/pairs/", pairs_, nl_.partner.size(), rolling_);
  for (std::size_t k = 0; k < walls_c_.size(); ++k)
    load_store(r, "dem/contacts/wall_" + std::to_string(k) + "/", walls_c_[k], n, rolling_);
  for (std::size_t b = 0; b < bodies_c_.size(); ++b) {
    const std::string at = "dem/bodies/" + std::to_string(b) + "/";
    load_store(r, at, bodies_c_[b], n, rolling_);
    r.array(at + "candidates", body_cand_[b]);
    for (auto i : body_cand_[b])
      if (i >= n) r.fail(at + "candidates holds a particle out of range");
  }
  r.array("dem/bodies/search_position", body_cand_pos_, bodies_c_.size());
  r.array("dem/bodies/search_rotation", body_cand_angle_, bodies_c_.size());
  r.array("dem/external_force", f_ext_);
  if (!f_ext_.empty() && f_ext_.size() != n) r.fail("dem/external_force does not match the particle count");
  if (r.has("dem/walls/force")) {  // absent in checkpoints written before the wall loads
    std::vector<Vec<D>> wf, wi;
    r.array("dem/walls/force", wf, walls_.size());
    r.array("dem/walls/impulse", wi, walls_.size());
    for (std::size_t k = 0; k < walls_.size(); ++k) wall_loads_[k] = {wf[k], wi[k]};
  }
  index_of_id_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) index_of_id_[p_.id[i]] = static_cast<std::uint32_t>(i);
  split_work();
}

template void load_particles<2>(const StateReader&, Particles<2>&);
template void load_particles<3>(const StateReader&, Particles<3>&);
template void DemSolver<2>::save_state(StateWriter&) const;
template void DemSolver<3>::save_state(StateWriter&) const;
template void DemSolver<2>::load_state(const StateReader&);
template void DemSolver<3>::load_state(const StateReader&);

}  // namespace ibdem
