#include "ibdem/app/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "ibdem/dem/insertion.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

std::vector<FlatWall> domain_walls(const Scene& s) {
  std::vector<FlatWall> w;
  for (int k = 0; k < s.dimensions; ++k)
    if (!s.periodic[k]) {
      w.push_back({k, -1, s.lower[k]});
      w.push_back({k, +1, s.upper[k]});
    }
  return w;
}

template <int D>
Simulation<D>::Simulation(const Scene& s, int threads) : s_(s), rng_(s.seed), threads_(threads) {
  Particles<D> p;
  create_particles<D>(s, rng_, p);
  dt_ = resolve_dem_time_step(s);
  Box box;
  box.lower = s.lower;
  box.upper = s.upper;
  box.periodic = s.periodic;
  double rmin = 1e300;
  for (double r : p.radius) rmin = std::min(rmin, r);
  DemSettings ds;
  ds.dt = dt_;
  ds.skin = s.dem.skin * rmin;
  ds.sort_interval = s.dem.sort_interval;
  ds.max_overlap = s.dem.max_overlap;
  ds.threads = threads;
  Vec<D> g;
  for (int k = 0; k < D; ++k) g[k] = s.gravity[k];
  dem_ = std::make_unique<DemSolver<D>>(std::move(p), MaterialTable(s), box, domain_walls(s), s.wall_material, g, ds);
  bool any_settle = std::any_of(s.species.begin(), s.species.end(), [](const SpeciesSpec& sp) { return sp.settle; });
  if (any_settle) settle();
  assign_bands();
  if (s.gas) make_gas();
}

template <int D>
GasGrid<D> gas_grid(const Scene& s, double mean_diameter) {
  std::array<int, D> n{};
  std::array<double, D> lo{}, hi{};
  std::array<bool, D> per{};
  for (int a = 0; a < D; ++a) {
    n[a] = s.gas->cells[a];
    lo[a] = s.lower[a];
    hi[a] = s.upper[a];
    per[a] = s.periodic[a];
  }
  return GasGrid<D>(n, lo, hi, per, s.depth.value_or(mean_diameter));
}

template <int D>
void Simulation<D>::make_gas() {
  const GasSpec& gs = *s_.gas;
  auto& p = dem_->particles();
  double dsum = 0;
  for (double r : p.radius) dsum += 2 * r;
  const double dmean = p.size() ? dsum / p.size() : 0;
  GasGrid<D> grid = gas_grid<D>(s_, dmean);
  GasSettings gset;
  sub_ = gas_substeps(s_, dt_);
  gset.dt = sub_ * dt_;
  gset.temperature = gs.temperature;
  gset.molar_mass = gs.molar_mass;
  gset.viscosity = gs.viscosity;
  gset.bulk_viscosity = gs.bulk_viscosity;
  gset.pressure = gs.pressure;
  gset.tolerance = gs.tolerance;
  gset.max_iterations = gs.max_iterations;
  for (int a = 0; a < 3; ++a) gset.gravity[a] = s_.gravity[a];
  gset.vertical_axis = s_.vertical_axis();
  if (gs.has_drive) {
    gset.drive_axis = gs.drive_axis;
    gset.drive_velocity = gs.drive_superficial_velocity;
  }
  gset.threads = threads_;
  std::array<GasBoundary, 2 * D> bc{};
  for (int f = 0; f < 2 * D; ++f) {
    bc[f].type = gas_face_type(gs.boundaries[f].type);
    bc[f].velocity = gs.boundaries[f].velocity;
    bc[f].ramp_time = gs.boundaries[f].ramp_time;
    bc[f].pressure = gs.boundaries[f].pressure;
    for (int a = 0; a < 3; ++a) bc[f].wall_velocity[a] = gs.boundaries[f].wall_velocity[a];
  }
  gas_ = std::make_unique<GasSolver<D>>(grid, gset, bc);
  coupling_ = std::make_unique<GasParticleCoupling<D>>(grid);
  // The gas at rest over the (settled) bed, and the forces it exerts.
  gas_->initialize(coupling_->void_fraction(p));
  coupling_->deposit_drag(p, *gas_);
  coupling_->particle_forces(p, *gas_, dem_->external_force());
}

