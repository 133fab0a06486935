// Owned particles, ghosts and migration across MPI ranks
// (parallel/particle_halo.hpp).
#include "ibdem/parallel/particle_halo.hpp"

#include <algorithm>
#include <cstring>
#include <type_traits>

namespace ibdem {

namespace {

template <typename T>
void put(std::vector<char>& b, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  const auto* c = reinterpret_cast<const char*>(&v);
  b.insert(b.end(), c, c + sizeof(T));
}

template <typename T>
void take(const char*& at, T& v) {
  std::memcpy(&v, at, sizeof(T));
  at += sizeof(T);
}

// Every field of the rows `idx` (and their rows of each store), the
// coordinate `axis` of x shifted by `shift`.
template <int D>
void pack_rows(const Particles<D>& p, const std::vector<std::uint32_t>& idx, const std::vector<ContactStore<D>*>& stores,
               int axis, double shift, std::vector<char>& b) {
  Particles<D>::for_each_field(p, [&](const ParticleField& f, const auto& a) {
    const bool is_x = std::strcmp(f.name, "x") == 0;
    for (std::uint32_t i : idx) {
      if constexpr (std::is_same_v<std::decay_t<decltype(a[i])>, Vec<D>>) {
        if (is_x) {
          Vec<D> x = a[i];
          x[axis] += shift;
          put(b, x);
          continue;
        }
      }
      put(b, a[i]);
    }
  });
  for (const auto* s : stores) {
    for (std::uint32_t i : idx) put(b, s->hist[i]);
    if (!s->roll.empty())
      for (std::uint32_t i : idx) put(b, s->roll[i]);
  }
}

// Appends n rows packed by pack_rows (stores grow with the particles).
template <int D>
void unpack_rows(Particles<D>& p, std::size_t n, const std::vector<ContactStore<D>*>& stores, const char*& at) {
  const std::size_t base = p.size();
  p.resize(base + n);
  Particles<D>::for_each_field(p, [&](const ParticleField&, auto& a) {
    for (std::size_t k = 0; k < n; ++k) take(at, a[base + k]);
  });
  for (auto* s : stores) {
    grow_to(s->hist, base + n);
    for (std::size_t k = 0; k < n; ++k) take(at, s->hist[base + k]);
    if (!s->roll.empty()) {
      grow_to(s->roll, base + n);
      for (std::size_t k = 0; k < n; ++k) take(at, s->roll[base + k]);
    }
  }
}

int peer(int r) { return r < 0 ? MPI_PROC_NULL : r; }

// Sends `out` to `to` and receives from `from` (either may be MPI_PROC_NULL).
void exchange(MPI_Comm c, int to, int from, int tag, const std::vector<char>& out, std::vector<char>& in) {
  std::uint64_t n_out = out.size(), n_in = 0;
  MPI_Sendrecv(&n_out, 1, MPI_UINT64_T, to, tag, &n_in, 1, MPI_UINT64_T, from, tag, c, MPI_STATUS_IGNORE);
  in.assign(n_in, 0);
  MPI_Sendrecv(out.data(), static_cast<int>(n_out), MPI_BYTE, to, tag + 1, in.data(), static_cast<int>(n_in), MPI_BYTE,
               from, tag + 1, c, MPI_STATUS_IGNORE);
}

}  // namespace

template <int D>
ParticleHalo<D>::ParticleHalo(MPI_Comm comm, SlabSplit split, double ghost_width)
    : comm_(comm), split_(std::move(split)), ghost_(ghost_width) {
  MPI_Comm_rank(comm_, &rank_);
}

template <int D>
Box ParticleHalo<D>::local_box(const Box& domain, double skin) const {
  Box b = domain;
  const int a = split_.axis;
  b.lower[a] = split_.cut[rank_] - ghost_ - skin;
  b.upper[a] = split_.cut[rank_ + 1] + ghost_ + skin;
  b.periodic[a] = false;
  return b;
}

template <int D>
std::vector<std::uint32_t> ParticleHalo<D>::owned_of(const Particles<D>& p) const {
  std::vector<std::uint32_t> own;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (split_.owner(p.x[i][split_.axis]) == rank_) own.push_back(i);
  return own;
}

template <int D>
std::vector<std::uint32_t> ParticleHalo<D>::leaving(const Particles<D>& p, std::size_t n_own) const {
  const int a = split_.axis;
  const double lo = split_.cut[rank_], hi = split_.cut[rank_ + 1];
  const bool down = split_.lower_neighbor(rank_) >= 0, up = split_.upper_neighbor(rank_) >= 0;
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < n_own; ++i) {
    const double s = p.x[i][a];
    if ((s < lo && down) || (s >= hi && up)) out.push_back(i);
  }
  return out;
}

