#include "ibdem/app/rank_plan.hpp"

#include <algorithm>
#include <sstream>

#include "ibdem/gas/grid.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

Box scene_box(const Scene& s) {
  Box box;
  box.lower = s.lower;
  box.upper = s.upper;
  box.periodic = s.periodic;
  return box;
}

template <int D>
RankPlan plan_rank_slabs(const Scene& s, const Particles<D>& p, int n) {
  const Box box = scene_box(s);
  Vec<D> g;
  for (int k = 0; k < D; ++k) g[k] = s.gravity[k];
  const int axis = slab_axis<D>(box, g);
  RankPlan plan;
  std::ostringstream d;
  if (s.species.empty()) {
    if (!s.gas) throw InputError(s.file + ": a scene without particles or gas has nothing to share between MPI ranks");
    // The gas alone: nothing to balance but the cells; slabs of equal cell
    // counts along the axis a bed would be cut along.
    const int cells = s.gas->cells[axis];
    constexpr int kPlanes = GasGrid<D>::kGhost;  // a halo one rank deep
    if (cells < kPlanes * n)
      throw InputError(s.file + ": [gas] cells has " + std::to_string(cells) + " along " + "xyz"[axis] +
                       ", too few for " + std::to_string(n) + " MPI ranks (each needs " + std::to_string(kPlanes) +
                       " planes of cells): at most " + std::to_string(cells / kPlanes));
    SlabSplit& split = plan.split;
    split.axis = axis;
    split.ranks = n;
    split.periodic = s.periodic[axis];
    const double h = (s.upper[axis] - s.lower[axis]) / cells;
    for (int r = 0; r <= n; ++r) split.cut.push_back(r == n ? s.upper[axis] : s.lower[axis] + (r * cells / n) * h);
    d << n << " MPI ranks, the gas alone: the grid divided into slabs along " << "xyz"[axis] << ": cells";
    for (int f : cells_of_slabs(split, s.lower[axis], h, cells)) d << " " << f;
    plan.said = d.str();
    return plan;
  }
  double rmin = 1e300, rmax = 0;
  for (double r : p.radius) rmin = std::min(rmin, r), rmax = std::max(rmax, r);
  const double ghost = 2 * rmax + s.dem.skin * rmin;  // the pair cut-off of the neighbor list
  try {
    plan.split = balanced_slabs<D>(box, axis, p.x, n, 2 * ghost);
  } catch (const InputError& e) {
    throw InputError(s.file + ": " + e.what());
  }
  d << n << " MPI ranks, slabs along " << "xyz"[axis] << " cut at equal particle counts (each at least " << 2 * ghost
    << " m): cuts";
  for (double c : plan.split.cut) d << " " << c;
  plan.said = d.str();  // the run adds the counts once the DEM has its slabs
  return plan;
}

template RankPlan plan_rank_slabs<2>(const Scene&, const Particles<2>&, int);
template RankPlan plan_rank_slabs<3>(const Scene&, const Particles<3>&, int);

}  // namespace ibdem
