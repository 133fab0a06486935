#pragma once
// Internal to src/geometry (and its tests): exact signed distances of many points close to
// one another, for building distance grids (distance_grid.cpp). The mesh
// shape implements it by gathering once the triangles that can hold the
// closest point of any of the points and scanning only those.
#include <cstddef>

#include "ibdem/util/vec.hpp"

namespace ibdem::detail {

class BatchDistance {
 public:
  virtual ~BatchDistance() = default;
  // d[i] = the shape's distance(x[i], nullptr) (up to rounding) for points
  // x[i] within `radius` of `centre`, whose distance is `centre_distance`.
  virtual void distances(const Vec<3>& centre, double centre_distance, double radius, const Vec<3>* x,
                         std::size_t count, double* d) const = 0;
  // Queries so far whose side the pseudonormals left open and ray parity
  // decided (mesh_shape.cpp), for the tests.
  virtual std::size_t side_fallbacks() const = 0;
};

}  // namespace ibdem::detail
