// The DEM's checkpoint rows and pair springs, fetched by rank 0 in pieces
// (dem/checkpoint_pieces.hpp).
#include "ibdem/dem/checkpoint_pieces.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <string>

#include "ibdem/util/error.hpp"

namespace ibdem {

template <int D>
CheckpointPieces<D>::CheckpointPieces(const DemSolver<D>& dem) : dem_(dem) {
  const ParticleHalo<D>* halo = dem.halo();
  if (!halo) throw RunError("a checkpoint in pieces needs the DEM divided between ranks (a bug)");
  comm_ = halo->comm();
  rank_ = halo->rank();
  MPI_Comm_size(comm_, &ranks_);
  const std::uint64_t mine = dem.owned();
  MPI_Allreduce(&mine, &total_, 1, MPI_UINT64_T, MPI_SUM, comm_);
  const auto& id = dem.particles().id;
  by_id_.resize(dem.owned());
  std::iota(by_id_.begin(), by_id_.end(), 0u);
  std::sort(by_id_.begin(), by_id_.end(), [&](std::uint32_t a, std::uint32_t b) { return id[a] < id[b]; });
}

template <int D>
void CheckpointPieces<D>::ask(Request what, std::int64_t a, std::int64_t b) const {
  std::int64_t words[3] = {what, a, b};
  MPI_Bcast(words, 3, MPI_INT64_T, 0, comm_);
}

template <int D>
void CheckpointPieces<D>::rows_of(std::int64_t first, std::int64_t last, std::vector<double>* out) {
  const auto& id = dem_.particles().id;
  const auto lo = std::lower_bound(by_id_.begin(), by_id_.end(), first,
                                   [&](std::uint32_t i, std::int64_t x) { return id[i] < x; });
  const auto hi = std::lower_bound(lo, by_id_.end(), last, [&](std::uint32_t i, std::int64_t x) { return id[i] < x; });
  const int n = static_cast<int>(hi - lo), width = dem_.checkpoint_row_width();
  std::vector<std::int64_t> ids(n);
  for (int k = 0; k < n; ++k) ids[k] = id[lo[k]];
  std::vector<double> rows;
  rows.reserve(static_cast<std::size_t>(n) * width);
  dem_.append_checkpoint_rows(by_id_.data() + (lo - by_id_.begin()), static_cast<std::size_t>(n), rows);
  std::vector<int> counts(rank_ == 0 ? ranks_ : 0), starts, row_counts, row_starts;
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
  std::vector<std::int64_t> all_ids;
  std::vector<double> all_rows;
  if (rank_ == 0) {
    starts.assign(ranks_, 0);
    row_counts.assign(ranks_, 0);
    row_starts.assign(ranks_, 0);
    for (int r = 0; r < ranks_; ++r) {
      if (r > 0) starts[r] = starts[r - 1] + counts[r - 1];
      row_counts[r] = counts[r] * width;
      row_starts[r] = starts[r] * width;
    }
    const int total = starts[ranks_ - 1] + counts[ranks_ - 1];
    all_ids.resize(total);
    all_rows.resize(static_cast<std::size_t>(total) * width);
  }
  MPI_Gatherv(ids.data(), n, MPI_INT64_T, all_ids.data(), counts.data(), starts.data(), MPI_INT64_T, 0, comm_);
  MPI_Gatherv(rows.data(), n * width, MPI_DOUBLE, all_rows.data(), row_counts.data(), row_starts.data(), MPI_DOUBLE,
              0, comm_);
  if (rank_ != 0) return;
  // Row k of out: id first + k.
  const std::size_t span = static_cast<std::size_t>(last - first);
  out->assign(span * width, 0.0);
  std::vector<char> seen(span, 0);
  for (std::size_t k = 0; k < all_ids.size(); ++k) {
    const std::int64_t at = all_ids[k] - first;
    if (at < 0 || static_cast<std::size_t>(at) >= span || seen[at])
      throw RunError("checkpoint: particle id " + std::to_string(all_ids[k]) + " given twice or out of its range (a bug)");
    seen[at] = 1;
    std::memcpy(out->data() + at * width, all_rows.data() + k * width, width * sizeof(double));
  }
  if (all_ids.size() != span)
    throw RunError("checkpoint: " + std::to_string(span - all_ids.size()) + " particle ids of " +
                   std::to_string(first) + " .. " + std::to_string(last - 1) + " are on no rank (a bug)");
}

template <int D>
void CheckpointPieces<D>::rows(std::int64_t first, std::int64_t last, std::vector<double>& out) {
  ask(kRows, first, last);
  rows_of(first, last, &out);
}

template <int D>
std::uint64_t CheckpointPieces<D>::counts_of(std::vector<std::uint64_t>* out) {
  const std::uint64_t mine = dem_.pair_record_count();
  if (out) out->assign(ranks_, 0);
  MPI_Gather(&mine, 1, MPI_UINT64_T, out ? out->data() : nullptr, 1, MPI_UINT64_T, 0, comm_);
  return mine;
}

template <int D>
std::vector<std::uint64_t> CheckpointPieces<D>::record_counts() {
  ask(kCounts, 0, 0);
  std::vector<std::uint64_t> counts;
  counts_of(&counts);
  return counts;
}

template <int D>
void CheckpointPieces<D>::next_records(std::size_t at_least, std::vector<PairRecord<D>>& out) {
  out.clear();
  dem_.pair_records(record_cursor_, at_least, out);
}

template <int D>
void CheckpointPieces<D>::records(int rank, std::size_t at_least, std::vector<PairRecord<D>>& out) {
  ask(kRecords, rank, static_cast<std::int64_t>(at_least));
  if (rank == 0) return next_records(at_least, out);
  MPI_Status st;
  MPI_Probe(rank, 71, comm_, &st);
  int bytes = 0;
  MPI_Get_count(&st, MPI_BYTE, &bytes);
  out.resize(static_cast<std::size_t>(bytes) / sizeof(PairRecord<D>));
  MPI_Recv(out.data(), bytes, MPI_BYTE, rank, 71, comm_, MPI_STATUS_IGNORE);
}

template <int D>
void CheckpointPieces<D>::end() {
  if (ended_) return;
  ended_ = true;
  ask(kEnd, 0, 0);
}

template <int D>
void CheckpointPieces<D>::serve() {
  std::vector<PairRecord<D>> piece;
  for (;;) {
    std::int64_t words[3] = {0, 0, 0};
    MPI_Bcast(words, 3, MPI_INT64_T, 0, comm_);
    switch (words[0]) {
      case kEnd:
        ended_ = true;
        return;
      case kRows:
        rows_of(words[1], words[2], nullptr);
        break;
      case kCounts:
        counts_of(nullptr);
        break;
      case kRecords:
        if (words[1] != rank_) break;
        next_records(static_cast<std::size_t>(words[2]), piece);
        MPI_Send(piece.data(), static_cast<int>(piece.size() * sizeof(PairRecord<D>)), MPI_BYTE, 0, 71, comm_);
        break;
      default:
        throw RunError("checkpoint: rank 0 asked for piece " + std::to_string(words[0]) + " (a bug)");
    }
  }
}

template class CheckpointPieces<2>;
template class CheckpointPieces<3>;

}  // namespace ibdem
