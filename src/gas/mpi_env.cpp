#include "ibdem/util/mpi_env.hpp"

#include <mpi.h>

#include <cstdlib>

namespace ibdem {

namespace {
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
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  std::atexit(finalize);
}

}  // namespace ibdem
