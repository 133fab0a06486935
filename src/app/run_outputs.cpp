#include "ibdem/app/run_outputs.hpp"

#include <chrono>
#include <filesystem>
#include <iomanip>

#include "ibdem/io/checkpoint_file.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

namespace fs = std::filesystem;

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

template <int D>
RunOutputs<D>::RunOutputs(const Scene& s, Simulation<D>& sim, std::string dir, const RunOptions& o,
                          const StateReader* resume)
    : s_(s), sim_(sim), dir_(std::move(dir)), ckpt_path_((fs::path(dir_) / "checkpoint.h5").string()),
      on_frame_(o.on_frame) {
  half_step_ = 0.5 * sim.dem_time_step() * sim.dem_steps_per_gas_step();
  const GasSolver<D>* gas = sim.gas_view();  // the whole grid (gathered on rank 0 when divided)
  probes_ = make_particle_probes<D>(s, sim.particles().size());
  for (auto& p : make_body_probes<D>(s, sim.bodies(), sim.slab_depth())) probes_.push_back(std::move(p));
  if (gas)
    for (auto& p : make_gas_probes<D>(s, *gas)) probes_.push_back(std::move(p));
  next_sample_.assign(probes_.size(), 0.0);
  next_ckpt_ = s.output.checkpoint_interval;
  if (s.output.interval > 0) {
    FrameLabels labels;
    for (const auto& m : s.materials) labels.materials.push_back(m.name);
    labels.lower = s.lower;
    labels.upper = s.upper;
    labels.clip_bodies = true;
    frames_.emplace(dir_, labels);
  }
  if (resume) load_state(*resume);  // before the files open: they continue where the checkpoint was
  for (auto& p : probes_) p->open((fs::path(dir_) / "probes").string());
  // gas_steps.csv: the SIMPLE loop of every gas step.
  if (gas) {
    const fs::path log = fs::path(dir_) / "gas_steps.csv";
    if (resume) {
      keep_first_lines(log.string(), gas_log_rows_ + 1);
      gas_log_.open(log, std::ios::app);
    } else {
      gas_log_.open(log);
      gas_log_ << "t,simple_iterations,residual,linear_iterations,cfl,viscous_iterations\n";
    }
    gas_log_ << std::setprecision(8);
  }
  if (!resume) {
    sample(0.0, true);
    if (frames_) write_frame(0.0);
  } else {
    ckpt_time_ = sim.time();
  }
}

template <int D>
ProbeInput<D> RunOutputs<D>::probe_input() const {
  ProbeInput<D> in{sim_.particles(), sim_.gas_view(), &sim_.bodies(), &sim_.frame(), half_step_};
  if (sim_.has_particles()) {
    in.walls = &sim_.dem().walls();
    in.wall_loads = &sim_.wall_loads();
  }
  return in;
}

template <int D>
void RunOutputs<D>::sample(double t, bool force) {
  const auto t0 = Clock::now();
  const ProbeInput<D> in = probe_input();
  for (std::size_t k = 0; k < probes_.size(); ++k) {
    const double iv = probes_[k]->spec().interval;
    if (force || sample_due(k, t)) {
      probes_[k]->sample(t, in);
      next_sample_[k] += iv;
      while (iv > 0 && next_sample_[k] <= t) next_sample_[k] += iv;
    }
  }
  tm_.probes += seconds_since(t0);
}

// VTK frames for ParaView, every [output] interval (0 = none).
template <int D>
void RunOutputs<D>::write_frame(double t) {
  const auto t0 = Clock::now();
  if (sim_.has_particles()) {
    std::vector<Vec<D>> fc;
    std::vector<int> z;
    ParticleExtras<D> extras;
    if (s_.output.contact_force) extras.contact_force = &(fc = sim_.contact_force_sum());
    if (s_.output.coordination_number) extras.coordination = &(z = sim_.coordination_numbers());
    frames_->write_particles(t, sim_.particles(), extras);
  }
  if (const GasSolver<D>* gas = sim_.gas_view()) frames_->write_gas(t, *gas, sim_.cell_alpha_view());
  if (!sim_.bodies().empty()) frames_->write_bodies(t, sim_.bodies());
  if (on_frame_) on_frame_(dir_, frames_->frames() - 1, t);
  next_frame_ += s_.output.interval;
  while (next_frame_ <= t) next_frame_ += s_.output.interval;
  tm_.frames += seconds_since(t0);
}

