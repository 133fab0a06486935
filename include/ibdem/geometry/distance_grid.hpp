#pragma once
// A narrow-band cache of a shape's signed distance, for the particle contact
// of every DEM step.
//
// The exact distance is sampled at the nodes of a regular grid (spacing h)
// over the shape's bounding box grown by band + 2 h, in blocks of 8^3 nodes
// (7^3 cells; neighbouring blocks share their face nodes, so every cell lies
// in one block). A block whose centre is farther than band + its half
// diagonal from the surface lies wholly outside the band (the distance is
// 1-Lipschitz) and keeps only its centre distance. Inside the band the
// distance is trilinear in the cell and the normal is the normalised
// gradient of that interpolant; outside the band or the grid, distance()
// asks the exact shape, so every answer is right and only the band is fast.
//
// dimensions == 2: only the plane z = 0 is sampled (8^2-node blocks,
// bilinear, normal in the plane: right for shapes that are prisms along z
// near z = 0, such as the 2-D tube); queries off z = 0 go to the exact shape.
//
// Crop (crop_lower, crop_upper, body frame, default unbounded): the grid
// covers only the part of the grown bounding box inside the crop box (on
// the axes where they overlap), e.g. the part of a fixed body inside the
// domain; queries outside it go to the exact shape as any outside the grid.
//
// Error inside the band (docs/geometry.md): for a smooth distance,
// |d_grid - d| <= (h^2 / 8) (max|d_xx| + max|d_yy| + max|d_zz|) <=
// D h^2 kappa / 8, kappa the largest curvature of the level sets within the
// cell, D the dimensions. Across a facet edge of a triangulated surface the
// distance has a kink instead: the gradient turns by the angle theta between
// the facets, adding up to (h / 4) theta per axis. Values are stored as float
// (relative 6e-8).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ibdem/geometry/solid_shape.hpp"

namespace ibdem {

class DistanceGrid final : public SolidShape {
 public:
  enum class Lookup {
    interpolated,  // *d and *n from the grid, |*d| <= band
    far,           // farther than the band from the surface; *d = +band or -band gives the side
    outside,       // outside the grid, off z = 0 in 2-D, or no gradient: ask the exact shape
  };
  struct Stats {
    double spacing = 0, band = 0;
    int dimensions = 3;
    std::array<int, 3> blocks{{0, 0, 0}};  // per axis
    std::size_t blocks_total = 0, blocks_sampled = 0;
    std::size_t exact_queries = 0;  // during the build
    std::size_t bytes = 0;          // node values, block table, centre distances
    double build_seconds = 0;       // wall clock, all threads
  };

  // spacing h > 0 and band > 0 in m; dimensions 2 or 3. Builds with OpenMP
  // threads, so exact->distance() must be safe to call concurrently (that of
  // every ibdem shape is). Throws InputError for bad arguments or a grid of
  // more than 2^26 blocks (an unbounded shape in 3-D).
  DistanceGrid(std::shared_ptr<const SolidShape> exact, double spacing, double band, int dimensions,
               const Vec<3>& crop_lower = Vec<3>{{-kUnbounded, -kUnbounded, -kUnbounded}},
               const Vec<3>& crop_upper = Vec<3>{{kUnbounded, kUnbounded, kUnbounded}});
  static constexpr double kUnbounded = 1e300;

  // The fast path: no allocation, no virtual call. n may be null.
  Lookup lookup(const Vec<3>& x, double* d, Vec<3>* n) const noexcept;

  double distance(const Vec<3>& x, Vec<3>* n) const override;
  Vec<3> lower() const override { return exact_->lower(); }
  Vec<3> upper() const override { return exact_->upper(); }
  MassProperties mass_properties() const override { return exact_->mass_properties(); }
  bool bounded() const override { return exact_->bounded(); }
  void surface_mesh(std::vector<Vec<3>>& points, std::vector<std::array<int, 3>>& triangles,
                    int resolution = 64) const override {
    exact_->surface_mesh(points, triangles, resolution);
  }
  // "distance grid, spacing .. m, band .. m, 3-D[, cropped]: K of N blocks sampled,
  // .. MB, built in .. s (.. exact queries); over <exact>"
  std::string describe() const override;

  const Stats& stats() const { return stats_; }
  const SolidShape& exact() const { return *exact_; }

 private:
  static constexpr int kCells = 7;           // cells along a block edge
  static constexpr int kNodes = kCells + 1;  // nodes along a block edge

  std::shared_ptr<const SolidShape> exact_;
  Vec<3> origin_{{0, 0, 0}};  // the first node
  double h_, inv_h_, band_;
  int dims_;
  bool cropped_ = false;
  std::array<int, 3> nb_{{1, 1, 1}};  // blocks per axis
  int block_size_;                    // nodes per block: kNodes^dims
  std::vector<std::int32_t> block_;   // first node value / block_size_, or -1: outside the band
  std::vector<float> centre_;         // exact distance at each block's centre
  std::vector<float> values_;         // nodes of the sampled blocks, x fastest
  Stats stats_;
};

// The grid as a SolidShape (distance() with the exact fallback).
std::unique_ptr<SolidShape> make_distance_grid(
    std::shared_ptr<const SolidShape> exact, double spacing, double band, int dimensions,
    const Vec<3>& crop_lower = Vec<3>{{-DistanceGrid::kUnbounded, -DistanceGrid::kUnbounded, -DistanceGrid::kUnbounded}},
    const Vec<3>& crop_upper = Vec<3>{{DistanceGrid::kUnbounded, DistanceGrid::kUnbounded, DistanceGrid::kUnbounded}});

}  // namespace ibdem
