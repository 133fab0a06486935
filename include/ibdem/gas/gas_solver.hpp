#pragma once
// The slightly compressible gas of the paper (Eqs. 4, 12, 18-22), advanced
// with the adapted SIMPLE algorithm of the numerical procedure, steps 4-8,
// and the pressure-correction equation of the Appendix (Eqs. A1-A20).
//
// Primary variables: the face mass fluxes G = eps_e rho u (the momentum of
// Eq. 21) and the cell masses eps_e rho per unit volume. The momentum
// terms H (Eq. 22) are explicit (Eq. 21); the pressure, the ideal-gas
// density (Eq. 12) and the particle drag are implicit:
//
//   G^{n+1} = (1 - alpha) D [G^n + dt (H^n + S) - dt eps_e grad p^{n+1}] + alpha eps_e rho U_obj   (Eq. A3)
//   D = 1 / (1 + dt B / (eps_e rho))
//
// where B and S come from the coupling (GasStepInput): the drag on the gas is
// -F*_fp = B (u_p - u^{n+1}) summed over particles (Eq. 11), so
// S = sum beta v / V, B = sum beta / V at each face. Semi-implicit drag
// keeps a packed bed stable at gas steps far above its drag relaxation
// time eps rho / beta (about 2 us for the paper's bed).
//
// Every cell conserves its mass exactly: after the SIMPLE loop the cell
// masses are advanced with the converged fluxes (Eq. A1), and the
// pressure is the ideal-gas pressure of that mass (Eq. 12). The SIMPLE
// residual then measures only how far p and the fluxes are from agreeing.
//
// The immersed bodies' alpha and U_obj per face (Eqs. 15-17, 23-24), also
// inputs of the step, enter the assembly as in Eqs. A6-A19.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ibdem/gas/boundary.hpp"
#include "ibdem/gas/ghost_exchange.hpp"
#include "ibdem/gas/grid.hpp"
#include "ibdem/gas/struct_system.hpp"
#include "ibdem/util/state_archive.hpp"

namespace ibdem {

// [gas] as the loader resolves it (the defaults are the schema's,
// gas_defaults() in scene/loader.hpp), with what a run adds: the time
// step rounded to whole DEM steps, gravity and the threads.
struct GasSettings {
  double dt = 0;                  // s
  double temperature = 0, molar_mass = 0;
  double viscosity = 0, bulk_viscosity = 0;
  double pressure = 0;            // initial pressure at the top of the vertical axis, Pa
  double tolerance = 0;           // relative mass residual per cell for the SIMPLE loop
  int max_iterations = 0;
  double divergence_residual = 0; // above this after the loop: the step diverged, RunError
  LinearSolverKind linear_solver = LinearSolverKind::Multigrid;
  bool implicit_viscous = false;  // [gas] viscous: the viscous predictor (viscous_predictor.cpp), or explicit
  double linear_tolerance = 0;    // the pressure solve's residual, as a fraction of tolerance x pressure
  std::array<double, 3> gravity{};
  int vertical_axis = 1;
  // [gas.drive]: the mean superficial mass flux along a periodic axis held at rho_0 U (-1: none).
  int drive_axis = -1;
  double drive_velocity = 0;
  double drive_ramp_time = 0;  // > 0: the held velocity rises linearly from 0 over this time
  int threads = 1;
  // [gas] coupling_at_bodies = "fluid" (issue 21): with bodies and particles,
  // u_f is Eq. 16's interstitial velocity (eps_e u - alpha U) / (eps_e - alpha),
  // eps_e - alpha floored at void_floor (1 - alpha); false: u_f = G* / (eps_e rho).
  bool interstitial_at_bodies = false;
  double void_floor = 0.05;  // the coupling's floor of the real void fraction (Eq. 20)
  // Under mpirun: the ranks' shares of the pressure correction and the
  // viscous predictor (the grid itself is whole on every rank, issue 19).
  SystemRanks linear_ranks;
};

// The explicit viscous term's step limit (forward Euler, central
// differences): 1 / (2 nu sum 1/h^2), nu = (4/3 mu + mu_b) / rho, the
// normal stress's diffusivity. inv_h2: sum over the axes of 1 / h^2.
inline double viscous_diffusion_limit(double mu, double mu_b, double rho, double inv_h2) {
  return 1 / (2 * (4.0 / 3.0 * mu + mu_b) / rho * inv_h2);
}

template <int D>
using FaceFields = std::array<std::vector<double>, D>;  // one value per storage index, per face component

// What a gas step takes from the particles and the bodies (procedure
// steps 3 and 2), every storage index of the grid; null: none of them.
template <int D>
struct GasStepInput {
  const std::vector<double>* void_fraction = nullptr;  // eps_e per cell (Eqs. 14, 20); required
  const FaceFields<D>* drag_coefficient = nullptr;     // B = sum w beta / V (Eq. 11)
  const FaceFields<D>* drag_source = nullptr;          // S = sum w beta v / V
  const FaceFields<D>* solid_fraction = nullptr;       // alpha (Eqs. 15, 25-27)
  const FaceFields<D>* object_velocity = nullptr;      // U_obj (Eq. 17)
};

struct GasStepStats {
  int iterations = 0;         // pressure corrections in this step
  double residual = 0;        // final relative continuity residual (max over cells)
  long linear_iterations = 0; // Krylov iterations of the pressure solves, summed over the corrections
  long viscous_iterations = 0; // Krylov iterations of the implicit viscous predictor, all components
  double max_cfl = 0;         // dt sum_a |u_a| / h_a, largest cell
};

struct GasTimings {
  double momentum = 0, assembly = 0, linear = 0, update = 0;
};

template <int D>
class GasSolver {
 public:
  static constexpr double kGasConstant = 8.314472;  // J/(mol K), Eq. 12

