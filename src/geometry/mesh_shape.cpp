// Signed distance to a closed triangle surface (mesh_shape.hpp).
#include "ibdem/geometry/mesh_shape.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ibdem/geometry/stl_surface.hpp"

namespace ibdem {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, K>;
using Tree = Side::AABB_tree;  // one tree serves both the distance and the side

class MeshShape final : public SolidShape {
 public:
  MeshShape(const TriangleSurface& s, std::string name) : name_(std::move(name)), surface_(s) {
    std::vector<Mesh::Vertex_index> v;
    v.reserve(s.vertices.size());
    for (const Vec<3>& p : s.vertices) v.push_back(mesh_.add_vertex(Point(p[0], p[1], p[2])));
    for (const auto& t : s.triangles) {
      if (mesh_.add_face(v[t[0]], v[t[1]], v[t[2]]) == Mesh::null_face())
        throw std::invalid_argument("make_mesh_shape: the triangles do not form a manifold surface");
      const Vec<3> n = cross(s.vertices[t[1]] - s.vertices[t[0]], s.vertices[t[2]] - s.vertices[t[0]]);
      const double l = norm(n);
      normals_.push_back(l > 0 ? n * (1 / l) : Vec<3>{{0, 0, 1}});
    }
    for (auto h : mesh_.halfedges())
      if (mesh_.is_border(h)) throw std::invalid_argument("make_mesh_shape: the surface is not closed");
    surface_bounds(s, lower_, upper_);
    on_surface_ = 1e-10 * norm(upper_ - lower_);
    mass_ = surface_mass_properties(s);
    tree_ = std::make_unique<Tree>(mesh_.faces().begin(), mesh_.faces().end(), mesh_);
    tree_->build();
    const auto start = hints();  // copied into the tree's kd-tree
    tree_->accelerate_distance_queries(start.begin(), start.end());
    side_ = std::make_unique<Side>(*tree_);
  }
  MeshShape(const MeshShape&) = delete;  // the tree points into mesh_
  MeshShape& operator=(const MeshShape&) = delete;

  // Start points of the closest-point search. CGAL's default is one vertex
  // per triangle; on long slivers (the side of a tessellated tube, 10 mm by
  // 61 um) the nearest of them can be half a tube away, and the search
  // starts from a poor bound: 9.4 us a query on the tube, 2.4 us with these
  // hints, each centroid and points every diagonal/64 along longer edges.
  std::vector<Tree::Point_and_primitive_id> hints() const {
    const double spacing = norm(upper_ - lower_) / 64;
    std::vector<Tree::Point_and_primitive_id> h;
    for (auto f : mesh_.faces()) {
      Point p[3];
      int c = 0;
      for (auto v : mesh_.vertices_around_face(mesh_.halfedge(f))) p[c++] = mesh_.point(v);
      h.emplace_back(CGAL::centroid(p[0], p[1], p[2]), f);
      for (int e = 0; e < 3; ++e) {
        const Point &a = p[e], &b = p[(e + 1) % 3];
        const int n = std::min(64, static_cast<int>(std::sqrt(CGAL::squared_distance(a, b)) / spacing));
        for (int i = 1; i <= n; ++i) h.emplace_back(CGAL::barycenter(a, 1.0 - double(i) / (n + 1), b, double(i) / (n + 1)), f);
      }
    }
    return h;
  }

  double distance(const Vec<3>& x, Vec<3>* n) const override {
    const Point p(x[0], x[1], x[2]);
    const auto [c, face] = tree_->closest_point_and_primitive(p);
    const Vec<3> r{{x[0] - c.x(), x[1] - c.y(), x[2] - c.z()}};
    const double d = norm(r);
    const CGAL::Bounded_side side = (*side_)(p);
    if (side == CGAL::ON_BOUNDARY) {
      if (n) *n = normals_[face];
      return 0;
    }
    const double s = side == CGAL::ON_UNBOUNDED_SIDE ? 1.0 : -1.0;
    if (n) *n = d > on_surface_ ? r * (s / d) : normals_[face];
    return s * d;
  }
  Vec<3> lower() const override { return lower_; }
  Vec<3> upper() const override { return upper_; }
  MassProperties mass_properties() const override { return mass_; }
  void surface_mesh(std::vector<Vec<3>>& points, std::vector<std::array<int, 3>>& triangles, int) const override {
    points = surface_.vertices;
    triangles = surface_.triangles;
  }
  std::string describe() const override {
    return name_ + ", " + std::to_string(surface_.triangles.size()) + " triangles";
  }

 private:
  std::string name_;
  TriangleSurface surface_;  // for display
  Mesh mesh_;
  std::vector<Vec<3>> normals_;  // per face index
  Vec<3> lower_, upper_;
  double on_surface_;
  MassProperties mass_;
  std::unique_ptr<Tree> tree_;
  std::unique_ptr<Side> side_;
};

}  // namespace

std::unique_ptr<SolidShape> make_mesh_shape(const TriangleSurface& surface, const std::string& name) {
  return std::make_unique<MeshShape>(surface, name);
}

std::unique_ptr<SolidShape> make_stl_shape(const std::string& path, double scale) {
  return make_mesh_shape(load_stl_surface(path, scale), "STL " + path);
}

}  // namespace ibdem
