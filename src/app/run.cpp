// `ibdem run` and `ibdem check`.
#include "ibdem/app/run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "ibdem/app/progress.hpp"
#include "ibdem/app/simulation.hpp"
#include "ibdem/app/stability.hpp"
#include "ibdem/io/checkpoint_file.hpp"
#include "ibdem/io/json.hpp"
#include "ibdem/io/vtk_output.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

std::atomic<bool> g_interrupted{false};

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

int thread_count(int requested) { return requested > 0 ? requested : omp_get_num_procs(); }

std::string limits_json(const std::vector<StepLimit>& limits) {
  std::vector<std::string> items;
  for (const auto& l : limits)
    items.push_back(Json::Object()
                        .str("name", l.name)
                        .num("limit", l.limit)
                        .num("used", l.used)
                        .add("hard", l.hard ? "true" : "false")
                        .str("detail", l.detail)
                        .dump(4));
  return Json::array(items);
}

// A checkpoint continues only the scene that wrote it (end_time may change).
void check_same_scene(const Scene& s, const StateReader& r) {
  auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string l;
    while (std::getline(in, l))
      if (l.rfind("#", 0) != 0 && l.rfind("end_time", 0) != 0) out.push_back(l);
    return out;
  };
  const auto a = lines(r.read_text("run/scene")), b = lines(s.resolved_toml);
  for (std::size_t k = 0; k < std::max(a.size(), b.size()); ++k) {
    const std::string x = k < a.size() ? a[k] : "(end)", y = k < b.size() ? b[k] : "(end)";
    if (x != y)
      r.fail("written by another scene than " + s.file + ": the checkpoint's resolved scene has `" + x +
             "` where this one has `" + y + "` (only end_time may change between a run and its --resume)");
  }
}

