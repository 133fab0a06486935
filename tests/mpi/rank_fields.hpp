#pragma once
// Whether every rank of MPI_COMM_WORLD holds the same field, bit for bit
// (replicated state must: the MPI tests check it).
#include <mpi.h>

#include <vector>

namespace ibdem::test {

inline bool same_on_every_rank(const std::vector<double>& f) {
  std::vector<double> lo(f), hi(f);
  MPI_Allreduce(MPI_IN_PLACE, lo.data(), static_cast<int>(lo.size()), MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, hi.data(), static_cast<int>(hi.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return lo == hi;
}

}  // namespace ibdem::test
