#include "ibdem/geometry/body_shape.hpp"

#include "ibdem/geometry/distance_grid.hpp"
#include "ibdem/geometry/mesh_shape.hpp"
#include "ibdem/geometry/stl_surface.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

std::shared_ptr<const SolidShape> make_body_shape(const Scene& s, const BodySpec& b, double spacing) {
  std::unique_ptr<SolidShape> shape;
  const Vec<3> axis{{b.axis[0], b.axis[1], b.axis[2]}};
  if (b.shape_type == "sphere")
    shape = make_sphere(b.radius);
  else if (b.shape_type == "cylinder")
    shape = make_cylinder(b.radius, axis, b.length);
  else if (b.shape_type == "box")
    shape = make_box({{b.half_extents[0], b.half_extents[1], b.half_extents[2]}});
  else {
    // The CGAL pipeline (checks, repair, AABB tree), then a narrow-band
    // distance cache for the per-step particle queries (the exact tree
    // answers outside it). 2-D: 40 nodes either side at `spacing`; 3-D,
    // where nodes cost a cube: 5 x coarser (half the smallest radius: the
    // error ~ 3 h^2 curvature / 8 is 0.06 % of r at the paper's pipe) and 6
    // nodes either side (3 r: the contact band is r + skin = 1.3 r).
    const double scale = stl_unit_scale(b.units, s.file + ": [[bodies]] \"" + b.name + "\" units");
    std::shared_ptr<const SolidShape> exact = make_stl_shape(b.surface, scale);
    const double h = s.dimensions == 2 ? spacing : 5 * spacing;
    const double band = s.dimensions == 2 ? 40 * h : 6 * h;
    shape = make_distance_grid(exact, h, band, s.dimensions);
  }
  if (b.invert) shape = make_inverted(std::move(shape));
  return shape;
}

}  // namespace ibdem
