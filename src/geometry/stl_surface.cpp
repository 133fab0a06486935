// STL surfaces: the repair and check pipeline of stl_surface.hpp, through
// CGAL Polygon_mesh_processing (Epick: exact predicates, so the orientation,
// degeneracy and intersection tests are exact on the stored doubles).
#include "ibdem/geometry/stl_surface.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

#include "ibdem/util/error.hpp"
#include "stl_reader.hpp"

namespace ibdem {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Polygon = std::vector<std::size_t>;
using Key = std::array<double, 3>;

std::string at(const Point& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

std::string count(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Vertices with identical coordinates (in m), merged without tolerance: the
// distinct coordinates sorted, and each triangle corner's index among them.
struct Merged {
  std::vector<Key> keys;
  std::vector<std::array<std::size_t, 3>> triangles;
  // The index of a point with exactly these coordinates, or SIZE_MAX.
  std::size_t index(const Key& k) const {
    const auto it = std::lower_bound(keys.begin(), keys.end(), k);
    return it != keys.end() && *it == k ? static_cast<std::size_t>(it - keys.begin()) : SIZE_MAX;
  }
};

Key scaled(const Vec<3>& v, double scale) { return {v[0] * scale, v[1] * scale, v[2] * scale}; }

Merged merge_exact(const std::vector<stl::Facet>& facets, double scale) {
  Merged m;
  m.keys.reserve(3 * facets.size());
  for (const auto& f : facets)
    for (const auto& v : f.v) m.keys.push_back(scaled(v, scale));
  std::sort(m.keys.begin(), m.keys.end());
  m.keys.erase(std::unique(m.keys.begin(), m.keys.end()), m.keys.end());
  m.triangles.reserve(facets.size());
  for (const auto& f : facets) {
    std::array<std::size_t, 3> t;
    for (int c = 0; c < 3; ++c) t[c] = m.index(scaled(f.v[c], scale));
    m.triangles.push_back(t);
  }
  return m;
}

// The triangles' vertex orders as read, to count the ones the pipeline
// reverses: sorted corner indices -> corners in file order.
class ReadOrientation {
 public:
  explicit ReadOrientation(const std::vector<std::array<std::size_t, 3>>& tris) {
    entries_.reserve(tris.size());
    for (const auto& t : tris) entries_.push_back({sorted(t), t});
    std::sort(entries_.begin(), entries_.end());
  }
  // True if T is a triangle as read with its vertex order reversed.
  bool reversed(const std::array<std::size_t, 3>& t) const {
    const auto s = sorted(t);
    const auto it = std::lower_bound(entries_.begin(), entries_.end(), Entry{s, {0, 0, 0}},
                                     [](const Entry& a, const Entry& b) { return a.key < b.key; });
    if (it == entries_.end() || it->key != s) return false;  // made by the repair
    const auto& r = it->read;
    for (int k = 0; k < 3; ++k)
      if (r[k] == t[0]) return !(r[(k + 1) % 3] == t[1]);
    return false;
  }

 private:
  struct Entry {
    std::array<std::size_t, 3> key, read;
    bool operator<(const Entry& o) const { return key < o.key; }
  };
  static std::array<std::size_t, 3> sorted(std::array<std::size_t, 3> t) {
    std::sort(t.begin(), t.end());
    return t;
  }
  std::vector<Entry> entries_;
};

// Non-manifold simplices met while orienting the soup.
struct SoupVisitor : PMP::Default_orientation_visitor {
  std::set<std::pair<std::size_t, std::size_t>>* edges;
  std::set<std::size_t>* vertices;
  void non_manifold_edge(std::size_t a, std::size_t b, std::size_t) { edges->insert(std::minmax(a, b)); }
  void non_manifold_vertex(std::size_t v, std::size_t) { vertices->insert(v); }
};

K::Triangle_3 triangle(const Mesh& mesh, Mesh::Face_index f) {
  const auto h = mesh.halfedge(f);
  return {mesh.point(mesh.source(h)), mesh.point(mesh.target(h)), mesh.point(mesh.target(mesh.next(h)))};
}

// A point where two crossing triangles meet (for the message).
Point meeting_point(const K::Triangle_3& a, const K::Triangle_3& b) {
  const auto x = CGAL::intersection(a, b);
  if (x) {
    if (const Point* p = boost::get<Point>(&*x)) return *p;
    if (const K::Segment_3* s = boost::get<K::Segment_3>(&*x)) return CGAL::midpoint(s->source(), s->target());
    if (const K::Triangle_3* t = boost::get<K::Triangle_3>(&*x)) return CGAL::centroid(*t);
    if (const auto* v = boost::get<std::vector<Point>>(&*x); v && !v->empty()) return (*v)[0];
  }
  return CGAL::centroid(a);
}

// Sum over the faces of the signed tetrahedra with the origin: the enclosed
// volume of a closed, outward surface (divergence theorem), defined for a
// self-intersecting one too (overlaps count twice).
double signed_volume(const Mesh& m) {
  double v = 0;
  for (auto f : m.faces()) {
    const K::Triangle_3 t = triangle(m, f);
    const auto a = t[0] - CGAL::ORIGIN, b = t[1] - CGAL::ORIGIN, c = t[2] - CGAL::ORIGIN;
    v += CGAL::scalar_product(a, CGAL::cross_product(b, c)) / 6.0;
  }
  return v;
}

// The largest distance from a vertex of `now` to the surface `before`.
double largest_move(const Mesh& before, const Mesh& now) {
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  Tree tree(faces(before).first, faces(before).second, before);
  tree.accelerate_distance_queries();
  double worst = 0;
  for (auto v : now.vertices()) worst = std::max(worst, tree.squared_distance(now.point(v)));
  return std::sqrt(worst);
}

// The soup after the exact merge, without triangles that repeat a vertex
// (their count is returned) and without points no triangle uses.
std::size_t make_soup(const Merged& m, std::vector<Point>& points, std::vector<Polygon>& polygons) {
  std::vector<std::size_t> slot(m.keys.size(), SIZE_MAX);
  std::size_t dropped = 0;
  for (const auto& t : m.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      ++dropped;
      continue;
    }
    Polygon p(3);
    for (int c = 0; c < 3; ++c) {
      if (slot[t[c]] == SIZE_MAX) {
        slot[t[c]] = points.size();
        const Key& k = m.keys[t[c]];
        points.emplace_back(k[0], k[1], k[2]);
      }
      p[c] = slot[t[c]];
    }
    polygons.push_back(std::move(p));
  }
  return dropped;
}

}  // namespace

double stl_unit_scale(const std::string& units, const std::string& where) {
  if (units == "m") return 1.0;
  if (units == "mm") return 1e-3;
  throw InputError(where + ": units '" + units + "': expected m or mm");
}

SurfaceReport inspect_stl(const std::string& path, double scale, TriangleSurface* surface) {
  if (!(scale > 0) || !std::isfinite(scale))
    throw InputError(path + ": the scale must be a positive number (m per file unit), not " + std::to_string(scale));
  const stl::Facets in = stl::read(path);
  SurfaceReport r;
  r.file = path;
  r.format = in.format;
  r.scale = scale;
  r.triangles_read = in.facets.size();
  if (in.trailing_bytes > 0)
    r.notes.push_back(std::to_string(in.trailing_bytes) + " bytes after the last triangle of the binary file were ignored");

  for (const auto& f : in.facets) {
    const Vec<3> n = cross(f.v[1] - f.v[0], f.v[2] - f.v[0]);
    if (dot(n, f.normal) < 0) ++r.stored_normals_disagreeing;
  }
  if (r.stored_normals_disagreeing > 0)
    r.notes.push_back(count(r.stored_normals_disagreeing, "facet normal", "facet normals") +
                      " stored in the file point against the vertex order (ignored: the vertex order and the "
                      "orientation below define the outside)");

  // 1. Exact merge of identical coordinates; triangles with a repeated vertex.
  const Merged merged = merge_exact(in.facets, scale);
  r.vertices = merged.keys.size();
  r.duplicate_vertices_merged = 3 * r.triangles_read - r.vertices;
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  r.degenerate_faces_dropped = make_soup(merged, points, polygons);

  // 2. Duplicate triangles: copies facing the same way keep one; a pair
  // facing opposite ways is a double wall inside the solid and both go.
  r.duplicate_faces_dropped =
      PMP::merge_duplicate_polygons_in_polygon_soup(points, polygons, CGAL::parameters::require_same_orientation(true));
  const std::size_t walls =
      PMP::merge_duplicate_polygons_in_polygon_soup(points, polygons, CGAL::parameters::erase_all_duplicates(true));
  r.duplicate_faces_dropped += walls;
  if (walls > 0)
    r.notes.push_back("removed " + count(walls, "triangle", "triangles") +
                      " of internal double walls (coincident triangles facing opposite ways)");
  PMP::repair_polygon_soup(points, polygons);

  if (polygons.empty()) {
    r.problems.push_back("no triangles are left after dropping degenerate and duplicate ones");
    return r;
  }

  // 3. Consistent orientation of the soup, then a mesh. Where no manifold
  // surface exists, CGAL duplicates vertices; the visitor records where.
  std::set<std::pair<std::size_t, std::size_t>> nm_edges;
  std::set<std::size_t> nm_vertices;
  SoupVisitor visitor;
  visitor.edges = &nm_edges;
  visitor.vertices = &nm_vertices;
  PMP::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(visitor));
  for (const auto& e : nm_edges) nm_vertices.erase(e.first), nm_vertices.erase(e.second);
  r.non_manifold_edges = nm_edges.size();
  r.non_manifold_vertices = nm_vertices.size();
  if (!nm_edges.empty())
    r.problems.push_back("the surface is not manifold: " +
                         count(nm_edges.size(), "edge is", "edges are") + " shared by more than two triangles, one at " +
                         at(points[nm_edges.begin()->first]) + ".." + at(points[nm_edges.begin()->second]) +
                         " m; each edge of a closed surface bounds exactly two triangles");
  if (!nm_vertices.empty())
    r.problems.push_back("the surface is not manifold at " + count(nm_vertices.size(), "vertex", "vertices") +
                         " where it pinches to a point, one at " + at(points[*nm_vertices.begin()]) +
                         " m; the solids meeting there must be separated or joined");

