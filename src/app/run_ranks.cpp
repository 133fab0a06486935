// The ranks other than 0 of `mpirun -np N ibdem run` (app/run_ranks.hpp):
// the same set-up, then each step as rank 0 says; no file is written here.
#include "ibdem/app/run_ranks.hpp"

#include <mpi.h>
#include <omp.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <iostream>

#include "ibdem/app/simulation.hpp"
#include "ibdem/io/checkpoint_file.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/mpi_env.hpp"

namespace ibdem {

extern std::atomic<bool> g_interrupted;

namespace {

template <int D>
int worker_dim(const Scene& s, const RunOptions& o) {
  if (broadcast(0) != kRanksGo) return kExitBadInput;  // rank 0 refused the run folder or the options
  const int threads = o.threads > 0 ? o.threads : omp_get_num_procs();
  std::unique_ptr<CheckpointReader> resume;  // rank 0 has checked it belongs to this scene
  if (o.resume) {
    const std::string dir = o.out_dir.empty() ? (std::filesystem::path("runs") / s.name).string() : o.out_dir;
    resume = std::make_unique<CheckpointReader>((std::filesystem::path(dir) / "checkpoint.h5").string());
  }
  Simulation<D> sim(s, threads, resume.get(), {}, &g_interrupted);
  resume.reset();
  sim.gather(true);  // frame 0, the samples at t = 0, a checkpoint of the settled bed
  sim.release_gathered();
  for (;;) {
    if (broadcast(0) == kRanksStop) break;
    try {
      sim.advance();
    } catch (const RunError& e) {  // every rank stops at the same step (DemSolver::step)
      std::cerr << "ibdem: rank " << mpi_rank() << ": " << e.what() << "\n";
      break;
    }
    const int next = broadcast(0);
    if (next == kRanksGather || next == kRanksCheckpoint) {
      sim.gather(next == kRanksCheckpoint);
      sim.release_gathered();
    } else if (next == kRanksHealth) {
      sim.gather_health();
    }
  }
  sim.gather(true);  // rank 0's last samples, checkpoint and report
  return broadcast(0);
}

}  // namespace

int run_worker(const Scene& s, const RunOptions& o) {
  return s.dimensions == 2 ? worker_dim<2>(s, o) : worker_dim<3>(s, o);
}

}  // namespace ibdem
