#pragma once
// The DEM engine (Eqs. 1-2, 34-36): contact forces, velocity-Verlet
// integration, neighbor list, contact history, domain walls, bodies.
#include <cstdint>
#include <memory>
#include <vector>

#include "ibdem/dem/contact/contact_law.hpp"
#include "ibdem/dem/contact_store.hpp"
#include "ibdem/dem/dem_settings.hpp"
#include "ibdem/dem/material_table.hpp"
#include "ibdem/dem/neighbor_list.hpp"
#include "ibdem/dem/particles.hpp"
#include "ibdem/dem/walls.hpp"
#include "ibdem/ibm/periodic_images.hpp"
#include "ibdem/ibm/rigid_body.hpp"
#include "ibdem/parallel/particle_halo.hpp"
#include "ibdem/util/state_archive.hpp"

namespace ibdem {

template <int D>
class CheckpointPieces;  // dem/checkpoint_pieces.hpp

// The particles of a checkpoint (dem_state.cpp), in their stored order.
template <int D>
void load_particles(const StateReader& r, Particles<D>& p);

struct DemTimings {
  double contacts = 0, integration = 0, neighbor = 0;
};

// Who a particle touches: another particle, a flat domain wall or a body.
enum class PartnerKind : std::uint8_t { Particle, Wall, Body };
struct Partner {
  PartnerKind kind = PartnerKind::Particle;
  std::uint32_t index = 0;  // particle index, wall or body number
};

template <int D>
class DemSolver {
 public:
  // With `split` (MPI, issue 19): every rank passes the same full set of
  // particles and keeps only those of its slab (distribute() below).
  DemSolver(Particles<D> particles, MaterialTable materials, Box box, std::vector<FlatWall> walls,
            Vec<D> gravity, const DemSettings& settings, DemRun run, MPI_Comm comm = MPI_COMM_NULL,
            const SlabSplit* split = nullptr);

  // One velocity-Verlet step of dt.
  void step();
  // Forces for the current state (also called by step()).
  void compute_forces();

  Particles<D>& particles() { return p_; }
  const Particles<D>& particles() const { return p_; }
  // The pair properties of every contact (settling may swap them, [dem] settle_damping).
  const MaterialTable& materials() const { return mat_; }
  void set_materials(MaterialTable m) { mat_ = std::move(m); }
  // Large solid objects the particles touch (the contact law with the
  // body's material and surface velocity, from the body's signed distance).
  // The bodies' contact_force and contact_torque are set by every force
  // evaluation. The vector must outlive the solver.
  void attach_bodies(std::vector<RigidBody<D>>* bodies, const PeriodicFrame<D>& frame);

  // Extra force per particle (drag), by index; cleared by nobody. Once
  // held, a row per particle of particles() that travels with its particle
  // between ranks and into checkpoints gathered from ranks.
  std::vector<Vec<D>>& external_force() { return f_ext_; }
  void hold_external_force();

  double time_step() const { return run_.dt; }
  // The overlap (fraction of the smaller radius) that stops a step.
  void set_max_overlap(double f) { max_overlap_limit_ = f; }
  double max_overlap() const { return max_overlap_limit_; }
  const DemTimings& timings() const { return tm_; }
  void reset_timings() { tm_ = {}; }
  std::uint64_t steps() const { return steps_; }
  int neighbor_builds() const { return nl_.builds(); }
  std::size_t listed_pairs() const;     // each pair once, also across ranks
  std::size_t active_contacts() const;  // particle-particle, -wall and -body; a pair across ranks on one of them
  double kinetic_energy() const;        // translational + rotational
  // Stored in every normal, tangential and rolling spring: particle pairs,
  // walls and bodies.
  double elastic_energy() const;
  // Largest overlap / smaller radius seen in the last force evaluation.
  double max_overlap_ratio() const { return max_overlap_; }
  // Per particle, from the last force evaluation: the sum of its contact
  // forces (particles, walls, bodies; N) and its number of contacts.
  std::vector<Vec<D>> contact_force_sum() const;
  // The flat walls and, per wall, the force the particles exert on it.
  const std::vector<FlatWall>& walls() const { return walls_; }
  const std::vector<WallLoad<Vec<D>>>& wall_loads() const { return wall_loads_; }
  std::vector<int> coordination_numbers() const;