template <int D>
std::size_t ParticleHalo<D>::migrate(Particles<D>& p, std::size_t n_own, const std::vector<std::uint32_t>& leave,
                                     const std::vector<ContactStore<D>*>& stores,
                                     const std::vector<PairRecord<D>>& out, std::vector<PairRecord<D>>& in) {
  const int a = split_.axis;
  const double L = split_.length();
  const int last = split_.ranks - 1;
  // Ghosts go; the stores hold rows for the owned particles only.
  p.resize(n_own);
  for (auto* s : stores) {
    s->hist.resize(n_own);
    if (!s->roll.empty()) s->roll.resize(n_own);
  }
  std::vector<std::uint32_t> down, up;
  std::vector<char> gone(n_own, 0);
  for (std::uint32_t i : leave) {
    (p.x[i][a] < split_.cut[rank_] ? down : up).push_back(i);
    gone[i] = 1;
  }
  std::vector<std::int64_t> down_ids, up_ids;
  for (auto i : down) down_ids.push_back(p.id[i]);
  for (auto i : up) up_ids.push_back(p.id[i]);
  auto message = [&](const std::vector<std::uint32_t>& rows, const std::vector<std::int64_t>& ids, double shift) {
    std::vector<char> b;
    put(b, static_cast<std::uint64_t>(rows.size()));
    pack_rows(p, rows, stores, a, shift, b);
    std::vector<std::int64_t> sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    std::vector<const PairRecord<D>*> recs;
    for (const auto& r : out)
      if (std::binary_search(sorted.begin(), sorted.end(), r.a)) recs.push_back(&r);
    put(b, static_cast<std::uint64_t>(recs.size()));
    for (const auto* r : recs) put(b, *r);
    return b;
  };
  const std::vector<char> to_down = message(down, down_ids, rank_ == 0 ? L : 0.0);
  const std::vector<char> to_up = message(up, up_ids, rank_ == last ? -L : 0.0);
  std::vector<char> from_up, from_down;
  exchange(comm_, peer(split_.lower_neighbor(rank_)), peer(split_.upper_neighbor(rank_)), 10, to_down, from_up);
  exchange(comm_, peer(split_.upper_neighbor(rank_)), peer(split_.lower_neighbor(rank_)), 20, to_up, from_down);
  // Keep the staying rows in their order, then append the arrivals.
  std::vector<std::uint32_t> keep;
  keep.reserve(n_own);
  for (std::uint32_t i = 0; i < n_own; ++i)
    if (!gone[i]) keep.push_back(i);
  p.permute(keep);
  p.resize(keep.size());
  for (auto* s : stores) {
    s->permute(keep);
    s->hist.resize(keep.size());
    if (!s->roll.empty()) s->roll.resize(keep.size());
  }
  in.clear();
  for (const auto* msg : {&from_up, &from_down}) {
    if (msg->empty()) continue;
    const char* at = msg->data();
    std::uint64_t n = 0, nr = 0;
    take(at, n);
    unpack_rows(p, n, stores, at);
    take(at, nr);
    for (std::uint64_t k = 0; k < nr; ++k) {
      PairRecord<D> r;
      take(at, r);
      in.push_back(r);
    }
  }
  return p.size();
}

