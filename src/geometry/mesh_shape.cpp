// Signed distance to a closed triangle surface (mesh_shape.hpp).
#include "ibdem/geometry/mesh_shape.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ibdem/geometry/stl_surface.hpp"
#include "local_distance.hpp"

namespace ibdem {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Side = CGAL::Side_of_triangle_mesh<Mesh, K>;
using Tree = Side::AABB_tree;  // CGAL's tree: only for the fallback side test

Vec<3> unit(const Vec<3>& v) {
  const double l = norm(v);
  return l > 0 ? v * (1 / l) : Vec<3>{{0, 0, 0}};
}

// One triangle, as the queries read it: a corner, two edges, the unit
// normal, the edge lengths, twice the area, the bounding box.
struct Face {
  Vec<3> a, ab, ac, n;
  double lab, lbc, lac, area2;
  Vec<3> lo, hi;
};

class MeshShape final : public SolidShape, public detail::BatchDistance {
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
    if (s.triangles.empty()) throw std::invalid_argument("make_mesh_shape: no triangles");
    for (auto h : mesh_.halfedges())
      if (mesh_.is_border(h)) throw std::invalid_argument("make_mesh_shape: the surface is not closed");
    surface_bounds(s, lower_, upper_);
    on_surface_ = 1e-10 * norm(upper_ - lower_);
    scale_ = norm(upper_ - lower_);
    for (int k = 0; k < 3; ++k) scale_ += std::max(std::abs(lower_[k]), std::abs(upper_[k]));
    mass_ = surface_mass_properties(s);
    pseudonormals();
    std::vector<int> order(faces_.size());
    for (std::size_t f = 0; f < order.size(); ++f) order[f] = static_cast<int>(f);
    nodes_.reserve(2 * faces_.size() / kLeaf + 2);
    build_hierarchy(order, 0, static_cast<int>(order.size()));
    leaf_faces_ = std::move(order);
    // CGAL's tree serves only the fallback side test (ray parity).
    tree_ = std::make_unique<Tree>(mesh_.faces().begin(), mesh_.faces().end(), mesh_);
    tree_->build();
    side_ = std::make_unique<Side>(*tree_);
  }
  MeshShape(const MeshShape&) = delete;  // the tree points into mesh_
  MeshShape& operator=(const MeshShape&) = delete;

  // Angle-weighted pseudonormals (Baerentzen & Aanaes, IEEE TVCG 11(3) 2005):
  // of a face its normal, of an edge the sum of its two faces' normals, of a
  // vertex the sum of its faces' normals weighted by their angles there.
  void pseudonormals() {
    const auto& V = surface_.vertices;
    const auto& T = surface_.triangles;
    vertex_normals_.assign(V.size(), Vec<3>::zero());
    face_edges_.resize(T.size());
    faces_.resize(T.size());
    std::unordered_map<std::uint64_t, int> edge_of;  // (low vertex, high vertex) -> edge
    edge_of.reserve(3 * T.size() / 2);
    std::vector<Vec<3>> edge_sum;
    for (std::size_t f = 0; f < T.size(); ++f) {
      const auto& t = T[f];
      const Vec<3>& n = normals_[f];
      Face& F = faces_[f];
      F.a = V[t[0]];
      F.ab = V[t[1]] - V[t[0]];
      F.ac = V[t[2]] - V[t[0]];
      F.n = n;
      F.lab = norm(F.ab);
      F.lac = norm(F.ac);
      F.lbc = norm(F.ac - F.ab);
      F.area2 = norm(cross(F.ab, F.ac));
      for (int k = 0; k < 3; ++k) {
        F.lo[k] = std::min({V[t[0]][k], V[t[1]][k], V[t[2]][k]});
        F.hi[k] = std::max({V[t[0]][k], V[t[1]][k], V[t[2]][k]});
      }
      for (int k = 0; k < 3; ++k) {
        const int i = t[k], j = t[(k + 1) % 3], o = t[(k + 2) % 3];
        // The angle at t[k] between its two edges, by atan2 (accurate at 0 and pi).
        const Vec<3> u = V[j] - V[i], w = V[o] - V[i];
        vertex_normals_[i] += n * std::atan2(norm(cross(u, w)), dot(u, w));
        const std::uint64_t key = (std::uint64_t(std::min(i, j)) << 32) | std::uint64_t(std::max(i, j));
        const auto [it, added] = edge_of.try_emplace(key, static_cast<int>(edge_sum.size()));
        if (added) edge_sum.push_back(Vec<3>::zero());
        edge_sum[it->second] += n;
        face_edges_[f][k] = it->second;  // edge k: t[k] -> t[k + 1]
      }
    }
    edge_normals_.resize(edge_sum.size());
    for (std::size_t e = 0; e < edge_sum.size(); ++e) edge_normals_[e] = unit(edge_sum[e]);  // angle pi each
    for (Vec<3>& n : vertex_normals_) n = unit(n);
  }