template <int D>
RunResult run_dim(const Scene& s, const RunOptions& o) {
  const auto wall0 = Clock::now();
  const int threads = thread_count(o.threads);
  RunResult res;
  res.out_dir = o.out_dir.empty() ? (fs::path("runs") / s.name).string() : o.out_dir;
  fs::create_directories(fs::path(res.out_dir) / "probes");
  {
    std::ofstream rs(fs::path(res.out_dir) / "scene.resolved.toml");
    rs << s.resolved_toml;
  }
  const double end_time = o.end_time.value_or(s.end_time);
  const std::string ckpt_path = (fs::path(res.out_dir) / "checkpoint.h5").string();
  std::unique_ptr<CheckpointReader> resume;
  if (o.resume) {
    resume = std::make_unique<CheckpointReader>(ckpt_path);
    check_same_scene(s, *resume);
  }

  Simulation<D> sim(s, threads, resume.get(), settle_progress(s.dem.settle_max_time, s.dem.settle_speed));
  DemSolver<D>& dem = sim.dem();
  const double dt = sim.dem_time_step();
  std::vector<std::string> warnings;
  const auto limits = stability_limits(s, dt, warnings);
  enforce_hard_limits(s, limits);
  GasSolver<D>* gas = sim.gas();
  if (auto* c = sim.coupling(); c && c->floored_cells() > 0)
    warnings.push_back("at the start " + std::to_string(c->floored_cells()) +
                       " gas cells had a void fraction below 0.05 (lowest " + std::to_string(c->min_raw_void_fraction()) +
                       "): cells smaller than the particles? They are held at 0.05");
  const double mass0 = gas ? gas->total_mass() : 0.0;
  bool closed = gas != nullptr;
  if (gas)
    for (const auto& b : gas->boundaries()) closed = closed && !b.open();
  // Outputs the scene asks for that this version does not write yet: said
  // plainly in the report, never silently dropped.
  if (sim.setup().relax_steps > 0)
    warnings.push_back("particles started overlapping by up to " + std::to_string(sim.setup().overlap_initial) +
                       " of the smaller radius; pushed apart over " + std::to_string(sim.setup().relax_steps) +
                       " DEM steps (speeds capped) to " + std::to_string(sim.setup().overlap_relaxed) + " before t = 0");
  if (!sim.setup().settled)
    warnings.push_back("settling stopped after [dem] settle_max_time = " + std::to_string(s.dem.settle_max_time) +
                       " s before the particles came to rest (rms speed above settle_speed)");

  auto probes = make_particle_probes<D>(s, dem.particles().size());
  for (auto& p : make_body_probes<D>(s, sim.bodies(), sim.slab_depth())) probes.push_back(std::move(p));
  if (gas)
    for (auto& p : make_gas_probes<D>(s, *gas)) probes.push_back(std::move(p));
  std::vector<double> next_sample(probes.size(), 0.0);
  if (resume) {
    for (auto& p : probes) p->load_state(*resume, "probes/" + p->spec().name + "/");
    resume->array("run/next_sample", next_sample, probes.size());
  }
  for (auto& p : probes) p->open((fs::path(res.out_dir) / "probes").string());

  // DEM steps to end_time; with gas, the nearest whole number of gas steps.
  const std::uint64_t sub = static_cast<std::uint64_t>(sim.dem_steps_per_gas_step());
  std::uint64_t n_steps = static_cast<std::uint64_t>(std::ceil(end_time / dt - 1e-9));
  if (sub > 1) n_steps = std::max<std::uint64_t>(1, std::llround(end_time / (dt * sub))) * sub;
  // Samples and frames are due at the step nearest their time.
  const double half_step = 0.5 * dt * static_cast<double>(sub);
  const double setup_wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  Progress progress(end_time, o.quiet);
  double probe_seconds = 0;
  auto sample = [&](double t, bool force) {
    const auto t0 = Clock::now();
    for (std::size_t k = 0; k < probes.size(); ++k) {
      const double iv = probes[k]->spec().interval;
      if (force || iv == 0 || t >= next_sample[k] - half_step) {
        probes[k]->sample(t, ProbeInput<D>{dem.particles(), gas, &sim.bodies(), &sim.frame(), half_step});
        next_sample[k] += iv;
        while (iv > 0 && next_sample[k] <= t) next_sample[k] += iv;
      }
    }
    probe_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  };
  if (!resume) sample(0.0, true);
  // VTK frames for ParaView, every [output] interval (0 = none).
  // gas_steps.csv: the SIMPLE loop of every gas step.
  std::ofstream gas_log;
  std::uint64_t gas_log_rows = 0;
  if (gas) {
    const fs::path log_path = fs::path(res.out_dir) / "gas_steps.csv";
    if (resume) {
      gas_log_rows = static_cast<std::uint64_t>(resume->integer("run/gas_log_rows"));
      keep_first_lines(log_path.string(), gas_log_rows + 1);
      gas_log.open(log_path, std::ios::app);
    } else {
      gas_log.open(log_path);
      gas_log << "t,simple_iterations,residual,linear_iterations,cfl\n";
    }
    gas_log << std::setprecision(8);
  }
  std::optional<FrameSeries> frames;
  double next_frame = 0, output_seconds = 0;
  auto write_frame = [&](double t) {
    const auto t0 = Clock::now();
    std::vector<Vec<D>> fc;
    std::vector<int> z;
    ParticleExtras<D> extras;
    if (s.output.contact_force) extras.contact_force = &(fc = dem.contact_force_sum());
    if (s.output.coordination_number) extras.coordination = &(z = dem.coordination_numbers());
    frames->write_particles(t, dem.particles(), extras);
    if (gas) frames->write_gas(t, *gas, sim.ibm() ? &sim.ibm()->cell_alpha() : nullptr);
    if (!sim.bodies().empty()) frames->write_bodies(t, sim.bodies());
    if (o.on_frame) o.on_frame(res.out_dir, frames->frames() - 1, t);
    next_frame += s.output.interval;
    while (next_frame <= t) next_frame += s.output.interval;
    output_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  };
  if (s.output.interval > 0) {
    FrameLabels labels;
    for (const auto& m : s.materials) labels.materials.push_back(m.name);
    labels.lower = s.lower;
    labels.upper = s.upper;
    labels.clip_bodies = true;
    frames.emplace(res.out_dir, labels);
    if (resume) {
      frames->load_state(*resume);
      next_frame = resume->scalar("run/next_frame");
    } else {
      write_frame(0.0);
    }
  }

  // checkpoint.h5 every [output] checkpoint_interval, and when the run stops
  // (completed or interrupted; a failed run keeps its last good one).
  const double ckpt_interval = s.output.checkpoint_interval;
  double next_ckpt = resume ? resume->scalar("run/next_checkpoint") : ckpt_interval;
  double ckpt_seconds = 0, ckpt_time = resume ? sim.time() : -1;
  std::size_t ckpt_count = 0;
  auto write_checkpoint = [&](double t) {
    const auto t0 = Clock::now();
    CheckpointWriter w(ckpt_path);
    w.write_text("run/scene", s.resolved_toml);
    w.write_text("run/scene_file", fs::absolute(s.file).string());
    w.integer("run/dimensions", D);
    sim.save_state(w);
    for (const auto& p : probes) p->save_state(w, "probes/" + p->spec().name + "/");
    w.array("run/next_sample", next_sample);
    w.scalar("run/next_frame", next_frame);
    w.scalar("run/next_checkpoint", next_ckpt);
    w.integer("run/gas_log_rows", static_cast<std::int64_t>(gas_log_rows));
    if (frames) frames->save_state(w);
    for (auto& p : probes) p->flush();
    if (gas_log.is_open()) gas_log.flush();
    w.commit();
    ckpt_time = t;
    ++ckpt_count;
    ckpt_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  };

  // Settling (or relaxing overlaps) cannot be interrupted and resumed, and
  // can take long: its result is kept at once, as a checkpoint at t = 0.
  const bool had_setup = sim.setup().settle_steps > 0 || sim.setup().relax_steps > 0;
  if (!resume && ckpt_interval > 0 && had_setup) write_checkpoint(0.0);

  const auto loop0 = Clock::now();
  std::uint64_t step = sim.steps();
  const std::uint64_t step0 = step;
  progress.start_at(static_cast<double>(step0) * dt, step0);
  res.status = "completed";
  try {
    while (step < n_steps) {
      if (g_interrupted.load(std::memory_order_relaxed)) {
        res.status = "interrupted";
        res.exit_code = kExitInterrupted;
        break;
      }
      step += static_cast<std::uint64_t>(sim.advance());  // the paper's procedure, steps 1-9
      const double t = step * dt;
      if (gas) {
        const GasStepStats& gs = gas->last();
        gas_log << t << "," << gs.iterations << "," << gs.residual << "," << gs.linear_iterations << ","
                << gs.max_cfl << "\n";
        ++gas_log_rows;
      }
      sample(t, false);
      if (frames && t >= next_frame - half_step) write_frame(t);
      if (ckpt_interval > 0 && t >= next_ckpt - half_step && step < n_steps) {
        while (next_ckpt <= t + half_step) next_ckpt += ckpt_interval;
        write_checkpoint(t);
      }
      progress.update(t, step, dem.particles().size());
    }
  } catch (const RunError& e) {
    std::ostringstream m;
    m << "the run failed at t = " << step * dt << " s: " << e.what();
    res.status = "failed";
    res.exit_code = kExitRunFailed;
    res.message = m.str();
  }
  const double sim_time = step * dt;
  const double loop_wall = std::chrono::duration<double>(Clock::now() - loop0).count();
  progress.done(sim_time, step, dem.particles().size());
  // The state at the stop, before finish() (a histogram's file is written
  // from its sums and stays continuable).
  if (res.status != "failed") {
    try {
      write_checkpoint(sim_time);
    } catch (const RunError& e) {
      res.status = "failed";
      res.exit_code = kExitRunFailed;
      res.message = e.what();
    }
  }
  for (auto& p : probes) {
    p->finish(sim_time, ProbeInput<D>{dem.particles(), gas, &sim.bodies(), &sim.frame(), half_step});
    p->flush();
  }
  if (res.status == "interrupted")
    warnings.push_back("interrupted at t = " + std::to_string(sim_time) + " s; checkpoint written: `ibdem run " +
                       s.file + " --out " + res.out_dir + " --resume` continues");
  if (res.status == "failed")
    warnings.push_back(ckpt_time >= 0 ? "the last good checkpoint (t = " + std::to_string(ckpt_time) + " s) is kept in " + ckpt_path
                                      : std::string("no checkpoint was written before the failure"));

  // report.json (interface.md "What a run writes").
  const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  const auto& tm = dem.timings();
  Json::Object timings;
  timings.num("setup", setup_wall).num("contacts", tm.contacts).num("neighbor", tm.neighbor)
      .num("integration", tm.integration).num("probes", probe_seconds);
  const GasRunStats& gst = sim.gas_stats();
  Json::Object gas_json;
  if (gas) {
    timings.num("coupling", gst.coupling_seconds).num("gas", gst.gas_seconds);
    const auto& gt = gas->timings();
    Json::Object gas_phases;
    gas_phases.num("momentum", gt.momentum).num("assembly", gt.assembly).num("linear_solver", gt.linear)
        .num("update", gt.update);
    timings.add("gas_phases", gas_phases.dump(4));
    const double n = gst.steps ? static_cast<double>(gst.steps) : 1.0;
    gas_json.integer("steps", static_cast<std::int64_t>(gst.steps))
        .num("simple_iterations_mean", gst.simple_iterations / n)
        .integer("simple_iterations_max", gst.max_simple_iterations)
        .num("linear_iterations_mean", gst.linear_iterations / n)
        .num("residual_max", gst.max_residual)
        .integer("unconverged_steps", static_cast<std::int64_t>(gst.unconverged))
        .num("cfl_max", gst.max_cfl)
        .num("mass_initial", mass0)
        .num("mass_final", gas->total_mass());
    if (s.gas->has_drive()) gas_json.num("drive_pressure_gradient", gas->drive_gradient());
    if (gst.unconverged > 0)
      warnings.push_back(std::to_string(gst.unconverged) + " gas steps ended the SIMPLE loop above [gas] tolerance " +
                         "(largest residual " + std::to_string(gst.max_residual) + "); raise max_iterations");
  }
  if (frames) timings.num("output", output_seconds);
  if (ckpt_count) timings.num("checkpoint", ckpt_seconds);
  std::vector<std::string> bodies_json;
  if (!sim.bodies().empty()) {
    double ibm_seconds = sim.ibm() ? sim.ibm()->update_seconds() : 0.0;
    timings.num("bodies", sim.body_seconds() + ibm_seconds);
    for (const auto& b : sim.bodies()) {
      auto vec = [](const Vec<D>& v) {
        std::vector<std::string> c;
        for (int a = 0; a < D; ++a) c.push_back(Json::number(v[a]));
        return Json::array(c);
      };
      Json::Object bo;
      bo.str("name", b.name()).str("shape", b.shape().describe()).add("centre", vec(b.center()))
          .add("velocity", vec(b.velocity())).add("force_gas", vec(b.gas_force)).add("force_contact", vec(b.contact_force));
      if (b.is_free()) bo.num("mass", b.mass());
      bodies_json.push_back(bo.dump(4));
    }
  }
  Json::Object probes_json;
  for (const auto& p : probes) {
    Json::Object po;
    for (const auto& [k, v] : p->summary()) po.num(k, v);
    probes_json.add(p->spec().name, po.dump(4));
  }
  std::vector<std::string> warn_json;
  for (const auto& w : warnings) warn_json.push_back(Json::quote(w));
  Json::Object setup;
  setup.integer("settle_steps", static_cast<std::int64_t>(sim.setup().settle_steps))
      .num("settle_time", sim.setup().settle_time)
      .num("settle_wall_seconds", sim.setup().settle_wall)
      .integer("relax_steps", static_cast<std::int64_t>(sim.setup().relax_steps))
      .num("overlap_initial", sim.setup().overlap_initial)
      .num("overlap_relaxed", sim.setup().overlap_relaxed);
  Json::Object r;
  r.str("scene", s.name)
      .str("status", res.status)
      .num("sim_time", sim_time)
      .num("wall_seconds", wall)
      .num("loop_wall_seconds", loop_wall)
      .integer("dem_steps", static_cast<std::int64_t>(step))
      .integer("dem_steps_this_run", static_cast<std::int64_t>(step - step0))
      .integer("gas_steps", static_cast<std::int64_t>(gst.steps))
      .num("dem_time_step", dt);
  if (gas) r.num("gas_time_step", gas->dt()); else r.null("gas_time_step");
  r.integer("particles", static_cast<std::int64_t>(dem.particles().size()))
      .integer("cells", gas ? static_cast<std::int64_t>(gas->grid().cells) : 0)
      .num("particle_steps_per_second",
           loop_wall > 0 ? dem.particles().size() * static_cast<double>(step - step0) / loop_wall : 0);
  if (resume) r.num("resumed_from", step0 * dt); else r.null("resumed_from");
  if (ckpt_time >= 0) r.num("checkpoint_time", ckpt_time); else r.null("checkpoint_time");
  // Relative change of the gas mass where no gas crosses the boundary.
  if (gas && closed) r.num("gas_mass_drift", (gas->total_mass() - mass0) / mass0); else r.null("gas_mass_drift");
  r.integer("threads", threads)
      .integer("frames", frames ? static_cast<std::int64_t>(frames->frames()) : 0)
      .integer("neighbor_builds", dem.neighbor_builds())
      .integer("listed_pairs", static_cast<std::int64_t>(dem.listed_pairs()))
      .integer("active_contacts", static_cast<std::int64_t>(dem.active_contacts()))
      .num("kinetic_energy_final", dem.kinetic_energy())
      .add("setup", setup.dump(2))
      .add("timings", timings.dump(2))
      .add("warnings", Json::array(warn_json))
      .add("stability", limits_json(limits))
      .add("probes", probes_json.dump(2));
  if (gas) r.add("gas", gas_json.dump(2));
  if (!bodies_json.empty()) r.add("bodies", Json::array(bodies_json));
  if (!res.message.empty()) r.str("error", res.message);
  std::ofstream rep(fs::path(res.out_dir) / "report.json");
  rep << r.dump() << "\n";
  res.sim_time = sim_time;
  res.wall_seconds = wall;
  res.dem_steps = step;
  res.gas_steps = gst.steps;
  for (const auto& p : probes) res.probes.emplace_back(p->spec().name, p->summary());
  if (!rep) throw RunError((fs::path(res.out_dir) / "report.json").string() + ": cannot write the report");
  return res;
}

