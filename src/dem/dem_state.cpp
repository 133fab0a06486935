// The DEM's part of a checkpoint (dem_solver.hpp save_state/load_state).
// Everything that decides the next step is stored as it is in memory, so a
// resumed run takes the same neighbor-list rebuilds and sums the forces in
// the same order: bit-identical with the same thread count.
#include <malloc.h>

#include <cstring>
#include <string>
#include <type_traits>

#include "ibdem/dem/checkpoint_pieces.hpp"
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

// The walls' force and impulse (the wall probe's accumulators).
template <typename V>
void save_wall_loads(StateWriter& w, const std::vector<WallLoad<V>>& loads) {
  std::vector<V> wf, wi;
  for (const auto& l : loads) {
    wf.push_back(l.force);
    wi.push_back(l.impulse);
  }
  w.array("dem/walls/force", wf);
  w.array("dem/walls/impulse", wi);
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
  if (halo_) throw RunError("a DEM divided between ranks is written by save_gathered on rank 0 (a bug)");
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
  save_wall_loads(w, wall_loads_);
}

template <int D>
void DemSolver<D>::pair_records(std::size_t& from, std::size_t at_least, std::vector<PairRecord<D>>& out) const {
  const std::size_t n = owned();
  for (; from < n && out.size() < at_least; ++from)
    for (std::uint32_t k = nl_.offset[from]; k < nl_.offset[from + 1]; ++k) {
      const std::uint32_t j = nl_.partner[k];
      if (pairs_.hist[k].radius <= 0 || !pair_is_mine(static_cast<std::uint32_t>(from), j)) continue;
      out.push_back({p_.id[from], p_.id[j], pairs_.hist[k], rolling_ ? pairs_.roll[k] : spin_zero<D>()});
    }
}

template <int D>
std::size_t DemSolver<D>::pair_record_count() const {
  std::size_t c = 0;
  for (std::size_t i = 0; i < owned(); ++i)
    for (std::uint32_t k = nl_.offset[i]; k < nl_.offset[i + 1]; ++k)
      c += pairs_.hist[k].radius > 0 && pair_is_mine(static_cast<std::uint32_t>(i), nl_.partner[k]);
  return c;
}

namespace {
// A particle field's values per particle in a checkpoint row: doubles as
// they are, an integer as one int64 in the bits of a double.
template <typename T>
constexpr std::size_t row_doubles() {
  return std::is_integral_v<T> ? 1 : sizeof(T) / sizeof(double);
}
}  // namespace

template <int D>
int DemSolver<D>::checkpoint_row_width() const {
  constexpr int h = sizeof(contact::TangentialHistory<D>) / sizeof(double), sp = sizeof(Spin<D>) / sizeof(double);
  int fields = 0;
  Particles<D>::for_each_field(p_, [&](const ParticleField&, const auto& a) {
    fields += static_cast<int>(row_doubles<std::decay_t<decltype(a[0])>>());
  });
  return fields + static_cast<int>(walls_c_.size() + bodies_c_.size()) * (h + (rolling_ ? sp : 0)) + (ext_ ? D : 0) + D;
}

template <int D>
void DemSolver<D>::append_checkpoint_rows(const std::uint32_t* which, std::size_t n, std::vector<double>& out) const {
  auto put = [&](const auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_integral_v<T>) {
      const std::int64_t x = v;
      double d;
      std::memcpy(&d, &x, sizeof d);
      out.push_back(d);
    } else {
      const auto* d = reinterpret_cast<const double*>(&v);
      out.insert(out.end(), d, d + sizeof(v) / sizeof(double));
    }
  };
  const auto& xb = nl_.build_positions();
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t i = which[q];
    Particles<D>::for_each_field(p_, [&](const ParticleField&, const auto& a) { put(a[i]); });
    for (const auto* stores : {&walls_c_, &bodies_c_})
      for (const auto& w : *stores) {
        put(w.hist[i]);
        if (rolling_) put(w.roll[i]);
      }
    if (ext_) put(f_ext_[i]);
    put(xb[i]);
  }
}

