#pragma once
// Running and checking scenes (interface.md "Command line").
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ibdem/scene/scene.hpp"

namespace ibdem {

struct RunOptions {
  std::string out_dir;                 // "" = runs/<scene name>
  std::optional<double> end_time;      // --end-time
  int threads = 0;                     // 0 = all cores
  bool quiet = false;
  bool resume = false;
  bool overwrite = false;              // --overwrite: replace an earlier run in out_dir
  // Called after each VTK frame is written (frames/*_<index>.*, listed in
  // series.pvd): `ibdem run` renders frames while the run goes on with it.
  std::function<void(const std::string& out_dir, std::size_t index, double t)> on_frame;
};

struct RunResult {
  std::string status;  // completed | failed | interrupted
  int exit_code = 0;
  std::string out_dir;
  std::string message;  // why it failed
  // As in report.json, filled when the run ends (ibdem study reads them).
  double sim_time = 0, wall_seconds = 0;
  std::uint64_t dem_steps = 0, gas_steps = 0;
  // Each probe's summary, in scene order: name, then (key, value) pairs.
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, double>>>> probes;
};

// Set by SIGINT / SIGTERM; the run loop stops at the next step.
extern std::atomic<bool> g_interrupted;

RunResult run_scene(const Scene& s, const RunOptions& o);
// Validates everything a run would (time steps, particle creation), prints
// the set-up and the stability report. Throws InputError like run would.
// ranks > 1: also what `mpirun -np ranks ibdem run` refuses for the split
// (app/rank_plan.hpp), and how it would divide the scene.
void check_scene(const Scene& s, std::ostream& out, int ranks = 1);

}  // namespace ibdem
