#pragma once
// The geometry of a [[bodies]] table: an analytic shape or an STL surface
// (through the CGAL pipeline, with a narrow-band distance cache for the
// per-step particle queries), inverted for a container.
#include <memory>

#include "ibdem/geometry/solid_shape.hpp"
#include "ibdem/scene/scene.hpp"

namespace ibdem {

// `spacing`: node spacing of the distance cache of STL surfaces (m), e.g.
// a fraction of the smallest particle radius. Throws InputError naming the
// scene file and the body for a surface that cannot be used.
std::shared_ptr<const SolidShape> make_body_shape(const Scene& s, const BodySpec& b, double spacing);

}  // namespace ibdem