template <int D>
int Simulation<D>::advance() {
  if (!gas_) {
    dem_->step();  // 1. particles (Eqs. 1-2)
    return 1;
  }
  using Clock = std::chrono::steady_clock;
  for (int k = 0; k < sub_; ++k) dem_->step();  // 1. particles, the gas's force held
  auto& p = dem_->particles();
  auto t0 = Clock::now();
  const auto& eps = coupling_->void_fraction(p);  // 3. void fractions (Eqs. 14, 20)
  coupling_->deposit_drag(p, *gas_);             //    drag coefficients (Eqs. 5, 11)
  auto t1 = Clock::now();
  const GasStepStats& st = gas_->step(eps);        // 4-9. the gas (Eqs. 18-22, A1-A20)
  auto t2 = Clock::now();
  coupling_->particle_forces(p, *gas_, dem_->external_force());  // Eq. 3 for the next steps
  auto t3 = Clock::now();
  auto& g = gas_stats_;
  ++g.steps;
  g.simple_iterations += static_cast<std::uint64_t>(st.iterations);
  g.linear_iterations += static_cast<std::uint64_t>(st.linear_iterations);
  g.max_simple_iterations = std::max(g.max_simple_iterations, st.iterations);
  g.max_residual = std::max(g.max_residual, st.residual);
  g.max_cfl = std::max(g.max_cfl, st.max_cfl);
  if (st.residual > gas_->settings().tolerance) ++g.unconverged;
  g.coupling_seconds += std::chrono::duration<double>((t1 - t0) + (t3 - t2)).count();
  g.gas_seconds += std::chrono::duration<double>(t2 - t1).count();
  return sub_;
}

template <int D>
void Simulation<D>::settle() {
  const auto t0 = std::chrono::steady_clock::now();
  const int vert = s_.vertical_axis();
  const double g = std::abs(s_.gravity[vert]);
  if (g <= 0) {
    setup_.settled = false;
    return;
  }
  // Not before the free-fall time over the insertion height has passed.
  double h = 0;
  for (const auto& sp : s_.species)
    if (sp.has_insert) h = std::max(h, sp.insert_upper[vert] - sp.insert_lower[vert]);
  const double t_min = std::sqrt(2 * h / g);
  const std::uint64_t check_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(1e-4 / dt_));
  const std::uint64_t max_steps = static_cast<std::uint64_t>(s_.dem.settle_max_time / dt_);
  auto& p = dem_->particles();
  std::uint64_t n = 0;
  setup_.settled = false;
  while (n < max_steps) {
    dem_->step();
    ++n;
    if (n % check_every == 0 && n * dt_ >= t_min) {
      double v2 = 0;
      for (const auto& v : p.v) v2 += dot(v, v);
      if (std::sqrt(v2 / p.size()) < s_.dem.settle_speed) {
        setup_.settled = true;
        break;
      }
    }
  }
  for (auto& v : p.v) v = Vec<D>::zero();
  for (auto& w : p.w) w = spin_zero<D>();
  dem_->compute_forces();
  dem_->reset_timings();  // the run's timings start at t = 0; settling is "setup"
  setup_.settle_steps = n;
  setup_.settle_time = n * dt_;
  setup_.settle_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <int D>
void Simulation<D>::assign_bands() {
  auto& p = dem_->particles();
  const int vert = s_.vertical_axis();
  double lo = 1e300, hi = -1e300;
  for (const auto& x : p.x) {
    lo = std::min(lo, x[vert]);
    hi = std::max(hi, x[vert]);
  }
  const int nb = s_.render.bands;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double f = hi > lo ? (p.x[i][vert] - lo) / (hi - lo) : 0.0;
    p.band[i] = std::min(nb - 1, static_cast<int>(f * nb));
  }
}

template GasGrid<2> gas_grid<2>(const Scene&, double);
template GasGrid<3> gas_grid<3>(const Scene&, double);
template class Simulation<2>;
template class Simulation<3>;

}  // namespace ibdem
