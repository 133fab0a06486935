#pragma once
// The linear systems of a gas step (the pressure correction of Eq. A10, the
// implicit viscous predictor): one unknown per point of a box of the grid,
// a (1 + 2D)-point stencil whose slots are O, -x, +x, -y, +y (, -z, +z).
// The caller folds its boundary conditions into the rows; a neighbour
// outside a non-periodic edge of the box has coefficient 0, across a
// periodic one it is the point at the other edge.
//
// Two solvers ([gas] linear_solver): "multigrid", hypre's structured
// multigrid PFMG on hypre's Struct interface, whose boxes are the ranks'
// blocks of the grid: as the preconditioner of BiCGSTAB for the pressure
// correction (the matrix is not symmetric where moving bodies add the a''
// terms of Eqs. A12-A18), and V-cycles alone for the strongly diagonally
// dominant viscous predictor (to 1e-13, where BiCGSTAB's recursive
// residual would stall at ~1e-10 and leave noise in a flow that should be
// exact); "bicgstab", Eigen's BiCGSTAB with a diagonal preconditioner (the
// solver of ibdem 0.4, kept to compare).
#include <mpi.h>

#include <array>
#include <memory>
#include <vector>

namespace ibdem {

enum class LinearSolverKind { Multigrid, Bicgstab };
enum class SystemKind { General, DiagonallyDominant };  // pressure correction; viscous predictor

template <int D>
struct StructBox {
  std::array<int, D> lo{}, hi{};  // inclusive index range of the unknowns, per axis
  std::array<bool, D> periodic{};
  std::size_t size() const {
    std::size_t n = 1;
    for (int a = 0; a < D; ++a) n *= static_cast<std::size_t>(hi[a] - lo[a] + 1);
    return n;
  }
  // Point q's offsets from lo, per axis (box order: the first axis fastest).
  std::array<int, D> coords(std::size_t q) const {
    std::array<int, D> c{};
    for (int a = 0; a < D; ++a) {
      const auto e = static_cast<std::size_t>(hi[a] - lo[a] + 1);
      c[a] = static_cast<int>(q % e);
      q /= e;
    }
    return c;
  }
  // Point q's neighbour along axis a (dir -1 or +1), wrapped across a
  // periodic edge; -1 beyond a non-periodic one.
  long neighbor(std::size_t q, int a, int dir) const {
    std::array<int, D> c = coords(q);
    const int e = hi[a] - lo[a] + 1;
    c[a] += dir;
    if (c[a] < 0 || c[a] >= e) {
      if (!periodic[a]) return -1;
      c[a] = (c[a] + e) % e;
    }
    long idx = 0;
    for (int b = D - 1; b >= 0; --b) idx = idx * (hi[b] - lo[b] + 1) + c[b];
    return idx;
  }
};

// The ranks' shares of a system (issue 19): rank r solves the points whose
// grid index along `axis` lies in [first[r], first[r + 1]) (grid indices,
// as StructBox's lo and hi; a rank whose share misses the box solves
// nothing). Every rank passes the whole box's rows and receives the whole
// solution, the same bits on every rank; with `local_rows` (a gas grid
// divided into slabs, gas/ghost_exchange.hpp) each rank passes and receives
// only its share's rows, in its share's box order. Empty `first`: one
// process solves the whole box (MPI_COMM_SELF). Only "multigrid" is
// divided; "bicgstab" solves the whole box on every rank (and refuses
// local rows).
struct SystemRanks {
  MPI_Comm comm = MPI_COMM_SELF;
  int axis = 0;
  std::vector<int> first;  // ranks + 1 grid indices along axis
  bool local_rows = false;
  bool divided() const { return first.size() > 2; }
};

template <int D>
class StructSystem {
 public:
  static constexpr int kSlots = 1 + 2 * D;
  virtual ~StructSystem() = default;
  // Solves A x = b to ||b - A x|| <= max(rel_tol ||b||, abs_tol), x holding
  // the first guess (abs_tol: the residual round-off leaves, so that a tiny
  // b does not ask for the impossible). A: kSlots coefficients per unknown, unknowns in box order (the
  // first axis fastest). `new_matrix`: A changed since the last solve enough
  // that the preconditioner is built anew (the multigrid hierarchy); else the
  // last one serves. Returns the Krylov iterations.
  virtual long solve(const std::vector<double>& a, const std::vector<double>& b, std::vector<double>& x,
                     double rel_tol, double abs_tol, bool new_matrix) = 0;
  // Solves the multigrid handed to the diagonally preconditioned BiCGSTAB
  // because its own ended further from the solution than it started.
  virtual long fallbacks() const { return 0; }
};

template <int D>
std::unique_ptr<StructSystem<D>> make_struct_system(LinearSolverKind kind, const StructBox<D>& box, int threads,
                                                    SystemKind system = SystemKind::General,
                                                    const SystemRanks& ranks = {});

}  // namespace ibdem