template <int D>
void DemSolver<D>::save_gathered(StateWriter& w, CheckpointPieces<D>& pieces,
                                 const std::vector<WallLoad<Vec<D>>>& loads, std::size_t piece_bytes) const {
  w.integer("dem/steps", static_cast<std::int64_t>(steps_));
  w.integer("dem/neighbor/builds", nl_.builds());
  constexpr std::size_t h = sizeof(contact::TangentialHistory<D>) / sizeof(double), sp = sizeof(Spin<D>) / sizeof(double);
  {  // the pair springs, rank by rank (rank 0's first), as one rank's gather would list them
    const std::vector<std::uint64_t> counts = pieces.record_counts();
    std::uint64_t total = 0;
    for (auto c : counts) total += c;
    const std::string at = "dem/contacts/records/";
    w.begin_rows(at + "ids", 'i', total, 2);
    w.begin_rows(at + "history", 'd', total, h);
    if (rolling_) w.begin_rows(at + "rolling", 'd', total, sp);
    std::vector<PairRecord<D>> piece;
    std::vector<std::int64_t> ids;
    std::vector<double> col;
    const std::size_t per_piece = std::max<std::size_t>(1, piece_bytes / sizeof(PairRecord<D>));
    for (int r = 0; r < static_cast<int>(counts.size()); ++r)
      for (pieces.records(r, per_piece, piece); !piece.empty(); pieces.records(r, per_piece, piece)) {
        ids.clear();
        for (const auto& rec : piece) ids.insert(ids.end(), {rec.a, rec.b});
        w.put_rows(at + "ids", ids.data(), piece.size());
        col.clear();
        for (const auto& rec : piece) {
          const auto* d = reinterpret_cast<const double*>(&rec.h);
          col.insert(col.end(), d, d + h);
        }
        w.put_rows(at + "history", col.data(), piece.size());
        if (!rolling_) continue;
        col.clear();
        for (const auto& rec : piece) {
          const auto* d = reinterpret_cast<const double*>(&rec.roll);
          col.insert(col.end(), d, d + sp);
        }
        w.put_rows(at + "rolling", col.data(), piece.size());
      }
    w.end_rows(at + "ids");
    w.end_rows(at + "history");
    if (rolling_) w.end_rows(at + "rolling");
  }
  // Rows of checkpoint_row_width() doubles per particle, by id, in id
  // ranges: the particle's fields, its wall springs, its body springs (each:
  // history, rolling), the held drag (with gas), then its position at the
  // last neighbor-list build. Each column group is its own entry, as
  // save_state writes it (integers as int64).
  const std::size_t n = pieces.total(), width = static_cast<std::size_t>(checkpoint_row_width());
  const std::size_t nw = walls_c_.size(), nb = bodies_c_.size(), per = h + (rolling_ ? sp : 0);
  struct Column {
    std::string name;
    std::size_t at, width, rows;
    char kind;
  };
  std::vector<Column> cols;
  std::size_t at = 0;
  Particles<D>::for_each_field(p_, [&](const ParticleField& f, const auto& a) {
    using T = std::decay_t<decltype(a[0])>;
    cols.push_back({std::string("dem/particles/") + f.name, at, row_doubles<T>(), n, std::is_integral_v<T> ? 'i' : 'd'});
    at += row_doubles<T>();
  });
  for (std::size_t k = 0; k < nw + nb; ++k) {  // the walls', then the bodies' springs
    const std::string g = k < nw ? "dem/contacts/wall_" + std::to_string(k) + "/" : "dem/bodies/" + std::to_string(k - nw) + "/";
    cols.push_back({g + "history", at + k * per, h, n, 'd'});
    if (rolling_) cols.push_back({g + "rolling", at + k * per + h, sp, n, 'd'});
    if (k >= nw) w.array(g + "candidates", std::vector<std::uint32_t>{});  // searched afresh at the resume
  }
  cols.push_back({"dem/external_force", width - 2 * D, D, ext_ ? n : 0, 'd'});
  cols.push_back({"dem/neighbor/build_positions", width - D, D, n, 'd'});
  for (const Column& c : cols) w.begin_rows(c.name, c.kind, c.rows, c.width);
  const std::size_t span = std::max<std::size_t>(1, piece_bytes / (width * sizeof(double)));
  std::vector<double> rows, col;
  std::vector<std::int64_t> ints;
  for (std::size_t first = 0; first < n; first += span) {
    const std::size_t last = std::min(n, first + span);
    pieces.rows(static_cast<std::int64_t>(first), static_cast<std::int64_t>(last), rows);
    for (const Column& c : cols) {
      if (c.rows == 0) continue;
      // The column's 8-byte values: doubles, or int64 in their bits.
      auto take = [&](auto& out) {
        out.resize((last - first) * c.width);
        for (std::size_t i = 0; i < last - first; ++i)
          std::memcpy(out.data() + i * c.width, rows.data() + i * width + c.at, c.width * sizeof(double));
        w.put_rows(c.name, out.data(), last - first);
      };
      if (c.kind == 'i') take(ints);
      else take(col);
    }
  }
  for (const Column& c : cols) w.end_rows(c.name);
  w.array("dem/bodies/search_position", body_cand_pos_);
  w.array("dem/bodies/search_rotation", body_cand_angle_);
  save_wall_loads(w, loads);
}