template <int D>
void ParticleHalo<D>::build_ghosts(Particles<D>& p, std::size_t n_own) {
  const int a = split_.axis;
  const double L = split_.length();
  const int last = split_.ranks - 1;
  send_down_.clear();
  send_up_.clear();
  const bool down = split_.lower_neighbor(rank_) >= 0, up = split_.upper_neighbor(rank_) >= 0;
  for (std::uint32_t i = 0; i < n_own; ++i) {
    const double s = p.x[i][a];
    if (down && s < split_.cut[rank_] + ghost_) send_down_.push_back(i);
    if (up && s >= split_.cut[rank_ + 1] - ghost_) send_up_.push_back(i);
  }
  shift_down_ = rank_ == 0 ? L : 0.0;
  shift_up_ = rank_ == last ? -L : 0.0;
  const std::vector<ContactStore<D>*> none;
  std::vector<char> to_down, to_up, from_up, from_down;
  pack_rows(p, send_down_, none, a, shift_down_, to_down);
  pack_rows(p, send_up_, none, a, shift_up_, to_up);
  exchange(comm_, peer(split_.lower_neighbor(rank_)), peer(split_.upper_neighbor(rank_)), 30, to_down, from_up);
  exchange(comm_, peer(split_.upper_neighbor(rank_)), peer(split_.lower_neighbor(rank_)), 40, to_up, from_down);
  // Bytes per particle: every field once.
  std::size_t row = 0;
  Particles<D>::for_each_field(p, [&](const ParticleField&, const auto& f) { row += sizeof(f[0]); });
  p.resize(n_own);
  recv_from_up_ = from_up.size() / row;
  recv_from_down_ = from_down.size() / row;
  for (const auto* msg : {&from_up, &from_down}) {
    const char* at = msg->data();
    unpack_rows(p, msg->size() / row, none, at);
  }
}

template <int D>
void ParticleHalo<D>::update_ghosts(Particles<D>& p, std::size_t n_own) const {
  const int a = split_.axis;
  constexpr std::size_t row = sizeof(Vec<D>) * 2 + sizeof(Spin<D>);
  auto pack = [&](const std::vector<std::uint32_t>& idx, double shift) {
    std::vector<char> b;
    b.reserve(idx.size() * row);
    for (std::uint32_t i : idx) {
      Vec<D> x = p.x[i];
      x[a] += shift;
      put(b, x);
      put(b, p.v[i]);
      put(b, p.w[i]);
    }
    return b;
  };
  auto unpack = [&](const std::vector<char>& b, std::size_t first, std::size_t n) {
    const char* at = b.data();
    for (std::size_t k = first; k < first + n; ++k) {
      take(at, p.x[k]);
      take(at, p.v[k]);
      take(at, p.w[k]);
    }
  };
  const std::vector<char> to_down = pack(send_down_, shift_down_), to_up = pack(send_up_, shift_up_);
  std::vector<char> from_up(recv_from_up_ * row), from_down(recv_from_down_ * row);
  MPI_Sendrecv(to_down.data(), static_cast<int>(to_down.size()), MPI_BYTE, peer(split_.lower_neighbor(rank_)), 50,
               from_up.data(), static_cast<int>(from_up.size()), MPI_BYTE, peer(split_.upper_neighbor(rank_)), 50,
               comm_, MPI_STATUS_IGNORE);
  MPI_Sendrecv(to_up.data(), static_cast<int>(to_up.size()), MPI_BYTE, peer(split_.upper_neighbor(rank_)), 60,
               from_down.data(), static_cast<int>(from_down.size()), MPI_BYTE, peer(split_.lower_neighbor(rank_)), 60,
               comm_, MPI_STATUS_IGNORE);
  unpack(from_up, n_own, recv_from_up_);
  unpack(from_down, n_own + recv_from_up_, recv_from_down_);
}

