// The narrow-band distance grid of distance_grid.hpp.
#include "ibdem/geometry/distance_grid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "ibdem/util/error.hpp"
#include "local_distance.hpp"

namespace ibdem {

namespace {
constexpr std::size_t kMaxBlocks = std::size_t{1} << 26;  // 512 MB of block table and centre distances
}

DistanceGrid::DistanceGrid(std::shared_ptr<const SolidShape> exact, double spacing, double band, int dimensions,
                           const Vec<3>& crop_lower, const Vec<3>& crop_upper)
    : exact_(std::move(exact)), h_(spacing), inv_h_(1 / spacing), band_(band), dims_(dimensions) {
  const auto start = std::chrono::steady_clock::now();
  std::ostringstream where;
  where << "distance grid (spacing " << spacing << " m, band " << band << " m, " << dimensions << "-D)";
  if (!exact_) throw InputError(where.str() + ": no shape given");
  if (!(spacing > 0) || !(band > 0) || !std::isfinite(spacing) || !std::isfinite(band))
    throw InputError(where.str() + ": spacing and band must be positive numbers");
  if (dimensions != 2 && dimensions != 3) throw InputError(where.str() + ": dimensions must be 2 or 3");

  // Blocks over the bounding box grown by band + 2 h, cropped to the crop
  // box (if they overlap), the grid centred on it.
  const double grow = band + 2 * spacing, block = kCells * spacing;
  Vec<3> lo = exact_->lower(), hi = exact_->upper();
  for (int k = 0; k < dims_; ++k) {
    lo[k] -= grow;
    hi[k] += grow;
    if (std::max(lo[k], crop_lower[k]) < std::min(hi[k], crop_upper[k])) {
      cropped_ = cropped_ || crop_lower[k] > lo[k] || crop_upper[k] < hi[k];
      lo[k] = std::max(lo[k], crop_lower[k]);
      hi[k] = std::min(hi[k], crop_upper[k]);
    }
  }
  double total = 1;
  for (int k = 0; k < dims_; ++k) {
    const double extent = hi[k] - lo[k];
    const double n = std::ceil(extent / block);
    total *= n;
    if (!std::isfinite(extent) || !(n >= 1) || total > static_cast<double>(kMaxBlocks)) {
      std::ostringstream m;
      m << where.str() << " over " << exact_->describe() << ": more than " << kMaxBlocks
        << " blocks; use a larger spacing or a bounded shape";
      throw InputError(m.str());
    }
    nb_[k] = static_cast<int>(n);
    origin_[k] = lo[k] - 0.5 * (n * block - extent);
  }
  block_size_ = dims_ == 3 ? kNodes * kNodes * kNodes : kNodes * kNodes;
  const std::size_t blocks = static_cast<std::size_t>(nb_[0]) * nb_[1] * nb_[2];
  const double half_diagonal = 0.5 * block * std::sqrt(static_cast<double>(dims_));
  auto block_corner = [&](std::size_t b) {
    const std::size_t bx = b % nb_[0], by = (b / nb_[0]) % nb_[1], bz = b / (std::size_t(nb_[0]) * nb_[1]);
    return Vec<3>{{origin_[0] + bx * block, origin_[1] + by * block, dims_ == 3 ? origin_[2] + bz * block : 0.0}};
  };

  // 1. Block centres: a block is sampled if the band may reach into it.
  block_.assign(blocks, -1);
  centre_.assign(blocks, 0.0f);
  std::vector<char> sampled(blocks, 0);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks); ++b) {
    Vec<3> c = block_corner(b);
    for (int k = 0; k < dims_; ++k) c[k] += 0.5 * block;
    const double d = exact_->distance(c, nullptr);
    centre_[b] = static_cast<float>(d);
    sampled[b] = std::abs(d) <= band_ + half_diagonal;
  }
  std::int32_t next = 0;
  for (std::size_t b = 0; b < blocks; ++b)
    if (sampled[b]) block_[b] = next++;
  values_.resize(static_cast<std::size_t>(next) * block_size_);

  // 2. The nodes of the sampled blocks, by quarter block (4^D nodes). A node
  // farther than band + one cell diagonal from the surface only needs its
  // side: every cell touching it lies outside the band, all its corners hold
  // more than band, so the interpolant exceeds the band there and the query
  // goes to the exact shape. Such a node gets the lower bound |d_q| - |x - q|
  // from its quarter's centre q (1-Lipschitz), with the sign of d_q.
  const double cell_diagonal = h_ * std::sqrt(static_cast<double>(dims_));
  const int quarters = dims_ == 3 ? 8 : 4;
  // A shape that answers many nearby points at once (the mesh shape: the
  // triangles near the block once, then each point against them) gets the
  // block's quarter centres and then its nodes in two batches.
  const auto* batch = dynamic_cast<const detail::BatchDistance*>(exact_.get());
  std::size_t exact_nodes = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : exact_nodes)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks); ++b) {
    if (block_[b] < 0) continue;
    const Vec<3> corner = block_corner(b);
    float* v = values_.data() + static_cast<std::size_t>(block_[b]) * block_size_;
    Vec<3> centre = corner, qc[8], pending[kNodes * kNodes * kNodes];
    for (int k = 0; k < dims_; ++k) centre[k] += 0.5 * block;
    const double radius = half_diagonal * (1 + 1e-12);
    double dq[8], value[kNodes * kNodes * kNodes];
    int slot[kNodes * kNodes * kNodes];
    for (int q = 0; q < quarters; ++q) {
      const int qx = 4 * (q & 1), qy = 4 * ((q >> 1) & 1), qz = 4 * (q >> 2);
      qc[q] = {{corner[0] + (qx + 1.5) * h_, corner[1] + (qy + 1.5) * h_, dims_ == 3 ? corner[2] + (qz + 1.5) * h_ : 0.0}};
    }
    double dc = 0;
    if (batch) {
      dc = exact_->distance(centre, nullptr);
      batch->distances(centre, dc, radius, qc, quarters, dq);
    } else {
      for (int q = 0; q < quarters; ++q) dq[q] = exact_->distance(qc[q], nullptr);
    }
    int count = 0;
    for (int q = 0; q < quarters; ++q) {
      const int qx = 4 * (q & 1), qy = 4 * ((q >> 1) & 1), qz = 4 * (q >> 2);
      for (int iz = qz; iz < (dims_ == 3 ? qz + 4 : 1); ++iz)
        for (int iy = qy; iy < qy + 4; ++iy)
          for (int ix = qx; ix < qx + 4; ++ix) {
            const Vec<3> x{{corner[0] + ix * h_, corner[1] + iy * h_, corner[2] + iz * h_}};
            const double bound = std::abs(dq[q]) - norm(x - qc[q]);
            const int at = (iz * kNodes + iy) * kNodes + ix;
            if (bound > band_ + cell_diagonal) {
              v[at] = static_cast<float>(dq[q] > 0 ? bound : -bound);
            } else {
              pending[count] = x;
              slot[count++] = at;
            }
          }
    }
    if (batch) {
      batch->distances(centre, dc, radius, pending, count, value);
    } else {
      for (int i = 0; i < count; ++i) value[i] = exact_->distance(pending[i], nullptr);
    }
    for (int i = 0; i < count; ++i) v[slot[i]] = static_cast<float>(value[i]);
    exact_nodes += count;
  }

  stats_.spacing = h_;
  stats_.band = band_;
  stats_.dimensions = dims_;
  stats_.blocks = nb_;
  stats_.blocks_total = blocks;
  stats_.blocks_sampled = static_cast<std::size_t>(next);
  stats_.exact_queries = blocks + static_cast<std::size_t>(next) * (quarters + (batch ? 1 : 0)) + exact_nodes;
  stats_.bytes = values_.size() * sizeof(float) + block_.size() * sizeof(std::int32_t) + centre_.size() * sizeof(float);
  stats_.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