// Rows `rows` (ascending) of a per-particle entry of n rows, read in pieces
// of 64k rows: a rank of a resumed run never holds the whole of one.
template <typename T>
void read_kept(const StateReader& r, const std::string& name, const std::vector<std::uint32_t>& rows, std::size_t n,
               std::vector<T>& out) {
  if (r.rows(name) != n) r.fail(name + " has " + std::to_string(r.rows(name)) + " rows where the checkpoint has " +
                                std::to_string(n) + " particles");
  constexpr std::size_t piece = std::size_t{1} << 16;
  out.clear();
  out.reserve(rows.size());
  std::vector<T> got;
  auto next = rows.begin();
  for (std::size_t first = 0; first < n && next != rows.end(); first += piece) {
    const std::size_t last = std::min(n, first + piece);
    if (*next >= last) continue;
    r.array_rows(name, first, last - first, got);
    for (; next != rows.end() && *next < last; ++next) out.push_back(got[*next - first]);
  }
}

// A checkpoint onto a fresh neighbor list: the particles (of this rank's
// slab, on several ranks) and their wall springs, the pair springs as
// records (from the file's records, or from its list), then a rebuild.
// Each entry is read in pieces, keeping this rank's rows: no rank holds
// every particle (docs/parallel.md, memory).
template <int D>
void DemSolver<D>::load_rebuilt(const StateReader& r) {
  const std::size_t n_all = r.rows("dem/particles/id");
  // The list is built where the run built its last one (the positions at
  // that build, as the slabs were then), so that the next rebuild and the
  // wrapping of periodic positions fall at the same steps as without the
  // stop: the resumed run then differs only in the order of its force sums.
  Particles<D> at_build;
  r.array("dem/neighbor/build_positions", at_build.x, n_all);
  std::vector<std::uint32_t> rows;
  if (halo_) {
    if (n_all != n_total_)
      r.fail("the checkpoint holds " + std::to_string(n_all) + " particles, this run " + std::to_string(n_total_));
    rows = halo_->owned_of(at_build);  // by the build positions: the slabs as at the last rebuild
  } else {
    if (n_all != p_.size())
      r.fail("the checkpoint holds " + std::to_string(n_all) + " particles, this solver " + std::to_string(p_.size()));
    rows.resize(n_all);
    for (std::uint32_t i = 0; i < n_all; ++i) rows[i] = i;
  }
  // What the constructor built from the set it was given is replaced here:
  // handed back first (a rank's particles, list and springs).
  p_ = Particles<D>();
  pairs_ = {};
  for (auto* stores : {&walls_c_, &bodies_c_})
    for (auto& c : *stores) c = {};
  std::vector<std::uint32_t>().swap(nl_.offset);
  std::vector<std::uint32_t>().swap(nl_.partner);
  std::vector<std::uint8_t>().swap(nl_.shift);
  index_of_id_ = {};
  malloc_trim(0);
  Particles<D> p;
  Particles<D>::for_each_field(p, [&](const ParticleField& f, auto& a) {
    read_kept(r, std::string("dem/particles/") + f.name, rows, n_all, a);
  });
  std::vector<char> mine(n_all, 0);  // this rank's particles, by id
  for (const std::int64_t id : p.id) {
    if (id < 0 || static_cast<std::size_t>(id) >= n_all) r.fail("dem/particles/id holds an id out of range");
    mine[id] = 1;
  }
  std::vector<Vec<D>> now(n_all);  // where the particles are, by id
  for (std::size_t q = 0; q < rows.size(); ++q) {
    now[p.id[q]] = p.x[q];
    p.x[q] = at_build.x[rows[q]];
  }
  at_build = Particles<D>();
  n_own_ = rows.size();
  p_ = std::move(p);
  if (const std::size_t nf = r.rows("dem/external_force"); nf > 0) {  // the held drag (with gas)
    if (nf != n_all) r.fail("dem/external_force does not match the particle count");
    ext_ = true;
    read_kept(r, "dem/external_force", rows, n_all, f_ext_);
  }
  for (auto [stores, at] : {std::pair{&walls_c_, std::string("dem/contacts/wall_")}, std::pair{&bodies_c_, std::string("dem/bodies/")}})
    for (std::size_t k = 0; k < stores->size(); ++k) {
      ContactStore<D>& c = (*stores)[k];
      const std::string g = at + std::to_string(k) + "/";
      read_kept(r, g + "history", rows, n_all, c.hist);
      c.roll.clear();
      if (rolling_) read_kept(r, g + "rolling", rows, n_all, c.roll);
    }
  steps_ = static_cast<std::uint64_t>(r.integer("dem/steps"));
  if (r.has("dem/walls/force")) {
    std::vector<Vec<D>> wf, wi;
    r.array("dem/walls/force", wf, walls_.size());
    r.array("dem/walls/impulse", wi, walls_.size());
    const bool first = !halo_ || halo_->rank() == 0;  // summed over the ranks: rank 0 carries them on
    for (std::size_t k = 0; k < walls_.size(); ++k) wall_loads_[k] = first ? WallLoad<Vec<D>>{wf[k], wi[k]} : WallLoad<Vec<D>>{};
  }
  nl_.restore({}, static_cast<int>(r.integer("dem/neighbor/builds")));
  rebuild();  // ghosts, a fresh list; the forces are the file's
  // The pair springs that touch this rank's particles (a pair across a cut
  // is listed, and needs its spring, on both sides), into the fresh list a
  // piece at a time (matched by id: in any order).
  std::vector<PairRecord<D>> records;
  auto keep = [&](std::int64_t a, std::int64_t b, const contact::TangentialHistory<D>& h, const Spin<D>& roll) {
    if (a < 0 || b < 0 || static_cast<std::size_t>(std::max(a, b)) >= n_all) return false;
    if (mine[a] || mine[b]) records.push_back({a, b, h, roll});
    return true;
  };
  if (r.has("dem/contacts/records/ids")) {
    const std::string at = "dem/contacts/records/";
    const std::size_t n_rec = r.rows(at + "ids");
    constexpr std::size_t piece = std::size_t{1} << 16;
    std::vector<contact::TangentialHistory<D>> hist;
    std::vector<Spin<D>> roll;
    for (std::size_t first = 0; first < n_rec; first += piece) {
      const std::size_t n = std::min(piece, n_rec - first);
      const std::vector<std::int64_t> ids = r.read_integer_rows(at + "ids", 2, first, n);
      r.array_rows(at + "history", first, n, hist);
      if (rolling_) r.array_rows(at + "rolling", first, n, roll);
      for (std::size_t k = 0; k < n; ++k)
        if (!keep(ids[2 * k], ids[2 * k + 1], hist[k], rolling_ ? roll[k] : spin_zero<D>()))
          r.fail(at + "ids holds an id out of range");
      apply_records(records);
      records.clear();
    }
  } else {  // a one-rank checkpoint: its list, in its stored order
    const std::vector<std::int64_t> ids = r.read_integers("dem/particles/id");
    std::vector<std::uint32_t> offset, partner;
    r.array("dem/neighbor/offset", offset, n_all + 1);
    r.array("dem/neighbor/partner", partner);
    ContactStore<D> pairs;
    load_store(r, "dem/contacts/pairs/", pairs, partner.size(), rolling_);
    if (offset.back() != partner.size()) r.fail("dem/neighbor/offset does not match the partner list");
    for (std::size_t i = 0; i < n_all; ++i)
      for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) {
        if (partner[k] >= n_all) r.fail("dem/neighbor/partner holds a particle out of range");
        if (pairs.hist[k].radius > 0 &&
            !keep(ids[i], ids[partner[k]], pairs.hist[k], rolling_ ? pairs.roll[k] : spin_zero<D>()))
          r.fail("dem/particles/id holds an id out of range");
      }
    apply_records(records);
  }
  for (std::size_t i = 0; i < owned(); ++i) p_.x[i] = now[p_.id[i]];  // back to where the particles are
  if (halo_) halo_->update_ghosts(p_, n_own_);
}

