#pragma once
#include <mpi.h>

#include <vector>
// MPI, for hypre's solvers and the ranks of a run: started on first use (a
// plain `ibdem run` of a scene with gas is a singleton MPI process; under
// mpirun, one rank of many) with MPI_THREAD_FUNNELED (OpenMP threads make
// no MPI calls; the main thread does), finalized at exit. Commands that
// need no solver (check, render, plot, geometry) never start it.
namespace ibdem {

void ensure_mpi();
bool mpi_started();
// The ranks mpirun started (OpenMPI's OMPI_COMM_WORLD_SIZE; 1 without
// mpirun), known before MPI starts.
int launched_ranks();
// This process's rank among them (OMPI_COMM_WORLD_RANK; 0 without mpirun).
int launched_rank();
// This process's rank and the ranks of MPI_COMM_WORLD (0 and 1 before MPI starts).
int mpi_rank();
int mpi_ranks();
// Broadcasts root's x to every rank (x unchanged on one rank).
int broadcast(int x);
// Every rank's `values` summed element by element, onto every rank of
// `comm`: summed on rank 0 and broadcast, so every rank holds the same
// bits (what replicated state needs; MPI_Allreduce does not promise it).
void sum_everywhere(MPI_Comm comm, std::vector<double>& values);
// A duplicate of MPI_COMM_WORLD for hypre's solvers on several ranks (their
// messages apart from the run's own), made on first use.
MPI_Comm solver_comm();

}  // namespace ibdem
