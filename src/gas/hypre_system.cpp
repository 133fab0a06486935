// The "multigrid" linear solver (struct_system.hpp): hypre's Struct
// interface (the grid as boxes, one per rank: the ranks' shares of the
// box, SystemRanks, or the whole box on one process), PFMG
// (semicoarsening multigrid, V-cycles with two red-black Gauss-Seidel or
// weighted Jacobi sweeps before and after): one cycle as the preconditioner of BiCGSTAB, or
// cycles alone for a diagonally dominant system.
#include <HYPRE_struct_ls.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ibdem/gas/struct_system.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/mpi_env.hpp"

namespace ibdem {

template <int D>
std::unique_ptr<StructSystem<D>> make_eigen_system(const StructBox<D>& box, int threads);

namespace {

void check(HYPRE_Int err, const char* what) {
  if (err) {
    HYPRE_ClearAllErrors();
    throw std::runtime_error(std::string("hypre: ") + what + " failed (error " + std::to_string(err) + ")");
  }
}

template <int D>
class HypreSystem final : public StructSystem<D> {
 public:
  static constexpr int kSlots = StructSystem<D>::kSlots;
  static constexpr double kFloor = 1e-10;

  HypreSystem(const StructBox<D>& box, int threads, SystemKind kind, const SystemRanks& ranks)
      : box_(box), threads_(threads), alone_(kind == SystemKind::DiagonallyDominant) {
    ensure_mpi();
    for (int a = 0; a < D; ++a) {
      lo_[a] = box.lo[a];
      hi_[a] = box.hi[a];
    }
    local_ = ranks.local_rows && ranks.divided();
    if (ranks.divided()) share(ranks);
    const MPI_Comm comm = comm_;
    HYPRE_StructGridCreate(comm, D, &grid_);
    if (!empty_) HYPRE_StructGridSetExtents(grid_, lo_, hi_);
    HYPRE_Int period[3] = {0, 0, 0};
    for (int a = 0; a < D; ++a)
      if (box.periodic[a]) period[a] = box.hi[a] - box.lo[a] + 1;
    HYPRE_StructGridSetPeriodic(grid_, period);
    for (int a = 0; a < D; ++a) periodic_[a] = box.periodic[a];
    check(HYPRE_StructGridAssemble(grid_), "grid assembly");
    HYPRE_StructStencilCreate(D, kSlots, &stencil_);
    for (int s = 0; s < kSlots; ++s) {
      HYPRE_Int off[3] = {0, 0, 0};
      if (s > 0) off[(s - 1) / 2] = (s - 1) % 2 ? 1 : -1;
      HYPRE_StructStencilSetElement(stencil_, s, off);
      entries_[s] = s;
    }
    HYPRE_StructMatrixCreate(comm, grid_, stencil_, &A_);
    HYPRE_StructMatrixInitialize(A_);
    HYPRE_StructVectorCreate(comm, grid_, &b_);
    HYPRE_StructVectorCreate(comm, grid_, &x_);
    HYPRE_StructVectorInitialize(b_);
    HYPRE_StructVectorInitialize(x_);
    if (local_) {  // for b - A x over the ranks
      HYPRE_StructVectorCreate(comm, grid_, &r_);
      HYPRE_StructVectorInitialize(r_);
      HYPRE_StructVectorCreate(comm, grid_, &ax_);
      HYPRE_StructVectorInitialize(ax_);
      HYPRE_StructVectorAssemble(ax_);
    }
  }

  ~HypreSystem() override {
    destroy_solvers();
    if (r_) HYPRE_StructVectorDestroy(r_);
    if (ax_) HYPRE_StructVectorDestroy(ax_);
    HYPRE_StructVectorDestroy(x_);
    HYPRE_StructVectorDestroy(b_);
    HYPRE_StructMatrixDestroy(A_);
    HYPRE_StructStencilDestroy(stencil_);
    HYPRE_StructGridDestroy(grid_);
  }

  long fallbacks() const override { return fallbacks_; }

