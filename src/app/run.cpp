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
#include "ibdem/app/rank_plan.hpp"
#include "ibdem/app/report.hpp"
#include "ibdem/app/run_folder.hpp"
#include "ibdem/app/run_header.hpp"
#include "ibdem/app/static_checks.hpp"
#include "ibdem/app/run_outputs.hpp"
#include "ibdem/app/run_ranks.hpp"
#include "ibdem/app/simulation.hpp"
#include "ibdem/app/stability.hpp"
#include "ibdem/io/checkpoint_file.hpp"
#include "ibdem/io/json.hpp"
#include "ibdem/io/vtk_output.hpp"
#include "ibdem/scene/loader.hpp"
#include "ibdem/scene/resolved_text.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/mpi_env.hpp"

namespace ibdem {

std::atomic<bool> g_interrupted{false};

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

int thread_count(int requested) { return requested > 0 ? requested : omp_get_num_procs(); }

// Keys added since 0.4 whose default is not what older builds did: a
// checkpoint whose resolved scene (which lists every key) lacks one ran with
// the older behaviour, so that is what it is compared with, and resuming it
// asks for the key to be set to it.
struct OlderBehaviour {
  const char* table;  // the [table] the key goes in
  const char* line;   // the key as older builds ran
  std::vector<const char*> needs;  // headers the scene must have for the key to matter
};
const std::vector<OlderBehaviour>& older_behaviours() {
  static const std::vector<OlderBehaviour> t = {
      {"[gas]", "coupling_at_bodies = \"cell\"", {"[[particles]]", "[[bodies]]"}},  // issue 21: before, whole-cell weights
  };
  return t;
}

std::string with_older_behaviours(std::string text) {
  for (const auto& o : older_behaviours()) {
    const std::string key = std::string(o.line).substr(0, std::string(o.line).find(' '));
    auto has_line = [&](const std::string& l) {
      return text.rfind(l, 0) == 0 || text.find("\n" + l) != std::string::npos;
    };
    bool applies = has_line(o.table) && !has_line(key + " =");
    for (const char* h : o.needs) applies = applies && has_line(h);
    if (!applies) continue;
    const std::size_t at = text.rfind(o.table, 0) == 0 ? 0 : text.find("\n" + std::string(o.table)) + 1;
    const std::size_t eol = text.find('\n', at);
    text.insert(eol == std::string::npos ? text.size() : eol + 1, std::string(o.line) + "\n");
  }
  return text;
}

// A checkpoint continues only the scene that wrote it (end_time may change).
// Floats compare by value: a checkpoint of a build that wrote them with 17
// digits continues under one that writes them shortest; keys added since,
// at their defaults, are no difference.
void check_same_scene(const Scene& s, const StateReader& r) {
  auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(with_shortest_floats(text));
    std::string l;
    while (std::getline(in, l))
      if (l.rfind("#", 0) != 0 && l.rfind("end_time", 0) != 0) out.push_back(l);
    return out;
  };
  // The checkpoint's scene resolved again by this build: a key added since
  // (with its default) is then no difference, a value changed by the user is.
  std::string theirs = with_older_behaviours(r.read_text("run/scene"));
  try {
    theirs = load_scene_text(theirs, s.file).resolved_toml;
  } catch (const InputError&) {  // not a scene this build reads: compared as stored
  }
  const auto a = lines(theirs), b = lines(s.resolved_toml);
  for (std::size_t k = 0; k < std::max(a.size(), b.size()); ++k) {
    const std::string x = k < a.size() ? a[k] : "(end)", y = k < b.size() ? b[k] : "(end)";
    if (x != y)
      r.fail("written by another scene than " + s.file + ": the checkpoint's resolved scene has `" + x +
             "` where this one has `" + y + "` (only end_time may change between a run and its --resume)");
  }
}

// What the run has to say before it starts, beside the stability report.
template <int D>
std::vector<std::string> start_warnings(const Scene& s, Simulation<D>& sim) {
  std::vector<std::string> w;
  if (auto* c = sim.coupling(); c && c->floored_cells() > 0)
    w.push_back("at the start " + std::to_string(c->floored_cells()) +
                " gas cells had a void fraction below 0.05 (lowest " + std::to_string(c->min_raw_void_fraction()) +
                "): cells smaller than the particles? They are held at 0.05");
  if (sim.setup().relax_steps > 0)
    w.push_back("particles started overlapping by up to " + std::to_string(sim.setup().overlap_initial) +
                " of the smaller radius; pushed apart over " + std::to_string(sim.setup().relax_steps) +
                " DEM steps (speeds capped) to " + std::to_string(sim.setup().overlap_relaxed) + " before t = 0");
  if (!sim.setup().settled)
    w.push_back("settling stopped after [dem] settle_max_time = " + std::to_string(s.dem.settle_max_time) +
                " s before the particles came to rest (rms speed above settle_speed)");
  return w;
}

