#pragma once
// STL surfaces for immersed bodies: read (ASCII or binary), repair, check.
//
// The pipeline (CGAL Polygon_mesh_processing): scale to metres; merge
// vertices with identical coordinates (exact, no tolerance); drop triangles
// with a repeated vertex; drop duplicate triangles (a pair facing opposite
// ways is an internal double wall: both go); orient the polygon soup
// consistently and make it a mesh; collapse zero-area triangles; find border
// edges, non-manifold edges and vertices, self-intersections and connected
// components; orient every component outward (positive enclosed volume).
// Used by make_stl_shape (mesh_shape.hpp) and `ibdem geometry`.
#include <cstddef>
#include <string>
#include <vector>

#include "ibdem/geometry/solid_shape.hpp"
#include "ibdem/geometry/triangle_surface.hpp"

namespace ibdem {

struct SurfaceReport {
  std::string file;
  std::string format;                         // "ASCII" or "binary"
  double scale = 1;                           // file unit in m
  std::size_t triangles_read = 0;
  std::size_t vertices = 0;                   // distinct vertices after the exact merge
  std::size_t duplicate_vertices_merged = 0;  // 3 x triangles_read - vertices
  std::size_t degenerate_faces_dropped = 0;   // a repeated vertex, or zero area
  std::size_t duplicate_faces_dropped = 0;
  std::size_t faces_reoriented = 0;           // triangles whose vertex order was reversed
  std::size_t stored_normals_disagreeing = 0; // facet normals in the file opposite to their vertex order
  std::size_t triangles = 0;                  // in the repaired surface
  Vec<3> lower{{0, 0, 0}}, upper{{0, 0, 0}};  // bounding box, m
  double area = 0;                            // m^2
  MassProperties mass;                        // volume, centroid, inertia about it at unit density
  std::size_t components = 0;                 // connected components
  std::size_t border_edges = 0;
  std::size_t non_manifold_edges = 0;         // edges of more than two triangles
  std::size_t non_manifold_vertices = 0;      // where the surface pinches to a point
  std::size_t self_intersections = 0;         // pairs of crossing triangles (as read)
  // Repairs made (holes filled, self-intersections removed) and where.
  std::size_t holes_filled = 0;
  bool intersections_removed = false;
  std::size_t shells_merged = 0;              // crossing shells replaced by their union (0: none)
  std::vector<Vec<3>> repair_locations;       // m, up to 10
  double repair_volume_change = 0;            // relative to the enclosed volume
  double repair_largest_move = 0;             // m: farthest vertex of the repaired surface from the one read
  bool repaired() const { return holes_filled > 0 || intersections_removed; }
  std::vector<std::string> notes;             // what the pipeline fixed, and what is worth knowing
  std::vector<std::string> problems;          // why the surface cannot bound a body; empty = usable
  bool usable() const { return problems.empty(); }
  bool reoriented() const { return faces_reoriented > 0; }
};

// Reads, repairs and inspects PATH (coordinates times SCALE give metres).
// Small holes (up to 64 border edges each) are filled and
// self-intersections removed locally (CGAL Polygon_mesh_processing:
// triangulate_hole, experimental::remove_self_intersections); a repair that
// fails or changes the enclosed volume by more than 0.1 % is a problem,
// one that succeeds a note with the count, where, the volume change and
// the largest vertex move.
// Geometric faults go into the report's problems; throws InputError, naming
// the file, only if it cannot be read as STL (missing, empty, truncated,
// malformed). If SURFACE is given it receives the repaired triangles.
SurfaceReport inspect_stl(const std::string& path, double scale, TriangleSurface* surface = nullptr);

// The repaired surface of PATH, which must be closed and manifold without
// self-intersections; otherwise throws InputError with one line per problem,
// "PATH: the surface is not closed: 12 border edges, one at (..)..(..) m; ...".
TriangleSurface load_stl_surface(const std::string& path, double scale, SurfaceReport* report = nullptr);

// Writes a surface as binary STL, coordinates divided by SCALE (the file's
// units); throws RunError if it cannot.
void write_stl(const std::string& path, const TriangleSurface& s, double scale, const std::string& header);

// One line per problem, each "FILE: problem" (the InputError message).
std::string problems_message(const SurfaceReport& r);

// "m" -> 1, "mm" -> 1e-3; anything else throws InputError naming WHERE.
double stl_unit_scale(const std::string& units, const std::string& where);

}  // namespace ibdem