template <int D>
void ParticleHalo<D>::gather_to_root(const Particles<D>& p, std::size_t n_own, const std::vector<double>& extra,
                                     int width, Particles<D>& all, std::vector<double>& all_extra) const {
  std::size_t row = width * sizeof(double);
  Particles<D>::for_each_field(p, [&](const ParticleField& f, const auto& a) { row += f.output ? sizeof(a[0]) : 0; });
  // In chunks of about 1 MB, so that no rank holds a packed copy of all its
  // particles beside them (the 1e6-particle bed's memory, docs/parallel.md).
  const std::size_t per = std::max<std::size_t>(1, (std::size_t{1} << 20) / row);
  std::vector<char> chunk;
  auto pack_chunk = [&](std::size_t from) {
    const std::size_t to = std::min(n_own, from + per);
    chunk.clear();
    Particles<D>::for_each_field(p, [&](const ParticleField& f, const auto& a) {
      if (f.output)
        for (std::size_t i = from; i < to; ++i) put(chunk, a[i]);
    });
    for (std::size_t k = from * width; k < to * width; ++k) put(chunk, extra[k]);
  };
  const std::uint64_t n_mine = n_own;
  std::uint64_t total = 0;
  MPI_Reduce(&n_mine, &total, 1, MPI_UINT64_T, MPI_SUM, 0, comm_);
  if (rank_ != 0) {  // chunk by chunk to rank 0, an empty message last
    for (std::size_t from = 0; from < n_own; from += per) {
      pack_chunk(from);
      MPI_Send(chunk.data(), static_cast<int>(chunk.size()), MPI_BYTE, 0, 70, comm_);
    }
    MPI_Send(nullptr, 0, MPI_BYTE, 0, 70, comm_);
    all = Particles<D>();
    all_extra.clear();
    return;
  }
  all = Particles<D>();
  Particles<D>::for_each_field(all, [&](const ParticleField& f, auto& a) {
    if (f.output) a.resize(total);
  });
  all_extra.assign(total * width, 0.0);
  // Each chunk's rows straight to the place of their id (row k = id k).
  auto place = [&](const std::vector<char>& b) {
    const std::size_t n = b.size() / row;
    // The fields are packed one after the other (pack_rows); ids come last.
    std::size_t id_at = 0, field_at = 0;
    Particles<D>::for_each_field(all, [&](const ParticleField& f, const auto& a) {
      if (std::strcmp(f.name, "id") == 0) id_at = field_at;
      field_at += f.output ? n * sizeof(a[0]) : 0;
    });
    std::vector<std::int64_t> ids(n);
    std::memcpy(ids.data(), b.data() + id_at, n * sizeof(std::int64_t));
    const char* at = b.data();
    Particles<D>::for_each_field(all, [&](const ParticleField& f, auto& a) {
      if (f.output)
        for (std::size_t k = 0; k < n; ++k) take(at, a[ids[k]]);
    });
    for (std::size_t k = 0; k < n; ++k)
      for (int c = 0; c < width; ++c) take(at, all_extra[ids[k] * width + c]);
  };
  for (std::size_t from = 0; from < n_own; from += per) {
    pack_chunk(from);
    place(chunk);
  }
  for (int r = 1; r < split_.ranks; ++r)
    for (;;) {
      MPI_Status st;
      MPI_Probe(r, 70, comm_, &st);
      int size = 0;
      MPI_Get_count(&st, MPI_BYTE, &size);
      chunk.resize(size);
      MPI_Recv(chunk.data(), size, MPI_BYTE, r, 70, comm_, MPI_STATUS_IGNORE);
      if (size == 0) break;
      place(chunk);
    }
}

template <int D>
double ParticleHalo<D>::max(double x) const {
  double y = 0;
  MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return y;
}

template <int D>
double ParticleHalo<D>::sum(double x) const {
  double y = 0;
  MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_SUM, comm_);
  return y;
}

template <int D>
std::uint64_t ParticleHalo<D>::sum(std::uint64_t x) const {
  std::uint64_t y = 0;
  MPI_Allreduce(&x, &y, 1, MPI_UINT64_T, MPI_SUM, comm_);
  return y;
}

template class ParticleHalo<2>;
template class ParticleHalo<3>;

}  // namespace ibdem
