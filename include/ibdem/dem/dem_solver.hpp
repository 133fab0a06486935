#pragma once
// The DEM engine (Eqs. 1-2, 34-36): contact forces, velocity-Verlet
// integration, neighbor list, contact history, domain walls.
#include <cstdint>
#include <vector>

#include "ibdem/dem/contact/mindlin.hpp"
#include "ibdem/dem/material_table.hpp"
#include "ibdem/dem/neighbor_list.hpp"
#include "ibdem/dem/particles.hpp"
#include "ibdem/dem/walls.hpp"
#include "ibdem/ibm/periodic_images.hpp"
#include "ibdem/ibm/rigid_body.hpp"
#include "ibdem/util/state_archive.hpp"

namespace ibdem {

// The particles of a checkpoint (dem_state.cpp), in their stored order.
template <int D>
void load_particles(const StateReader& r, Particles<D>& p);

struct DemSettings {
  double dt = 0;
  double skin = 0;             // absolute, m
  int sort_interval = 1;       // cell-sort every N rebuilds (0: never)
  double max_overlap = 0.1;    // fraction of the smaller radius
  int threads = 1;
};

struct DemTimings {
  double contacts = 0, integration = 0, neighbor = 0;
};

template <int D>
class DemSolver {
 public:
  DemSolver(Particles<D> particles, MaterialTable materials, Box box, std::vector<FlatWall> walls,
            int wall_material, Vec<D> gravity, DemSettings settings);

  // One velocity-Verlet step of dt.
  void step();
  // Forces for the current state (also called by step()).
  void compute_forces();

  Particles<D>& particles() { return p_; }
  const Particles<D>& particles() const { return p_; }
  // Large solid objects the particles touch (Hertz-Mindlin with the body's
  // material and surface velocity, from the body's signed distance). The
  // bodies' contact_force and contact_torque are set by every force
  // evaluation. The vector must outlive the solver.
  void attach_bodies(std::vector<RigidBody<D>>* bodies, const PeriodicFrame<D>& frame);

  // Extra force per particle (drag, later), by index; cleared by nobody.
  std::vector<Vec<D>>& external_force() { return f_ext_; }

  double time_step() const { return s_.dt; }
  // The overlap (fraction of the smaller radius) that stops a step.
  void set_max_overlap(double f) { s_.max_overlap = f; }
  double max_overlap() const { return s_.max_overlap; }
  void set_gravity(const Vec<D>& g) { g_ = g; }
  const DemTimings& timings() const { return tm_; }
  void reset_timings() { tm_ = {}; }
  std::uint64_t steps() const { return steps_; }
  int neighbor_builds() const { return nl_.builds(); }
  std::size_t listed_pairs() const { return nl_.pair_count(); }
  std::size_t active_contacts() const;  // particle-particle, -wall and -body
  // Per particle, from the last force evaluation: the sum of its contact
  // forces (particles, walls, bodies; N) and its number of contacts.
  std::vector<Vec<D>> contact_force_sum() const;
  std::vector<int> coordination_numbers() const;
  double kinetic_energy() const;   // translational + rotational
  double elastic_energy() const;   // stored in Hertz normal springs (2/5 F d) and tangential springs
  // Largest overlap / smaller radius seen in the last force evaluation.
  double max_overlap_ratio() const { return max_overlap_; }

  // The whole state a restart needs to continue bit for bit: particles in
  // their current order with forces, the neighbor list and its build
  // positions, every contact history, body candidates, drag (dem_state.cpp).
  void save_state(StateWriter& w) const;
  void load_state(const StateReader& r);

  // Index of each particle id (ids are 0..N-1).
  std::uint32_t index_of(std::int64_t id) const { return index_of_id_[id]; }

 private:
  void rebuild();
  // The force loop over particles [lo, hi) owned by thread tid: writes
  // directly into the owned range, defers contributions to other ranges.
  void forces_range(std::uint32_t lo, std::uint32_t hi, int tid);
  // Adds the deferred contributions of every thread that land in [lo, hi).
  void apply_deferred(std::uint32_t lo, std::uint32_t hi, int nthreads);
  void finish_overlap(int nthreads);
  void transfer_history(const std::vector<std::uint32_t>& old_offset, const std::vector<std::uint32_t>& old_partner,
                        const std::vector<contact::TangentialHistory<D>>& old_hist,
                        const std::vector<std::int64_t>& old_id);
  void check_state() const;
  // Particles within the skin of each body; refreshed at every rebuild and
  // whenever a body's surface has travelled half the skin since.
  void find_body_candidates();
  bool bodies_moved_far() const;
  void body_contacts(std::uint32_t lo, std::uint32_t hi, int tid, double& worst, std::int64_t& wi, std::int64_t& wj);
  void sum_body_forces(int nthreads);

  Particles<D> p_;
  MaterialTable mat_;
  Box box_;
  std::vector<FlatWall> walls_;
  int wall_material_;
  Vec<D> g_;
  DemSettings s_;
  NeighborList<D> nl_;
  std::vector<contact::TangentialHistory<D>> hist_;                 // per listed pair
  std::vector<std::vector<contact::TangentialHistory<D>>> wall_hist_;  // per wall, per particle
  std::vector<Vec<D>> f_ext_;
  std::vector<RigidBody<D>>* bodies_ = nullptr;
  PeriodicFrame<D> frame_;
  std::vector<std::vector<contact::TangentialHistory<D>>> body_hist_;  // per body, per particle
  std::vector<std::vector<std::uint32_t>> body_cand_;                 // per body, sorted particle indices
  std::vector<Vec<D>> body_cand_pos_;                                  // body centre at the last search
  std::vector<double> body_cand_angle_;                                // and its rotation (angle or trace)
  std::vector<std::uint32_t> index_of_id_;
  struct Deferred {
    std::uint32_t j;
    Vec<D> f;
    Spin<D> t;
  };
  struct alignas(64) ThreadScratch {
    std::vector<Deferred> deferred;
    double worst = 0, max_disp2 = 0, check = 0;
    std::int64_t worst_i = -1, worst_j = -1;
    std::vector<Vec<D>> body_f;
    std::vector<Spin<D>> body_t;
  };
  std::vector<ThreadScratch> scratch_;
  DemTimings tm_;
  std::uint64_t steps_ = 0;
  double max_overlap_ = 0;
  std::int64_t worst_pair_[2] = {-1, -1};
};

}  // namespace ibdem