  // The side of x (+1 outside, -1 inside) from the pseudonormal of the
  // feature of face f that holds c, the closest point of the surface to x
  // (on f); 0 if that cannot be told for sure. The feature is the Voronoi
  // region of the triangle that x lies in (the regions of Ericson's
  // closest-point test: a vertex, an edge or the face). Every region that x
  // lies in or within `tol` of (rounding) is a candidate: the true one gives
  // the right sign (the theorem), a neighbouring one the same sign near the
  // common boundary, so the candidates must all agree, each by more than
  // the rounding of x - c.
  int pseudonormal_side(const Vec<3>& x, std::size_t f, const Vec<3>& c) const {
    const Face& F = faces_[f];
    const auto& t = surface_.triangles[f];
    const Vec<3> ap = x - F.a, bp = ap - F.ab, cp = ap - F.ac;
    const double d1 = dot(F.ab, ap), d2 = dot(F.ac, ap), d3 = dot(F.ab, bp), d4 = dot(F.ac, bp);
    const double d5 = dot(F.ab, cp), d6 = dot(F.ac, cp);
    const double va = d3 * d6 - d5 * d4, vb = d5 * d2 - d1 * d6, vc = d1 * d4 - d3 * d2;
    const double lab = F.lab, lac = F.lac, lbc = F.lbc, area2 = F.area2;
    if (!(area2 > 0 && lab > 0 && lac > 0 && lbc > 0)) return 0;
    // Region conditions g >= 0 as lengths: distances of x from the planes
    // that bound the regions.
    const double ga = va / (area2 * lbc), gb = vb / (area2 * lac), gc = vc / (area2 * lab);
    const double g[7][3] = {
        {ga, gb, gc},                                  // the face
        {-gc, d1 / lab, -d3 / lab},                    // edge ab (edge 0)
        {-ga, (d4 - d3) / lbc, (d5 - d6) / lbc},       // edge bc (edge 1)
        {-gb, d2 / lac, -d6 / lac},                    // edge ca (edge 2)
        {-d1 / lab, -d2 / lac, -d1 / lab},             // vertex a
        {d3 / lab, (d3 - d4) / lbc, d3 / lab},         // vertex b
        {d6 / lac, (d6 - d5) / lbc, d6 / lac},         // vertex c
    };
    const double amax = std::max({std::abs(ap[0]), std::abs(ap[1]), std::abs(ap[2])});
    const double tol = 1e-9 * (scale_ + amax);
    const double eps = 1e-12 * (scale_ + std::max({std::abs(x[0]), std::abs(x[1]), std::abs(x[2])}));
    const Vec<3> r = x - c;
    int side = 0;
    for (int k = 0; k < 7; ++k) {
      if (std::min({g[k][0], g[k][1], g[k][2]}) < -tol) continue;
      const Vec<3>& n = k == 0   ? F.n
                        : k <= 3 ? edge_normals_[face_edges_[f][k - 1]]
                                 : vertex_normals_[t[k - 4]];
      const double s = dot(r, n);
      if (!(std::abs(s) > eps)) return 0;
      const int here = s > 0 ? 1 : -1;
      if (side != 0 && here != side) return 0;
      side = here;
    }
    return side;
  }