DistanceGrid::Lookup DistanceGrid::lookup(const Vec<3>& x, double* d, Vec<3>* n) const noexcept {
  if (dims_ == 2 && x[2] != 0) return Lookup::outside;
  int cell[3] = {0, 0, 0};
  double t[3] = {0, 0, 0};
  for (int k = 0; k < dims_; ++k) {
    const double f = (x[k] - origin_[k]) * inv_h_;
    const int cells = nb_[k] * kCells;
    if (!(f >= 0 && f <= cells)) return Lookup::outside;  // also NaN
    cell[k] = std::min(static_cast<int>(f), cells - 1);
    t[k] = f - cell[k];
  }
  int b[3], l[3];
  for (int k = 0; k < 3; ++k) {
    b[k] = cell[k] / kCells;
    l[k] = cell[k] - b[k] * kCells;
  }
  const std::size_t block = (static_cast<std::size_t>(b[2]) * nb_[1] + b[1]) * nb_[0] + b[0];
  const std::int32_t slot = block_[block];
  if (slot < 0) {
    *d = centre_[block] > 0 ? band_ : -band_;
    return Lookup::far;
  }
  const float* v = values_.data() + static_cast<std::size_t>(slot) * block_size_ + (l[2] * kNodes + l[1]) * kNodes + l[0];
  constexpr int sy = kNodes, sz = kNodes * kNodes;
  const double tx = t[0], ty = t[1], uy = 1 - ty;
  // Differences along x on the four x-edges of the cell, and their means.
  const double c00 = v[0], c10 = v[sy], dx00 = v[1] - v[0], dx10 = v[sy + 1] - v[sy];
  double value, gx, gy, gz = 0;
  if (dims_ == 2) {
    const double e0 = c00 + tx * dx00, e1 = c10 + tx * dx10;  // the cell's y = 0 and y = 1 edges
    value = e0 + ty * (e1 - e0);
    gx = (uy * dx00 + ty * dx10) * inv_h_;
    gy = (e1 - e0) * inv_h_;
  } else {
    const double tz = t[2], uz = 1 - tz;
    const double c01 = v[sz], c11 = v[sz + sy], dx01 = v[sz + 1] - v[sz], dx11 = v[sz + sy + 1] - v[sz + sy];
    const double e00 = c00 + tx * dx00, e10 = c10 + tx * dx10, e01 = c01 + tx * dx01, e11 = c11 + tx * dx11;
    const double f0 = e00 + ty * (e10 - e00), f1 = e01 + ty * (e11 - e01);  // the z = 0 and z = 1 faces
    value = f0 + tz * (f1 - f0);
    gx = (uz * (uy * dx00 + ty * dx10) + tz * (uy * dx01 + ty * dx11)) * inv_h_;
    gy = (uz * (e10 - e00) + tz * (e11 - e01)) * inv_h_;
    gz = (f1 - f0) * inv_h_;
  }
  if (std::abs(value) > band_) {
    *d = value > 0 ? band_ : -band_;
    return Lookup::far;
  }
  if (n) {
    const double g = std::sqrt(gx * gx + gy * gy + gz * gz);
    if (!(g > 0)) return Lookup::outside;
    *n = {{gx / g, gy / g, gz / g}};
  }
  *d = value;
  return Lookup::interpolated;
}

double DistanceGrid::distance(const Vec<3>& x, Vec<3>* n) const {
  double d;
  if (lookup(x, &d, n) == Lookup::interpolated) return d;
  return exact_->distance(x, n);
}

std::string DistanceGrid::describe() const {
  std::ostringstream s;
  s.precision(4);
  s << "distance grid, spacing " << h_ << " m, band " << band_ << " m, " << dims_ << "-D"
    << (dims_ == 2 ? " (z = 0)" : "") << (cropped_ ? ", cropped" : "") << ": " << stats_.blocks_sampled << " of " << stats_.blocks_total
    << " blocks of " << kNodes << "^" << dims_ << " nodes sampled, " << stats_.bytes / 1048576.0 << " MB, built in "
    << stats_.build_seconds << " s (" << stats_.exact_queries << " exact queries); over " << exact_->describe();
  return s.str();
}

std::unique_ptr<SolidShape> make_distance_grid(std::shared_ptr<const SolidShape> exact, double spacing, double band,
                                               int dimensions, const Vec<3>& crop_lower, const Vec<3>& crop_upper) {
  return std::make_unique<DistanceGrid>(std::move(exact), spacing, band, dimensions, crop_lower, crop_upper);
}

}  // namespace ibdem