  Mesh mesh;
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    r.problems.push_back("the triangles cannot be joined into a surface mesh");
    return r;
  }
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);

  // 4. Zero-area triangles (three distinct collinear corners): collapsed or
  // flipped away by CGAL.
  std::size_t zero_area = 0;
  for (auto f : mesh.faces())
    if (PMP::is_degenerate_triangle_face(f, mesh)) ++zero_area;
  if (zero_area > 0) {
    const bool all = PMP::remove_degenerate_faces(mesh);
    mesh.collect_garbage();
    r.degenerate_faces_dropped += zero_area;
    if (!all) {
      std::size_t left = 0;
      Point where;
      for (auto f : mesh.faces())
        if (PMP::is_degenerate_triangle_face(f, mesh)) {
          if (left++ == 0) where = mesh.point(mesh.target(mesh.halfedge(f)));
        }
      r.problems.push_back(count(left, "zero-area triangle", "zero-area triangles") +
                           " could not be removed, one at " + at(where) + " m");
    }
  }
  if (r.degenerate_faces_dropped > 0)
    r.notes.push_back("dropped " + count(r.degenerate_faces_dropped, "degenerate triangle", "degenerate triangles") +
                      " (a repeated vertex or zero area)");
  if (r.duplicate_faces_dropped > walls)
    r.notes.push_back("dropped " + count(r.duplicate_faces_dropped - walls, "duplicate triangle", "duplicate triangles"));

  // 5. Holes: each small border cycle (at most kSmallHole edges, spanning
  // at most 1 % of the surface's area as a cone from its centre) is filled
  // (triangulate_hole, no refinement); the volume the patch adds beyond the
  // flat cone over its boundary measures how much the fill guessed.
  constexpr std::size_t kSmallHole = 64;
  const double area_read = PMP::area(mesh);
  double guessed = 0;
  std::set<Mesh::Halfedge_index> seen;
  std::vector<Mesh::Halfedge_index> holes;
  for (auto h : mesh.halfedges())
    if (mesh.is_border(h) && !seen.count(h)) {
      std::size_t n = 0;
      for (auto g : CGAL::halfedges_around_face(h, mesh)) seen.insert(g), ++n;
      if (n <= kSmallHole) holes.push_back(h);
    }
  for (auto h : holes) {
    K::Vector_3 c(0, 0, 0);
    std::size_t n = 0;
    for (auto g : CGAL::halfedges_around_face(h, mesh)) c = c + (mesh.point(mesh.target(g)) - CGAL::ORIGIN), ++n;
    const Point centre = CGAL::ORIGIN + c / static_cast<double>(n);
    double span = 0;
    for (auto g : CGAL::halfedges_around_face(h, mesh))
      span += std::sqrt(CGAL::squared_area(centre, mesh.point(mesh.source(g)), mesh.point(mesh.target(g))));
    if (span > 0.01 * area_read) continue;  // not a small hole: reported below
    std::vector<Mesh::Face_index> patch;
    PMP::triangulate_hole(mesh, h, std::back_inserter(patch));
    if (patch.empty()) continue;
    double cone = 0;
    for (auto f : patch) {
      const K::Triangle_3 t = triangle(mesh, f);
      cone += CGAL::scalar_product(t[0] - centre, CGAL::cross_product(t[1] - centre, t[2] - centre)) / 6.0;
    }
    guessed += std::abs(cone);
    ++r.holes_filled;
    if (r.repair_locations.size() < 10) r.repair_locations.push_back({{centre.x(), centre.y(), centre.z()}});
  }

  // Border edges left: one border halfedge per edge of a hole.
  Mesh::Halfedge_index border;
  for (auto h : mesh.halfedges())
    if (mesh.is_border(h) && r.border_edges++ == 0) border = h;
  if (r.holes_filled > 0 && r.border_edges == 0) {
    const double volume = std::abs(signed_volume(mesh));
    const double change = volume > 0 ? guessed / volume : 1.0;
    r.repair_volume_change = std::max(r.repair_volume_change, change);
    if (change > 1e-3)
      r.problems.push_back("the surface is not closed, and filling its " + count(r.holes_filled, "hole", "holes") +
                           " would guess " + std::to_string(100 * change) + " % of the volume (more than 0.1 %); one at " +
                           at(Point(r.repair_locations[0][0], r.repair_locations[0][1], r.repair_locations[0][2])) +
                           " m; close the surface in the CAD tool");
  }
  if (r.border_edges > 0)
    r.problems.push_back("the surface is not closed: " + count(r.border_edges, "border edge", "border edges") +
                         ", one at " + at(mesh.point(mesh.source(border))) + ".." +
                         at(mesh.point(mesh.target(border))) + " m; an immersed body needs a closed surface");

  // 6. Self-intersections: removed locally where CGAL can (smoothing or
  // refilling the crossing region), kept only if the enclosed volume moves
  // by at most 0.1 %.
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> crossing;
  PMP::self_intersections(mesh.faces(), mesh, std::back_inserter(crossing));
  r.self_intersections = crossing.size();
  if (!crossing.empty() && r.border_edges == 0) {
    std::vector<Point> near;
    for (std::size_t k = 0; k < crossing.size() && near.size() < 10; ++k) {
      const Point p = meeting_point(triangle(mesh, crossing[k].first), triangle(mesh, crossing[k].second));
      bool apart = true;
      for (const Point& q : near) apart = apart && CGAL::squared_distance(p, q) > 1e-12;
      if (apart) near.push_back(p);
    }
    // Separate shells that cross one another (a boss or a part left
    // unmerged): their union, by corefinement. Crossings within one shell:
    // CGAL's local removal.
    std::vector<Mesh> parts;
    PMP::split_connected_components(mesh, parts);
    bool shells = parts.size() > 1;
    for (auto& p : parts) {
      shells = shells && !PMP::does_self_intersect(p);
      if (shells) PMP::orient_to_bound_a_volume(p);
    }
    Mesh before, fixed;
    double v0 = 0;
    bool ok = false;
    try {
      if (shells) {
        for (const auto& p : parts) {
          CGAL::copy_face_graph(p, before);
          v0 += std::abs(signed_volume(p));
        }
        fixed = parts[0];
        ok = true;
        for (std::size_t k = 1; k < parts.size() && ok; ++k) {
          Mesh u, other = parts[k];
          ok = PMP::corefine_and_compute_union(fixed, other, u);
          fixed = std::move(u);
        }
      } else {
        PMP::orient(mesh);
        before = mesh;
        v0 = std::abs(signed_volume(before));
        fixed = mesh;
        ok = PMP::experimental::remove_self_intersections(fixed, CGAL::parameters::preserve_genus(false));
      }
    } catch (const std::exception&) {
      ok = false;
    }
    if (ok) ok = !PMP::does_self_intersect(fixed) && CGAL::is_closed(fixed);
    const double change = ok && v0 != 0 ? std::abs(std::abs(signed_volume(fixed)) - v0) / v0 : 1.0;
    const std::string where = count(crossing.size(), "pair", "pairs") + " of triangles cross, one near " + at(near[0]) + " m";
    if (!ok) {
      r.problems.push_back("the surface intersects itself: " + where + "; " +
                           (shells ? "the union of its " + std::to_string(parts.size()) + " shells failed"
                                   : std::string("CGAL's local repair could not remove the crossings")) +
                           "; an immersed body needs a surface that bounds its volume once, without overlapping parts");
    } else if (change > 1e-3) {
      r.problems.push_back("the surface intersects itself: " + where + "; " +
                           (shells ? "the union of its " + std::to_string(parts.size()) + " shells" : std::string("removing the crossings")) +
                           " would change the enclosed volume by " + std::to_string(100 * change) +
                           " % (more than 0.1 %): repair it in the CAD tool");
    } else {
      fixed.collect_garbage();
      r.repair_largest_move = std::max(r.repair_largest_move, largest_move(before, fixed));
      r.repair_volume_change = std::max(r.repair_volume_change, change);
      r.intersections_removed = true;
      if (shells) r.shells_merged = parts.size();
      for (const Point& p : near)
        if (r.repair_locations.size() < 10) r.repair_locations.push_back({{p.x(), p.y(), p.z()}});
      mesh = std::move(fixed);
      crossing.clear();
    }
  } else if (!crossing.empty()) {
    r.problems.push_back(
        "the surface intersects itself: " + count(crossing.size(), "pair", "pairs") + " of triangles cross, one near " +
        at(meeting_point(triangle(mesh, crossing[0].first), triangle(mesh, crossing[0].second))) +
        " m; an immersed body needs a surface that bounds its volume once, without overlapping parts");
  }
  if (r.repaired()) {
    std::ostringstream m;
    m.precision(3);
    m << "repaired: ";
    if (r.holes_filled) m << count(r.holes_filled, "hole", "holes") << " filled";
    if (r.holes_filled && r.intersections_removed) m << ", ";
    if (r.intersections_removed)
      m << count(r.self_intersections, "crossing pair", "crossing pairs") << " of triangles removed"
        << (r.shells_merged > 1 ? " (the union of " + std::to_string(r.shells_merged) + " crossing shells)" : std::string());
    m << " near";
    for (const auto& p : r.repair_locations)
      m << " (" << p[0] / r.scale << ", " << p[1] / r.scale << ", " << p[2] / r.scale << ")";
    m << " (file units); enclosed volume changed by " << 100 * r.repair_volume_change << " %, largest vertex move "
      << r.repair_largest_move << " m";
    r.notes.push_back(m.str());
  }

  // 7. Components, and each oriented outward: nested shells bound a volume
  // together when the surface is valid; otherwise each component by itself.
  auto cc = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:component", 0).first;
  r.components = PMP::connected_components(mesh, cc);
  if (r.components > 1) r.notes.push_back(std::to_string(r.components) + " connected components (one rigid body)");
  if (r.border_edges == 0 && crossing.empty())
    PMP::orient_to_bound_a_volume(mesh);
  else
    PMP::orient(mesh);

  // 8. The repaired surface: used vertices only, in mesh order.
  TriangleSurface s;
  std::vector<int> vertex(mesh.number_of_vertices(), -1);
  const ReadOrientation read(merged.triangles);
  for (auto f : mesh.faces()) {
    std::array<int, 3> t;
    std::array<std::size_t, 3> as_merged;
    int c = 0;
    for (auto v : mesh.vertices_around_face(mesh.halfedge(f))) {
      if (vertex[v] < 0) {
        vertex[v] = static_cast<int>(s.vertices.size());
        const Point& p = mesh.point(v);
        s.vertices.push_back({{p.x(), p.y(), p.z()}});
      }
      t[c] = vertex[v];
      const Point& p = mesh.point(v);
      as_merged[c] = merged.index({p.x(), p.y(), p.z()});
      ++c;
    }
    s.triangles.push_back(t);
    // Triangles made by the repair have no triangle as read to compare with.
    if (std::find(as_merged.begin(), as_merged.end(), SIZE_MAX) == as_merged.end() && read.reversed(as_merged))
      ++r.faces_reoriented;
  }
  if (r.faces_reoriented > 0)
    r.notes.push_back("reversed the vertex order of " + count(r.faces_reoriented, "triangle", "triangles") +
                      " so that every normal points out of the solid");

  r.triangles = s.triangles.size();
  surface_bounds(s, r.lower, r.upper);
  r.area = surface_area(s);
  r.mass = surface_mass_properties(s);
  if (r.problems.empty() && !(r.mass.volume > 0))
    r.problems.push_back("the closed surface encloses no volume");
  if (surface) *surface = std::move(s);
  return r;
}

