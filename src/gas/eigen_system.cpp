// The "bicgstab" linear solver (struct_system.hpp): the box's stencil as an
// Eigen sparse matrix, BiCGSTAB with a diagonal preconditioner.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include "ibdem/gas/struct_system.hpp"

namespace ibdem {

namespace {

template <int D>
class EigenSystem final : public StructSystem<D> {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  static constexpr int kSlots = StructSystem<D>::kSlots;

  EigenSystem(const StructBox<D>& box, int threads) : threads_(threads) {
    const std::size_t n = box.size();
    auto neighbor = [&](std::size_t r, int a, int dir) { return box.neighbor(r, a, dir); };
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(n * kSlots);
    for (std::size_t r = 0; r < n; ++r) {
      t.emplace_back(static_cast<int>(r), static_cast<int>(r), 0.0);
      for (int a = 0; a < D; ++a)
        for (int dir : {-1, 1})
          if (long o = neighbor(r, a, dir); o >= 0) t.emplace_back(static_cast<int>(r), static_cast<int>(o), 0.0);
    }
    A_.resize(static_cast<int>(n), static_cast<int>(n));
    A_.setFromTriplets(t.begin(), t.end());
    A_.makeCompressed();
    pos_.assign(n * kSlots, -1);
    for (std::size_t r = 0; r < n; ++r) {
      pos_[r * kSlots] = &A_.coeffRef(static_cast<int>(r), static_cast<int>(r)) - A_.valuePtr();
      for (int a = 0; a < D; ++a)
        for (int k = 0; k < 2; ++k)
          if (long o = neighbor(r, a, k ? 1 : -1); o >= 0)
            pos_[r * kSlots + 1 + 2 * a + k] = &A_.coeffRef(static_cast<int>(r), static_cast<int>(o)) - A_.valuePtr();
    }
    solver_.setMaxIterations(20000);
  }

  long solve(const std::vector<double>& a, const std::vector<double>& b, std::vector<double>& x, double rel_tol,
             double abs_tol, bool) override {
    double* val = A_.valuePtr();
    std::fill(val, val + A_.nonZeros(), 0.0);
    for (std::size_t k = 0; k < pos_.size(); ++k)
      if (pos_[k] >= 0) val[pos_[k]] += a[k];
    const Eigen::Index n = static_cast<Eigen::Index>(b.size());
    const Eigen::Map<const Eigen::VectorXd> bv(b.data(), n);
    Eigen::Map<Eigen::VectorXd> xv(x.data(), n);
    const double bnorm = bv.norm();
    solver_.setTolerance(bnorm > 0 ? std::max(rel_tol, abs_tol / bnorm) : rel_tol);
    Eigen::setNbThreads(threads_);  // Eigen's own OpenMP: the run's --threads, not every core
    solver_.compute(A_);
    const Eigen::VectorXd guess = xv;
    xv = solver_.solveWithGuess(bv, guess);
    return static_cast<long>(solver_.iterations());
  }

 private:
  int threads_;
  Matrix A_;
  std::vector<std::ptrdiff_t> pos_;  // offset in A's values of each (row, slot); -1: none
  Eigen::BiCGSTAB<Matrix, Eigen::DiagonalPreconditioner<double>> solver_;
};

}  // namespace

template <int D>
std::unique_ptr<StructSystem<D>> make_eigen_system(const StructBox<D>& box, int threads) {
  return std::make_unique<EigenSystem<D>>(box, threads);
}

template std::unique_ptr<StructSystem<2>> make_eigen_system<2>(const StructBox<2>&, int);
template std::unique_ptr<StructSystem<3>> make_eigen_system<3>(const StructBox<3>&, int);

}  // namespace ibdem
