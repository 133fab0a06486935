#pragma once
// A triangle surface: shared vertices and triangles by index, in metres.
// Each triangle is counter-clockwise seen from the fluid, so the right-hand
// rule gives the outward normal of the solid (the sign convention of
// solid_shape.hpp, Eq. 25). No CGAL here: the mass properties are plain sums.
#include <array>
#include <vector>

#include "ibdem/geometry/solid_shape.hpp"

namespace ibdem {

struct TriangleSurface {
  std::vector<Vec<3>> vertices;             // m
  std::vector<std::array<int, 3>> triangles;
};

// Total area of the triangles (m^2).
double surface_area(const TriangleSurface& s);

// Volume, centroid and inertia about the centroid at unit density of the
// solid the surface encloses, by the divergence theorem: a sum of signed
// tetrahedra (reference point, triangle). Right for a closed, consistently
// oriented surface; the volume is negative if the triangles face inwards.
MassProperties surface_mass_properties(const TriangleSurface& s);

// Bounding box of the vertices.
void surface_bounds(const TriangleSurface& s, Vec<3>& lower, Vec<3>& upper);

}  // namespace ibdem
