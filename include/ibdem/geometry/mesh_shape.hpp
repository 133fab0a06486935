#pragma once
// A solid bounded by a closed triangle surface, queried by exact signed
// distance (> 0 in the fluid, Eq. 25 convention of solid_shape.hpp).
//
// The unsigned distance is the distance to the closest point of the surface
// (a bounding-box hierarchy of the faces); the side comes from the
// angle-weighted pseudonormal of the feature (face, edge or vertex) holding
// that point (Baerentzen & Aanaes, IEEE TVCG 11(3) 2005), and where that
// cannot be told for sure (x within rounding of the surface, or of the
// boundary between two features' Voronoi regions with different answers)
// from CGAL::Side_of_triangle_mesh (ray parity with exact predicates), so
// the sign is right arbitrarily close to edges and vertices. The normal is
// (x - closest) / |x - closest|, turned outward; on the surface (closer than
// 1e-10 of the bounding-box diagonal) it is the normal of the closest
// triangle.
//
// Thread safety: the hierarchy, the pseudonormals and CGAL's tree for the
// fallback are built in the constructor, so distance() only reads shared
// data; concurrent calls from OpenMP threads are safe.
#include <memory>
#include <string>

#include "ibdem/geometry/solid_shape.hpp"
#include "ibdem/geometry/stl_surface.hpp"
#include "ibdem/geometry/triangle_surface.hpp"

namespace ibdem {

// The solid inside SURFACE, which must be closed, manifold, free of
// self-intersections and oriented outward (as load_stl_surface returns it).
// describe() gives "NAME, N triangles".
std::unique_ptr<SolidShape> make_mesh_shape(const TriangleSurface& surface, const std::string& name);

// The solid of an STL file (load_stl_surface: throws InputError naming the
// file and each problem); describe() gives "STL PATH, N triangles".
std::unique_ptr<SolidShape> make_stl_shape(const std::string& path, double scale, SurfaceReport* report = nullptr);

}  // namespace ibdem
