#pragma once
// report.json (interface.md "What a run writes"): what a run did, from the
// simulation, its outputs and the run loop's own record.
#include <string>
#include <vector>

#include "ibdem/app/run_outputs.hpp"
#include "ibdem/app/stability.hpp"

namespace ibdem {

// What only the run loop knows.
struct RunRecord {
  std::string status, message;  // completed | failed | interrupted; why it failed
  std::vector<std::string> warnings;
  std::vector<StepLimit> limits;
  int threads = 1;
  std::uint64_t step = 0, step0 = 0;  // DEM steps at the end, and at the start of this run
  bool resumed = false;
  double setup_wall = 0, loop_wall = 0, wall = 0;
  double gas_mass0 = 0;
  bool gas_closed = false;  // no gas crosses the boundary
};

// Writes DIR/report.json; throws RunError naming the file if it cannot.
template <int D>
void write_report(const std::string& dir, const Scene& s, const Simulation<D>& sim, const RunOutputs<D>& out,
                  const RunRecord& r);

}  // namespace ibdem
