#pragma once
// What `ibdem run` says before it steps: the set-up's time steps and step
// counts, the frames and checkpoints due with their disk estimate, and
// every warning (they are in report.json too); then, after a short timed
// start, the estimated wall time of the run.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "ibdem/scene/scene.hpp"

namespace ibdem {

struct RunPlan {
  double dem_dt = 0;                 // s; 0 without particles
  double gas_dt = 0;                 // s; 0 without gas
  std::uint64_t steps = 0;           // step counter units (DEM steps, or gas steps without particles)
  std::uint64_t gas_steps = 0;
  double start_time = 0, end_time = 0;
  std::uint64_t frames = 0, checkpoints = 0;
  double frame_bytes = 0, checkpoint_bytes = 0;  // measured on the first written, else estimated
  std::size_t probe_files = 0;
  double probe_bytes = 0;  // the probe files at the end: as written, and the rows due (run.cpp run_plan)
};

// Warnings about the output schedule of a plan: more than 1e4 frames, or a
// checkpoint every few steps, probe files of more than 1 GB.
std::vector<std::string> output_warnings(const Scene& s, const RunPlan& p);

void print_run_header(std::ostream& o, const Scene& s, const std::string& out_dir, const RunPlan& p,
                      const std::vector<std::string>& warnings);

// "18.5 kB", "1.2 GB".
std::string format_bytes(double bytes);

// "estimated wall time ..." from the steps done so far.
void print_estimate(std::ostream& o, double wall_seconds, std::uint64_t steps_done, std::uint64_t steps_left);

}  // namespace ibdem