// DEM steps to end_time; with gas, the nearest whole number of gas steps.
std::uint64_t total_steps(double end_time, double dt, std::uint64_t sub) {
  if (sub > 1) return std::max<std::uint64_t>(1, std::llround(end_time / (dt * sub))) * sub;
  return static_cast<std::uint64_t>(std::ceil(end_time / dt - 1e-9));
}

// The steps, frames and checkpoints from step0 to n_steps (`sub` DEM steps
// per gas step), with sizes estimated from n particles and the gas cells.
RunPlan plan_steps(const Scene& s, double dt, std::uint64_t sub, std::uint64_t step0, std::uint64_t n_steps, double n,
                   double cells) {
  RunPlan p;
  if (!s.species.empty()) p.dem_dt = dt;
  if (s.gas) p.gas_dt = dt * static_cast<double>(sub);
  p.steps = n_steps - step0;
  p.gas_steps = s.gas ? p.steps / sub : 0;
  p.start_time = static_cast<double>(step0) * dt;
  p.end_time = static_cast<double>(n_steps) * dt;
  const double span = p.end_time - p.start_time;
  if (s.output.interval > 0) p.frames = static_cast<std::uint64_t>(std::floor(span / s.output.interval + 1e-9));
  p.checkpoints = 1 + (s.output.checkpoint_interval > 0
                           ? static_cast<std::uint64_t>(std::floor(span / s.output.checkpoint_interval + 1e-9))
                           : 0);
  p.frame_bytes = 60 * n + 40 * cells;
  p.checkpoint_bytes = 700 * n + 150 * cells;
  return p;
}

