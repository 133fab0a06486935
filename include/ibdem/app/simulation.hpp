#pragma once
// A simulation owns small components and runs the paper's procedure step
// by step: particles (step 1, Eqs. 1-2), void fractions (step 3), the gas
// (steps 4-9) with its drag on the particles; the bodies (step 2) plug in
// beside them.
#include <mpi.h>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "ibdem/app/stability.hpp"
#include "ibdem/coupling/gas_particle_coupling.hpp"
#include "ibdem/dem/checkpoint_pieces.hpp"
#include "ibdem/dem/dem_solver.hpp"
#include "ibdem/gas/gas_solver.hpp"
#include "ibdem/parallel/gas_halo.hpp"
#include "ibdem/ibm/immersed_boundary.hpp"
#include "ibdem/ibm/rigid_body.hpp"
#include "ibdem/parallel/slab_split.hpp"
#include "ibdem/probes/probe.hpp"
#include "ibdem/scene/scene.hpp"
#include "ibdem/util/state_archive.hpp"

namespace ibdem {

// What the gas steps did, summed over the run.
struct GasRunStats {
  std::uint64_t steps = 0, unconverged = 0;
  std::uint64_t simple_iterations = 0, linear_iterations = 0, viscous_iterations = 0;
  int max_simple_iterations = 0;
  double max_residual = 0, max_cfl = 0;
  double coupling_seconds = 0, gas_seconds = 0;
};

struct SetupReport {
  std::uint64_t settle_steps = 0;
  double settle_time = 0, settle_wall = 0;
  bool settled = true;
  // Particles created overlapping (from files): pushed apart before t = 0.
  std::uint64_t relax_steps = 0;
  double overlap_initial = 0, overlap_relaxed = 0;  // largest overlap / smaller radius
};

template <int D>
class Simulation {
 public:
  // With `resume`, the state comes from a checkpoint instead of insertion
  // and settling (its scene must be this scene: run.cpp checks).
  // `settle_report` (if set) is told the settling's simulated time and rms
  // particle speed every 1e-4 s of it (run.cpp prints a line now and then).
  using SettleReport = std::function<void(double t, double rms_speed)>;
  // `interrupt` (if set) is polled every DEM step of settling and
  // relaxing: once true they stop by throwing Interrupted.
  Simulation(const Scene& s, int threads, const StateReader* resume = nullptr, SettleReport settle_report = {},
             const std::atomic<bool>* interrupt = nullptr);

  // The whole state (checkpoint.h5): clock, random state, particles and
  // contacts, bodies, gas; continuing from it is bit-identical.
  void save_state(StateWriter& w) const;

  // Pluviates the particles under gravity, gas off, until at rest.
  void settle(const SettleReport& report = {});
  // Pushes apart particles created overlapping by more than 0.1 % of the
  // smaller radius: DEM steps with every speed capped so that no particle
  // moves more than 1e-3 of the smallest radius per step (no explosion of the
  // stored elastic energy), until the largest overlap is below 0.1 %; then
  // the initial velocities are restored.
  void relax_overlaps();
  // Assigns initial height bands (render.bands) from the current positions.
  void assign_bands();

  // One gas step (its whole number of DEM steps, then steps 3-9) or, in
  // vacuum, one DEM step. Returns the DEM steps taken.
  int advance();

  // The particles (the DEM's, or none in a scene of the gas alone). On
  // more than one rank: all of them as of the last gather(), in id order, on
  // rank 0 (empty elsewhere), with only the fields the outputs read
  // (ParticleField::output: no forces or masses); the DEM's own are
  // dem().particles().
  bool has_particles() const { return dem_ != nullptr; }
  const Particles<D>& particles() const {
    return ranks_ > 1 ? gathered_ : dem_ ? dem_->particles() : no_particles_;
  }
  // How many particles the run has (on more than one rank: as of the last
  // gather, on rank 0; it stays after release_gathered()).
  std::size_t particle_count() const { return ranks_ > 1 ? gathered_count_ : particles().size(); }
  // On more than one rank, once the outputs have read them: the gathered
  // particles handed back to the system (rank 0 held all particles between
  // outputs; the next gather brings them), and on every rank the buffers
  // the gather packed; a checkpoint's session closed (close_checkpoint).
  void release_gathered();
  // Rank 0, after gather(true) and its checkpoint (or none): the other
  // ranks leave gather(true), where they served the checkpoint's pieces.
  // release_gathered() does it too; again, or on one rank: nothing.
  void close_checkpoint();

