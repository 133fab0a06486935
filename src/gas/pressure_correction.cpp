// Steps 5-6 of the procedure: the pressure-correction equation (Eqs.
// A7-A20) for every interior cell, rows scaled by 1 / (eps_e M / RT) so
// that p' is in Pa and the diagonal is about one, solved by the scene's
// linear solver (struct_system.hpp; the system is not symmetric once
// bodies move: the a'' terms, Eqs. A12-A18).
#include <algorithm>
#include <chrono>
#include <cmath>

#include "gas_internal.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

template <int D>
long GasSolver<D>::correct_pressure() {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  constexpr int kSlots = StructSystem<D>::kSlots;  // O, then W and E of each axis
  double* val = pcoef_.data();
  std::fill(pcoef_.begin(), pcoef_.end(), 0.0);
  const double dt = s_.dt;
  const bool ibm = bodies_;
  const std::ptrdiff_t N = static_cast<std::ptrdiff_t>(cells_.size());
#pragma omp parallel for schedule(static) num_threads(s_.threads)
  for (std::ptrdiff_t r = 0; r < N; ++r) {
    const std::size_t c = cells_[r];
    const auto i = g_.coords(c);
    const double scale = 1 / (eps_[c] * k_);
    double diag = eps_[c] * k_;  // Eq. A8: d(eps_e rho)/dp
    for (int a = 0; a < D; ++a) {
      const std::ptrdiff_t sa = g_.stride[a];
      const double w = dt / g_.h[a];
      const bool per = g_.periodic[a];  // a cut is no edge either: its neighbour is on the next slab
      const bool at_lo = !per && !cut(a, 0) && i[a] == 0, at_hi = !per && !cut(a, 1) && i[a] == g_.n[a] - 1;
      // Next to an outflow face the boundary flux copies the flux below it
      // (zero gradient), so the two cancel in this cell's balance.
      if ((at_lo && bc_[2 * a].type == GasFace::Outflow) || (at_hi && bc_[2 * a + 1].type == GasFace::Outflow)) continue;
      // a'' of Eqs. A12-A18: the object's share of the face flux, alpha M/(2RT) eps_e U_obj (p_L + p_U)
      // (alpha and U_obj are read on face n of a periodic axis too: set it to face 0's values)
      auto object_term = [&](std::size_t f) {
        return ibm ? 0.25 * blend(a)[f] * (eps_[f - sa] + eps_[f]) * k_ * uobj(a)[f] : 0.0;
      };
      // Lower face: G = G* - c (p'_O - p'_W) + e (p'_W + p'_O), enters with -dt/h.
      if (!at_lo || bc_[2 * a].type == GasFace::Pressure) {
        const double cf = dfac_[a][c], e = object_term(c);
        if (at_lo)
          diag += 2 * w * cf;  // fixed pressure on the face: p'_W = -p'_O
        else {
          diag += w * (cf - e);                                  // a'_W of Eq. A11 in a_O (Eq. A19)
          val[r * kSlots + 1 + 2 * a] += scale * w * (-cf - e);  // a'_W + a''_W
        }
      }
      // Upper face: G = G* - c (p'_E - p'_O) + e (p'_O + p'_E), enters with +dt/h.
      if (!at_hi || bc_[2 * a + 1].type == GasFace::Pressure) {
        const std::size_t f = c + sa;
        const double cf = dfac_[a][f], e = object_term(f);
        if (at_hi)
          diag += 2 * w * cf;
        else {
          diag += w * (cf + e);                                  // a'_E of Eq. A13 in a_O
          val[r * kSlots + 2 + 2 * a] += scale * w * (-cf + e);  // a'_E + a''_E
        }
      }
    }
    val[r * kSlots] += scale * diag;
    prhs_[r] = -resid_[c] * scale;  // b of Eq. A20, in Pa
  }
  const auto t1 = Clock::now();
  tm_.assembly += std::chrono::duration<double>(t1 - t0).count();

  double bnorm = 0;
  for (double v : prhs_) bnorm += v * v;
  sum_ranks(&bnorm, 1);
  bnorm = std::sqrt(bnorm);
  const double cells = domain_cells_;
  long iters = 0;
  if (bnorm > 0) {
    // Solve to linear_tolerance x the SIMPLE tolerance, in Pa, per cell
    // (rms), and by at least a factor 100 (0.4's bound): the SIMPLE loop's
    // next correction takes up what one solve leaves.
    const double target = s_.linear_tolerance * s_.tolerance * s_.pressure * std::sqrt(cells);
    const bool first = stats_.iterations == 0;
    // The first correction of a step starts from the last step's and builds
    // the multigrid hierarchy anew; the others start from zero and reuse it.
    if (first) psol_ = pwarm_;
    else std::fill(psol_.begin(), psol_.end(), 0.0);
    const double roundoff = 1e-14 * s_.pressure * std::sqrt(cells);
    iters = psys_->solve(pcoef_, prhs_, psol_, std::clamp(target / bnorm, 1e-14, 1e-2), roundoff, first);
    bool finite = true;
    for (double v : psol_) finite = finite && std::isfinite(v);
    if (!(max_ranks(finite ? 0.0 : 1.0) == 0))
      throw RunError("gas step " + std::to_string(steps_ + 1) +
                     ": the pressure-correction solve (Eq. A10) gave non-finite values");
    if (first) pwarm_ = psol_;
    for (std::ptrdiff_t r = 0; r < N; ++r) {  // Eq. A5
      pstar_[cells_[r]] += psol_[r];
      dp_[cells_[r]] += psol_[r];
    }
    fill_cell_ghosts(pstar_, true);
    fill_cell_ghosts(dp_, true, &dp0_);
  }
  tm_.linear += std::chrono::duration<double>(Clock::now() - t1).count();
  return iters;
}

template long GasSolver<2>::correct_pressure();
template long GasSolver<3>::correct_pressure();

}  // namespace ibdem