  // The whole state a restart needs to continue bit for bit: particles in
  // their current order with forces, the neighbor list and its build
  // positions, every contact history, body candidates, drag (dem_state.cpp).
  // On several ranks, or from a checkpoint written on several, the list is
  // built afresh at load and the run continues to round-off.
  void save_state(StateWriter& w) const;
  void load_state(const StateReader& r);

  // Index of each particle id (ids are 0..N-1).
  std::uint32_t index_of(std::int64_t id) const { return index_of_id_[id]; }

  // MPI (issue 19): every rank built the solver with the same full set of
  // particles; from here on each keeps and steps the particles of its slab
  // of `split`, with ghost copies of its neighbours' within twice the
  // largest radius plus the skin (parallel/particle_halo.hpp). One rank in
  // `comm`: nothing changes. Not yet with bodies or drag (refused with
  // InputError).
  void distribute(MPI_Comm comm, const SlabSplit& split);
  // The particles this rank steps: the first owned() of particles(); the
  // rest are ghosts. Without distribute(): all of them.
  std::size_t owned() const { return halo_ ? n_own_ : p_.size(); }
  const ParticleHalo<D>* halo() const { return halo_.get(); }
  // Force and impulse on every wall summed over the ranks (collective).
  std::vector<WallLoad<Vec<D>>> total_wall_loads() const;

  // Checkpoints on several ranks (dem_state.cpp, checkpoint_pieces.hpp):
  // this rank's share of the contact state for rank 0 to write. The active
  // pair springs of its particles, each pair once over all ranks (where the
  // smaller id is), appended to `out` from owned particle `from` on, whole
  // particles at a time until `out` holds at least `at_least` (`from`
  // advanced past them); how many there are in all.
  void pair_records(std::size_t& from, std::size_t at_least, std::vector<PairRecord<D>>& out) const;
  std::size_t pair_record_count() const;
  // Per particle, checkpoint_row_width() doubles: its fields (an integer
  // as an int64 in a double's bits), its wall and body springs, its held
  // drag (with gas) and its position at the last neighbor-list build;
  // appended for owned particles which[0 .. n).
  int checkpoint_row_width() const;
  void append_checkpoint_rows(const std::uint32_t* which, std::size_t n, std::vector<double>& out) const;
  // The DEM's part of a checkpoint on several ranks, on rank 0: every
  // particle in id order with its row, and the pair springs (as records),
  // fetched from every rank in pieces; no neighbor list: it is built afresh
  // when the checkpoint is read, on any number of ranks (load_state).
  // Pieces of about `piece_bytes` each.
  void save_gathered(StateWriter& w, CheckpointPieces<D>& pieces,
                     const std::vector<WallLoad<Vec<D>>>& loads, std::size_t piece_bytes = std::size_t{4} << 20) const;

 private:
  struct ThreadScratch;
  void rebuild();
  // Contiguous particle ranges of about equal work (particles plus listed
  // pairs), one per thread, from the current neighbor list.
  void split_work();
  // The force loop over particles [lo, hi) owned by thread tid: writes
  // directly into the owned range, defers contributions to other ranges.
  void forces_range(std::uint32_t lo, std::uint32_t hi, int tid);
  template <class Law, bool Rolling>
  void forces_range(const Law& law, std::uint32_t lo, std::uint32_t hi, ThreadScratch& sc);
  template <class Law, bool Rolling>
  void wall_contacts(const Law& law, std::uint32_t lo, std::uint32_t hi, ThreadScratch& sc);
  template <class Law, bool Rolling>
  void body_contacts(const Law& law, std::uint32_t lo, std::uint32_t hi, ThreadScratch& sc);
  // Adds the deferred contributions of every thread that land in [lo, hi).
  void apply_deferred(std::uint32_t lo, std::uint32_t hi, int nthreads);
  void finish_step(int nthreads);
  void transfer_history(const std::vector<std::uint32_t>& old_offset, const std::vector<std::uint32_t>& old_partner,
                        const ContactStore<D>& old, const std::vector<std::int64_t>& old_id);
  void check_state() const;
  // Particles within the skin of each body; refreshed at every rebuild and
  // whenever a body's surface has travelled half the skin since.
  void find_body_candidates();
  bool bodies_moved_far() const;
  void sum_body_forces(int nthreads);
  template <typename F>
  void for_each_contact(F&& f) const;  // f(i, partner, overlap, pair mass, props, history, rolling spring or null)

