#pragma once
// Two-way coupling of particles and gas (Eqs. 3, 5, 8-11, 14, 20).
//
// Every particle is spread over the 2^D nearest cell centres (for volume,
// Eqs. 14 and 20) and, per velocity component, over the 2^D nearest faces
// of that component (for drag), with linear hat weights. The weights are
// continuous in the particle's position, so the void fraction does not
// jump when a particle crosses a face. Weights that would fall outside a
// wall are folded back onto the nearest cell or solved face, so no volume
// and no force is lost. The same weights interpolate the gas to the
// particle and spread the particle's drag back to the gas, so the drag on
// the gas is exactly minus the drag on the particles (Eq. 11).
//
// A gas step, as the paper's procedure orders it:
//   after the DEM sub-steps,  void_fraction()  -> eps_e^{n+1}  (step 3)
//                              deposit_drag()   -> B, S, inputs of the gas step
//   after the gas step,       particle_forces() -> Eq. 3 for each particle,
//                              held over the next DEM sub-steps.
//
// On several MPI ranks (issue 19) each rank spreads the particles it steps
// (the first `owned` of its particles; ghosts are another rank's) and the
// grid sums are added over the ranks (rank 0 sums, then sends the totals),
// so every rank holds the same void fraction and drag fields, and the drag
// on the gas stays exactly minus the sum of the drags on the particles.
#include <mpi.h>

#include <array>
#include <memory>
#include <vector>

#include "ibdem/coupling/coupling_at_bodies.hpp"
#include "ibdem/coupling/drag/drag_law.hpp"
#include "ibdem/dem/particles.hpp"
#include "ibdem/gas/gas_solver.hpp"
#include "ibdem/coupling/void_fraction_2d.hpp"
#include "ibdem/gas/stencil.hpp"

namespace ibdem {

template <int D>
class GasParticleCoupling {
 public:
  static constexpr int kCorners = Stencil<D>::kCorners;
  GasParticleCoupling(const GasGrid<D>& grid, drag::DragModel drag, double eps_floor = 0.05,
                      void2d::Model void_2d = void2d::Model::Slab,
                      atbodies::Model at_bodies = atbodies::Model::Fluid);

  // Eq. 14: eps_e = 1 - V_p / V_cell per interior cell (storage index
  // space); in 2-D with void2d::Model::Hoomans, the discs' area fraction
  // turned 3-D (coupling/void_fraction_2d.hpp). Also records the weights of
  // every particle for the calls below.
  const std::vector<double>& void_fraction(const Particles<D>& p, std::size_t owned);

  // Drag coefficients beta_i (Eq. 3's eps f_d = beta (u - v), the scene's
  // drag law: Eq. 5 for Di Felice) from the gas state and the particles'
  // velocities now, spread onto the faces as B and S (Eq. 11).
  void deposit_drag(const Particles<D>& p, std::size_t owned, const GasSolver<D>& gas);
  // Per face of each component, every storage index: B = sum_i w beta_i / V
  // and S = sum_i w beta_i v_i / V of the last deposit_drag().
  const FaceFields<D>& drag_coefficient() const { return B_; }
  const FaceFields<D>& drag_source() const { return S_; }

  // Eq. 3 for each particle with the gas's new state:
  // -V_p grad p + V_p div tau + beta (u(x_p) - v_p), v_p as deposited;
  // `force` gets a row per particle of p, zero beyond the owned ones.
  void particle_forces(const Particles<D>& p, std::size_t owned, const GasSolver<D>& gas, std::vector<Vec<D>>& force);

  // The drag part of the last particle_forces(), per particle, and the
  // force per volume it puts on the gas at each face (F*_fp of Eq. 11).
  const std::vector<Vec<D>>& particle_drag() const { return drag_; }
  std::array<std::vector<double>, D> gas_drag_field(const GasSolver<D>& gas) const;

  // The bodies' solid fraction per cell and per face (storage index space)
  // for the real void fraction of Eq. 20 and, with atbodies::Model::Fluid,
  // the weights that keep particle volume and drag in the fluid part
  // (coupling_at_bodies.hpp); null: no bodies.
  void set_solid_fraction(const std::vector<double>* alpha_cells, const FaceFields<D>* alpha_faces = nullptr) {
    alpha_ = alpha_cells;
    alpha_faces_ = alpha_faces;
  }

  // The ranks whose particles share this grid (MPI_COMM_NULL: one), the
  // grid whole on each: the spread fields are summed over them.
  void set_ranks(MPI_Comm comm) { comm_ = comm; }
  // The grid divided between the ranks (the coupling made on this rank's
  // slab, GasGrid::part): what the hat weights spread beyond a cut is
  // handed to its owner, and the ghost planes are filled for the
  // interpolation; the counts of floored cells are summed over the ranks.
  void set_slab(std::shared_ptr<const GasGhostExchange<D>> slab) { slab_ = std::move(slab); }

  // Cells where eps_e fell below the floor (heavily overlapping particles or
  // cells smaller than particles): counted, and held at the floor.
  std::size_t floored_cells() const { return floored_; }
  double min_raw_void_fraction() const { return min_raw_; }
  // With bodies: interior cells whose real void fraction (Eq. 20) fell
  // below the floor at the last deposit_drag(), held there (issue 21:
  // particle volume spread into cells a body fills). The largest counts
  // of either kind since this object was made (report.json).
  std::size_t real_floored_cells() const { return real_floored_; }
  std::size_t max_floored_cells() const { return max_floored_; }
  std::size_t max_real_floored_cells() const { return max_real_floored_; }

 private:
  GasGrid<D> g_;
  drag::DragModel law_;
  double eps_floor_;
  bool hoomans_ = false;  // 2-D: void fraction from the disc area fraction
  std::vector<std::size_t> cells_;  // interior cells
  std::vector<double> eps_, eps_real_;
  const std::vector<double>* alpha_ = nullptr;
  const FaceFields<D>* alpha_faces_ = nullptr;
  bool fluid_part_ = true;  // atbodies::Model::Fluid
  std::vector<Stencil<D>> cell_w_;
  std::vector<std::array<Stencil<D>, D>> face_w_;
  std::vector<double> beta_;
  std::vector<Vec<D>> v_dep_, drag_;
  FaceFields<D> B_, S_;
  std::size_t floored_ = 0, real_floored_ = 0, max_floored_ = 0, max_real_floored_ = 0;
  double min_raw_ = 1;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::shared_ptr<const GasGhostExchange<D>> slab_;
  // Spread values: summed over the ranks (whole grids), or handed to the
  // owner of the cells beyond a cut and filled back (a divided grid).
  void combine(std::vector<double>& f) const;
};

}  // namespace ibdem
