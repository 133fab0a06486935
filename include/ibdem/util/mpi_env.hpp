#pragma once
// MPI, for hypre's solvers: started on first use (a plain `ibdem run` is a
// singleton MPI process; under mpirun, one rank of many) with
// MPI_THREAD_FUNNELED (OpenMP threads make no MPI calls), finalized at exit.
// Commands that need no solver (check, render, plot, geometry) never start it.
namespace ibdem {

void ensure_mpi();
bool mpi_started();

}  // namespace ibdem