  // MPI ranks (issue 19; simulation_ranks.cpp). Under mpirun every rank
  // makes (or reads from the checkpoint) the same particles and keeps those
  // of its slab of the domain before the DEM is built; relaxing overlaps,
  // settling and the steps then run divided; rank 0 writes checkpoints from
  // a gathered state, which any rank count resumes. The gas grid is whole on
  // every rank, its linear systems shared out along the same slabs (a scene
  // of the gas alone: slabs of equal cell counts, only its solves shared).
  int ranks() const { return ranks_; }
  // Collective: the particles, the walls' loads and the DEM's health from
  // every rank onto rank 0, for the outputs (probes, frames, report); with
  // `checkpoint`, then a session in which save_state() on rank 0 fetches
  // the contact springs in pieces (dem/checkpoint_pieces.hpp): the other
  // ranks return only once rank 0 calls close_checkpoint().
  void gather(bool checkpoint = false);
  // Collective: the DEM's health only (energy, contacts, overlap), for a
  // progress line.
  void gather_health();
  // How the particles were divided: the axis, the cuts and the counts.
  const std::string& decomposition() const { return decomposition_; }
  // As of the last gather() on more than one rank (rank 0), else the DEM's.
  const std::vector<WallLoad<Vec<D>>>& wall_loads() const;
  double kinetic_energy() const;
  std::size_t active_contacts() const;
  std::size_t listed_pairs() const;
  double max_overlap_ratio() const;
  // Per particle of particles(): contact force sum (N) and coordination
  // number, for frames that ask for them ([output] fields).
  std::vector<Vec<D>> contact_force_sum() const;
  std::vector<int> coordination_numbers() const;
  DemSolver<D>& dem() { return *dem_; }  // has_particles() only
  const DemSolver<D>& dem() const { return *dem_; }
  GasSolver<D>* gas() { return gas_ ? gas_.get() : nullptr; }
  const GasSolver<D>* gas() const { return gas_ ? gas_.get() : nullptr; }
  // The gas as the outputs read it (probes, frames, checkpoints, report):
  // gas() itself, or with the grid divided between the ranks (the gas
  // alone on several ranks) the whole grid gathered on rank 0 by gather().
  const GasSolver<D>* gas_view() const { return gas_out_ ? gas_out_.get() : gas(); }
  // The bodies' solid fraction at the cell centres on gas_view()'s grid (frames).
  const std::vector<double>* cell_alpha_view() const {
    if (!ibm_) return nullptr;
    return gas_out_ ? &cell_alpha_out_ : &ibm_->cell_alpha();
  }
  GasParticleCoupling<D>* coupling() { return coupling_ ? coupling_.get() : nullptr; }
  const GasParticleCoupling<D>* coupling() const { return coupling_ ? coupling_.get() : nullptr; }
  std::vector<RigidBody<D>>& bodies() { return bodies_; }
  const std::vector<RigidBody<D>>& bodies() const { return bodies_; }
  ImmersedBoundary<D>* ibm() { return ibm_ ? ibm_.get() : nullptr; }
  const ImmersedBoundary<D>* ibm() const { return ibm_ ? ibm_.get() : nullptr; }
  const PeriodicFrame<D>& frame() const { return frame_; }
  // Simulated time since the end of set-up (s).
  double time() const { return static_cast<double>(steps_) * dt_; }
  std::uint64_t steps() const { return steps_; }  // DEM steps since the end of set-up
  double body_seconds() const { return body_seconds_; }
  // 2-D slab depth ([domain] depth or the mean particle diameter).
  double slab_depth() const { return depth_; }
  int dem_steps_per_gas_step() const { return sub_; }
  const GasRunStats& gas_stats() const { return gas_stats_; }
  const Scene& scene() const { return s_; }
  double dem_time_step() const { return dt_; }
  const SetupReport& setup() const { return setup_; }
  std::mt19937_64& rng() { return rng_; }

