#include "ibdem/util/mpi_env.hpp"

#include <mpi.h>

#include <cstdlib>

namespace ibdem {

namespace {
// All ranks on this machine (or no mpirun at all) and no transport chosen
// by the user: OpenMPI's point-to-point layer ob1 over shared memory is
// what it ends with anyway; naming it skips the probe of network fabrics
// (0.2 s of MPI_Init here, 0.04 s without it).
void prefer_shared_memory() {
  if (std::getenv("OMPI_MCA_pml")) return;
  const char* world = std::getenv("OMPI_COMM_WORLD_SIZE");
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const bool one_node = !world || (local && std::atoi(local) == std::atoi(world));
  if (one_node) setenv("OMPI_MCA_pml", "ob1", 0);
}

void finalize() {
  int done = 0;
  MPI_Finalized(&done);
  if (!done) MPI_Finalize();
}
}  // namespace

bool mpi_started() {
  int on = 0;
  MPI_Initialized(&on);
  return on != 0;
}

void ensure_mpi() {
  if (mpi_started()) return;
  prefer_shared_memory();
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  std::atexit(finalize);
}

int launched_ranks() {
  const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
  const int r = n ? std::atoi(n) : 1;
  return r > 0 ? r : 1;
}

int launched_rank() {
  const char* r = std::getenv("OMPI_COMM_WORLD_RANK");
  return r ? std::atoi(r) : 0;
}

int mpi_rank() {
  if (!mpi_started()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int mpi_ranks() {
  if (!mpi_started()) return 1;
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

int broadcast(int x) {
  if (mpi_ranks() > 1) MPI_Bcast(&x, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return x;
}

void sum_everywhere(MPI_Comm comm, std::vector<double>& values) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const int n = static_cast<int>(values.size());
  MPI_Reduce(rank == 0 ? MPI_IN_PLACE : values.data(), values.data(), n, MPI_DOUBLE, MPI_SUM, 0, comm);
  MPI_Bcast(values.data(), n, MPI_DOUBLE, 0, comm);
}

MPI_Comm solver_comm() {
  ensure_mpi();
  static const MPI_Comm comm = [] {
    MPI_Comm c = MPI_COMM_NULL;
    MPI_Comm_dup(MPI_COMM_WORLD, &c);
    return c;
  }();
  return comm;
}

}  // namespace ibdem