  // Bounding-box hierarchy of the faces for the closest-point search
  // (instead of CGAL's AABB tree search and its kd-tree of start points:
  // the same answers to rounding, 5 x faster on the tube and the pipe,
  // docs/geometry.md): median split of the centroids along the
  // longest axis, leaves of up to kLeaf faces.
  static constexpr int kLeaf = 4;
  struct Node {
    Vec<3> lo, hi;
    int first, count;  // leaf: leaf_faces_[first, first + count); inner (count 0): children first, second
    int second;
  };
  int build_hierarchy(std::vector<int>& order, int begin, int end) {
    const int at = static_cast<int>(nodes_.size());
    nodes_.push_back({});
    Node node{};
    node.lo = {{1e300, 1e300, 1e300}};
    node.hi = {{-1e300, -1e300, -1e300}};
    Vec<3> clo = node.lo, chi = node.hi;
    for (int i = begin; i < end; ++i) {
      const Face& F = faces_[order[i]];
      for (int k = 0; k < 3; ++k) {
        node.lo[k] = std::min(node.lo[k], F.lo[k]);
        node.hi[k] = std::max(node.hi[k], F.hi[k]);
        const double c = 0.5 * (F.lo[k] + F.hi[k]);
        clo[k] = std::min(clo[k], c);
        chi[k] = std::max(chi[k], c);
      }
    }
    if (end - begin <= kLeaf) {
      node.first = begin;
      node.count = end - begin;
    } else {
      int axis = 0;
      for (int k = 1; k < 3; ++k)
        if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
      const int mid = (begin + end) / 2;
      std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, [&](int a, int b) {
        return faces_[a].lo[axis] + faces_[a].hi[axis] < faces_[b].lo[axis] + faces_[b].hi[axis];
      });
      node.count = 0;
      node.first = build_hierarchy(order, begin, mid);
      node.second = build_hierarchy(order, mid, end);
    }
    nodes_[at] = node;
    return at;
  }

  static double box_distance2(const Vec<3>& x, const Vec<3>& lo, const Vec<3>& hi) {
    double s = 0;
    for (int k = 0; k < 3; ++k) {
      const double out = std::max({lo[k] - x[k], x[k] - hi[k], 0.0});
      s += out * out;
    }
    return s;
  }

  // The closest point c of the surface to x, its face and squared distance.
  void closest(const Vec<3>& x, std::size_t& face, Vec<3>& c, double& best) const {
    best = 1e300;
    face = 0;
    std::pair<double, int> stack[128];
    int top = 0;
    stack[top++] = {box_distance2(x, nodes_[0].lo, nodes_[0].hi), 0};
    while (top > 0) {
      const auto [bd, at] = stack[--top];
      if (bd >= best) continue;
      const Node& node = nodes_[at];
      if (node.count > 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          const int f = leaf_faces_[i];
          const Face& F = faces_[f];
          const double plane = dot(x - F.a, F.n);
          if (plane * plane >= best) continue;
          const Vec<3> q = closest_on_face(x, f);
          const Vec<3> r = x - q;
          const double d2 = dot(r, r);
          if (d2 < best) {
            best = d2;
            face = f;
            c = q;
          }
        }
        continue;
      }
      const int a = node.first, b = node.second;
      const double da = box_distance2(x, nodes_[a].lo, nodes_[a].hi), db = box_distance2(x, nodes_[b].lo, nodes_[b].hi);
      // The nearer child on top (searched first).
      if (da <= db) {
        if (db < best) stack[top++] = {db, b};
        if (da < best) stack[top++] = {da, a};
      } else {
        if (da < best) stack[top++] = {da, a};
        if (db < best) stack[top++] = {db, b};
      }
    }
  }

  double distance(const Vec<3>& x, Vec<3>* n) const override {
    std::size_t f;
    Vec<3> c;
    double d2;
    closest(x, f, c, d2);
    const Vec<3> r = x - c;
    const double d = std::sqrt(d2);
    int s = pseudonormal_side(x, f, c);
    if (s == 0) {
      // Fallback (x on or within rounding of the surface, or candidate
      // features that disagree): ray parity with exact predicates.
      fallbacks_.fetch_add(1, std::memory_order_relaxed);
      const CGAL::Bounded_side side = (*side_)(Point(x[0], x[1], x[2]));
      if (side == CGAL::ON_BOUNDARY) {
        if (n) *n = normals_[f];
        return 0;
      }
      s = side == CGAL::ON_UNBOUNDED_SIDE ? 1 : -1;
    }
    if (n) *n = d > on_surface_ ? r * (s / d) : normals_[f];
    return s * d;
  }

  // Closest point of face f to x (Ericson, Real-Time Collision Detection, 5.1.5).
  Vec<3> closest_on_face(const Vec<3>& x, std::size_t f) const {
    const Face& F = faces_[f];
    const Vec<3> ap = x - F.a;
    const double d1 = dot(F.ab, ap), d2 = dot(F.ac, ap);
    if (d1 <= 0 && d2 <= 0) return F.a;
    const Vec<3> bp = ap - F.ab;
    const double d3 = dot(F.ab, bp), d4 = dot(F.ac, bp);
    if (d3 >= 0 && d4 <= d3) return F.a + F.ab;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return F.a + F.ab * (d1 / (d1 - d3));
    const Vec<3> cp = ap - F.ac;
    const double d5 = dot(F.ab, cp), d6 = dot(F.ac, cp);
    if (d6 >= 0 && d5 <= d6) return F.a + F.ac;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return F.a + F.ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
      return F.a + F.ab + (F.ac - F.ab) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double denom = 1 / (va + vb + vc);
    return F.a + F.ab * (vb * denom) + F.ac * (vc * denom);
  }

  // The grid build's batches (local_distance.hpp): the triangles within
  // |centre_distance| + 2 radius of the centre hold the closest point of
  // every x within radius of it; sorted by their distance to the centre,
  // scanned per point with two lower bounds (that distance less |x -
  // centre|, the distance to the triangle's bounding box and to its plane).
  void distances(const Vec<3>& centre, double centre_distance, double radius, const Vec<3>* x, std::size_t count,
                 double* d) const override {
    const double reach = std::abs(centre_distance) + 2 * radius;
    std::vector<std::pair<double, std::size_t>> near;  // (distance to the centre, face)
    int stack[128], top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const int at = stack[--top];
      const Node& node = nodes_[at];
      if (box_distance2(centre, node.lo, node.hi) > reach * reach) continue;
      if (node.count > 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          const int f = leaf_faces_[i];
          const double dc = norm(centre - closest_on_face(centre, f));
          if (dc <= reach) near.emplace_back(dc, f);
        }
      } else {
        stack[top++] = node.first;
        stack[top++] = node.second;
      }
    }
    std::sort(near.begin(), near.end());
    for (std::size_t i = 0; i < count; ++i) {
      const double rx = norm(x[i] - centre);
      double best = 1e300;
      std::size_t bf = 0;
      Vec<3> bc{{0, 0, 0}};
      if (rx <= radius) {
        for (const auto& [dc, f] : near) {
          const double lower = dc - rx;
          if (lower > 0 && lower * lower >= best) break;
          const Face& F = faces_[f];
          double box = 0;
          for (int k = 0; k < 3; ++k) {
            const double out = std::max({F.lo[k] - x[i][k], x[i][k] - F.hi[k], 0.0});
            box += out * out;
          }
          if (box >= best) continue;
          const double plane = dot(x[i] - F.a, F.n);
          if (plane * plane >= best) continue;
          const Vec<3> c = closest_on_face(x[i], f);
          const Vec<3> r = x[i] - c;
          const double d2 = dot(r, r);
          if (d2 < best) {
            best = d2;
            bf = f;
            bc = c;
          }
        }
      }
      const int s = best < 1e300 ? pseudonormal_side(x[i], bf, bc) : 0;
      d[i] = s != 0 ? s * std::sqrt(best) : distance(x[i], nullptr);
    }
  }

  std::size_t side_fallbacks() const override { return fallbacks_.load(std::memory_order_relaxed); }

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
  TriangleSurface surface_;  // for display, and the pseudonormals' topology
  Mesh mesh_;
  std::vector<Vec<3>> normals_;  // per face index
  std::vector<Face> faces_;
  std::vector<std::array<int, 3>> face_edges_;  // edge k of face f: triangles[f][k] -> [k + 1]
  std::vector<Vec<3>> edge_normals_, vertex_normals_;
  Vec<3> lower_, upper_;
  double on_surface_, scale_;
  MassProperties mass_;
  std::vector<Node> nodes_;
  std::vector<int> leaf_faces_;  // faces in leaf order
  std::unique_ptr<Tree> tree_;
  std::unique_ptr<Side> side_;
  mutable std::atomic<std::size_t> fallbacks_{0};
};

}  // namespace

std::unique_ptr<SolidShape> make_mesh_shape(const TriangleSurface& surface, const std::string& name) {
  return std::make_unique<MeshShape>(surface, name);
}

std::unique_ptr<SolidShape> make_stl_shape(const std::string& path, double scale, SurfaceReport* report) {
  SurfaceReport r;
  TriangleSurface s = load_stl_surface(path, scale, &r);
  std::string what = "STL " + path;
  if (r.repaired()) what += " (repaired)";
  if (report) *report = std::move(r);
  return make_mesh_shape(std::move(s), what);
}

}  // namespace ibdem
