// Static refusals shared by `run` (before settling) and `check`
// (static_checks.hpp).
#include "ibdem/app/static_checks.hpp"

#include <unistd.h>

#include <cmath>
#include <sstream>

#include "ibdem/probes/probe.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

double memory_estimate(const Scene& s, std::size_t n_particles) {
  double cells = 0;
  if (s.gas) {
    cells = 1;
    for (int k = 0; k < s.dimensions; ++k) cells *= s.gas->cells[k];
  }
  return 1.2 * (550.0 * static_cast<double>(n_particles) + 770.0 * cells);
}

double machine_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

void refuse_memory(const Scene& s) {
  std::size_t n = 0;
  for (const auto& sp : s.species) n += static_cast<std::size_t>(sp.count);
  const double need = memory_estimate(s, n), have = machine_memory();
  if (have > 0 && need > have) {
    std::ostringstream m;
    m << s.file << ": this scene needs about " << need / 1e9 << " GB (" << n << " particles"
      << (s.gas ? " and the [gas] cells" : "") << "; 0.55 kB per particle, 0.77 kB per gas cell) and this machine has "
      << have / 1e9 << " GB; lower [[particles]] count or [gas] cells, or run on a larger machine";
    throw InputError(m.str());
  }
}

template <int D>
void refuse_static(const Scene& s, std::size_t n_particles) {
  make_particle_probes<D>(s, n_particles);  // throws for an id beyond the count
}

template <int D>
void refuse_filling_bodies(const Scene& s, const std::vector<RigidBody<D>>& bodies, const PeriodicFrame<D>& frame) {
  // A body whose solid covers the whole domain (a surface read inverted, a
  // box larger than the domain): nothing could move. Sampled on a lattice
  // of 24^D points at the cell-like centres.
  for (const auto& b : bodies) {
    const int n = 24;
    std::size_t inside = 0, total = 0;
    std::array<int, 3> i{};
    for (i[2] = 0; i[2] < (D == 3 ? n : 1); ++i[2])
      for (i[1] = 0; i[1] < n; ++i[1])
        for (i[0] = 0; i[0] < n; ++i[0]) {
          Vec<D> x;
          for (int a = 0; a < D; ++a) x[a] = s.lower[a] + (i[a] + 0.5) / n * (s.upper[a] - s.lower[a]);
          inside += b.distance(frame.image_of(b, x), nullptr) < 0;
          ++total;
        }
    if (inside == total)
      throw InputError(s.file + ": [[bodies]] \"" + b.name() +
                       "\" fills the whole domain (every one of " + std::to_string(total) +
                       " sample points lies inside its solid): a surface read inside out (see invert), a body "
                       "larger than the domain, or a wrong position or scale");
  }
}

template void refuse_static<2>(const Scene&, std::size_t);
template void refuse_static<3>(const Scene&, std::size_t);
template void refuse_filling_bodies<2>(const Scene&, const std::vector<RigidBody<2>>&, const PeriodicFrame<2>&);
template void refuse_filling_bodies<3>(const Scene&, const std::vector<RigidBody<3>>&, const PeriodicFrame<3>&);

}  // namespace ibdem