  // `bodies`: immersed bodies will take part (their inputs, the virtual
  // force and the fluid velocity u_f of Eq. 16 are kept).
  GasSolver(GasGrid<D> grid, GasSettings settings, std::array<GasBoundary, 2 * D> bc, bool bodies = false);
  // On a rank's slab of a grid divided between MPI ranks (issue 19): the
  // fields live on slab->local() (storage indices of the slab, its ghost
  // planes beyond a cut filled from the neighbour after every update),
  // the boundaries are the domain's, applied only where the slab meets
  // the domain's faces, the sums and largest values of a step are taken
  // over all ranks (settings.linear_ranks.comm, with the same cuts), and
  // the linear systems take this rank's rows alone. The inputs of step()
  // must hold their values in the slab's ghost planes too. Every rank
  // calls every member (they are collective) but the field accessors.
  GasSolver(std::shared_ptr<const GasGhostExchange<D>> slab, GasSettings settings,
            std::array<GasBoundary, 2 * D> bc, bool bodies = false);
  // The whole grid's fields on the rank that writes the outputs of a
  // divided solver (frames, probes, checkpoints), without linear systems:
  // gather_to() fills it, step() it cannot take.
  static GasSolver output_mirror(GasGrid<D> whole, GasSettings settings, std::array<GasBoundary, 2 * D> bc,
                                 bool bodies);
  // Divided (collective): every field of a checkpoint or an output, the
  // warm start and the last step's figures onto `whole` on rank 0 (null on
  // the others). Undivided: a copy of the fields into `whole`.
  // `all` false: only the fields the outputs read (probes and frames:
  // pressure, density, void fraction, mass, the face velocities, fluxes,
  // pressure gradient, stress divergence, f' and u_f).
  void gather_to(GasSolver* whole, bool all = true) const;
  // This slab's part of a whole grid's state (a checkpoint read into a
  // whole grid's solver on this rank), in place of load_state().
  void take_part(const GasSolver& whole);
  ~GasSolver();
  GasSolver(GasSolver&&) noexcept;
  GasSolver& operator=(GasSolver&&) noexcept;

  // Gas at rest in hydrostatic balance, the effective void fraction given
  // per interior cell (storage index space, ghosts ignored).
  void initialize(const std::vector<double>& eps_e);

  bool has_bodies() const { return bodies_; }
  // Output at the solved faces: the virtual force f' of the last step (N/m^3,
  // Eqs. 23-24) and the fluid's own velocity u_f (Eq. 16).
  const std::vector<double>& virtual_force(int a) const { return fprime_[a]; }
  // The velocity the particles feel: u_f with bodies, u without.
  const std::vector<double>& fluid_velocity(int a) const { return bodies_ ? uf_[a] : u_[a]; }

  // Steps 4-8 of the procedure: advances the gas by dt to the void
  // fractions eps_e (interior cells) with the particles' drag and the
  // bodies' alpha and U_obj. Throws RunError on non-finite values or a
  // convective CFL number above 1.
  const GasStepStats& step(const GasStepInput<D>& in);