// A run's plan, with the sizes of the first frame and checkpoint written
// where there are any.
template <int D>
RunPlan run_plan(const Scene& s, const Simulation<D>& sim, const RunOutputs<D>& out, const std::string& dir, double dt,
                 std::uint64_t step0, std::uint64_t n_steps) {
  const std::uint64_t sub = std::max<std::uint64_t>(1, sim.dem_steps_per_gas_step());
  const double cells = sim.gas_view() ? static_cast<double>(sim.gas_view()->grid().interior().size()) : 0.0;
  RunPlan p = plan_steps(s, dt, sub, step0, n_steps, static_cast<double>(sim.particles().size()), cells);
  std::error_code ec;
  const fs::path frames = fs::path(dir) / "frames";
  if (out.frames() > 0 && fs::is_directory(frames, ec)) {
    double fb = 0;
    for (const auto& e : fs::directory_iterator(frames, ec))
      if (e.is_regular_file(ec)) fb += static_cast<double>(e.file_size(ec));
    p.frame_bytes = fb / static_cast<double>(out.frames());
  }
  const fs::path ck(out.checkpoint_path());
  if (fs::exists(ck, ec)) p.checkpoint_bytes = static_cast<double>(fs::file_size(ck, ec));
  // Probe files: what is written (the header, the row at the start) and
  // one row per interval to come (per step without one), each as long as
  // the last row written or 16 characters per column (12 digits with an
  // exponent), whichever is longer: the row at t = 0 is mostly zeros. A
  // histogram's one table at the end is left out (a few kB).
  const double calls = static_cast<double>(p.gas_steps > 0 ? p.gas_steps : p.steps);
  for (const auto& probe : out.probes()) {
    const fs::path file = fs::path(dir) / "probes" / (probe->spec().name + ".csv");
    std::ifstream csv(file, std::ios::binary);
    std::string line;
    if (!std::getline(csv, line)) continue;
    const double full_row = 16.0 * (1.0 + static_cast<double>(std::count(line.begin(), line.end(), ',')));
    double row = full_row;
    const auto size = static_cast<std::streamoff>(fs::file_size(file, ec));
    const auto body = static_cast<std::streamoff>(line.size() + 1);
    if (size > body) {  // the last row, read from the file's end (a resumed run's file may be large)
      csv.clear();
      csv.seekg(std::max(body, size - 4096));
      std::string tail((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
      if (!tail.empty() && tail.back() == '\n') tail.pop_back();
      const auto cut = tail.rfind('\n');
      row = std::max(full_row, static_cast<double>(tail.size() - (cut == std::string::npos ? 0 : cut + 1) + 1));
    }
    const double iv = probe->spec().interval;
    const double rows = iv > 0 ? std::floor((p.end_time - p.start_time) / iv + 1e-9) : calls;
    ++p.probe_files;
    p.probe_bytes += static_cast<double>(fs::file_size(file, ec)) + rows * row;
  }
  return p;
}

template <int D>
RunResult run_loop(const Scene& s, const RunOptions& o, Simulation<D>& sim, RunRecord& rec, RunResult& res,
                   std::unique_ptr<CheckpointReader> resume, Clock::time_point wall0);

template <int D>
RunResult run_dim(const Scene& s, const RunOptions& o) {
  const auto wall0 = Clock::now();
  const int ranks = mpi_ranks();  // mpirun -np N: this is rank 0 (run_ranks.hpp)
  RunRecord rec;
  rec.threads = thread_count(o.threads);
  RunResult res;
  res.out_dir = o.out_dir.empty() ? (fs::path("runs") / s.name).string() : o.out_dir;
  std::unique_ptr<CheckpointReader> resume;
  try {
    prepare_run_folder(res.out_dir, o.resume, o.overwrite);
    std::ofstream(fs::path(res.out_dir) / "scene.resolved.toml") << s.resolved_toml;
    if (o.resume) {
      resume = std::make_unique<CheckpointReader>((fs::path(res.out_dir) / "checkpoint.h5").string());
      check_same_scene(s, *resume);
    }
  } catch (...) {
    broadcast(0);  // the other ranks stop too (exit 2)
    throw;
  }
  broadcast(kRanksGo);

  Simulation<D> sim(s, rec.threads, resume.get(), settle_progress(s.dem.settle_max_time, s.dem.settle_speed),
                    &g_interrupted);
  if (ranks > 1) {  // every rank set up its slab alike
    sim.gather(true);
  }
  try {
    return run_loop(s, o, sim, rec, res, std::move(resume), wall0);
  } catch (const std::exception& e) {  // rank 0 alone: the others wait in a collective
    if (ranks == 1) throw;
    std::cerr << "ibdem: error: " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, dynamic_cast<const InputError*>(&e) ? kExitBadInput : kExitRunFailed);
    throw;
  }
}

template <int D>
RunResult run_loop(const Scene& s, const RunOptions& o, Simulation<D>& sim, RunRecord& rec, RunResult& res,
                   std::unique_ptr<CheckpointReader> resume, Clock::time_point wall0) {
  const int ranks = sim.ranks();
  const double dt = sim.dem_time_step();
  rec.limits = stability_limits(s, dt, rec.warnings);
  enforce_hard_limits(s, rec.limits);
  for (auto& w : start_warnings(s, sim)) rec.warnings.push_back(std::move(w));
  if (const GasSolver<D>* gas = sim.gas_view()) {
    rec.gas_mass0 = gas->total_mass();
    rec.gas_closed = std::none_of(gas->boundaries().begin(), gas->boundaries().end(),
                                  [](const GasBoundary& b) { return b.open(); });
  }
  RunOutputs<D> out(s, sim, res.out_dir, o, resume.get());
  // Settling (or relaxing overlaps) cannot be interrupted and resumed, and
  // can take long: its result is kept at once, as a checkpoint at t = 0.
  if (!resume && s.output.checkpoint_interval > 0 && (sim.setup().settle_steps > 0 || sim.setup().relax_steps > 0))
    out.checkpoint(0.0);
  rec.resumed = resume != nullptr;
  resume.reset();

  const double end_time = o.end_time.value_or(s.end_time);
  const std::uint64_t n_steps = total_steps(end_time, dt, sim.dem_steps_per_gas_step());
  rec.setup_wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  rec.step = rec.step0 = sim.steps();
  {
    out.flush();  // the probe files as they stand, for the plan's estimate of their size
    const RunPlan plan = run_plan(s, sim, out, res.out_dir, dt, rec.step0, n_steps);
    for (auto& w : output_warnings(s, plan)) rec.warnings.push_back(std::move(w));
    print_run_header(std::cout, s, res.out_dir, plan, rec.warnings);
    if (ranks > 1) std::cout << "  " << sim.decomposition() << "\n" << std::flush;
  }
  if (ranks > 1) sim.release_gathered();  // the outputs at the start have read it
  const auto loop0 = Clock::now();
  Progress progress(end_time, o.quiet);
  progress.start_at(static_cast<double>(rec.step0) * dt, rec.step0);
  // Health on every progress line: energy, contacts and the largest overlap
  // of the DEM; corrections and CFL of the last gas step.
  progress.set_health([&sim] {
    char b[160];
    std::string h;
    if (sim.has_particles()) {
      std::snprintf(b, sizeof b, "KE %.3g J  contacts %zu  overlap %.3g", sim.kinetic_energy(), sim.active_contacts(),
                    sim.max_overlap_ratio());
      h += b;
    }
    if (const GasSolver<D>* gas = sim.gas()) {
      std::snprintf(b, sizeof b, "%sSIMPLE %d  CFL %.2g", h.empty() ? "" : "  ", gas->last().iterations,
                    gas->last().max_cfl);
      h += b;
    }
    return h;
  });
  rec.status = "completed";
  bool estimated = false;  // the estimate of the wall time, once after a short timed start
  std::uint64_t looked = rec.step0;
  // On more than one rank the others wait at the top of each step for
  // rank 0's word (run_ranks.hpp), unless the loop ended by telling them
  // to stop or by a failure they shared (a DEM step fails on every rank).
  bool others_waiting = ranks > 1;
  try {
    while (rec.step < n_steps) {
      const bool stop = g_interrupted.load(std::memory_order_relaxed);
      if (ranks > 1) {
        broadcast(stop ? kRanksStop : kRanksStep);
        others_waiting = stop ? false : true;
      }
      if (stop) {
        rec.status = "interrupted";
        break;
      }
      try {
        rec.step += static_cast<std::uint64_t>(sim.advance());  // the paper's procedure, steps 1-9
      } catch (const RunError&) {
        others_waiting = false;
        throw;
      }
      const double t = static_cast<double>(rec.step) * dt;
      if (ranks > 1) {
        const int due = out.due(t, rec.step < n_steps);
        const int next = due == 2   ? kRanksCheckpoint
                         : due == 1 ? kRanksGather
                         : progress.looks(rec.step) ? kRanksHealth
                                                    : kRanksNothing;
        broadcast(next);
        if (next == kRanksGather || next == kRanksCheckpoint) sim.gather(next == kRanksCheckpoint);
        else if (next == kRanksHealth) sim.gather_health();
      }
      out.after_step(t, rec.step < n_steps);
      if (ranks > 1) sim.release_gathered();
      progress.update(t, rec.step, sim.particle_count());
      if (!estimated && rec.step - looked >= 256) {
        looked = rec.step;
        const double w = std::chrono::duration<double>(Clock::now() - loop0).count();
        if (w >= 2.0) {
          estimated = true;
          if (rec.step < n_steps) print_estimate(std::cout, w, rec.step - rec.step0, n_steps - rec.step);
        }
      }
    }
  } catch (const RunError& e) {
    rec.status = "failed";
    rec.message = "the run failed at t = " + Json::number(static_cast<double>(rec.step) * dt) + " s: " + e.what();
  }
  if (ranks > 1) sim.close_checkpoint();  // a checkpoint that failed: the others stop serving its pieces
  if (others_waiting) broadcast(kRanksStop);
  if (ranks > 1) sim.gather(true);  // the state at the stop, for its checkpoint, finish() and the report
  const double sim_time = static_cast<double>(rec.step) * dt;
  rec.loop_wall = std::chrono::duration<double>(Clock::now() - loop0).count();
  progress.done(sim_time, rec.step, sim.particle_count());
  // The state at the stop, before finish() (a histogram's file is written
  // from its sums and stays continuable); a failed run keeps its last good one.
  if (rec.status != "failed") {
    try {
      out.checkpoint(sim_time);
    } catch (const RunError& e) {
      rec.status = "failed";
      rec.message = e.what();
    }
  }
  if (ranks > 1) sim.close_checkpoint();
  // A write that fails from here on fails the run too, without hiding the
  // failure that came first.
  auto failed_write = [&](const RunError& e) {
    rec.message = rec.status == "failed" ? rec.message + "; then " + e.what() : std::string(e.what());
    rec.status = "failed";
  };
  try {
    out.finish(sim_time);
  } catch (const RunError& e) {
    failed_write(e);
  }
  if (rec.status == "interrupted")
    rec.warnings.push_back("interrupted at t = " + std::to_string(sim_time) + " s; checkpoint written: `ibdem run " +
                           s.file + " --out " + res.out_dir + " --resume` continues");
  if (rec.status == "failed")
    rec.warnings.push_back(out.checkpoint_time() >= 0
                               ? "the last good checkpoint (t = " + std::to_string(out.checkpoint_time()) +
                                     " s) is kept in " + out.checkpoint_path()
                               : std::string("no checkpoint was written before the failure"));
  rec.wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  try {
    write_report(res.out_dir, s, sim, out, rec);
  } catch (const RunError& e) {
    failed_write(e);
  }

  res.status = rec.status;
  res.exit_code = rec.status == "failed" ? kExitRunFailed : rec.status == "interrupted" ? kExitInterrupted : 0;
  broadcast(res.exit_code);  // the other ranks end with it
  res.message = rec.message;
  res.sim_time = sim_time;
  res.wall_seconds = rec.wall;
  res.dem_steps = rec.step;
  res.gas_steps = sim.gas_stats().steps;
  for (const auto& p : out.probes()) res.probes.emplace_back(p->spec().name, p->summary());
  return res;
}

template <int D>
void check_dim(const Scene& s, std::ostream& out, int ranks) {
  refuse_memory(s);  // first: a scene too large for the machine is refused before anything is built
  const double dt = resolve_time_step(s);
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
  if (s.species.empty()) out << "particles  none (the gas alone: no DEM)\n";
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    const auto& sp = s.species[k];
    out << "species " << k + 1 << "  " << s.materials[sp.material].name << ": ";
    if (sp.file.empty()) {
      out << sp.count << " inserted, d = " << sp.diameter_mean << " +- " << sp.diameter_std << " m"
          << (sp.settle ? ", settled" : "");
      if (sp.settle && s.dem.settle_damping >= 0) out << " (damping " << s.dem.settle_damping << " while settling)";
      out << "\n";
    } else
      out << "from " << sp.file << "\n";
  }
  if (!s.species.empty())
    for (int f = 0; f < 2 * D; ++f) {
      const Scene::WallFace& w = s.walls[f];
      if (w.material < 0) continue;
      out << "wall       " << kFaceNames[f] << ": " << s.materials[w.material].name;
      const double u = std::hypot(w.velocity[0], w.velocity[1], w.velocity[2]);
      if (u > 0) {
        out << ", moving at [";
        for (int k = 0; k < D; ++k) out << (k ? ", " : "") << w.velocity[k];
        out << "] m/s";
      } else {
        out << ", at rest";
      }
      out << "\n";
    }
  if (s.gas) {
    const auto& gs = *s.gas;
    out << "gas        " << gs.cells[0];
    for (int k = 1; k < D; ++k) out << " x " << gs.cells[k];
    out << " cells of";
    for (int k = 0; k < D; ++k) out << (k ? " x " : " ") << (s.upper[k] - s.lower[k]) / gs.cells[k];
    const int sub = gas_substeps(s, dt);
    out << " m; time step " << sub * dt << " s";
    if (!s.species.empty()) out << " (" << sub << " DEM steps)";
    out << "; pressure solver " << (gs.solver.linear_solver == LinearSolverKind::Multigrid ? "multigrid" : "bicgstab")
        << "\n";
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
  {  // the output schedule, as run would see it from t = 0
    double n = 0, cells = s.gas ? 1 : 0;
    for (const auto& sp : s.species) n += sp.count;
    for (int k = 0; k < D && s.gas; ++k) cells *= s.gas->cells[k];
    const std::uint64_t sub = s.gas ? static_cast<std::uint64_t>(gas_substeps(s, dt)) : 1;
    const RunPlan p = plan_steps(s, dt, sub, 0, total_steps(s.end_time, dt, sub), n, cells);
    for (auto& w : output_warnings(s, p)) warnings.push_back(std::move(w));
  }
  for (const auto& w : warnings) out << "warning: " << w << "\n";
  enforce_hard_limits(s, limits);
  // What run refuses before settling: the insertion tried for real, probe
  // ids, the memory estimate, a body filling the domain.
  std::mt19937_64 rng(s.seed);
  const auto frame = scene_frame<D>(s);
  const auto bodies = scene_bodies<D>(s);
  const auto p = scene_particles<D>(s, rng, bodies, frame);
  out << "set-up     " << p.size() << " particles placed (the run's own insertion); memory about "
      << format_bytes(memory_estimate(s, p.size())) << " of " << format_bytes(machine_memory()) << "\n";
  if (ranks > 1) {
    const RankPlan plan = plan_rank_slabs<D>(s, p, ranks);
    out << "ranks      " << plan.said << "\n";
  }
}

}  // namespace

RunResult run_scene(const Scene& s, const RunOptions& o) {
  if (mpi_rank() != 0) {  // mpirun -np N: the other ranks (run_ranks.cpp)
    RunResult r;
    r.exit_code = run_worker(s, o);
    return r;
  }
  return s.dimensions == 2 ? run_dim<2>(s, o) : run_dim<3>(s, o);
}

void check_scene(const Scene& s, std::ostream& out, int ranks) {
  if (s.dimensions == 2) check_dim<2>(s, out, ranks); else check_dim<3>(s, out, ranks);
}

}  // namespace ibdem
