#pragma once
// The DEM's checkpoint on several MPI ranks, written by rank 0 in pieces
// (issue 19's memory target, docs/parallel.md): rank 0 asks for the
// checkpoint rows of one id range at a time, or for the next piece of one
// rank's pair springs, and every rank answers from its own particles; no
// rank ever holds more than a piece of another rank's state.
//
// Every request is one complete exchange (a broadcast of the request, then
// its messages), so rank 0 may stop between requests (a failed write) and
// still end the session with end(). The other ranks serve() from the
// moment they open the session until rank 0 ends it.
#include <cstdint>
#include <vector>

#include "ibdem/dem/dem_solver.hpp"

namespace ibdem {

template <int D>
class CheckpointPieces {
 public:
  // Collective: every rank of the DEM's halo opens it after the same gather.
  explicit CheckpointPieces(const DemSolver<D>& dem);
  CheckpointPieces(const CheckpointPieces&) = delete;
  CheckpointPieces& operator=(const CheckpointPieces&) = delete;

  // How many particles the ranks own together (ids 0 .. total() - 1).
  std::uint64_t total() const { return total_; }
  // Rank 0. The checkpoint rows (DemSolver::checkpoint_row_width() doubles
  // each) of the particles with ids first .. last - 1, in id order; throws
  // RunError if an id in the range is on no rank.
  void rows(std::int64_t first, std::int64_t last, std::vector<double>& out);
  // Rank 0. How many pair springs each rank holds (DemSolver::pair_records).
  std::vector<std::uint64_t> record_counts();
  // Rank 0. The next pair springs of `rank`, at least `at_least` unless its
  // last (whole particles' worth, in the order of pair_records()); empty
  // once that rank has given them all.
  void records(int rank, std::size_t at_least, std::vector<PairRecord<D>>& out);
  // Rank 0: ends the session (the others return from serve()).
  void end();
  // The other ranks: answers rank 0's requests until it ends the session.
  void serve();

 private:
  enum Request : std::int64_t { kEnd = 0, kRows = 1, kCounts = 2, kRecords = 3 };
  void ask(Request what, std::int64_t a, std::int64_t b) const;
  // Every rank's part of rows(): its particles of the range, gathered on rank 0.
  void rows_of(std::int64_t first, std::int64_t last, std::vector<double>* out);
  std::uint64_t counts_of(std::vector<std::uint64_t>* out);
  void next_records(std::size_t at_least, std::vector<PairRecord<D>>& out);

  const DemSolver<D>& dem_;
  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  std::vector<std::uint32_t> by_id_;  // this rank's owned particles in id order
  std::uint64_t total_ = 0;
  std::size_t record_cursor_ = 0;     // the next owned particle whose pair springs are sent
  bool ended_ = false;
};

}  // namespace ibdem
