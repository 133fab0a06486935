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
Simulation<D>::Simulation(const Scene& s, int threads) : s_(s), rng_(s.seed) {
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

template class Simulation<2>;
template class Simulation<3>;

}  // namespace ibdem