  Particles<D> p_;
  MaterialTable mat_;
  Box box_;
  std::vector<FlatWall> walls_;
  Vec<D> g_;
  DemSettings s_;
  DemRun run_;
  double max_overlap_limit_;
  bool rolling_ = false;
  NeighborList<D> nl_;
  ContactStore<D> pairs_;               // per listed pair
  std::vector<ContactStore<D>> walls_c_;   // per wall, per particle
  std::vector<WallLoad<Vec<D>>> wall_loads_;
  std::vector<ContactStore<D>> bodies_c_;  // per body, per particle
  std::vector<Vec<D>> f_ext_;
  bool ext_ = false;  // hold_external_force()
  std::vector<RigidBody<D>>* bodies_ = nullptr;
  PeriodicFrame<D> frame_;
  std::vector<std::vector<std::uint32_t>> body_cand_;  // per body, sorted particle indices
  std::vector<Vec<D>> body_cand_pos_;                  // body centre at the last search
  std::vector<double> body_cand_angle_;                // and its rotation (angle or trace)
  std::vector<std::uint32_t> index_of_id_;  // by id; kNone: not on this rank
  static constexpr std::uint32_t kNone = 0xffffffffu;
  std::unique_ptr<ParticleHalo<D>> halo_;
  std::size_t n_own_ = 0, n_total_ = 0;  // with a halo: owned here, and in all
  // Migration at a rebuild: the owned particles that leave and the pair
  // histories that go with them; the records that arrived.
  void migrate(const std::vector<std::uint32_t>& old_offset, const std::vector<std::uint32_t>& old_partner,
               const ContactStore<D>& old, std::vector<PairRecord<D>>& arrived);
  void apply_records(const std::vector<PairRecord<D>>& records);
  // A pair listed under owned particle i with partner j is this rank's to
  // count and to write: within the rank always, across a cut (listed on
  // both ranks) where the smaller id is.
  bool pair_is_mine(std::uint32_t i, std::uint32_t j) const { return j < owned() || p_.id[i] < p_.id[j]; }
  // A checkpoint read onto a fresh neighbor list: written on several ranks,
  // or read on several (load_state).
  void load_rebuilt(const StateReader& r);
  // Keeps this rank's particles of the full set and sets up the halo and
  // the neighbor list of its slab (no list built yet).
  void take_slab(MPI_Comm comm, const SlabSplit& split);
  std::vector<std::uint32_t> split_;  // thread t owns [split_[t], split_[t + 1])
  struct Deferred {
    std::uint32_t j;
    Vec<D> f;
    Spin<D> t;
  };
  struct alignas(64) ThreadScratch {
    std::vector<Deferred> deferred;
    double worst = 0, max_disp2 = 0, check = 0;
    std::uint32_t worst_i = 0;
    Partner worst_with;
    std::vector<Vec<D>> body_f;
    std::vector<Spin<D>> body_t;
    std::vector<Vec<D>> wall_f;
    void note(double ratio, std::uint32_t i, Partner with) {
      if (ratio > worst) {
        worst = ratio;
        worst_i = i;
        worst_with = with;
      }
    }
  };
  std::vector<ThreadScratch> scratch_;
  DemTimings tm_;
  std::uint64_t steps_ = 0;
  double max_overlap_ = 0;
  std::uint32_t worst_i_ = 0;
  Partner worst_with_;
};

}  // namespace ibdem