  long solve(const std::vector<double>& a, const std::vector<double>& b, std::vector<double>& x, double rel_tol,
             double abs_tol, bool new_matrix) override {
    // The values hypre wants: every slot of every point, 0 where the
    // neighbour is outside a non-periodic edge (the caller's rows hold 0 there).
    if (!empty_) {
      check(HYPRE_StructMatrixSetBoxValues(A_, lo_, hi_, kSlots, entries_, mine(a, kSlots, a_mine_)), "matrix values");
      check(HYPRE_StructVectorSetBoxValues(b_, lo_, hi_, mine(b, 1, b_mine_)), "right-hand side");
      check(HYPRE_StructVectorSetBoxValues(x_, lo_, hi_, mine(x, 1, x_mine_)), "first guess");
    }
    check(HYPRE_StructMatrixAssemble(A_), "matrix assembly");
    HYPRE_StructVectorAssemble(b_);
    HYPRE_StructVectorAssemble(x_);
    HYPRE_Int its = 0;
    if (alone_) {
      if (new_matrix || !set_up_) set_up();
      HYPRE_StructPFMGSetTol(pfmg_, std::max(rel_tol, 1e-13));
      HYPRE_StructPFMGSolve(pfmg_, A_, b_, x_);  // not converging is reported, not an error
      HYPRE_ClearAllErrors();
      HYPRE_StructPFMGGetNumIterations(pfmg_, &its);
    } else {
      // Below ~1e-10 the recursive residual of BiCGSTAB drifts from the true
      // one and the iteration wanders (seen at [gas] tolerance = 1e-12): ask
      // no more of it; a SIMPLE loop that wants more takes another correction.
      if (new_matrix || !set_up_) set_up();
      HYPRE_StructBiCGSTABSetTol(krylov_, std::max(rel_tol, kFloor));
      HYPRE_StructBiCGSTABSetAbsoluteTol(krylov_, abs_tol);
      HYPRE_StructBiCGSTABSolve(krylov_, A_, b_, x_);  // not converging is reported, not an error
      HYPRE_ClearAllErrors();
      HYPRE_StructBiCGSTABGetNumIterations(krylov_, &its);
    }
    // hypre's reported residual can be stale (an early exit at the absolute
    // tolerance inside an iteration): the true one decides. A solve that
    // ends further from the solution than it started (BiCGSTAB wandering
    // on a right-hand side at round-off, seen at [gas] tolerance 1e-12) is
    // done again by the diagonally preconditioned BiCGSTAB, and counted.
    if (local_) return its + check_local(a, b, x, rel_tol, abs_tol);
    const double r0 = residual_norm(a, b, x);
    std::vector<double> guess = x;
    solution(x);
    const double r1 = residual_norm(a, b, x);  // every rank alike: the whole box's rows and solution
    if (!(r1 <= std::max(r0, abs_tol))) {
      if (!fallback_) fallback_ = make_eigen_system<D>(box_, threads_);
      ++fallbacks_;
      x = guess;
      return its + fallback_->solve(a, b, x, rel_tol, abs_tol, true);
    }
    return its;
  }

