#include "ibdem/geometry/body_shape.hpp"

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
  else
    throw InputError(s.file + ": [[bodies]] \"" + b.name + "\": STL surfaces are read by the geometry pipeline (pending)");
  if (b.invert) shape = make_inverted(std::move(shape));
  return shape;
}

}  // namespace ibdem