template <int D>
bool RunOutputs<D>::sample_due(std::size_t k, double t) const {
  const double iv = probes_[k]->spec().interval;
  return iv == 0 || t >= next_sample_[k] - half_step_;
}

template <int D>
bool RunOutputs<D>::frame_due(double t) const {
  return frames_ && t >= next_frame_ - half_step_;
}

template <int D>
bool RunOutputs<D>::checkpoint_due(double t, bool more) const {
  return s_.output.checkpoint_interval > 0 && more && t >= next_ckpt_ - half_step_;
}

template <int D>
int RunOutputs<D>::due(double t, bool more) const {
  if (checkpoint_due(t, more)) return 2;
  for (std::size_t k = 0; k < probes_.size(); ++k)
    if (sample_due(k, t)) return 1;
  return frame_due(t) ? 1 : 0;
}

template <int D>
void RunOutputs<D>::after_step(double t, bool more) {
  if (const GasSolver<D>* gas = sim_.gas()) {
    const GasStepStats& g = gas->last();
    gas_log_ << t << "," << g.iterations << "," << g.residual << "," << g.linear_iterations << "," << g.max_cfl << ","
             << g.viscous_iterations << "\n";
    ++gas_log_rows_;
  }
  sample(t, false);
  if (frame_due(t)) write_frame(t);
  const double iv = s_.output.checkpoint_interval;
  if (checkpoint_due(t, more)) {
    while (next_ckpt_ <= t + half_step_) next_ckpt_ += iv;
    checkpoint(t);
  }
}

template <int D>
void RunOutputs<D>::checkpoint(double t) {
  const auto t0 = Clock::now();
  CheckpointWriter w(ckpt_path_);
  w.write_text("run/scene", s_.resolved_toml);
  w.write_text("run/scene_file", fs::absolute(s_.file).string());
  w.integer("run/dimensions", D);
  sim_.save_state(w);
  save_state(w);
  flush();
  w.commit();
  ckpt_time_ = t;
  ++tm_.checkpoint_count;
  tm_.checkpoints += seconds_since(t0);
}

template <int D>
void RunOutputs<D>::finish(double t) {
  const ProbeInput<D> in = probe_input();
  for (auto& p : probes_) p->finish(t, in);
  flush();
}

template <int D>
void RunOutputs<D>::flush() {
  for (auto& p : probes_) p->flush();
  if (gas_log_.is_open()) gas_log_.flush();
}

template <int D>
void RunOutputs<D>::save_state(StateWriter& w) const {
  for (const auto& p : probes_) p->save_state(w, "output/probes/" + p->spec().name + "/");
  w.array("output/next_sample", next_sample_);
  w.scalar("output/next_frame", next_frame_);
  w.scalar("output/next_checkpoint", next_ckpt_);
  w.integer("output/gas_log_rows", static_cast<std::int64_t>(gas_log_rows_));
  if (frames_) frames_->save_state(w);
}

template <int D>
void RunOutputs<D>::load_state(const StateReader& r) {
  for (auto& p : probes_) p->load_state(r, "output/probes/" + p->spec().name + "/");
  r.array("output/next_sample", next_sample_, probes_.size());
  next_frame_ = r.scalar("output/next_frame");
  next_ckpt_ = r.scalar("output/next_checkpoint");
  gas_log_rows_ = static_cast<std::uint64_t>(r.integer("output/gas_log_rows"));
  if (frames_) frames_->load_state(r);
}

template class RunOutputs<2>;
template class RunOutputs<3>;

}  // namespace ibdem