 private:
  // This rank's share of the box: the points of grid index first[r] ..
  // first[r + 1] - 1 along the ranks' axis, within the box.
  void share(const SystemRanks& ranks) {
    comm_ = ranks.comm;
    axis_ = ranks.axis;
    int n = 1;
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &n);
    if (static_cast<int>(ranks.first.size()) != n + 1)
      throw std::logic_error("SystemRanks: first holds " + std::to_string(ranks.first.size()) + " indices for " +
                             std::to_string(n) + " ranks");
    for (int r = 0; r < n; ++r) {
      const int lo = std::max(box_.lo[axis_], ranks.first[r]), hi = std::min(box_.hi[axis_], ranks.first[r + 1] - 1);
      shares_.push_back({lo, hi});
    }
    const auto [lo, hi] = shares_[rank_];
    empty_ = hi < lo;
    lo_[axis_] = lo;
    hi_[axis_] = hi;
    counts_.resize(n);
    starts_.assign(n + 1, 0);
    for (int r = 0; r < n; ++r) {
      counts_[r] = static_cast<int>(share_size(r));
      starts_[r + 1] = starts_[r] + counts_[r];
    }
  }
  std::size_t share_size(int r) const {
    const auto [lo, hi] = shares_[r];
    if (hi < lo) return 0;
    std::size_t n = 1;
    for (int a = 0; a < D; ++a) n *= static_cast<std::size_t>(a == axis_ ? hi - lo + 1 : box_.hi[a] - box_.lo[a] + 1);
    return n;
  }
  // Calls f(k, q) for the k-th point of rank r's share (its box order) and
  // its index q in the whole box.
  template <class F>
  void for_share(int r, F&& f) const {
    const auto [lo, hi] = shares_[r];
    if (hi < lo) return;
    std::size_t ext[3] = {1, 1, 1}, sub[3] = {1, 1, 1}, off[3] = {0, 0, 0};
    for (int a = 0; a < D; ++a) {
      ext[a] = static_cast<std::size_t>(box_.hi[a] - box_.lo[a] + 1);
      sub[a] = a == axis_ ? static_cast<std::size_t>(hi - lo + 1) : ext[a];
      off[a] = a == axis_ ? static_cast<std::size_t>(lo - box_.lo[a]) : 0;
    }
    std::size_t k = 0;
    for (std::size_t i2 = 0; i2 < sub[2]; ++i2)
      for (std::size_t i1 = 0; i1 < sub[1]; ++i1) {
        const std::size_t row = ((i2 + off[2]) * ext[1] + i1 + off[1]) * ext[0] + off[0];
        for (std::size_t i0 = 0; i0 < sub[0]; ++i0) f(k++, row + i0);
      }
  }
  // Local rows (SystemRanks::local_rows): x holds this rank's first guess;
  // the residuals before and after the solve are hypre's b - A x over all
  // ranks (the rows' neighbours across a cut are on other ranks). A solve
  // that ended further from the solution than it started is done again by
  // the diagonally preconditioned BiCGSTAB on the whole box gathered on
  // every rank, as on one process. Returns the fallback's iterations.
  long check_local(const std::vector<double>& a, const std::vector<double>& b, std::vector<double>& x,
                   double rel_tol, double abs_tol) {
    std::vector<double> guess = x;
    const double r0 = norm_of_residual(b, guess);
    if (!empty_) check(HYPRE_StructVectorGetBoxValues(x_, lo_, hi_, x.data()), "solution");
    const double r1 = norm_of_residual(b, x);
    if (r1 <= std::max(r0, abs_tol)) return 0;
    if (!fallback_) fallback_ = make_eigen_system<D>(box_, threads_);
    ++fallbacks_;
    std::vector<double> wa(box_.size() * kSlots), wb(box_.size()), wx(box_.size());
    gather_whole(a.data(), kSlots, wa);
    gather_whole(b.data(), 1, wb);
    gather_whole(guess.data(), 1, wx);
    const long its = fallback_->solve(wa, wb, wx, rel_tol, abs_tol, true);
    for_share(rank_, [&](std::size_t k, std::size_t q) { x[k] = wx[q]; });
    return its;
  }
  // ||b - A x|| over all ranks, b and x this rank's share.
  double norm_of_residual(const std::vector<double>& b, const std::vector<double>& x) {
    if (!empty_) check(HYPRE_StructVectorSetBoxValues(r_, lo_, hi_, const_cast<double*>(x.data())), "residual's x");
    HYPRE_StructVectorAssemble(r_);  // r_ = x (x_ keeps hypre's solution)
    check(HYPRE_StructMatrixMatvec(1.0, A_, r_, 0.0, ax_), "matrix-vector product");
    std::vector<double> ax(share_size(rank_), 0.0);
    if (!empty_) check(HYPRE_StructVectorGetBoxValues(ax_, lo_, hi_, ax.data()), "matrix-vector product");
    double sum = 0;
    for (std::size_t k = 0; k < ax.size(); ++k) sum += (b[k] - ax[k]) * (b[k] - ax[k]);
    MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_DOUBLE, MPI_SUM, comm_);
    return std::sqrt(sum);
  }
  // The whole box's array (`width` values per point) on every rank from
  // every rank's share (`mine`, its box order).
  void gather_whole(const double* mine, int width, std::vector<double>& out) {
    std::vector<int> counts(counts_.size()), starts(starts_.size());
    for (std::size_t r = 0; r < counts_.size(); ++r) counts[r] = counts_[r] * width;
    for (std::size_t r = 0; r < starts_.size(); ++r) starts[r] = starts_[r] * width;
    gathered_.resize(static_cast<std::size_t>(starts.back()));
    MPI_Allgatherv(mine, counts[rank_], MPI_DOUBLE, gathered_.data(), counts.data(), starts.data(), MPI_DOUBLE,
                   comm_);
    for (int r = 0; r < static_cast<int>(shares_.size()); ++r)
      for_share(r, [&](std::size_t k, std::size_t q) {
        std::copy_n(&gathered_[(starts_[r] + k) * width], width, &out[q * width]);
      });
  }

