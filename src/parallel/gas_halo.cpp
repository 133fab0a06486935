// The gas grid's slabs and their halo exchange (parallel/gas_halo.hpp).
#include "ibdem/parallel/gas_halo.hpp"

#include <algorithm>
#include <string>

#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {
constexpr int kFillUp = 11, kFillDown = 12, kAddDown = 21, kAddUp = 22;  // message tags
}

template <int D>
GasHalo<D>::GasHalo(const GasGrid<D>& whole, SystemRanks ranks) : whole_(whole), ranks_(std::move(ranks)) {
  const int a = ranks_.axis;
  const int k = GasGrid<D>::kGhost;
  if (a < 0 || a >= D) throw InputError("gas halo: axis " + std::to_string(a) + " is not an axis of the grid");
  if (ranks_.first.empty()) ranks_.first = {0, whole.n[a]};
  const int n = static_cast<int>(ranks_.first.size()) - 1;
  int size = 1;
  if (n > 1) {  // one share needs no MPI (nor MPI started)
    MPI_Comm_rank(ranks_.comm, &rank_);
    MPI_Comm_size(ranks_.comm, &size);
  }
  if (n != size && n != 1)
    throw InputError("gas halo: " + std::to_string(n) + " shares for " + std::to_string(size) + " ranks");
  if (ranks_.first.front() != 0 || ranks_.first.back() != whole.n[a])
    throw InputError("gas halo: the shares must cover cells 0 .. " + std::to_string(whole.n[a]) + " of axis " +
                     std::to_string(a));
  for (int r = 0; r < n; ++r) {
    const int cells = ranks_.first[r + 1] - ranks_.first[r];
    if (cells < (n > 1 ? k : 0))
      throw InputError("gas halo: rank " + std::to_string(r) + "'s share is " + std::to_string(cells) +
                       " cells of axis " + std::to_string(a) + ", fewer than the " + std::to_string(k) +
                       " ghost layers a halo one rank deep needs: fewer ranks, or more cells");
  }
  const int r = n > 1 ? rank_ : 0;
  local_ = whole.part(a, ranks_.first[r], ranks_.first[r + 1] - ranks_.first[r]);
  if (n > 1) {
    const bool per = whole.periodic[a];
    below_ = r > 0 ? r - 1 : (per ? n - 1 : MPI_PROC_NULL);
    above_ = r + 1 < n ? r + 1 : (per ? 0 : MPI_PROC_NULL);
  }
  plane_ = local_.total / static_cast<std::size_t>(local_.m[a]);
}

template <int D>
void GasHalo<D>::pack(const GasGrid<D>& g, int axis, const std::vector<double>& f, int from, int count,
                      std::vector<double>& out) {
  out.clear();
  for (int p = from; p < from + count; ++p) for_each_in_plane(g, axis, p, [&](std::size_t k) { out.push_back(f[k]); });
}

template <int D>
void GasHalo<D>::unpack(const GasGrid<D>& g, int axis, std::vector<double>& f, int from, int count,
                        const double* in, bool add) {
  for (int p = from; p < from + count; ++p)
    for_each_in_plane(g, axis, p, [&](std::size_t k) { f[k] = add ? f[k] + *in++ : *in++; });
}

template <int D>
void GasHalo<D>::fill(std::vector<double>& f) const {
  if (!divided()) return;
  const int a = ranks_.axis, k = GasGrid<D>::kGhost, n = local_.n[a];
  std::vector<double> send, recv(plane_ * k);
  // My top planes become the ghosts below the rank above; my bottom ones
  // the ghosts above the rank below.
  pack(local_, a, f, n - k, k, send);
  MPI_Sendrecv(send.data(), static_cast<int>(send.size()), MPI_DOUBLE, above_, kFillUp, recv.data(),
               static_cast<int>(recv.size()), MPI_DOUBLE, below_, kFillUp, ranks_.comm, MPI_STATUS_IGNORE);
  if (cut_below()) unpack(local_, a, f, -k, k, recv.data(), false);
  pack(local_, a, f, 0, k, send);
  MPI_Sendrecv(send.data(), static_cast<int>(send.size()), MPI_DOUBLE, below_, kFillDown, recv.data(),
               static_cast<int>(recv.size()), MPI_DOUBLE, above_, kFillDown, ranks_.comm, MPI_STATUS_IGNORE);
  if (cut_above()) unpack(local_, a, f, n, k, recv.data(), false);
}

