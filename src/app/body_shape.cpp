#include "ibdem/app/body_shape.hpp"

#include <algorithm>

#include "ibdem/geometry/distance_grid.hpp"
#include "ibdem/geometry/mesh_shape.hpp"
#include "ibdem/geometry/stl_surface.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

std::shared_ptr<const SolidShape> make_body_shape(const Scene& s, const BodySpec& b, double spacing) {
  std::unique_ptr<SolidShape> shape;
  const Vec<3> axis{{b.axis[0], b.axis[1], b.axis[2]}};
  const Vec<3> turn{{b.rotation_axis[0], b.rotation_axis[1], b.rotation_axis[2]}};
  if (b.shape == ShapeKind::Sphere)
    shape = make_placed(make_sphere(b.radius), b.scale, turn, b.rotation_angle);
  else if (b.shape == ShapeKind::Cylinder)
    shape = make_placed(make_cylinder(b.radius, axis, b.length), b.scale, turn, b.rotation_angle);
  else if (b.shape == ShapeKind::Box)
    shape = make_placed(make_box({{b.half_extents[0], b.half_extents[1], b.half_extents[2]}}), b.scale, turn,
                        b.rotation_angle);
  else {
    // The CGAL pipeline (checks, repair, AABB tree), then a narrow-band
    // distance cache for the per-step particle queries (the exact shape
    // answers outside it). 2-D: 40 nodes either side at `spacing`, or the
    // thickest annulus/residence probe of the body plus 4 nodes if wider and
    // the grid stays small, so that the probes' queries are interpolated
    // too; 3-D, where nodes cost a cube: 5 x coarser (half the smallest
    // radius: the error ~ 3 h^2 curvature / 8 is 0.06 % of r at the paper's
    // pipe) and 6 nodes either side (3 r: the contact band is r + skin =
    // 1.3 r).
    const double scale = stl_unit_scale(b.units, s.file + ": [[bodies]] \"" + b.name + "\" units");
    std::shared_ptr<const SolidShape> exact = make_placed(make_stl_shape(b.surface, scale), b.scale, turn, b.rotation_angle);
    const int D = s.dimensions;
    const double h = D == 2 ? spacing : 5 * spacing;
    double band = D == 2 ? 40 * h : 6 * h;
    if (D == 2) {
      double probe = 0;
      for (const ProbeSpec& p : s.probes)
        if ((p.kind == ProbeKind::AnnulusVoidFraction || p.kind == ProbeKind::ResidenceIndex) && p.body == b.name)
          probe = std::max(probe, p.thickness + 4 * h);
      // Affordable if every node of the grown box, as floats, fits in
      // kProbeBandBytes (an upper bound on the sampled blocks; the static
      // tube: 7 MB for 5.6 MB sampled).
      constexpr double kProbeBandBytes = 64.0 * 1048576;
      const Vec<3> lo = exact->lower(), hi = exact->upper();
      const double nodes = (hi[0] - lo[0] + 2 * (probe + 2 * h)) * (hi[1] - lo[1] + 2 * (probe + 2 * h)) / (h * h);
      if (probe > band && 4 * nodes <= kProbeBandBytes) band = probe;
    }
    // A fixed body (no rotation, its frame the world's shifted by its
    // position) is only queried inside the domain: along a periodic axis the
    // nearest image of a bounded body lies within half the period of it,
    // an unbounded one (a container) is queried at the wrapped points. Crop
    // to that, grown by the band and two nodes; a moving body keeps the
    // whole grid. Queries outside the crop go to the exact shape.
    Vec<3> lo{{-DistanceGrid::kUnbounded, -DistanceGrid::kUnbounded, -DistanceGrid::kUnbounded}};
    Vec<3> hi{{DistanceGrid::kUnbounded, DistanceGrid::kUnbounded, DistanceGrid::kUnbounded}};
    if (b.motion.kind == BodyMotion::Kind::Fixed) {
      for (int k = 0; k < D; ++k) {
        double a = s.lower[k] - b.position[k], c = s.upper[k] - b.position[k];
        if (s.periodic[k]) {
          const double half = 0.5 * (s.upper[k] - s.lower[k]);
          a = std::min(a, -half);
          c = std::max(c, half);
        }
        lo[k] = a - band - 2 * h;
        hi[k] = c + band + 2 * h;
      }
    }
    shape = make_distance_grid(exact, h, band, D, lo, hi);
  }
  if (b.invert) shape = make_inverted(std::move(shape));
  return shape;
}

}  // namespace ibdem
