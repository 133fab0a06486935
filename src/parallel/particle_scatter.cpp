#include "ibdem/parallel/particle_scatter.hpp"

#include <malloc.h>

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace ibdem {

namespace {
constexpr int kTag = 7301;
}  // namespace

void broadcast_split(MPI_Comm comm, SlabSplit& split) {
  int head[3] = {split.axis, split.ranks, split.periodic ? 1 : 0};
  MPI_Bcast(head, 3, MPI_INT, 0, comm);
  split.axis = head[0];
  split.ranks = head[1];
  split.periodic = head[2] != 0;
  split.cut.resize(static_cast<std::size_t>(split.ranks) + 1);
  MPI_Bcast(split.cut.data(), split.ranks + 1, MPI_DOUBLE, 0, comm);
}

template <int D>
void scatter_particles(MPI_Comm comm, const SlabSplit& split, Particles<D>& p, std::size_t chunk) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  if (size == 1) return;
  chunk = std::max<std::size_t>(chunk, 1);
  if (rank == 0) {
    std::vector<std::vector<std::uint32_t>> rows(size);
    for (std::uint32_t i = 0; i < p.size(); ++i) rows[split.owner(p.x[i][split.axis])].push_back(i);
    for (int r = 1; r < size; ++r) {
      const std::vector<std::uint32_t>& mine = rows[r];
      std::uint64_t n = mine.size();
      MPI_Send(&n, 1, MPI_UINT64_T, r, kTag, comm);
      for (std::size_t lo = 0; lo < mine.size(); lo += chunk) {
        const std::size_t hi = std::min(mine.size(), lo + chunk);
        Particles<D>::for_each_field(p, [&](const ParticleField&, auto& a) {
          std::decay_t<decltype(a)> b(hi - lo);
          for (std::size_t k = lo; k < hi; ++k) b[k - lo] = a[mine[k]];
          MPI_Send(b.data(), static_cast<int>(b.size() * sizeof(b[0])), MPI_BYTE, r, kTag, comm);
        });
      }
      std::vector<std::uint32_t>().swap(rows[r]);
    }
    p.keep(rows[0]);  // the whole set's memory goes back
    malloc_trim(0);
    return;
  }
  std::uint64_t n = 0;
  MPI_Recv(&n, 1, MPI_UINT64_T, 0, kTag, comm, MPI_STATUS_IGNORE);
  p = Particles<D>();
  Particles<D>::for_each_field(p, [&](const ParticleField&, auto& a) { a.resize(n); });
  for (std::size_t lo = 0; lo < n; lo += chunk) {
    const std::size_t hi = std::min<std::size_t>(n, lo + chunk);
    Particles<D>::for_each_field(p, [&](const ParticleField&, auto& a) {
      MPI_Recv(a.data() + lo, static_cast<int>((hi - lo) * sizeof(a[0])), MPI_BYTE, 0, kTag, comm, MPI_STATUS_IGNORE);
    });
  }
}

template void scatter_particles<2>(MPI_Comm, const SlabSplit&, Particles<2>&, std::size_t);
template void scatter_particles<3>(MPI_Comm, const SlabSplit&, Particles<3>&, std::size_t);

}  // namespace ibdem
