#pragma once
// A solid bounded by a closed triangle surface, queried by exact signed
// distance (> 0 in the fluid, Eq. 25 convention of solid_shape.hpp).
//
// The unsigned distance is the distance to the closest point of the surface
// (a CGAL AABB tree); the side comes from CGAL::Side_of_triangle_mesh (ray
// parity with exact predicates, new rays where one grazes an edge or a
// vertex), so the sign is right arbitrarily close to edges and vertices. The
// normal is (x - closest) / |x - closest|, turned outward; on the surface
// (closer than 1e-10 of the bounding-box diagonal) it is the normal of the
// closest triangle.
//
// Thread safety: the tree and its distance accelerator are built in the
// constructor, so distance() only reads shared data (CGAL builds them lazily
// otherwise, behind a mutex); concurrent calls from OpenMP threads are safe.
#include <memory>
#include <string>

#include "ibdem/geometry/solid_shape.hpp"
#include "ibdem/geometry/triangle_surface.hpp"

namespace ibdem {

// The solid inside SURFACE, which must be closed, manifold, free of
// self-intersections and oriented outward (as load_stl_surface returns it).
// describe() gives "NAME, N triangles".
std::unique_ptr<SolidShape> make_mesh_shape(const TriangleSurface& surface, const std::string& name);

// The solid of an STL file (load_stl_surface: throws InputError naming the
// file and each problem); describe() gives "STL PATH, N triangles".
std::unique_ptr<SolidShape> make_stl_shape(const std::string& path, double scale);

}  // namespace ibdem
