// Gas solver scaling: time per gas step, SIMPLE iterations, pressure-solve
// and viscous-predictor iterations, time per unknown and iteration, and
// the process's peak memory, for 2-D grids 64^2..512^2 and 3-D grids
// 32^3..128^3 of the same physical box (a column 12.8 mm wide, a packed
// lower half with the paper's drag, gas entering at 0.05 m/s at the
// bottom, leaving at the top). Prints medians over the timed steps.
//
//   build/bench/ibdem_gas_bench [--max2d 512] [--max3d 128] [--steps 10] [--threads N]
//                               [--solver multigrid|bicgstab] [--viscous implicit|explicit]
//                               [--only2d N | --only3d N]   (one grid: its own peak memory)
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "ibdem/coupling/drag/di_felice.hpp"
#include "ibdem/gas/gas_solver.hpp"
#include "ibdem/scene/loader.hpp"

using namespace ibdem;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

template <int D>
void run(int n, int steps, int threads, LinearSolverKind solver, bool implicit) {
  const double L = 0.0128;
  std::array<int, D> cells{};
  std::array<double, D> lo{}, hi{};
  std::array<bool, D> per{};
  for (int a = 0; a < D; ++a) {
    cells[a] = n;
    hi[a] = L;
    per[a] = a != 1;  // periodic sides, y vertical
  }
  GasGrid<D> g(cells, lo, hi, per, 1e-4);
  std::array<GasBoundary, 2 * D> bc{};
  bc[2].type = GasFace::MassInflow;
  bc[2].velocity = 0.05;
  bc[3].type = GasFace::Outflow;
  GasSettings s = gas_defaults();
  s.linear_solver = solver;
  s.implicit_viscous = implicit;
  s.dt = 5e-6;
  s.gravity = {0, -9.81, 0};
  s.threads = threads;
  GasSolver<D> gas(g, s, bc);
  // A packed lower half: eps 0.4-0.5 at random, the paper's particles' drag.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.4, 0.5);
  std::vector<double> eps(g.total, 1.0);
  for (std::size_t c : gas.interior_cells())
    if (g.coords(c)[1] < n / 2) eps[c] = u(rng);
  gas.initialize(eps);
  const double d = 100e-6, vp = M_PI / 6 * d * d * d;
  FaceFields<D> B, S;
  for (int a = 0; a < D; ++a) {
    B[a].assign(g.total, 0.0);
    S[a].assign(g.total, 0.0);
    for (std::size_t f : gas.solved_faces(a)) {
      const double e = 0.5 * (eps[f] + eps[f - g.stride[a]]);
      if (e >= 1) continue;
      const double np = (1 - e) / vp;  // particles per volume
      B[a][f] = np * drag::DiFelice::beta(1.2, 1.8e-5, d, e, 0.05 / e);
    }
  }
  const GasStepInput<D> in{&eps, &B, &S};
  for (int k = 0; k < 3; ++k) gas.step(in);  // warm up (start-up transient)
  std::vector<double> ms, simple, lin, visc, ns_per;
  const GasTimings t0 = gas.timings();
  for (int k = 0; k < steps; ++k) {
    const auto a = std::chrono::steady_clock::now();
    const GasTimings before = gas.timings();
    const GasStepStats st = gas.step(in);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    ms.push_back(1e3 * sec);
    simple.push_back(st.iterations);
    lin.push_back(static_cast<double>(st.linear_iterations));
    visc.push_back(static_cast<double>(st.viscous_iterations));
    const double lin_sec = gas.timings().linear - before.linear;
    if (st.linear_iterations > 0)
      ns_per.push_back(1e9 * lin_sec / (static_cast<double>(st.linear_iterations) * static_cast<double>(g.cells)));
  }
  const GasTimings t1 = gas.timings();
  const double tot = (t1.momentum - t0.momentum) + (t1.assembly - t0.assembly) + (t1.linear - t0.linear) +
                     (t1.update - t0.update);
  char grid[32];
  if (D == 2)
    std::snprintf(grid, sizeof grid, "%d^2", n);
  else
    std::snprintf(grid, sizeof grid, "%d^3", n);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("%-7s %9zu %11.2f %8.1f %9.0f %9.0f %12.2f %9.0f%% %9.0f%% %8.0f%% %8.0f%% %9.0f\n", grid, g.cells,
              median(ms), median(simple), median(lin), median(visc), median(ns_per),
              100 * (t1.momentum - t0.momentum) / tot, 100 * (t1.assembly - t0.assembly) / tot,
              100 * (t1.linear - t0.linear) / tot, 100 * (t1.update - t0.update) / tot, ru.ru_maxrss / 1024.0);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int max2 = 512, max3 = 128, steps = 10, threads = omp_get_num_procs(), only2 = 0, only3 = 0;
  LinearSolverKind solver = LinearSolverKind::Multigrid;
  bool implicit = false;  // the scene default
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--max2d") max2 = std::atoi(v.c_str());
    else if (k == "--max3d") max3 = std::atoi(v.c_str());
    else if (k == "--steps") steps = std::atoi(v.c_str());
    else if (k == "--threads") threads = std::atoi(v.c_str());
    else if (k == "--only2d") only2 = std::atoi(v.c_str());
    else if (k == "--only3d") only3 = std::atoi(v.c_str());
    else if (k == "--solver" && (v == "multigrid" || v == "bicgstab"))
      solver = v == "multigrid" ? LinearSolverKind::Multigrid : LinearSolverKind::Bicgstab;
    else if (k == "--viscous" && (v == "implicit" || v == "explicit")) implicit = v == "implicit";
    else {
      std::fprintf(stderr, "usage: %s [--max2d N] [--max3d N] [--steps N] [--threads N] [--solver multigrid|bicgstab] "
                           "[--viscous implicit|explicit] [--only2d N | --only3d N]\n", argv[0]);
      return 2;
    }
  }
  std::printf("gas step scaling: box 12.8 mm, dt 5e-6 s, packed lower half, inflow 0.05 m/s; %d threads, %d timed steps"
              " (medians); pressure solver %s, viscous %s\n", threads, steps,
              solver == LinearSolverKind::Multigrid ? "multigrid" : "bicgstab", implicit ? "implicit" : "explicit");
  std::printf("%-7s %9s %11s %8s %9s %9s %12s %10s %10s %9s %9s %9s\n", "grid", "cells", "ms/step", "SIMPLE", "pressure",
              "viscous", "ns/unk/iter", "momentum", "assembly", "linear", "update", "peak MiB");
  if (only2 || only3) {
    if (only2) run<2>(only2, steps, threads, solver, implicit);
    if (only3) run<3>(only3, steps, threads, solver, implicit);
    return 0;
  }
  for (int n = 64; n <= max2; n *= 2) run<2>(n, steps, threads, solver, implicit);
  for (int n = 32; n <= max3; n *= 2) run<3>(n, steps, threads, solver, implicit);
}