template <int D>
void GasHalo<D>::add_back(std::vector<double>& f) const {
  if (!divided()) return;
  const int a = ranks_.axis, k = GasGrid<D>::kGhost, n = local_.n[a];
  std::vector<double> send, recv(plane_ * k);
  // The ghosts below me lie on the top planes of the rank below, and the
  // ghosts above me on the bottom planes of the rank above.
  pack(local_, a, f, -k, k, send);
  MPI_Sendrecv(send.data(), static_cast<int>(send.size()), MPI_DOUBLE, below_, kAddDown, recv.data(),
               static_cast<int>(recv.size()), MPI_DOUBLE, above_, kAddDown, ranks_.comm, MPI_STATUS_IGNORE);
  std::vector<double> from_below(plane_ * k);
  pack(local_, a, f, n, k, send);
  MPI_Sendrecv(send.data(), static_cast<int>(send.size()), MPI_DOUBLE, above_, kAddUp, from_below.data(),
               static_cast<int>(from_below.size()), MPI_DOUBLE, below_, kAddUp, ranks_.comm, MPI_STATUS_IGNORE);
  const std::vector<double> zero(plane_ * k, 0.0);
  if (cut_below()) unpack(local_, a, f, -k, k, zero.data(), false);
  if (cut_above()) unpack(local_, a, f, n, k, zero.data(), false);
  if (cut_above()) unpack(local_, a, f, n - k, k, recv.data(), true);
  if (cut_below()) unpack(local_, a, f, 0, k, from_below.data(), true);
}

template <int D>
std::vector<double> GasHalo<D>::part(const std::vector<double>& whole_field) const {
  const int a = ranks_.axis, k = GasGrid<D>::kGhost, n = local_.n[a];
  const int first = local_.first[a] - whole_.first[a];
  std::vector<double> buf, out(local_.total);
  pack(whole_, a, whole_field, first - k, n + 2 * k, buf);
  unpack(local_, a, out, -k, n + 2 * k, buf.data(), false);
  return out;
}

template <int D>
std::vector<double> GasHalo<D>::gather(const std::vector<double>& f, int root) const {
  const int a = ranks_.axis, k = GasGrid<D>::kGhost, n = local_.n[a];
  if (!divided()) return f;
  const int shares = static_cast<int>(ranks_.first.size()) - 1;
  // My interior planes, and the planes beyond the domain's ends at the end ranks.
  const int lo = rank_ == 0 ? -k : 0, hi = rank_ == shares - 1 ? n + k : n;
  std::vector<double> mine;
  pack(local_, a, f, lo, hi - lo, mine);
  std::vector<int> counts(shares), offsets(shares);
  for (int r = 0; r < shares; ++r) {
    const int planes = ranks_.first[r + 1] - ranks_.first[r] + (r == 0 ? k : 0) + (r == shares - 1 ? k : 0);
    counts[r] = static_cast<int>(plane_ * static_cast<std::size_t>(planes));
    offsets[r] = r ? offsets[r - 1] + counts[r - 1] : 0;
  }
  std::vector<double> all(rank_ == root ? whole_.total : 0);
  MPI_Gatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
              MPI_DOUBLE, root, ranks_.comm);
  if (rank_ != root) return {};
  // Rank by rank, its planes in order: each rank's run of planes into the
  // whole grid at its place.
  std::vector<double> out(whole_.total);
  for (int r = 0; r < shares; ++r) {
    const int from = ranks_.first[r] - (r == 0 ? k : 0);
    const int planes = counts[r] / static_cast<int>(plane_);
    unpack(whole_, a, out, from, planes, all.data() + offsets[r], false);
  }
  return out;
}

template class GasHalo<2>;
template class GasHalo<3>;

}  // namespace ibdem