  const GasGrid<D>& grid() const { return g_; }  // the slab's, divided
  bool divided() const { return slab_ != nullptr; }
  const GasSettings& settings() const { return s_; }
  const std::array<GasBoundary, 2 * D>& boundaries() const { return bc_; }
  double dt() const { return s_.dt; }
  double initial_density() const { return rho0_; }

  // Fields (storage index space; ghosts filled after each step).
  const std::vector<double>& pressure() const { return p_; }
  const std::vector<double>& density() const { return rho_; }
  const std::vector<double>& void_fraction() const { return eps_; }  // effective, eps_e
  const std::vector<double>& velocity(int a) const { return u_[a]; }
  const std::vector<double>& mass_flux(int a) const { return G_[a]; }
  // Momentum terms of the last step at the faces: grad p and div tau
  // (Eq. 4), for the particle force of Eq. 3.
  const std::vector<double>& pressure_gradient(int a) const { return gradp_[a]; }
  const std::vector<double>& stress_divergence(int a) const { return divtau_[a]; }

  // Faces of component a whose momentum is solved (storage indices).
  const std::vector<std::size_t>& solved_faces(int a) const { return solved_[a]; }
  const std::vector<std::size_t>& interior_cells() const { return cells_; }

  // Every field that carries over between steps (checkpoints, gas_state.cpp);
  // load_state replaces initialize().
  void save_state(StateWriter& w) const;
  void load_state(const StateReader& r);

  double total_mass() const;               // sum eps_e rho V_cell, kg (all ranks)
  double drive_gradient() const { return drive_dpdx_; }  // Pa/m along the drive axis
  std::uint64_t steps() const { return steps_; }
  const GasStepStats& last() const { return stats_; }
  // Solves the multigrid gave back to the diagonally preconditioned
  // BiCGSTAB (a residual that grew), pressure and viscous, since start.
  long linear_fallbacks() const;
  const GasTimings& timings() const { return tm_; }

 private:
  GasSolver(GasGrid<D> grid, GasSettings settings, std::array<GasBoundary, 2 * D> bc, bool bodies,
            std::shared_ptr<const GasGhostExchange<D>> slab, bool systems = true);
  // Eq. 22 without the particle force (the coupling gives B and S):
  // convection (TVD, van Leer), eps_e div tau, eps_e rho g, at solved faces.
  void momentum_terms();
  // The implicit viscous terms at the predicted velocity, added to H.
  void implicit_viscous();
  // G* from the current pressure (Eq. A6).
  void predict_fluxes();
  // Relative residual of Eq. A1 per cell; returns the largest.
  double continuity_residual();
  // Builds Eq. A10 for p' and solves it; returns the BiCGSTAB iterations.
  long correct_pressure();
  // The new state from the converged fluxes (and, if advance_mass, Eq. A1).
  void finish_step(bool advance_mass);
  // pressure_bc: a fixed-pressure face's ghost is 2 p_b - f inside, or
  // base - f inside where base is given (dp = p* - p^n: base = dp0_).
  void fill_cell_ghosts(std::vector<double>& f, bool pressure_bc, const std::vector<double>* base = nullptr) const;
  // A pressure face's value at the end of the step being computed (its ramp).
  // min(1, t / ramp_time) at the end of the step being computed (1 without a ramp).
  double ramp_fraction(double ramp_time) const;
  double boundary_pressure(const GasBoundary& bc) const;
  void fill_velocity_ghosts(std::array<std::vector<double>, D>& u) const;
  // A face field's ghost planes from the interior: wrapped along periodic
  // axes, from the neighbour beyond a cut; beyond a wall left as they are.
  void wrap_ghost_planes(std::vector<double>& f) const;
  // What the particles read at their stencils' corners (Eq. 3: u_f, grad p,
  // div tau), its ghost planes wrapped and filled beyond the cuts.
  void wrap_particle_fields();
  void apply_flux_boundaries(std::array<std::vector<double>, D>& G) const;
  void update_drive();
  void check_finite() const;
  [[noreturn]] void report_divergence() const;
  // Divided grids: the slab's edges along each axis that are cuts (the
  // ghost planes come from a neighbour), and the domain's cells.
  bool cut(int a, int side) const { return side == 0 ? cut_lo_[a] : cut_hi_[a]; }
  bool wraps(int a) const { return g_.periodic[a] && !cut_lo_[a]; }  // periodic within this slab
  int domain_index(int a, int i) const { return i + g_.first[a]; }
  void fill_slab(std::vector<double>& f) const {
    if (slab_) slab_->fill(f);
  }
  // Sums and largest values over the ranks (this rank's alone when undivided).
  void sum_ranks(double* v, int n) const;
  double max_ranks(double v) const;
  // The rank holding the largest of v (the lowest on a tie; 0 undivided).
  int rank_of_max(double v) const;
  void make_solved_faces();
  // Every field a checkpoint carries, with its name (gas_state.cpp).
  template <typename Self, typename F>
  static void for_each_state_field(Self& self, F&& f);

