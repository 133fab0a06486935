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

namespace ibdem {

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
  // Extra force per particle (drag, later), by index; cleared by nobody.
  std::vector<Vec<D>>& external_force() { return f_ext_; }

  double time_step() const { return s_.dt; }
  void set_gravity(const Vec<D>& g) { g_ = g; }
  const DemTimings& timings() const { return tm_; }
  void reset_timings() { tm_ = {}; }
  std::uint64_t steps() const { return steps_; }
  int neighbor_builds() const { return nl_.builds(); }
  std::size_t listed_pairs() const { return nl_.pair_count(); }
  std::size_t active_contacts() const;
  double kinetic_energy() const;   // translational + rotational
  double elastic_energy() const;   // stored in Hertz normal springs (2/5 F d) and tangential springs
  // Largest overlap / smaller radius seen in the last force evaluation.
  double max_overlap_ratio() const { return max_overlap_; }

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
  };
  std::vector<ThreadScratch> scratch_;
  DemTimings tm_;
  std::uint64_t steps_ = 0;
  double max_overlap_ = 0;
  std::int64_t worst_pair_[2] = {-1, -1};
};

}  // namespace ibdem
