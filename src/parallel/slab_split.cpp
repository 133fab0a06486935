// Slabs of equal particle count (parallel/slab_split.hpp).
#include "ibdem/parallel/slab_split.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ibdem/util/error.hpp"
#include "ibdem/util/number_text.hpp"

namespace ibdem {

int SlabSplit::owner(double s) const {
  const double lo = cut.front(), L = length();
  if (periodic) s -= L * std::floor((s - lo) / L);
  const auto it = std::upper_bound(cut.begin() + 1, cut.end() - 1, s);
  return static_cast<int>(it - (cut.begin() + 1));
}

template <int D>
int slab_axis(const Box& box, const Vec<D>& gravity) {
  int best = -1;
  const double g = norm(gravity);
  for (int a = 0; a < D; ++a) {
    const bool across = std::abs(gravity[a]) <= 1e-9 * g;  // every axis when g = 0
    if (across && (best < 0 || box.length(a) > box.length(best))) best = a;
  }
  if (best < 0)  // gravity along every axis: the longest
    for (int a = 0; a < D; ++a)
      if (best < 0 || box.length(a) > box.length(best)) best = a;
  return best;
}

template <int D>
SlabSplit balanced_slabs(const Box& box, int axis, const std::vector<Vec<D>>& x, int ranks, double min_width) {
  SlabSplit s;
  s.axis = axis;
  s.ranks = ranks;
  s.periodic = box.periodic[axis];
  const double lo = box.lower[axis], hi = box.upper[axis], L = hi - lo;
  if (ranks * min_width > L)
    throw InputError("[domain] is " + shortest(L) + " m along " + std::string(1, "xyz"[axis]) + ", too short for " +
                     std::to_string(ranks) + " slabs of at least " + shortest(min_width) +
                     " m (twice the largest particle diameter plus the skin, so that ghosts come from the neighbours "
                     "only); at most " + std::to_string(std::max(1, static_cast<int>(std::floor(L / min_width)))) +
                     " ranks fit");
  std::vector<double> c;
  c.reserve(x.size());
  for (const auto& p : x) c.push_back(std::clamp(p[axis], lo, hi));
  std::sort(c.begin(), c.end());
  s.cut.assign(ranks + 1, lo);
  s.cut[ranks] = hi;
  for (int r = 1; r < ranks; ++r) {
    // The quantile r / ranks of the coordinates (uniform cuts without particles).
    const double q = c.empty() ? lo + L * r / ranks : c[std::min(c.size() - 1, c.size() * r / ranks)];
    s.cut[r] = q;
  }
  // Widen thin slabs: each at least min_width, sweeping up then down.
  for (int r = 1; r < ranks; ++r) s.cut[r] = std::max(s.cut[r], s.cut[r - 1] + min_width);
  for (int r = ranks - 1; r >= 1; --r) s.cut[r] = std::min(s.cut[r], s.cut[r + 1] - min_width);
  return s;
}

template int slab_axis<2>(const Box&, const Vec<2>&);
template int slab_axis<3>(const Box&, const Vec<3>&);
template SlabSplit balanced_slabs<2>(const Box&, int, const std::vector<Vec<2>>&, int, double);
template SlabSplit balanced_slabs<3>(const Box&, int, const std::vector<Vec<3>>&, int, double);

std::vector<int> cells_of_slabs(const SlabSplit& split, double lower, double h, int n) {
  std::vector<int> first(split.ranks + 1, 0);
  first[split.ranks] = n;
  for (int r = 1; r < split.ranks; ++r) {  // cell i's centre lower + (i + 1/2) h >= cut[r]
    const double i = std::ceil((split.cut[r] - lower) / h - 0.5);
    first[r] = static_cast<int>(std::clamp(i, static_cast<double>(first[r - 1]), static_cast<double>(n)));
  }
  return first;
}

}  // namespace ibdem
