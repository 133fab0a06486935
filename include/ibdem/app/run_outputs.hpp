#pragma once
// Everything a run writes while it goes and when it should: probes,
// frames for ParaView, gas_steps.csv and checkpoints, with their schedule
// (interface.md "What a run writes"). The run loop only tells it where the
// simulation is; one save/load here carries the outputs' part of a
// checkpoint (output/), the simulation its own (run/, dem/, gas/, bodies/).
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ibdem/app/run.hpp"
#include "ibdem/app/simulation.hpp"
#include "ibdem/io/vtk_output.hpp"
#include "ibdem/probes/probe.hpp"

namespace ibdem {

struct OutputTimings {
  double probes = 0, frames = 0, checkpoints = 0;
  std::size_t checkpoint_count = 0;
};

template <int D>
class RunOutputs {
 public:
  // Opens the probe files, the gas log and the frame series in `dir`; with
  // `resume`, continues them where the checkpoint left them, else samples
  // and writes frame 0 at t = 0.
  RunOutputs(const Scene& s, Simulation<D>& sim, std::string dir, const RunOptions& o, const StateReader* resume);

  // After the step that ended at t: the gas log's row, the samples and the
  // frame due, and a checkpoint if one is due before the end (`more`).
  void after_step(double t, bool more);
  // What after_step(t, more) will write: 2 a checkpoint, 1 a probe sample
  // or a frame, 0 nothing (on more than one rank the state is gathered for
  // it first).
  int due(double t, bool more) const;
  // checkpoint.h5 now (written whole, then renamed over the last one).
  void checkpoint(double t);
  // The run has stopped at t: the probes' last files.
  void finish(double t);
  // Everything written so far onto the disk (probe files, the gas log);
  // throws RunError naming the file if it cannot be.
  void flush();

  const std::vector<std::unique_ptr<Probe<D>>>& probes() const { return probes_; }
  std::size_t frames() const { return frames_ ? frames_->frames() : 0; }
  bool writes_frames() const { return frames_.has_value(); }
  // Simulated time of the last checkpoint written or resumed from; < 0: none.
  double checkpoint_time() const { return ckpt_time_; }
  const std::string& checkpoint_path() const { return ckpt_path_; }
  const OutputTimings& timings() const { return tm_; }

 private:
  void sample(double t, bool force);
  // The schedule after_step() and due() share.
  bool sample_due(std::size_t k, double t) const;
  bool frame_due(double t) const;
  bool checkpoint_due(double t, bool more) const;
  ProbeInput<D> probe_input() const;
  void write_frame(double t);
  void save_state(StateWriter& w) const;
  void load_state(const StateReader& r);

  const Scene& s_;
  Simulation<D>& sim_;
  std::string dir_, ckpt_path_;
  std::function<void(const std::string&, std::size_t, double)> on_frame_;
  double half_step_ = 0;  // samples and frames fall on the step nearest their time
  std::vector<std::unique_ptr<Probe<D>>> probes_;
  std::vector<double> next_sample_;
  std::optional<FrameSeries> frames_;
  double next_frame_ = 0;
  std::ofstream gas_log_;
  std::uint64_t gas_log_rows_ = 0;
  double next_ckpt_ = 0, ckpt_time_ = -1;
  OutputTimings tm_;
};

}  // namespace ibdem
