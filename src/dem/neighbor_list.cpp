#include "ibdem/dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ibdem/util/error.hpp"

namespace ibdem {

template <int D>
void NeighborList<D>::configure(const Box& box, double max_radius, double skin, std::size_t expected_particles) {
  box_ = box;
  skin_ = skin;
  cell_ = 2.0 * max_radius + skin;
  for (int k = 0; k < 3; ++k) {
    nc_[k] = 1;
    len_[k] = box.length(k);
  }
  for (unsigned code = 0; code < shifts_.size(); ++code)
    for (int k = 0; k < D; ++k) shifts_[code][k] = (static_cast<int>((code >> (2 * k)) & 3u) - 1) * len_[k];
  // Cells no smaller than the cut-off; a sparse box gets larger cells so
  // that the cell count stays near the particle count.
  double cell = cell_;
  for (;;) {
    double total = 1;
    for (int k = 0; k < D; ++k) total *= std::max(1.0, std::floor(box.length(k) / cell));
    if (total <= std::max<double>(4096, 4.0 * expected_particles)) break;
    cell *= 1.25;
  }
  for (int k = 0; k < D; ++k) {
    nc_[k] = std::max(1, static_cast<int>(std::floor(box.length(k) / cell)));
    // A periodic axis needs three cells for the minimum image; keep them
    // whenever the cut-off allows, however sparse the box.
    if (box.periodic[k]) nc_[k] = std::max(nc_[k], std::min(3, static_cast<int>(std::floor(box.length(k) / cell_))));
    if (box.periodic[k] && nc_[k] < 3)
      throw InputError(std::string("[domain] periodic axis ") + "xyz"[k] + " is " + std::to_string(box.length(k)) +
                       " m long, less than three particle diameters plus skin (" + std::to_string(3 * cell_) +
                       " m); make the domain longer or the axis non-periodic");
  }
}

template <int D>
int NeighborList<D>::cell_of(const Vec<D>& x) const {
  int c = 0;
  for (int k = D - 1; k >= 0; --k) {
    int ck = static_cast<int>((x[k] - box_.lower[k]) / len_[k] * nc_[k]);
    ck = std::clamp(ck, 0, nc_[k] - 1);
    c = c * nc_[k] + ck;
  }
  return c;
}

template <int D>
void NeighborList<D>::wrap(Particles<D>& p) const {
  for (int k = 0; k < D; ++k) {
    if (!box_.periodic[k]) continue;
    const double lo = box_.lower[k], L = len_[k];
    for (auto& x : p.x) {
      if (x[k] < lo || x[k] >= lo + L) {
        x[k] -= L * std::floor((x[k] - lo) / L);
        if (x[k] >= lo + L) x[k] -= L;  // round-off at the upper edge
      }
    }
  }
}

template <int D>
std::vector<std::uint32_t> NeighborList<D>::cell_order(Particles<D>& p) {
  wrap(p);
  const std::size_t n = p.size();
  int ncell = 1;
  for (int k = 0; k < D; ++k) ncell *= nc_[k];
  std::vector<std::uint32_t> count(ncell + 1, 0), order(n);
  std::vector<int> cell(n);
  for (std::size_t i = 0; i < n; ++i) ++count[(cell[i] = cell_of(p.x[i])) + 1];
  for (int c = 0; c < ncell; ++c) count[c + 1] += count[c];
  for (std::size_t i = 0; i < n; ++i) order[count[cell[i]]++] = static_cast<std::uint32_t>(i);
  return order;
}

template <int D>
void NeighborList<D>::build(Particles<D>& p) {
  wrap(p);
  const std::size_t n = p.size();
  int ncell = 1;
  for (int k = 0; k < D; ++k) ncell *= nc_[k];
  cell_start_.assign(ncell + 1, 0);
  cell_items_.resize(n);
  std::vector<int> cell(n);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[(cell[i] = cell_of(p.x[i])) + 1];
  for (int c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items_[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Half stencil: the neighbor cells with a lexicographically positive offset.
  std::vector<std::array<int, 3>> stencil;
  for (int dz = (D == 3 ? -1 : 0); dz <= (D == 3 ? 1 : 0); ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        std::array<int, 3> o{dx, dy, dz};
        int first = 0;
        for (int k = 2; k >= 0; --k)
          if (o[k] != 0) { first = o[k]; break; }
        if (first > 0) stencil.push_back(o);
      }

  offset.assign(n + 1, 0);
  partner.clear();
  shift.clear();
  std::array<int, 3> ci{0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec<D> xi = p.x[i];
    const double ri = p.radius[i];
    int c = cell[i];
    for (int k = 0; k < D; ++k) { ci[k] = c % nc_[k]; c /= nc_[k]; }
    auto consider = [&](std::uint32_t j, const Vec<D>& s, std::uint8_t code) {
      Vec<D> d = p.x[j] + s - xi;
      const double cut = ri + p.radius[j] + skin_;
      if (dot(d, d) < cut * cut) {
        partner.push_back(j);
        shift.push_back(code);
      }
    };
    // Own cell: partners after i in the cell.
    for (std::uint32_t q = cell_start_[cell[i]]; q < cell_start_[cell[i] + 1]; ++q) {
      std::uint32_t j = cell_items_[q];
      if (j > i) consider(j, Vec<D>::zero(), 0b010101);
    }
    for (const auto& o : stencil) {
      int cj = 0;
      std::uint8_t code = 0;
      Vec<D> s = Vec<D>::zero();
      bool skip = false;
      for (int k = D - 1; k >= 0; --k) {
        int a = ci[k] + o[k];
        int image = 1;
        if (a < 0 || a >= nc_[k]) {
          if (!box_.periodic[k]) { skip = true; break; }
          image = a < 0 ? 0 : 2;
          a = a < 0 ? a + nc_[k] : a - nc_[k];
          s[k] = (image - 1) * len_[k];
        }
        cj = cj * nc_[k] + a;
        code |= static_cast<std::uint8_t>(image << (2 * k));
      }
      if (skip) continue;
      for (std::uint32_t q = cell_start_[cj]; q < cell_start_[cj + 1]; ++q) consider(cell_items_[q], s, code);
    }
    offset[i + 1] = static_cast<std::uint32_t>(partner.size());
  }
  x_build_ = p.x;
  ++builds_;
}

template <int D>
void NeighborList<D>::keep_owned_first(std::size_t n_own) {
  const std::size_t n = offset.size() - 1;
  // The image of the partner seen from the other side: -L <-> +L per axis.
  auto inverse = [](std::uint8_t code) {
    std::uint8_t c = 0;
    for (int k = 0; k < 3; ++k) c |= static_cast<std::uint8_t>((2 - ((code >> (2 * k)) & 3u)) << (2 * k));
    return c;
  };
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) {
      const std::uint32_t j = partner[k];
      if (i < n_own) ++start[i + 1];
      else if (j < n_own) ++start[j + 1];
    }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1), new_partner(start[n]);
  std::vector<std::uint8_t> new_shift(start[n]);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) {
      const std::uint32_t j = partner[k];
      if (i < n_own) {
        new_partner[fill[i]] = j;
        new_shift[fill[i]++] = shift[k];
      } else if (j < n_own) {
        new_partner[fill[j]] = static_cast<std::uint32_t>(i);
        new_shift[fill[j]++] = inverse(shift[k]);
      }
    }
  offset.swap(start);
  partner.swap(new_partner);
  shift.swap(new_shift);
}

template class NeighborList<2>;
template class NeighborList<3>;

}  // namespace ibdem