std::string problems_message(const SurfaceReport& r) {
  std::string m;
  for (const auto& p : r.problems) m += (m.empty() ? "" : "\n") + r.file + ": " + p;
  return m;
}

TriangleSurface load_stl_surface(const std::string& path, double scale, SurfaceReport* report) {
  TriangleSurface s;
  SurfaceReport r = inspect_stl(path, scale, &s);
  if (!r.usable()) throw InputError(problems_message(r));
  if (report) *report = std::move(r);
  return s;
}

void write_stl(const std::string& path, const TriangleSurface& s, double scale, const std::string& header) {
  std::ofstream o(path, std::ios::binary);
  char h[80] = {};
  std::snprintf(h, sizeof h, "%s", header.c_str());
  o.write(h, 80);
  const std::uint32_t n = static_cast<std::uint32_t>(s.triangles.size());
  o.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : s.triangles) {
    const Vec<3>& a = s.vertices[t[0]];
    const Vec<3>& b = s.vertices[t[1]];
    const Vec<3>& c = s.vertices[t[2]];
    Vec<3> nrm = cross(b - a, c - a);
    const double len = std::sqrt(dot(nrm, nrm));
    if (len > 0) nrm = nrm * (1 / len);
    float rec[12];
    for (int k = 0; k < 3; ++k) {
      rec[k] = static_cast<float>(nrm[k]);
      rec[3 + k] = static_cast<float>(a[k] / scale);
      rec[6 + k] = static_cast<float>(b[k] / scale);
      rec[9 + k] = static_cast<float>(c[k] / scale);
    }
    o.write(reinterpret_cast<const char*>(rec), sizeof rec);
    const std::uint16_t attr = 0;
    o.write(reinterpret_cast<const char*>(&attr), 2);
  }
  o.close();
  if (!o) throw RunError(path + ": cannot write the STL file" + os_reason());
}

}  // namespace ibdem
