#include "ibdem/app/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "ibdem/app/insertion.hpp"
#include "ibdem/app/body_shape.hpp"
#include "ibdem/app/rank_plan.hpp"
#include "ibdem/app/static_checks.hpp"
#include "ibdem/parallel/particle_scatter.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/mpi_env.hpp"

namespace ibdem {

std::vector<FlatWall> domain_walls(const Scene& s) {
  std::vector<FlatWall> w;
  for (int k = 0; k < s.dimensions; ++k)
    if (!s.periodic[k]) {
      const auto& lo = s.walls[2 * k];
      const auto& hi = s.walls[2 * k + 1];
      w.push_back({k, -1, s.lower[k], lo.material, lo.velocity});
      w.push_back({k, +1, s.upper[k], hi.material, hi.velocity});
    }
  return w;
}

MaterialTable material_table(const Scene& s) {
  const int n = static_cast<int>(s.materials.size());
  std::vector<PairProps> props(static_cast<std::size_t>(n) * n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      if (const ContactSpec* c = s.contact(a, b)) props[a * n + b] = pair_props(s.materials[a], s.materials[b], c->params);
  return MaterialTable(n, std::move(props));
}

template <int D>
Simulation<D>::Simulation(const Scene& s, int threads, const StateReader* resume, SettleReport settle_report,
                          const std::atomic<bool>* interrupt)
    : s_(s), rng_(s.seed), threads_(threads), interrupt_(interrupt) {
  frame_ = scene_frame<D>(s);
  bodies_ = scene_bodies<D>(s);
  Particles<D> p;
  std::optional<SlabSplit> split;  // under mpirun: the ranks' slabs
  double rmin = 1e300, mean_d = 1e-3;
  // Under mpirun with particles rank 0 alone makes (or reads) the whole set,
  // plans the slabs and hands every rank its slab's part.
  const bool hand_out = mpi_ranks() > 1 && !s.species.empty();
  enum : int { kMade = 1, kRefused = 2, kFailed = 3 };
  if (!hand_out || mpi_rank() == 0) {
    try {
      if (resume) {
        if (!s.species.empty()) load_particles(*resume, p);  // the gas alone has none
      } else {
        p = scene_particles<D>(s, rng_, bodies_, frame_);  // with the static refusals, before any settling
      }
      split = plan_ranks(p, resume);
    } catch (const InputError&) {
      if (hand_out) broadcast(kRefused);  // the others end too, quietly (exit 2)
      throw;
    } catch (...) {
      if (hand_out) broadcast(kFailed);
      throw;
    }
    if (hand_out) broadcast(kMade);
    double dsum = 0;
    for (double r : p.radius) rmin = std::min(rmin, r), dsum += 2 * r;
    if (p.size()) mean_d = dsum / p.size();
  } else {
    const int made = broadcast(0);
    if (made == kRefused) throw InputError("rank 0 refused the scene (its message says why)");
    if (made != kMade) throw RunError("rank 0 could not set up the particles (its message says why)");
  }
  if (hand_out) {
    if (!split) split.emplace();
    broadcast_split(MPI_COMM_WORLD, *split);
    ranks_ = split->ranks;
    double v[2] = {rmin, mean_d};
    MPI_Bcast(v, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    rmin = v[0];
    mean_d = v[1];
    if (!resume) {  // insertion drew from the random engine on rank 0: its state to all
      std::ostringstream os;
      os << rng_;
      std::string st = os.str();
      int len = static_cast<int>(st.size());
      MPI_Bcast(&len, 1, MPI_INT, 0, MPI_COMM_WORLD);
      st.resize(len);
      MPI_Bcast(st.data(), len, MPI_CHAR, 0, MPI_COMM_WORLD);
      std::istringstream is(st);
      is >> rng_;
    }
    scatter_particles(MPI_COMM_WORLD, *split, p);
  }
  if (split) split_ = *split;
  dt_ = resolve_time_step(s);
  if (s.species.empty()) {  // the gas alone: no particles, no DEM; a step is a gas step
    depth_ = D == 2 ? s.depth.value_or(1.0) : 1.0;
    for (auto& b : bodies_) b.set_slab_depth(depth_);
    if (resume) {
      for (std::size_t b = 0; b < bodies_.size(); ++b) bodies_[b].load_state(*resume, "bodies/" + bodies_[b].name() + "/");
      steps_ = static_cast<std::uint64_t>(resume->integer("run/steps"));
    }
    if (s.gas) make_gas(resume);
    return;
  }
  const Box box = scene_box(s);
  const DemRun run{dt_, s.dem.skin * rmin, threads};
  Vec<D> g;
  for (int k = 0; k < D; ++k) g[k] = s.gravity[k];
  depth_ = D == 2 ? s.depth.value_or(mean_d) : 1.0;
  if (resume) depth_ = resume->scalar("run/slab_depth");  // as summed in the first run's particle order
  for (auto& b : bodies_) b.set_slab_depth(depth_);
  dem_ = std::make_unique<DemSolver<D>>(std::move(p), material_table(s), box, domain_walls(s), g, s.dem, run,
                                        split ? MPI_COMM_WORLD : MPI_COMM_NULL, split ? &*split : nullptr);
  if (split) {  // the decomposition as it came out: particles and ghosts per rank
    std::vector<std::uint64_t> counts(2 * ranks_);
    const std::uint64_t mine[2] = {dem_->owned(), dem_->particles().size() - dem_->owned()};
    MPI_Allgather(mine, 2, MPI_UINT64_T, counts.data(), 2, MPI_UINT64_T, MPI_COMM_WORLD);
    std::ostringstream d;
    d << " m; particles (+ ghosts)";
    for (int r = 0; r < ranks_; ++r) d << " " << counts[2 * r] << " (+" << counts[2 * r + 1] << ")";
    decomposition_ += d.str();
  }
  if (!bodies_.empty()) dem_->attach_bodies(&bodies_, frame_);
  if (resume) {
    dem_->load_state(*resume);
    for (std::size_t b = 0; b < bodies_.size(); ++b) bodies_[b].load_state(*resume, "bodies/" + bodies_[b].name() + "/");
    steps_ = static_cast<std::uint64_t>(resume->integer("run/steps"));
    std::istringstream rs(resume->read_text("run/random_state"));
    rs >> rng_;
    if (!rs) resume->fail("run/random_state is not a random-engine state");
    std::vector<double> su;
    resume->array("run/setup", su, 3);
    setup_ = {static_cast<std::uint64_t>(su[0]), su[1], resume->scalar("run/wall/settle_seconds"), su[2] != 0};
  } else {
    relax_overlaps();
    bool any_settle = std::any_of(s.species.begin(), s.species.end(), [](const SpeciesSpec& sp) { return sp.settle; });
    if (any_settle) settle(settle_report);
    assign_bands();
  }
  if (s.gas) make_gas(resume);
}

template <int D>
void Simulation<D>::save_state(StateWriter& w) const {
  w.integer("run/steps", static_cast<std::int64_t>(steps_));
  w.scalar("run/time", time());
  w.scalar("run/dem_time_step", dt_);
  w.scalar("run/slab_depth", depth_);
  std::ostringstream rs;
  rs << rng_;
  w.write_text("run/random_state", rs.str());
  w.array("run/setup", std::vector<double>{static_cast<double>(setup_.settle_steps), setup_.settle_time,
                                           setup_.settled ? 1.0 : 0.0});
  w.scalar("run/wall/settle_seconds", setup_.settle_wall);  // wall-clock entries live under run/wall/
  const GasRunStats& g = gas_stats_;
  w.array("run/gas_stats", std::vector<double>{static_cast<double>(g.steps), static_cast<double>(g.unconverged),
                                               static_cast<double>(g.simple_iterations),
                                               static_cast<double>(g.linear_iterations),
                                               static_cast<double>(g.max_simple_iterations), g.max_residual, g.max_cfl});
  w.scalar("run/gas_viscous_iterations", static_cast<double>(g.viscous_iterations));
  if (dem_ && ranks_ > 1) save_dem_gathered(w);
  else if (dem_) dem_->save_state(w);
  for (const auto& b : bodies_) b.save_state(w, "bodies/" + b.name() + "/");
  if (gas_) gas_view()->save_state(w);  // rank 0 after gather(true) when the grid is divided
}

template <int D>
GasGrid<D> gas_grid(const Scene& s, double mean_diameter) {
  std::array<int, D> n{};
  std::array<double, D> lo{}, hi{};
  std::array<bool, D> per{};
  for (int a = 0; a < D; ++a) {
    n[a] = s.gas->cells[a];
    lo[a] = s.lower[a];
    hi[a] = s.upper[a];
    per[a] = s.gas->periodic[a];  // the domain's, less an axis the gas enters and leaves by
  }
  return GasGrid<D>(n, lo, hi, per, s.depth.value_or(mean_diameter));
}

template <int D>
void Simulation<D>::make_gas(const StateReader* resume) {
  const GasSpec& gs = *s_.gas;
  GasGrid<D> grid = gas_grid<D>(s_, depth_);  // 2-D: the particles' slab depth
  GasSettings gset = gs.solver;  // the scene's, and what the run decides:
  sub_ = gas_substeps(s_, dt_);
  gset.dt = sub_ * dt_;
  for (int a = 0; a < 3; ++a) gset.gravity[a] = s_.gravity[a];
  gset.vertical_axis = s_.vertical_axis();
  gset.threads = threads_;
  const double floor = 0.05;  // the real void fraction's floor (Eq. 20), coupling and gas alike
  gset.void_floor = floor;
  gset.interstitial_at_bodies = dem_ && !bodies_.empty() && gs.coupling_at_bodies == atbodies::Model::Fluid;
  if (ranks_ > 1) {  // the linear systems shared out along the slabs
    const int a = split_.axis;
    gset.linear_ranks = {solver_comm(), a, cells_of_slabs(split_, grid.lower[a], grid.h[a], grid.n[a])};
  }
  std::array<GasBoundary, 2 * D> bc{};
  std::copy_n(gs.boundaries.begin(), 2 * D, bc.begin());
  // On several ranks the grid is divided into the same slabs as the
  // particles (or, the gas alone, slabs of equal cell counts).
  const bool divide = ranks_ > 1;
  if (divide) {
    gas_halo_ = std::make_shared<GasHalo<D>>(grid, gset.linear_ranks);
    gas_ = std::make_unique<GasSolver<D>>(gas_halo_, gset, bc, !bodies_.empty());
    if (mpi_rank() == 0)
      gas_out_ = std::make_unique<GasSolver<D>>(GasSolver<D>::output_mirror(grid, gset, bc, !bodies_.empty()));
  } else {
    gas_ = std::make_unique<GasSolver<D>>(grid, gset, bc, !bodies_.empty());
  }
  const GasGrid<D>& mine = gas_->grid();  // this rank's slab, or the whole grid
  if (dem_) {
    coupling_ = std::make_unique<GasParticleCoupling<D>>(mine, gs.drag, floor, gs.void_fraction_2d,
                                                         gs.coupling_at_bodies);
    if (gas_halo_) coupling_->set_slab(gas_halo_);  // the spread beside a cut handed to its owner
    dem_->hold_external_force();
  } else gas_only_eps_.assign(mine.total, 1.0);  // no particles: the gas fills every cell
  if (!bodies_.empty()) {
    std::array<double, D> up{};
    for (int a = 0; a < D; ++a) up[a] = s_.upper[a];
    std::array<bool, D> per{};  // the bodies repeat with the particles' domain
    for (int a = 0; a < D; ++a) per[a] = s_.periodic[a];
    ibm_ = std::make_unique<ImmersedBoundary<D>>(mine, up, threads_, &per);  // positions from domain indices
    ibm_->update(bodies_);
    if (coupling_) coupling_->set_solid_fraction(&ibm_->cell_alpha(), &ibm_->face_alpha());
  }
  if (resume) {  // the gas as it was; the particles' drag came with the DEM state
    if (divide) {  // the whole grid's state read on every rank, each keeping its slab's part
      GasSolver<D> whole = GasSolver<D>::output_mirror(grid, gset, bc, !bodies_.empty());
      whole.load_state(*resume);
      gas_->take_part(whole);
      if (gas_out_) *gas_out_ = std::move(whole);
    } else {
      gas_->load_state(*resume);
    }
    std::vector<double> g;
    resume->array("run/gas_stats", g, 7);
    gas_stats_.steps = static_cast<std::uint64_t>(g[0]);
    gas_stats_.unconverged = static_cast<std::uint64_t>(g[1]);
    gas_stats_.simple_iterations = static_cast<std::uint64_t>(g[2]);
    gas_stats_.linear_iterations = static_cast<std::uint64_t>(g[3]);
    gas_stats_.max_simple_iterations = static_cast<int>(g[4]);
    gas_stats_.max_residual = g[5];
    gas_stats_.max_cfl = g[6];
    if (resume->has("run/gas_viscous_iterations"))  // not in checkpoints of 0.5.0
      gas_stats_.viscous_iterations = static_cast<std::uint64_t>(resume->scalar("run/gas_viscous_iterations"));
    return;
  }
  if (!dem_) {
    gas_->initialize(gas_only_eps_);
    return;
  }
  // The gas at rest over the (settled) bed, and the forces it exerts.
  auto& p = dem_->particles();
  const std::size_t own = dem_->owned();
  gas_->initialize(coupling_->void_fraction(p, own));
  coupling_->deposit_drag(p, own, *gas_);
  coupling_->particle_forces(p, own, *gas_, dem_->external_force());
}

template <int D>
PeriodicFrame<D> scene_frame(const Scene& s) {
  PeriodicFrame<D> f;
  for (int a = 0; a < D; ++a) {
    f.periodic[a] = s.periodic[a];
    f.lower[a] = s.lower[a];
    f.length[a] = s.upper[a] - s.lower[a];
  }
  return f;
}

template <int D>
Particles<D> scene_particles(const Scene& s, std::mt19937_64& rng, const std::vector<RigidBody<D>>& bodies,
                             const PeriodicFrame<D>& frame) {
  refuse_memory(s);
  refuse_filling_bodies<D>(s, bodies, frame);
  Particles<D> p;
  InsideSolid<D> in_solid;
  if (!bodies.empty())
    in_solid = [&](const Vec<D>& x, double r) {
      for (const auto& b : bodies)
        if (b.distance(frame.image_of(b, x), nullptr) < r) return true;
      return false;
    };
  create_particles<D>(s, rng, p, in_solid);
  // Particles read from files must not start inside a body either.
  for (std::size_t i = 0; i < p.size() && !bodies.empty(); ++i)
    for (const auto& b : bodies) {
      const double gap = b.distance(frame.image_of(b, p.x[i]), nullptr);
      if (gap < p.radius[i] * (1 - s.dem.max_overlap))
        throw InputError(s.file + ": particle id " + std::to_string(p.id[i]) + " (from a [[particles]] file) lies " +
                         (gap < 0 ? "inside" : "too deep against") + " body \"" + b.name() +
                         "\" (centre " + std::to_string(gap) + " m from its surface, radius " +
                         std::to_string(p.radius[i]) + " m); move it out of the body");
    }
  refuse_static<D>(s, p.size());
  return p;
}

template <int D>
std::vector<RigidBody<D>> scene_bodies(const Scene& s_) {
  std::vector<RigidBody<D>> bodies_;
  if (s_.bodies.empty()) return bodies_;
  // Distance-cache spacing for STL surfaces: a tenth of the smallest
  // particle radius (interpolation error ~ spacing^2 x curvature); without
  // particles, a tenth of the smallest gas cell.
  double rmin = 1e300;
  for (double r : species_min_radius(s_))  // inserted: mean - 3 std; files: their smallest
    if (r > 0) rmin = std::min(rmin, r);
  if (s_.species.empty() && s_.gas)
    for (int a = 0; a < D; ++a) rmin = std::min(rmin, (s_.upper[a] - s_.lower[a]) / s_.gas->cells[a]);
  if (!(rmin < 1e299)) rmin = 1e-4;
  bodies_.reserve(s_.bodies.size());
  for (const auto& b : s_.bodies) {
    Vec<D> pos;
    for (int a = 0; a < D; ++a) pos[a] = b.position[a];
    try {
      bodies_.emplace_back(b.name, make_body_shape(s_, b, 0.1 * rmin), b.motion, b.material, pos, 1.0);
    } catch (const InputError& e) {
      const std::string what = e.what();
      if (what.rfind(s_.file, 0) == 0) throw;
      throw InputError(s_.file + ": [[bodies]] \"" + b.name + "\": " + what);
    }
  }
  return bodies_;
}

template <int D>
void Simulation<D>::move_bodies() {
  if (bodies_.empty()) return;
  const auto t0 = std::chrono::steady_clock::now();
  const double t = static_cast<double>(steps_ + 1) * dt_;
  for (auto& b : bodies_) {
    if (b.is_free()) {
      Vec<D> F = b.gas_force + b.contact_force;
      for (int a = 0; a < D; ++a) F[a] += b.mass() * s_.gravity[a];  // Eq. 28's m g
      b.integrate(dt_, F, b.gas_torque + b.contact_torque);
    } else {
      b.set_time(t);
    }
  }
  body_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <int D>
void Simulation<D>::dem_step() {
  move_bodies();           // 2. the bodies
  if (dem_) dem_->step();  // 1. the particles (Eqs. 1-2)
  ++steps_;
}

template <int D>
int Simulation<D>::advance() {
  if (!gas_) {
    dem_step();
    return 1;
  }
  using Clock = std::chrono::steady_clock;
  for (int k = 0; k < sub_; ++k) dem_step();  // 1-2. particles and bodies, the gas's force held
  if (ibm_) ibm_->update(bodies_);                 // alpha, U_obj at t^{n+1} (Eqs. 15, 17, 25-27), timed by the IBM
  auto t0 = Clock::now();
  GasStepInput<D> in{&gas_only_eps_};
  if (dem_) {
    auto& p = dem_->particles();
    in.void_fraction = &coupling_->void_fraction(p, dem_->owned());  // 3. void fractions (Eqs. 14, 20)
    coupling_->deposit_drag(p, dem_->owned(), *gas_);               //    drag coefficients (Eqs. 5, 11)
    in.drag_coefficient = &coupling_->drag_coefficient();
    in.drag_source = &coupling_->drag_source();
  }
  auto t1 = Clock::now();
  if (ibm_) {
    in.solid_fraction = &ibm_->face_alpha();
    in.object_velocity = &ibm_->face_object_velocity();
  }
  const GasStepStats& st = gas_->step(in);         // 4-9. the gas (Eqs. 18-24, A1-A20)
  auto t2 = Clock::now();
  if (dem_) coupling_->particle_forces(dem_->particles(), dem_->owned(), *gas_, dem_->external_force());  // Eq. 3, held
  if (ibm_) ibm_->collect_forces(bodies_, *gas_);                                         // Eqs. 28-29: - int f' dV
  if (ibm_ && gas_halo_) sum_body_gas_forces();
  auto t3 = Clock::now();
  auto& g = gas_stats_;
  ++g.steps;
  g.simple_iterations += static_cast<std::uint64_t>(st.iterations);
  g.linear_iterations += static_cast<std::uint64_t>(st.linear_iterations);
  g.viscous_iterations += static_cast<std::uint64_t>(st.viscous_iterations);
  g.max_simple_iterations = std::max(g.max_simple_iterations, st.iterations);
  g.max_residual = std::max(g.max_residual, st.residual);
  g.max_cfl = std::max(g.max_cfl, st.max_cfl);
  if (st.residual > gas_->settings().tolerance) ++g.unconverged;
  g.coupling_seconds += std::chrono::duration<double>((t1 - t0) + (t3 - t2)).count();
  g.gas_seconds += std::chrono::duration<double>(t2 - t1).count();
  return sub_;
}

template <int D>
void Simulation<D>::sum_body_gas_forces() {
  constexpr int kSpin = static_cast<int>(sizeof(Spin<D>) / sizeof(double));
  std::vector<double> v;
  for (const auto& b : bodies_) {
    for (int a = 0; a < D; ++a) v.push_back(b.gas_force[a]);
    const double* w = reinterpret_cast<const double*>(&b.gas_torque);
    v.insert(v.end(), w, w + kSpin);
  }
  sum_everywhere(solver_comm(), v);  // rank 0 sums, then broadcasts
  std::size_t k = 0;
  for (auto& b : bodies_) {
    for (int a = 0; a < D; ++a) b.gas_force[a] = v[k++];
    double* w = reinterpret_cast<double*>(&b.gas_torque);
    for (int c = 0; c < kSpin; ++c) w[c] = v[k++];
  }
}

template <int D>
void Simulation<D>::check_interrupt(const char* phase, std::uint64_t steps) const {
  const bool mine = interrupt_ && interrupt_->load(std::memory_order_relaxed);
  if (ranks_ > 1 ? all_max(mine ? 1.0 : 0.0) == 0.0 : !mine) return;  // on several ranks all stop at one step
  std::ostringstream m;
  m << "interrupted while " << phase << " (" << steps * dt_ << " s of it simulated, before t = 0): nothing of the "
    << "set-up is kept; run again to start it anew (once done, it is kept as the t = 0 checkpoint)";
  throw Interrupted(m.str());
}

template <int D>
void Simulation<D>::settle(const SettleReport& report) {
  const auto t0 = std::chrono::steady_clock::now();
  const int vert = s_.vertical_axis();
  const double g = std::abs(s_.gravity[vert]);
  if (g <= 0) {
    setup_.settled = false;
    return;
  }
  // Not before the free-fall time over the insertion height has passed.
  double h = 0;
  for (const auto& sp : s_.species)
    if (sp.has_insert) h = std::max(h, sp.insert_upper[vert] - sp.insert_lower[vert]);
  const double t_min = std::sqrt(2 * h / g);
  const std::uint64_t check_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(1e-4 / dt_));
  const std::uint64_t max_steps = static_cast<std::uint64_t>(s_.dem.settle_max_time / dt_);
  auto& p = dem_->particles();
  std::uint64_t n = 0;
  setup_.settled = false;
  for (auto& b : bodies_) b.stop();  // bodies at rest in their t = 0 pose
  // [dem] settle_damping: settle under that beta, run under [[contacts]]'.
  const bool swap = s_.dem.settle_damping >= 0;
  const MaterialTable run_materials = swap ? dem_->materials() : MaterialTable{};
  if (swap) dem_->set_materials(run_materials.with_damping(s_.dem.settle_damping));
  while (n < max_steps) {
    check_interrupt("settling", n);
    dem_->step();
    ++n;
    if (n % check_every == 0) {
      double v2 = 0;
      for (std::size_t i = 0; i < dem_->owned(); ++i) v2 += dot(p.v[i], p.v[i]);
      const double rms = std::sqrt(all_sum(v2) / all_sum(static_cast<double>(dem_->owned())));
      if (report) report(n * dt_, rms);
      if (n * dt_ >= t_min && rms < s_.dem.settle_speed) {
        setup_.settled = true;
        break;
      }
    }
  }
  if (swap) dem_->set_materials(run_materials);
  for (auto& v : p.v) v = Vec<D>::zero();
  for (auto& w : p.w) w = spin_zero<D>();
  for (auto& b : bodies_) b.set_time(0);
  dem_->compute_forces();
  dem_->reset_timings();  // the run's timings start at t = 0; settling is "setup"
  setup_.settle_steps = n;
  setup_.settle_time = n * dt_;
  setup_.settle_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <int D>
void Simulation<D>::relax_overlaps() {
  constexpr double kDone = 1e-3;  // overlap / smaller radius: stores ~1e-5 of the energy at 1e-2
  setup_.overlap_initial = setup_.overlap_relaxed = all_max(dem_->max_overlap_ratio());
  if (setup_.overlap_initial <= kDone) return;
  auto& p = dem_->particles();
  // The velocities to restore, by id (on several ranks every rank keeps
  // them all: its particles change while they are pushed apart).
  const std::size_t n_all = static_cast<std::size_t>(all_sum(static_cast<double>(dem_->owned())));
  std::vector<Vec<D>> v0(n_all);
  std::vector<Spin<D>> w0(n_all);
  for (std::size_t i = 0; i < dem_->owned(); ++i) {
    v0[p.id[i]] = p.v[i];
    w0[p.id[i]] = p.w[i];
  }
  if (ranks_ > 1) {
    MPI_Allreduce(MPI_IN_PLACE, v0.data(), static_cast<int>(v0.size() * D), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, w0.data(), static_cast<int>(w0.size() * sizeof(Spin<D>) / sizeof(double)), MPI_DOUBLE,
                  MPI_SUM, MPI_COMM_WORLD);
  }
  double rmin = 1e300;
  for (double r : p.radius) rmin = std::min(rmin, r);
  rmin = -all_max(-rmin);
  const double vcap = 1e-3 * rmin / dt_;
  const double limit = dem_->max_overlap();
  dem_->set_max_overlap(1e300);  // the start is known to overlap
  for (auto& b : bodies_) b.stop();
  for (auto& v : p.v) v = Vec<D>::zero();
  for (auto& w : p.w) w = spin_zero<D>();
  const std::uint64_t max_steps = static_cast<std::uint64_t>(s_.dem.settle_max_time / dt_);
  std::uint64_t n = 0;
  while (n < max_steps && all_max(dem_->max_overlap_ratio()) > kDone) {
    check_interrupt("pushing overlapping particles apart", n);
    dem_->step();
    ++n;
    for (std::size_t i = 0; i < dem_->owned(); ++i) {
      const double s = norm(p.v[i]);
      if (s > vcap) p.v[i] *= vcap / s;
      if constexpr (D == 2) {
        p.w[i] = std::clamp(p.w[i], -vcap / p.radius[i], vcap / p.radius[i]);
      } else {
        const double ws = norm(p.w[i]) * p.radius[i];
        if (ws > vcap) p.w[i] *= vcap / ws;
      }
    }
  }
  setup_.relax_steps = n;
  setup_.overlap_relaxed = all_max(dem_->max_overlap_ratio());
  dem_->set_max_overlap(limit);
  if (setup_.overlap_relaxed > limit)
    throw InputError(s_.file + ": particles start overlapping by up to " + std::to_string(setup_.overlap_initial) +
                     " of the smaller radius, and " + std::to_string(n) + " relaxation steps ([dem] settle_max_time) left " +
                     std::to_string(setup_.overlap_relaxed) + ", above [dem] max_overlap = " + std::to_string(limit) +
                     "; spread the particles of the [[particles]] file apart");
  for (std::size_t i = 0; i < dem_->owned(); ++i) {
    p.v[i] = v0[p.id[i]];
    p.w[i] = w0[p.id[i]];
  }
  for (auto& b : bodies_) b.set_time(0);
  dem_->compute_forces();
  dem_->reset_timings();
}

template <int D>
void Simulation<D>::assign_bands() {
  auto& p = dem_->particles();
  const int vert = s_.vertical_axis();
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < dem_->owned(); ++i) {
    lo = std::min(lo, p.x[i][vert]);
    hi = std::max(hi, p.x[i][vert]);
  }
  lo = -all_max(-lo);
  hi = all_max(hi);
  const int nb = s_.render.bands;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double f = hi > lo ? (p.x[i][vert] - lo) / (hi - lo) : 0.0;
    p.band[i] = std::min(nb - 1, static_cast<int>(f * nb));
  }
}

template GasGrid<2> gas_grid<2>(const Scene&, double);
template GasGrid<3> gas_grid<3>(const Scene&, double);
template PeriodicFrame<2> scene_frame<2>(const Scene&);
template PeriodicFrame<3> scene_frame<3>(const Scene&);
template std::vector<RigidBody<2>> scene_bodies<2>(const Scene&);
template std::vector<RigidBody<3>> scene_bodies<3>(const Scene&);
template Particles<2> scene_particles<2>(const Scene&, std::mt19937_64&, const std::vector<RigidBody<2>>&,
                                         const PeriodicFrame<2>&);
template Particles<3> scene_particles<3>(const Scene&, std::mt19937_64&, const std::vector<RigidBody<3>>&,
                                         const PeriodicFrame<3>&);
template class Simulation<2>;
template class Simulation<3>;

}  // namespace ibdem