 private:
  const Scene& s_;
  std::mt19937_64 rng_;
  int threads_ = 1;
  const std::atomic<bool>* interrupt_ = nullptr;
  void check_interrupt(const char* phase, std::uint64_t steps) const;
  double dt_ = 0;
  void make_gas(const StateReader* resume);
  // Step 2 of the procedure, before each DEM step: prescribed bodies to
  // their pose at t + dt; free bodies by Eqs. 28-29 with the last forces.
  void move_bodies();
  void dem_step();

  std::unique_ptr<DemSolver<D>> dem_;
  std::unique_ptr<GasSolver<D>> gas_;
  // The gas alone on several ranks: each rank steps its slab of the grid
  // (gas_halo_); rank 0 holds the whole grid's fields for the outputs.
  std::shared_ptr<GasHalo<D>> gas_halo_;
  std::unique_ptr<GasSolver<D>> gas_out_;
  std::vector<double> cell_alpha_out_;
  // The bodies' gas force and torque summed over the slabs (rank 0 sums,
  // then broadcasts: every rank moves a free body alike).
  void sum_body_gas_forces();
  std::unique_ptr<GasParticleCoupling<D>> coupling_;
  std::vector<RigidBody<D>> bodies_;
  std::unique_ptr<ImmersedBoundary<D>> ibm_;
  PeriodicFrame<D> frame_;
  std::uint64_t steps_ = 0;
  double body_seconds_ = 0;
  double depth_ = 1;
  int sub_ = 1;
  GasRunStats gas_stats_;
  SetupReport setup_;
  std::vector<double> gas_only_eps_;  // eps_e = 1: the void fraction without particles
  Particles<D> no_particles_;
  // On more than one rank (simulation_ranks.cpp): the gathered view.
  int ranks_ = 1;
  Particles<D> gathered_;
  std::vector<double> gathered_extra_;  // per particle: contact force sum (D), coordination (1), as output asks
  int gathered_width_ = 0;              // columns of gathered_extra_
  bool gathered_any_ = false;           // a gather since the last release_gathered()
  // After gather(true): the session in which rank 0 fetches the checkpoint's
  // rows and pair springs (the other ranks serve inside gather(true)).
  std::unique_ptr<CheckpointPieces<D>> pieces_;
  std::vector<WallLoad<Vec<D>>> gathered_loads_;
  double gathered_ke_ = 0, gathered_overlap_ = 0;
  std::size_t gathered_contacts_ = 0, gathered_pairs_ = 0, gathered_count_ = 0;
  std::string decomposition_;
  SlabSplit split_;  // the ranks' slabs (on more than one rank)
  // The slabs of this run's ranks (none on one rank); refuses what is not divided yet.
  std::optional<SlabSplit> plan_ranks(const Particles<D>& p, const StateReader* resume);
  // The DEM's part of a checkpoint on several ranks (rank 0, after gather(true)).
  void save_dem_gathered(StateWriter& w) const;
  // This rank's value, or every rank's largest or sum (one rank: itself).
  double all_max(double x) const;
  double all_sum(double x) const;
};

// The gas grid of a scene (2-D: slab depth = [domain] depth, or the mean
// particle diameter).
template <int D>
GasGrid<D> gas_grid(const Scene& s, double mean_diameter);

// Domain walls of the non-periodic faces.
std::vector<FlatWall> domain_walls(const Scene& s);

// The set-up a run starts from, also tried by `ibdem check`: the periodic
// frame, the bodies in their t = 0 poses, and the particles (inserted with
// rng, kept out of the bodies; with the refusals of static_checks.hpp
// before and after). Throw InputError as a run would.
template <int D>
PeriodicFrame<D> scene_frame(const Scene& s);
template <int D>
std::vector<RigidBody<D>> scene_bodies(const Scene& s);
template <int D>
Particles<D> scene_particles(const Scene& s, std::mt19937_64& rng, const std::vector<RigidBody<D>>& bodies,
                             const PeriodicFrame<D>& frame);

// The effective properties of every material pair the scene's [[contacts]] name.
MaterialTable material_table(const Scene& s);

}  // namespace ibdem