  GasGrid<D> g_;
  std::shared_ptr<const GasGhostExchange<D>> slab_;  // null: the whole grid
  std::array<int, D> nd_{};                          // the domain's cells per axis
  std::array<bool, D> cut_lo_{}, cut_hi_{};
  double domain_cells_ = 0;
  GasSettings s_;
  std::array<GasBoundary, 2 * D> bc_;
  double k_ = 0, rho0_ = 0;

  // The step's inputs (valid during step()); zero where an input is absent.
  // With Eq. 16's interstitial u_f = c u* + e (interstitial_at_bodies) the
  // drag on the gas B u_f - S is B c u* - (S - B e): B and S as the momentum
  // rows take them (interstitial_drag()).
  const std::vector<double>& B(int a) const {
    return interstitial_ ? Bi_[a] : in_.drag_coefficient ? (*in_.drag_coefficient)[a] : zero_;
  }
  const std::vector<double>& S(int a) const {
    return interstitial_ ? Si_[a] : in_.drag_source ? (*in_.drag_source)[a] : zero_;
  }
  void interstitial_drag();
  const std::vector<double>& alpha(int a) const { return (*in_.solid_fraction)[a]; }
  const std::vector<double>& uobj(int a) const { return (*in_.object_velocity)[a]; }
  // The alpha that blends the momentum with the body's (Eq. 21, the a'' of
  // A12-A18, the viscous rows): alpha itself, or above the explicit viscous
  // limit tau with implicit viscous terms alpha' with alpha' / (1 - alpha')
  // = dt / tau alpha / (1 - alpha), which keeps the steady no-slip surface
  // where Eq. 21 puts it at dt = tau (docs/gas.md).
  const std::vector<double>& blend(int a) const { return rescale_ ? alpha_eff_[a] : alpha(a); }
  void rescale_blend();

  bool bodies_ = false;
  GasStepInput<D> in_;
  std::vector<double> zero_;
  std::vector<double> p_, rho_, eps_, eps_old_, mass_, mass_old_, resid_, pstar_;
  // p* - p^n, kept apart: at c dt / h >> 1 the corrections that close the
  // mass balance fall below the last digit of p* (~1e5 Pa), and p* alone
  // would leave a continuity floor of 1e-16 (c dt / h)^2 (docs/gas.md).
  std::vector<double> dp_, dp0_;
  FaceFields<D> alpha_eff_;
  bool rescale_ = false;
  bool interstitial_ = false;  // this step: u_f = ufc_ u* + ufo_ (Eq. 16)
  FaceFields<D> ufc_, ufo_, Bi_, Si_;
  std::array<std::vector<double>, D> u_, G_, Gn_, H_, fprime_, uf_, gradp_, divtau_, dfac_;
  std::array<std::vector<std::size_t>, D> solved_;
  std::vector<std::size_t> cells_;
  double drive_dpdx_ = 0;
  bool initialized_ = false;
  std::uint64_t steps_ = 0;
  GasStepStats stats_;
  GasTimings tm_;

  // The pressure-correction system (Eq. A10): its coefficients, right-hand
  // side and solution per interior cell, the last step's first correction
  // (the next step's first guess), and the solver.
  std::vector<double> pcoef_, prhs_, psol_, pwarm_;
  std::unique_ptr<StructSystem<D>> psys_;
  // The implicit viscous predictor of each component: its unknown faces
  // (storage indices, box order), their neighbours in the box (-1: beyond a
  // wall), the rows, and what the boundaries add.
  struct ViscousSystem {
    std::unique_ptr<StructSystem<D>> sys;
    std::vector<std::size_t> faces;
    std::vector<long> neighbor;  // -2: across a cut (read from ustar)
    std::vector<double> ustar;   // divided: u* on the slab's faces, filled beyond the cuts
    std::vector<double> coef, rhs, u, diag_v, rhs_bc;
  };
  std::array<ViscousSystem, D> visc_;
  void make_viscous_systems();
};

}  // namespace ibdem
