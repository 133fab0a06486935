#pragma once
// Random non-overlapping particle sets for the tests.
#include <random>

#include "ibdem/dem/particles.hpp"
#include "ibdem/dem/neighbor_list.hpp"

namespace ibdem::test {

// n spheres with radii in [r_min, r_max] placed at random without overlap
// (minimum image on periodic axes), with random velocities of scale v.
template <int D>
Particles<D> random_particles(const Box& box, std::size_t n, double r_min, double r_max, double v,
                              std::uint64_t seed, double density = 2500) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, v);
  Particles<D> p;
  while (p.size() < n) {
    const double r = r_min + (r_max - r_min) * u(rng);
    Vec<D> x;
    for (int k = 0; k < D; ++k) {
      const double lo = box.lower[k] + (box.periodic[k] ? 0 : r), hi = box.upper[k] - (box.periodic[k] ? 0 : r);
      x[k] = lo + (hi - lo) * u(rng);
    }
    bool ok = true;
    for (std::size_t j = 0; j < p.size() && ok; ++j) {
      Vec<D> d = p.x[j] - x;
      for (int k = 0; k < D; ++k)
        if (box.periodic[k]) d[k] -= box.length(k) * std::round(d[k] / box.length(k));
      ok = dot(d, d) >= (r + p.radius[j]) * (r + p.radius[j]);
    }
    if (!ok) continue;
    Vec<D> vel;
    for (int k = 0; k < D; ++k) vel[k] = g(rng);
    p.add(x, vel, spin_zero<D>(), r, density, 0, static_cast<std::int64_t>(p.size()));
  }
  return p;
}

}  // namespace ibdem::test
