#pragma once
// `mpirun -np N ibdem run` (issue 19): rank 0 runs the run as on one rank
// (run.cpp) and tells the others, by a broadcast at each step, what comes;
// they step their slabs and join the collectives (run_ranks.cpp).
#include "ibdem/app/run.hpp"
#include "ibdem/scene/scene.hpp"

namespace ibdem {

// Rank 0's word at the top of each step, and after it.
enum RankCommand : int {
  kRanksStop = 0,        // top: the loop ends
  kRanksStep = 1,        // top: one more advance()
  kRanksNothing = 0,     // after: nothing to gather
  kRanksGather = 1,      // after: outputs are due: Simulation::gather()
  kRanksHealth = 2,      // after: a progress line may come: the DEM's health only
  kRanksCheckpoint = 3,  // after: a checkpoint is due: Simulation::gather(true)
  kRanksGo = 1,          // before set-up: the run folder is ready
};

// The run on a rank other than 0: returns the exit code rank 0 ends with.
int run_worker(const Scene& s, const RunOptions& o);

}  // namespace ibdem