  // This rank's values of a whole-box array (`width` per point), for hypre.
  double* mine(const std::vector<double>& all, int width, std::vector<double>& buf) const {
    if (shares_.empty() || local_) return const_cast<double*>(all.data());
    buf.resize(share_size(rank_) * width);
    for_share(rank_, [&](std::size_t k, std::size_t q) { std::copy_n(&all[q * width], width, &buf[k * width]); });
    return buf.data();
  }
  // hypre's solution onto the whole box, on every rank (each rank's share
  // sent to all: every rank ends with the same bits).
  void solution(std::vector<double>& x) {
    if (shares_.empty()) {
      check(HYPRE_StructVectorGetBoxValues(x_, lo_, hi_, x.data()), "solution");
      return;
    }
    x_mine_.resize(share_size(rank_));
    if (!empty_) check(HYPRE_StructVectorGetBoxValues(x_, lo_, hi_, x_mine_.data()), "solution");
    gather_whole(x_mine_.data(), 1, x);
  }

  // hypre's set-up of a solver allocates anew without freeing what the last
  // one built: a new hierarchy is a new solver.
  void destroy_solvers() {
    if (krylov_) HYPRE_StructBiCGSTABDestroy(krylov_);
    if (pfmg_) HYPRE_StructPFMGDestroy(pfmg_);
    krylov_ = pfmg_ = nullptr;
  }
  // Two sweeps before and after, on every level (SkipRelax 0): the packed
  // bed's void-fraction jump (a factor ~1e3 in the coefficients across a
  // cell) leaves one sweep and skipped levels at 19 BiCGSTAB iterations on
  // a 512^2 correction where these take 3. The sweeps are red-black
  // Gauss-Seidel, except for the pressure on a grid with a periodic axis:
  // there, close to singular (a closed or periodic gas without drag: the
  // diagonal exceeds the row sum only by the compressibility), the cycle
  // stopped reducing the residual (100 BiCGSTAB iterations without
  // progress on a 4 x 80 x 4 periodic box and on a 4 x 8 periodic
  // channel, unit_struct_system); weighted Jacobi takes 2-3 there. The
  // viscous systems (diagonal mf/dt) converge with red-black everywhere.
  void set_up() {
    destroy_solvers();
    const MPI_Comm comm = comm_;  // the grid's (above)
    HYPRE_StructPFMGCreate(comm, &pfmg_);
    const bool jacobi = !alone_ && (periodic_[0] || periodic_[1] || periodic_[2]);
    HYPRE_StructPFMGSetRelaxType(pfmg_, jacobi ? 1 : 2);  // weighted Jacobi, red-black Gauss-Seidel
    HYPRE_StructPFMGSetNumPreRelax(pfmg_, 2);
    HYPRE_StructPFMGSetNumPostRelax(pfmg_, 2);
    HYPRE_StructPFMGSetSkipRelax(pfmg_, 0);
    if (alone_) {
      HYPRE_StructPFMGSetMaxIter(pfmg_, 200);
      check(HYPRE_StructPFMGSetup(pfmg_, A_, b_, x_), "PFMG set-up");
    } else {
      HYPRE_StructPFMGSetMaxIter(pfmg_, 1);
      HYPRE_StructPFMGSetTol(pfmg_, 0.0);
      HYPRE_StructPFMGSetZeroGuess(pfmg_);
      HYPRE_StructBiCGSTABCreate(comm, &krylov_);
      HYPRE_StructBiCGSTABSetMaxIter(krylov_, 100);
      HYPRE_StructBiCGSTABSetPrecond(krylov_, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup, pfmg_);
      check(HYPRE_StructBiCGSTABSetup(krylov_, A_, b_, x_), "BiCGSTAB/PFMG set-up");
    }
    set_up_ = true;
  }