template <int D>
void DemSolver<D>::load_state(const StateReader& r) {
  if (halo_ || r.has("dem/contacts/records/ids")) {
    load_rebuilt(r);
    return;
  }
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
template void DemSolver<2>::pair_records(std::size_t&, std::size_t, std::vector<PairRecord<2>>&) const;
template std::size_t DemSolver<2>::pair_record_count() const;
template int DemSolver<2>::checkpoint_row_width() const;
template void DemSolver<2>::append_checkpoint_rows(const std::uint32_t*, std::size_t, std::vector<double>&) const;
template void DemSolver<2>::save_gathered(StateWriter&, CheckpointPieces<2>&,
                                          const std::vector<WallLoad<Vec<2>>>&, std::size_t) const;
template void DemSolver<3>::pair_records(std::size_t&, std::size_t, std::vector<PairRecord<3>>&) const;
template std::size_t DemSolver<3>::pair_record_count() const;
template int DemSolver<3>::checkpoint_row_width() const;
template void DemSolver<3>::append_checkpoint_rows(const std::uint32_t*, std::size_t, std::vector<double>&) const;
template void DemSolver<3>::save_gathered(StateWriter&, CheckpointPieces<3>&,
                                          const std::vector<WallLoad<Vec<3>>>&, std::size_t) const;

}  // namespace ibdem