template <int D>
void check_dim(const Scene& s, std::ostream& out) {
  const double dt = resolve_dem_time_step(s);
  std::vector<std::string> warnings;
  const auto limits = stability_limits(s, dt, warnings);
  out << "scene      " << s.name << " (" << s.file << ")\n"
      << "dimensions " << s.dimensions << ", domain ";
  for (int k = 0; k < D; ++k) out << (k ? " x " : "") << s.upper[k] - s.lower[k];
  out << " m, periodic:";
  bool any = false;
  for (int k = 0; k < D; ++k)
    if (s.periodic[k]) { out << " " << "xyz"[k]; any = true; }
  out << (any ? "" : " none") << "\n";
  out << "end_time   " << s.end_time << " s\n";
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    const auto& sp = s.species[k];
    out << "species " << k + 1 << "  " << s.materials[sp.material].name << ": ";
    if (sp.file.empty())
      out << sp.count << " inserted, d = " << sp.diameter_mean << " +- " << sp.diameter_std << " m"
          << (sp.settle ? ", settled" : "") << "\n";
    else
      out << "from " << sp.file << "\n";
  }
  if (s.gas) {
    const auto& gs = *s.gas;
    out << "gas        " << gs.cells[0];
    for (int k = 1; k < D; ++k) out << " x " << gs.cells[k];
    out << " cells of";
    for (int k = 0; k < D; ++k) out << (k ? " x " : " ") << (s.upper[k] - s.lower[k]) / gs.cells[k];
    const int sub = gas_substeps(s, dt);
    out << " m; time step " << sub * dt << " s (" << sub << " DEM steps)\n";
  } else {
    out << "gas        none (vacuum)\n";
  }
  if (s.bodies.empty()) out << "bodies     none (no immersed boundary)\n";
  for (const auto& b : s.bodies) {
    const BodyExtent e = body_extent(s, b);  // loads the surface; errors name the scene and the body
    out << "body       " << b.name << ": " << e.description
        << (b.invert && b.shape == ShapeKind::Surface ? ", inverted" : "") << "; " << motion_name(b.motion.kind);
    if (e.surface_speed > 0 && b.motion.kind != BodyMotion::Kind::Free) out << ", surface speed up to " << e.surface_speed << " m/s";
    out << "\n";
  }
  out << "\n";
  out << "stability (time-step limits)\n";
  for (const auto& l : limits)
    out << "  " << std::left << std::setw(28) << l.name << " limit " << std::setw(12) << l.limit << " s  used "
        << std::setw(12) << l.used << " s  " << (l.violated() ? (l.hard ? "REFUSED" : "WARNING") : "ok") << "  ("
        << l.detail << ")\n";
  for (const auto& w : warnings) out << "warning: " << w << "\n";
  enforce_hard_limits(s, limits);
}

}  // namespace

RunResult run_scene(const Scene& s, const RunOptions& o) {
  return s.dimensions == 2 ? run_dim<2>(s, o) : run_dim<3>(s, o);
}

void check_scene(const Scene& s, std::ostream& out) {
  if (s.dimensions == 2) check_dim<2>(s, out); else check_dim<3>(s, out);
}

}  // namespace ibdem