  // ||b - A x|| with the rows as given (periodic wrap, nothing beyond an edge).
  double residual_norm(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& x) const {
    long ext[3] = {1, 1, 1}, stride[3] = {1, 1, 1};
    for (int d = 0; d < D; ++d) ext[d] = box_.hi[d] - box_.lo[d] + 1;  // the whole box, not this rank's share
    for (int d = 1; d < 3; ++d) stride[d] = stride[d - 1] * ext[d - 1];
    const long rows = ext[1] * ext[2];  // lines along the first axis
    double sum = 0;
#pragma omp parallel for schedule(static) reduction(+ : sum) num_threads(threads_)
    for (long line = 0; line < rows; ++line) {
      const long c1 = line % ext[1], c2 = line / ext[1];
      const long c[3] = {0, c1, c2};
      // the neighbour lines across the other axes (-1: beyond an edge)
      long nb[2][2];
      for (int d = 1; d < 3; ++d)
        for (int side = 0; side < 2; ++side) {
          long o = c[d] + (side ? 1 : -1);
          if (d >= D || ((o < 0 || o >= ext[d]) && !periodic_[d])) {
            nb[d - 1][side] = -1;
            continue;
          }
          o = (o + ext[d]) % ext[d];
          nb[d - 1][side] = line * ext[0] + (o - c[d]) * stride[d];
        }
      const long base = line * ext[0];
      for (long i = 0; i < ext[0]; ++i) {
        const long q = base + i;
        const double* row = &a[static_cast<std::size_t>(q) * kSlots];
        double ax = row[0] * x[q];
        long im = i - 1, ip = i + 1;
        if (periodic_[0]) {
          im = (im + ext[0]) % ext[0];
          ip = ip % ext[0];
        }
        if (im >= 0) ax += row[1] * x[base + im];
        if (ip < ext[0]) ax += row[2] * x[base + ip];
        for (int d = 1; d < D; ++d)
          for (int side = 0; side < 2; ++side)
            if (nb[d - 1][side] >= 0) ax += row[1 + 2 * d + side] * x[nb[d - 1][side] + i];
        const double r = b[q] - ax;
        sum += r * r;
      }
    }
    return std::sqrt(sum);
  }

  StructBox<D> box_;
  int threads_;
  MPI_Comm comm_ = MPI_COMM_SELF;  // one process: the whole box; else the ranks' (SystemRanks)
  int axis_ = 0, rank_ = 0;                  // the ranks' axis; this rank in comm_
  std::vector<std::pair<int, int>> shares_;  // per rank: its grid indices along axis_ (empty: one process)
  std::vector<int> counts_, starts_;         // points per rank's share, and their offsets
  bool empty_ = false;                       // this rank's share misses the box
  bool local_ = false;                       // rows and solution of this rank's share only
  std::vector<double> a_mine_, b_mine_, x_mine_, gathered_;
  bool alone_;  // PFMG as the solver, not as BiCGSTAB's preconditioner
  std::unique_ptr<StructSystem<D>> fallback_;
  HYPRE_Int lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0};  // this rank's share of the box (all of it on one process)
  HYPRE_Int entries_[kSlots];
  HYPRE_StructGrid grid_ = nullptr;
  HYPRE_StructStencil stencil_ = nullptr;
  HYPRE_StructMatrix A_ = nullptr;
  HYPRE_StructVector b_ = nullptr, x_ = nullptr, r_ = nullptr, ax_ = nullptr;
  HYPRE_StructSolver pfmg_ = nullptr, krylov_ = nullptr;
  bool set_up_ = false;
  long fallbacks_ = 0;
  bool periodic_[3] = {false, false, false};
};

}  // namespace

template <int D>
std::unique_ptr<StructSystem<D>> make_struct_system(LinearSolverKind kind, const StructBox<D>& box, int threads,
                                                    SystemKind system, const SystemRanks& ranks) {
  if (kind == LinearSolverKind::Bicgstab) {
    if (ranks.local_rows && ranks.divided())
      throw InputError("[gas] linear_solver = \"bicgstab\" solves on one process and cannot take a gas grid "
                       "divided between MPI ranks: use \"multigrid\"");
    return make_eigen_system<D>(box, threads);
  }
  return std::make_unique<HypreSystem<D>>(box, threads, system, ranks);
}

template std::unique_ptr<StructSystem<2>> make_struct_system<2>(LinearSolverKind, const StructBox<2>&, int, SystemKind,
                                                                const SystemRanks&);
template std::unique_ptr<StructSystem<3>> make_struct_system<3>(LinearSolverKind, const StructBox<3>&, int, SystemKind,
                                                                const SystemRanks&);

}  // namespace ibdem
