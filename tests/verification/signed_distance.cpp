// Signed distance to triangle surfaces and the narrow-band distance grid,
// against the analytic sphere and cylinder (solid_shape.hpp). Numbers in
// docs/geometry.md; run with -s to print the tables.
//
// Sign convention (Eq. 25 of the paper, solid_shape.hpp): distance > 0 in
// the fluid, outside the solid; the normal points out of the solid.
#include <catch2/catch.hpp>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <vector>

#include "ibdem/app/body_shape.hpp"
#include "ibdem/geometry/distance_grid.hpp"
#include "ibdem/geometry/mesh_shape.hpp"
#include "ibdem/geometry/solid_shape.hpp"
#include "ibdem/geometry/triangle_surface.hpp"
#include "ibdem/scene/loader.hpp"
#include "../src/geometry/local_distance.hpp"  // the grid build's batches (internal)

using namespace ibdem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// UV sphere: N segments around z, N/2 stacks, vertices on the sphere.
TriangleSurface uv_sphere(double r, int n) {
  TriangleSurface s;
  const int stacks = n / 2;
  s.vertices.push_back({{0, 0, r}});
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < n; ++j) {
      const double th = kPi * i / stacks, ph = 2 * kPi * j / n;
      s.vertices.push_back({{r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)}});
    }
  s.vertices.push_back({{0, 0, -r}});
  const int south = static_cast<int>(s.vertices.size()) - 1;
  auto ring = [n](int i, int j) { return 1 + (i - 1) * n + (j % n); };
  for (int j = 0; j < n; ++j) {
    s.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    for (int i = 1; i + 1 < stacks; ++i) {
      s.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      s.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
    s.triangles.push_back({ring(stacks - 1, j), south, ring(stacks - 1, j + 1)});
  }
  return s;
}

// Cylinder along z, centred, N segments, caps as fans around their centres.
TriangleSurface cylinder(double r, double length, int n) {
  TriangleSurface s;
  const double h = 0.5 * length;
  for (int j = 0; j < n; ++j) {
    const double ph = 2 * kPi * j / n;
    s.vertices.push_back({{r * std::cos(ph), r * std::sin(ph), -h}});
    s.vertices.push_back({{r * std::cos(ph), r * std::sin(ph), h}});
  }
  s.vertices.push_back({{0, 0, -h}});
  s.vertices.push_back({{0, 0, h}});
  const int bottom = 2 * n, top = 2 * n + 1;
  for (int j = 0; j < n; ++j) {
    const int b0 = 2 * j, t0 = 2 * j + 1, b1 = 2 * ((j + 1) % n), t1 = b1 + 1;
    s.triangles.push_back({b0, b1, t1});
    s.triangles.push_back({b0, t1, t0});
    s.triangles.push_back({top, t0, t1});
    s.triangles.push_back({bottom, b1, b0});
  }
  return s;
}

// An L-shaped prism (non-convex: a concave edge along z at (a, a), saddle
// vertices at its ends), |z| <= h, the L {0 < x < 2a, 0 < y < a} united with
// {0 < x < a, 0 < y < 2a}; caps as fans from the reflex corner.
TriangleSurface l_prism(double a, double h) {
  TriangleSurface s;
  const double P[6][2] = {{0, 0}, {2 * a, 0}, {2 * a, a}, {a, a}, {a, 2 * a}, {0, 2 * a}};
  for (const auto& q : P) {
    s.vertices.push_back({{q[0], q[1], -h}});
    s.vertices.push_back({{q[0], q[1], h}});
  }
  for (int i = 0; i < 6; ++i) {
    const int b0 = 2 * i, t0 = b0 + 1, b1 = 2 * ((i + 1) % 6), t1 = b1 + 1;
    s.triangles.push_back({b0, b1, t1});
    s.triangles.push_back({b0, t1, t0});
  }
  for (int i : {4, 5, 0, 1}) {  // fans from corner 3: (3, 4, 5), (3, 5, 0), (3, 0, 1), (3, 1, 2)
    const int j = (i + 1) % 6;
    s.triangles.push_back({2 * 3 + 1, 2 * i + 1, 2 * j + 1});
    s.triangles.push_back({2 * 3, 2 * j, 2 * i});
  }
  return s;
}

// The side of the L-prism: +1 outside, -1 inside, 0 on its surface.
int l_prism_side(const Vec<3>& x, double a, double h) {
  auto in_box = [&](double x1, double y1) {  // -1 inside (open), 0 on the boundary, +1 outside (closed)
    const double m = std::min({x[0], x1 - x[0], x[1], y1 - x[1], x[2] + h, h - x[2]});
    return m > 0 ? -1 : m == 0 ? 0 : 1;
  };
  const int u = in_box(2 * a, a), v = in_box(a, 2 * a);
  if (u < 0 || v < 0) return -1;
  if (u > 0 && v > 0) return 1;
  return 0;  // on a boundary of one box and not inside the other: on the surface, or on the internal wall
}

// Angle-weighted pseudonormals (Baerentzen & Aanaes 2005) computed here
// independently of mesh_shape.cpp: per vertex, per edge (as a map from the
// ordered vertex pair), per face.
struct Pseudonormals {
  std::vector<Vec<3>> vertex, face;
  std::vector<std::array<int, 2>> edges;
  std::vector<Vec<3>> edge;
  std::vector<std::vector<int>> vertex_faces;
};

Pseudonormals pseudonormals(const TriangleSurface& s) {
  Pseudonormals p;
  p.vertex.assign(s.vertices.size(), Vec<3>::zero());
  p.vertex_faces.resize(s.vertices.size());
  std::map<std::pair<int, int>, int> index;
  for (std::size_t f = 0; f < s.triangles.size(); ++f) {
    const auto& t = s.triangles[f];
    Vec<3> n = cross(s.vertices[t[1]] - s.vertices[t[0]], s.vertices[t[2]] - s.vertices[t[0]]);
    n = n * (1 / norm(n));
    p.face.push_back(n);
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3], o = t[(k + 2) % 3];
      const Vec<3> u = s.vertices[j] - s.vertices[i], w = s.vertices[o] - s.vertices[i];
      p.vertex[i] += n * std::acos(dot(u, w) / (norm(u) * norm(w)));
      p.vertex_faces[i].push_back(static_cast<int>(f));
      const auto key = std::make_pair(std::min(i, j), std::max(i, j));
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, static_cast<int>(p.edges.size())).first;
        p.edges.push_back({key.first, key.second});
        p.edge.push_back(Vec<3>::zero());
      }
      p.edge[it->second] += n;
    }
  }
  for (Vec<3>& n : p.vertex) n = n * (1 / norm(n));
  for (Vec<3>& n : p.edge) n = n * (1 / norm(n));
  return p;
}

// Points off every feature along directions where the side is known: each
// vertex, edge midpoint and centroid moved by +-t along its pseudonormal
// (inside the feature's Voronoi region), and each vertex and edge midpoint
// moved along the normal of each face touching it (on the boundary between
// the Voronoi regions of the face and the feature: the hardest place for the
// feature classification). `expected(x)`: +1, -1, 0 to skip.
struct SignCount {
  std::size_t checked = 0, wrong = 0;
};

SignCount feature_signs(const SolidShape& mesh, const TriangleSurface& s, const std::function<int(const Vec<3>&, int)>& expected,
                        const std::vector<double>& steps) {
  const Pseudonormals pn = pseudonormals(s);
  SignCount c;
  auto check = [&](const Vec<3>& p, const Vec<3>& n) {
    for (double t : steps)
      for (int side : {1, -1}) {
        const Vec<3> x = p + n * (side * t);
        const int e = expected(x, side);
        if (e == 0) continue;
        ++c.checked;
        const double d = mesh.distance(x, nullptr);
        c.wrong += !(e > 0 ? d > 0 : d < 0);
      }
  };
  for (std::size_t v = 0; v < s.vertices.size(); ++v) {
    check(s.vertices[v], pn.vertex[v]);
    for (int f : pn.vertex_faces[v]) check(s.vertices[v], pn.face[f]);
  }
  for (std::size_t e = 0; e < pn.edges.size(); ++e) {
    const Vec<3> m = (s.vertices[pn.edges[e][0]] + s.vertices[pn.edges[e][1]]) * 0.5;
    check(m, pn.edge[e]);
    check(s.vertices[pn.edges[e][0]], pn.edge[e]);  // the edge/vertex boundary
  }
  for (std::size_t f = 0; f < s.triangles.size(); ++f) {
    const auto& t = s.triangles[f];
    const Vec<3> g = (s.vertices[t[0]] + s.vertices[t[1]] + s.vertices[t[2]]) * (1.0 / 3);
    check(g, pn.face[f]);
    // Points of each edge moved along this face's normal: face/edge boundary.
    for (int k = 0; k < 3; ++k) check((s.vertices[t[k]] * 0.75 + s.vertices[t[(k + 1) % 3]] * 0.25), pn.face[f]);
  }
  return c;
}

// Points x with |analytic distance| <= band, uniform in the grown box.
std::vector<Vec<3>> points_near(const SolidShape& shape, double band, int count, unsigned seed, bool plane = false) {
  std::mt19937_64 rng(seed);
  const Vec<3> lo = shape.lower(), hi = shape.upper();
  std::vector<Vec<3>> out;
  while (static_cast<int>(out.size()) < count) {
    Vec<3> x;
    for (int k = 0; k < 3; ++k) x[k] = std::uniform_real_distribution<double>(lo[k] - band, hi[k] + band)(rng);
    if (plane) x[2] = 0;
    if (std::abs(shape.distance(x, nullptr)) <= band) out.push_back(x);
  }
  return out;
}

// Points on the surface where the ray casting is hardest: every vertex,
// every edge midpoint, every triangle centroid.
std::vector<Vec<3>> surface_features(const TriangleSurface& s) {
  std::vector<Vec<3>> p = s.vertices;
  for (const auto& t : s.triangles) {
    const Vec<3> &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    p.push_back((a + b) * 0.5);
    p.push_back((b + c) * 0.5);
    p.push_back((c + a) * 0.5);
    p.push_back((a + b + c) * (1.0 / 3));
  }
  return p;
}

double relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

struct Tessellation {
  const char* name;
  std::function<TriangleSurface(int)> mesh;
  std::shared_ptr<const SolidShape> exact;
  double radius;
  // Bound on max error / chord error r (1 - cos(pi/N)) (see below).
  double chord_factor;
};

std::vector<Tessellation> tessellations() {
  const double r = 1e-3;
  // UV sphere: the farthest point of a latitude-longitude quad from the
  // sphere is its centre, r (1 - cos^2(pi/N)) ~ 2 r (1 - cos(pi/N)): factor
  // 2, and 2.05 for the O(1/N^2) rest. Cylinder: the chords of the circle
  // are the only approximation: factor 1 (1.001 for round-off).
  return {{"sphere", [r](int n) { return uv_sphere(r, n); }, make_sphere(r), r, 2.05},
          {"cylinder", [r](int n) { return cylinder(r, 4 * r, n); }, make_cylinder(r, {{0, 0, 1}}, 4 * r), r, 1.001}};
}

const int kSegments[] = {16, 32, 64, 128, 256};

// The grid against its exact shape at points in the band: the largest
// errors of distance and normal where the grid answers, and how many points
// it left to the exact shape although they lie inside band - bound (where
// the interpolant cannot reach past the band edge).
struct BandErrors {
  double distance = 0, normal = 0;
  std::size_t missed = 0;
};

BandErrors band_errors(const DistanceGrid& grid, const SolidShape& exact, const std::vector<Vec<3>>& points,
                       double bound) {
  BandErrors e;
  for (const Vec<3>& x : points) {
    double d;
    Vec<3> n, ne;
    const double truth = exact.distance(x, &ne);
    if (grid.lookup(x, &d, &n) != DistanceGrid::Lookup::interpolated) {
      e.missed += std::abs(truth) < grid.stats().band - bound;
      continue;
    }
    e.distance = std::max(e.distance, std::abs(d - truth));
    e.normal = std::max(e.normal, norm(n - ne));
    if (grid.stats().dimensions == 2) CHECK(n[2] == 0.0);
  }
  return e;
}

}  // namespace

TEST_CASE("Distance to a tessellated sphere and cylinder: second order in the segment size", "[distance]") {
  for (const Tessellation& t : tessellations()) {
    const auto points = points_near(*t.exact, 0.1 * t.radius, 3000, 7);
    std::printf("\n%s, r = %g m, %zu points with |d| <= 0.1 r:\n%8s %10s %12s %14s %8s %10s\n", t.name, t.radius,
                points.size(), "N", "triangles", "max error", "error/chord", "order", "seconds");
    double previous = 0;
    for (int n : kSegments) {
      // seconds: building the shape (its search tree) and the queries, for docs/accuracy.md.
      const auto t0 = std::chrono::steady_clock::now();
      const TriangleSurface s = t.mesh(n);
      const auto mesh = make_mesh_shape(s, t.name);
      double worst = 0;
      for (const Vec<3>& x : points) worst = std::max(worst, std::abs(mesh->distance(x, nullptr) - t.exact->distance(x, nullptr)));
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double chord = t.radius * (1 - std::cos(kPi / n));
      const double order = previous > 0 ? std::log2(previous / worst) : 0;
      std::printf("%8d %10zu %12.4e %14.4f %8.3f %10.4f\n", n, s.triangles.size(), worst, worst / chord, order, seconds);
      CHECK(worst <= t.chord_factor * chord);
      // Second order: the error is the chord's sagitta, ~ r (pi/N)^2 / 2;
      // 1.9 leaves room for the random points missing the worst place.
      if (previous > 0 && n >= 64) CHECK(order >= 1.9);
      previous = worst;
    }
  }
}

TEST_CASE("The sign is right everywhere, including next to edges and vertices", "[distance][sign]") {
  // The tessellations are convex and contain the origin, so on the ray from
  // the origin through a surface point p, (1 + e) p is outside and (1 - e) p
  // inside for any e > 0: exact expectations for Side_of_triangle_mesh at
  // vertices (up to N triangles meet at a cap centre), edges and faces.
  for (const Tessellation& t : tessellations()) {
    const TriangleSurface s = t.mesh(64);
    const auto mesh = make_mesh_shape(s, t.name);
    std::size_t checked = 0, wrong = 0;
    for (const Vec<3>& p : surface_features(s)) {
      Vec<3> n;
      const double d0 = mesh->distance(p, &n);
      CHECK(std::abs(d0) <= 1e-15);  // on the surface (rounding of the midpoints)
      CHECK(norm(n) == Approx(1.0).epsilon(1e-12));
      for (double e : {1e-3, 1e-6, 1e-9, 1e-12}) {
        const double out = mesh->distance(p * (1 + e), nullptr), in = mesh->distance(p * (1 - e), nullptr);
        wrong += !(out > 0) + !(in < 0);
        // At most the distance to p itself, up to the rounding of (1 + e) p
        // to doubles (a few ulp of |p|: 1e-18 m at 1 mm).
        CHECK(std::abs(out) <= e * norm(p) + 8 * DBL_EPSILON * norm(p));
        checked += 2;
      }
    }
    std::printf("\n%s, N = 64: %zu points next to vertices, edges and faces, %zu with the wrong sign "
                "(%zu queries with the side by ray parity, the points on the surface among them)\n",
                t.name, checked, wrong, dynamic_cast<const detail::BatchDistance&>(*mesh).side_fallbacks());
    CHECK(wrong == 0);
    // Random points farther from the analytic surface than the chord error
    // are on the same side of both.
    const double chord = t.radius * (1 - std::cos(kPi / 64));
    std::size_t disagree = 0, far = 0;
    for (const Vec<3>& x : points_near(*t.exact, 0.05 * t.radius, 5000, 11)) {
      const double exact = t.exact->distance(x, nullptr);
      if (std::abs(exact) <= t.chord_factor * chord) continue;
      ++far;
      disagree += (mesh->distance(x, nullptr) > 0) != (exact > 0);
    }
    CHECK(far > 1000);
    CHECK(disagree == 0);
  }
}

TEST_CASE("Normals of the tessellated surface point outward", "[distance][normal]") {
  // The nearest point lies on a triangle whose normal differs from the
  // radial (or cylinder) normal by at most its angular half-diagonal,
  // ~ sqrt(2) pi / N; at edges and vertices (x - c) / |x - c| lies between
  // the faces' normals. Bound: 2 pi / N.
  for (const Tessellation& t : tessellations()) {
    const int n = 64;
    const auto mesh = make_mesh_shape(t.mesh(n), t.name);
    double worst = 0;
    for (const Vec<3>& x : points_near(*t.exact, 0.1 * t.radius, 2000, 13)) {
      Vec<3> nm, ne;
      const double d = t.exact->distance(x, &ne);
      if (std::abs(d) < 0.02 * t.radius) continue;  // away from the facets' own scale
      mesh->distance(x, &nm);
      CHECK(norm(nm) == Approx(1.0).epsilon(1e-12));
      worst = std::max(worst, norm(nm - ne));
    }
    std::printf("\n%s, N = %d: largest |n_mesh - n_exact| %.4f (bound 2 pi / N = %.4f)\n", t.name, n, worst,
                2 * kPi / n);
    CHECK(worst <= 2 * kPi / n);
  }
}

TEST_CASE("Volume and inertia of the tessellations converge to the analytic ones", "[mass]") {
  // Inscribed tessellations lose volume ~ (pi/N)^2 (the area of a polygon
  // inscribed in a circle is (N/2pi) sin(2pi/N) of it): second order, and
  // the inertia alike. Signed-tetrahedra sums: surface_mass_properties.
  for (const Tessellation& t : tessellations()) {
    const MassProperties exact = t.exact->mass_properties();
    std::printf("\n%s mass properties (analytic V = %.6e m^3, Ixx = %.6e, Izz = %.6e):\n%8s %12s %12s %12s %8s\n",
                t.name, exact.volume, exact.inertia[0], exact.inertia[8], "N", "dV/V", "dIxx/Ixx", "dIzz/Izz",
                "order");
    double previous = 0;
    for (int n : kSegments) {
      const MassProperties m = surface_mass_properties(t.mesh(n));
      const double ev = relative(m.volume, exact.volume), ex = relative(m.inertia[0], exact.inertia[0]),
                   ez = relative(m.inertia[8], exact.inertia[8]);
      const double order = previous > 0 ? std::log2(previous / ev) : 0;
      std::printf("%8d %12.4e %12.4e %12.4e %8.3f\n", n, ev, ex, ez, order);
      // A tessellation inside the solid has less volume. The cylinder loses
      // 1 - (N/2pi) sin(2pi/N) ~ (2/3) pi^2/N^2, the UV sphere (measured)
      // 1.6 pi^2/N^2: 2 pi^2/N^2 bounds both; the inertia (measured up to
      // 2.5 pi^2/N^2) within 4 pi^2/N^2.
      CHECK(m.volume < exact.volume);
      CHECK(ev <= 2 * kPi * kPi / (n * n));
      CHECK(ex <= 4 * kPi * kPi / (n * n));
      CHECK(ez <= 4 * kPi * kPi / (n * n));
      if (previous > 0) CHECK(order == Approx(2.0).margin(0.05));  // smooth error: the order is sharp
      for (int k = 0; k < 3; ++k) CHECK(std::abs(m.centroid[k]) <= 1e-15);  // symmetric
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (i != j) CHECK(std::abs(m.inertia[3 * i + j]) <= 1e-12 * exact.inertia[0]);
      previous = ev;
    }
  }
}

TEST_CASE("Distance grid against an analytic sphere: second order inside the band, exact outside", "[grid]") {
  // Trilinear interpolation of a smooth f errs by at most
  // (h^2/8)(max|f_xx| + max|f_yy| + max|f_zz|) in a cell (one 1-D linear
  // error of h^2/8 max|f''| per axis; interpolation does not amplify). For
  // the distance to a sphere, |f_kk| <= 1/rho (the Hessian is (1 - n n^T) /
  // rho), rho >= r - band - sqrt(3) h in any cell of the band: bound
  // 3 h^2 kappa / 8 with kappa = 1/(r - band - sqrt(3) h), plus the float
  // storage, 6e-8 |d|. The interpolated gradient is a difference quotient
  // per axis, each within sqrt(3) h of x: |n_grid - n| <= 3 h kappa.
  const double r = 1e-3, band = 0.2 * r;
  auto sphere = std::shared_ptr<const SolidShape>(make_sphere(r));
  const auto inside_band = points_near(*sphere, band, 4000, 17);
  std::printf("\ngrid over sphere r = %g m, band %g m, %zu points in the band:\n%10s %12s %12s %8s %12s %12s %8s %10s %8s\n",
              r, band, inside_band.size(), "h", "max error", "bound", "ratio", "normal err", "bound", "order", "MB",
              "build s");
  double previous = 0;
  for (double h : {r / 10, r / 20, r / 40}) {
    const DistanceGrid grid(sphere, h, band, 3);
    const double kappa = 1 / (r - band - std::sqrt(3.0) * h);
    const double bound = 3 * h * h * kappa / 8 + 6e-8 * band, nbound = 3 * h * kappa;
    const BandErrors e = band_errors(grid, *sphere, inside_band, bound);
    const double worst = e.distance, nworst = e.normal;
    const double order = previous > 0 ? std::log2(previous / worst) : 0;
    std::printf("%10.3e %12.4e %12.4e %8.3f %12.4e %12.4e %8.3f %10.3f %8.3f\n", h, worst, bound, worst / bound, nworst,
                nbound, order, grid.stats().bytes / 1048576.0, grid.stats().build_seconds);
    CHECK(e.missed == 0);  // the whole band is served by the grid
    CHECK(worst <= bound);
    CHECK(nworst <= nbound);
    if (previous > 0) CHECK(order >= 1.8);
    previous = worst;

    // Outside the band and outside the grid: the exact shape's answer, bit
    // for bit (distance and normal).
    std::mt19937_64 rng(19);
    std::uniform_real_distribution<double> u(-3 * r, 3 * r);
    std::size_t outside = 0;
    for (int i = 0; i < 4000; ++i) {
      const Vec<3> x{{u(rng), u(rng), u(rng)}};
      Vec<3> n, ne;
      const double exact = sphere->distance(x, &ne);
      if (std::abs(exact) <= band * 1.01) continue;
      ++outside;
      double d;
      CHECK(grid.lookup(x, &d, nullptr) != DistanceGrid::Lookup::interpolated);
      CHECK(grid.distance(x, &n) == exact);
      CHECK((n[0] == ne[0] && n[1] == ne[1] && n[2] == ne[2]));
    }
    CHECK(outside > 2000);
  }
}

TEST_CASE("Distance grid in 2-D on z = 0: the tube of the paper", "[grid][2d]") {
  // The tube (geometry/tube_d5mm.stl, 256 segments) cut by z = 0 is a
  // 256-gon; its exact distance has kinks where the nearest facet changes:
  // the gradient turns by theta = 2 pi / 256 there. Bilinear error per cell:
  // smooth part 2 h^2 kappa / 8, kappa = 1/(r - band - sqrt(2) h), plus for
  // a kink (h/4) theta per axis (the 1-D linear interpolation error of a
  // function whose slope jumps by theta is at most h theta / 4).
  const double r = 2.5e-3, band = 1e-4;
  auto tube = std::shared_ptr<const SolidShape>(make_stl_shape(std::string(IBDEM_SOURCE_DIR) + "/geometry/tube_d5mm.stl", 1.0));
  const double theta = 2 * kPi / 256;
  const auto in_band = points_near(*tube, band, 3000, 23, true);
  std::printf("\n2-D grid over %s, band %g m, %zu points on z = 0 in the band:\n%10s %12s %12s %8s %12s %10s %8s\n",
              tube->describe().c_str(), band, in_band.size(), "h", "max error", "bound", "ratio", "normal err", "MB",
              "build s");
  for (double h : {2e-5, 1e-5, 5e-6}) {
    const DistanceGrid grid(tube, h, band, 2);
    const double kappa = 1 / (r - band - std::sqrt(2.0) * h);
    const double bound = 2 * h * h * kappa / 8 + 2 * (h / 4) * theta + 6e-8 * band;
    const BandErrors e = band_errors(grid, *tube, in_band, bound);
    const double worst = e.distance, nworst = e.normal;
    std::printf("%10.3e %12.4e %12.4e %8.3f %12.4e %10.3f %8.3f\n", h, worst, bound, worst / bound, nworst,
                grid.stats().bytes / 1048576.0, grid.stats().build_seconds);
    CHECK(e.missed == 0);
    CHECK(worst <= bound);
    // The exact normal itself jumps by theta at a kink, and the smooth part
    // of the gradient errs by 2 sqrt(2) h kappa (as in 3-D, two axes).
    CHECK(nworst <= theta + 2 * std::sqrt(2.0) * h * kappa);
    // Off the plane, the exact answer.
    for (std::size_t i = 0; i < 200; ++i) {
      const Vec<3> x{{in_band[i][0], in_band[i][1], 1e-4}};
      double d;
      CHECK(grid.lookup(x, &d, nullptr) == DistanceGrid::Lookup::outside);
      CHECK(grid.distance(x, nullptr) == tube->distance(x, nullptr));
    }
  }
  // The smooth case: an infinite analytic cylinder (a prism along z), where
  // only the smooth bound applies.
  auto disc = std::shared_ptr<const SolidShape>(make_cylinder(r, {{0, 0, 1}}, 0));
  const double h = 1e-5;
  const DistanceGrid grid(disc, h, band, 2);
  const double bound = 2 * h * h / (8 * (r - band - std::sqrt(2.0) * h)) + 6e-8 * band;
  double worst = 0;
  for (const Vec<3>& x : points_near(*disc, 0.9 * band, 3000, 29, true)) {
    double d;
    REQUIRE(grid.lookup(x, &d, nullptr) == DistanceGrid::Lookup::interpolated);
    worst = std::max(worst, std::abs(d - disc->distance(x, nullptr)));
  }
  std::printf("2-D grid over an analytic cylinder, h = %g m: max error %.4e, bound %.4e (ratio %.3f)\n", h, worst,
              bound, worst / bound);
  CHECK(worst <= bound);
  std::printf("%s\n", grid.describe().c_str());
}

TEST_CASE("Concurrent queries give the serial answers", "[distance][threads]") {
  // OpenMP threads share one shape: the CGAL trees are built up front, so
  // the queries only read (mesh_shape.hpp).
  const auto mesh = make_mesh_shape(uv_sphere(1e-3, 64), "sphere");
  const auto sphere = make_sphere(1e-3);
  const auto points = points_near(*sphere, 1e-4, 4000, 31);
  std::vector<double> serial(points.size()), parallel(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) serial[i] = mesh->distance(points[i], nullptr);
#pragma omp parallel for num_threads(2)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(points.size()); ++i)
    parallel[i] = mesh->distance(points[i], nullptr);
  CHECK(serial == parallel);
}

TEST_CASE("The sign from pseudonormals: in and on the Voronoi regions of vertices, edges, faces", "[distance][sign]") {
  // mesh_shape.cpp takes the side from the angle-weighted pseudonormal of
  // the feature holding the closest point (Baerentzen & Aanaes 2005). Points
  // along each feature's pseudonormal lie inside its Voronoi region; points
  // along a touching face's normal lie on the boundary between the regions
  // (where the classification is decided by rounding).
  const std::vector<double> steps = {1e-7, 1e-10, 1e-13};  // m, for r = 1 mm
  for (const Tessellation& t : tessellations()) {
    const TriangleSurface s = t.mesh(64);
    const auto mesh = make_mesh_shape(s, t.name);
    // Convex: inside iff behind every face plane; skip points within
    // rounding of a plane (on the surface: a rim vertex moved along the cap
    // normal into the side wall).
    const Pseudonormals pn = pseudonormals(s);
    auto expected = [&](const Vec<3>& x, int) {
      double m = -1e300;
      for (std::size_t f = 0; f < s.triangles.size(); ++f) m = std::max(m, dot(x - s.vertices[s.triangles[f][0]], pn.face[f]));
      return std::abs(m) < 1e-17 ? 0 : m > 0 ? 1 : -1;
    };
    const SignCount c = feature_signs(*mesh, s, expected, steps);
    std::printf("\n%s, N = 64: %zu points in or on the Voronoi regions of the features, %zu with the wrong sign "
                "(%zu sides by ray parity)\n",
                t.name, c.checked, c.wrong, dynamic_cast<const detail::BatchDistance&>(*mesh).side_fallbacks());
    CHECK(c.checked > 10000);
    CHECK(c.wrong == 0);
  }
  // Non-convex: the L-prism's concave edge and saddle vertices, against the
  // exact side of the L.
  const double a = 1e-3, h = 0.7e-3;
  const TriangleSurface L = l_prism(a, h);
  const auto mesh = make_mesh_shape(L, "L-prism");
  const SignCount c = feature_signs(*mesh, L, [&](const Vec<3>& x, int) { return l_prism_side(x, a, h); },
                                    {1e-4, 1e-7, 1e-10, 1e-13, 1e-16});
  std::printf("L-prism (concave edge, saddle vertices): %zu points in or on the Voronoi regions, %zu wrong "
              "(%zu sides by ray parity)\n",
              c.checked, c.wrong, dynamic_cast<const detail::BatchDistance&>(*mesh).side_fallbacks());
  CHECK(c.checked > 500);
  CHECK(c.wrong == 0);
  std::mt19937_64 rng(37);
  std::size_t random = 0, wrong = 0;
  for (double spread : {1e-3, 1e-6, 1e-9}) {
    // Random points near random surface points (of each face).
    for (int i = 0; i < 20000; ++i) {
      const auto& tri = L.triangles[i % L.triangles.size()];
      std::uniform_real_distribution<double> u(0, 1), w(-spread, spread);
      double b1 = u(rng), b2 = u(rng);
      if (b1 + b2 > 1) { b1 = 1 - b1; b2 = 1 - b2; }
      Vec<3> x = L.vertices[tri[0]] * (1 - b1 - b2) + L.vertices[tri[1]] * b1 + L.vertices[tri[2]] * b2;
      for (int k = 0; k < 3; ++k) x[k] += w(rng);
      const int e = l_prism_side(x, a, h);
      if (e == 0) continue;
      ++random;
      const double d = mesh->distance(x, nullptr);
      wrong += !(e > 0 ? d > 0 : d < 0);
    }
  }
  std::printf("L-prism: %zu random points within 1 mm, 1 um, 1 nm of the faces, %zu wrong\n", random, wrong);
  CHECK(wrong == 0);
}

TEST_CASE("Far from the surface: the sign, the distance, the inverted shape", "[distance][sign]") {
  const double r = 1e-3;
  const auto mesh = make_mesh_shape(cylinder(r, 4 * r, 64), "cylinder");
  const auto inverted = make_inverted(make_mesh_shape(cylinder(r, 4 * r, 64), "cylinder"));
  std::mt19937_64 rng(41);
  std::normal_distribution<double> g(0, 1);
  std::size_t wrong = 0;
  for (double R : {1e-2, 1.0, 1e2, 1e4}) {
    for (int i = 0; i < 2000; ++i) {
      Vec<3> u{{g(rng), g(rng), g(rng)}};
      const Vec<3> x = u * (R / norm(u));
      Vec<3> n;
      const double d = mesh->distance(x, &n), di = inverted->distance(x, nullptr);
      wrong += !(d > 0) + !(di < 0);
      // The surface lies within sqrt(r^2 + (2 r)^2) of the origin.
      CHECK(d >= R - std::sqrt(5.0) * r - 1e-15 * R);
      CHECK(d <= R);
      CHECK(di == -d);
      CHECK(dot(n, x) > 0);
    }
  }
  CHECK(wrong == 0);
}

TEST_CASE("Batched distances of the grid build equal the single queries", "[distance][grid]") {
  // distance_grid.cpp asks the mesh shape for the nodes of a quarter block
  // at once (local_distance.hpp): the same distances, the same signs.
  const double a = 1e-3, h = 0.7e-3;
  std::vector<std::pair<const char*, std::shared_ptr<const SolidShape>>> shapes = {
      {"L-prism", make_mesh_shape(l_prism(a, h), "L-prism")},
      {"sphere", make_mesh_shape(uv_sphere(1e-3, 32), "sphere")},
      {"tube", make_stl_shape(std::string(IBDEM_SOURCE_DIR) + "/geometry/tube_d5mm.stl", 1.0)}};
  std::mt19937_64 rng(43);
  for (const auto& [name, shape] : shapes) {
    const auto* batch = dynamic_cast<const detail::BatchDistance*>(shape.get());
    REQUIRE(batch != nullptr);
    const Vec<3> lo = shape->lower(), hi = shape->upper();
    std::size_t points = 0;
    double worst = 0;
    for (int c = 0; c < 300; ++c) {
      Vec<3> centre;
      for (int k = 0; k < 3; ++k) centre[k] = std::uniform_real_distribution<double>(lo[k] - 2e-4, hi[k] + 2e-4)(rng);
      const double radius = std::uniform_real_distribution<double>(1e-6, 2e-4)(rng);
      std::vector<Vec<3>> x(64);
      std::uniform_real_distribution<double> u(-radius / std::sqrt(3.0), radius / std::sqrt(3.0));
      for (auto& p : x) p = centre + Vec<3>{{u(rng), u(rng), u(rng)}};
      x[0] = centre;
      std::vector<double> d(x.size());
      batch->distances(centre, shape->distance(centre, nullptr), radius, x.data(), x.size(), d.data());
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double e = shape->distance(x[i], nullptr);
        REQUIRE((d[i] > 0) == (e > 0));
        worst = std::max(worst, std::abs(d[i] - e));
        ++points;
      }
    }
    std::printf("batched distances, %s: %zu points, largest |batch - single| %.3e m\n", name, points, worst);
    CHECK(worst <= 1e-17);  // rounding of the closest point (CGAL's or Ericson's)
  }
}

TEST_CASE("A cropped grid: interpolated inside the crop, exact outside it", "[grid][crop]") {
  // The pipe of the pneumatic scenes, 12 mm long, cropped to 3 mm of its
  // length as body_shape.cpp crops a fixed body to the domain.
  auto pipe = std::shared_ptr<const SolidShape>(make_stl_shape(std::string(IBDEM_SOURCE_DIR) + "/geometry/pipe_d6mm.stl", 1.0));
  const double h = 5e-5, band = 3e-4;
  const Vec<3> clo{{-1.5e-3, -1, -1}}, chi{{1.5e-3, 1, 1}};
  const DistanceGrid full(pipe, h, band, 3), cropped(pipe, h, band, 3, clo, chi);
  std::printf("\n%s\n%s\n", full.describe().c_str(), cropped.describe().c_str());
  CHECK(cropped.stats().bytes < full.stats().bytes / 2);
  std::mt19937_64 rng(47);
  std::size_t inside = 0, outside = 0;
  for (const Vec<3>& x : points_near(*pipe, 0.8 * band, 4000, 53)) {
    double d, dc;
    const auto lf = full.lookup(x, &d, nullptr);
    const bool in = x[0] >= clo[0] && x[0] <= chi[0];
    if (in) {
      ++inside;
      // The same nodes (the crop keeps the grid's spacing, not its origin):
      // both interpolate the same distance within the grid error.
      REQUIRE(cropped.lookup(x, &dc, nullptr) == DistanceGrid::Lookup::interpolated);
      CHECK(lf == DistanceGrid::Lookup::interpolated);
      CHECK(std::abs(dc - d) <= 2e-6);
    } else if (std::abs(x[0]) > chi[0] + band + 3 * h) {
      ++outside;
      CHECK(cropped.lookup(x, &dc, nullptr) == DistanceGrid::Lookup::outside);
      CHECK(cropped.distance(x, nullptr) == pipe->distance(x, nullptr));
    }
  }
  CHECK(inside > 500);
  CHECK(outside > 500);
}

TEST_CASE("Body shapes of the paper's scenes: the probes' band in 2-D, the crop of a fixed body", "[grid][crop][scene]") {
  // body_shape.cpp: the static tube's grid covers its 0.8 mm annulus and
  // residence probes (band = thickness + 4 h), so the annulus is answered
  // by interpolation within the grid error of distance_grid.hpp; the
  // pipe's grid is cropped to the 7.2 mm periodic domain of its 12 mm.
  {
    const Scene s = load_scene(std::string(IBDEM_SOURCE_DIR) + "/scenes/fluidized_tube_static.toml");
    REQUIRE(s.bodies.size() == 1);
    const double h = 5e-6, r = 2.5e-3, thickness = 0.8e-3, theta = 2 * kPi / 256;
    const auto shape = make_body_shape(s, s.bodies[0], h);  // 0.1 r_min of the 100 um particles
    const auto* grid = dynamic_cast<const DistanceGrid*>(shape.get());
    REQUIRE(grid != nullptr);
    const double band = grid->stats().band;
    CHECK(band >= thickness + 4 * h);
    const auto exact = make_stl_shape(s.bodies[0].surface, 1.0);
    // Points on the probes' own lattice (thickness / 20) over the tube's box
    // grown by the thickness, on z = 0, in the body frame.
    const double kappa = 1 / (r - band - std::sqrt(2.0) * h);
    const double bound = 2 * h * h * kappa / 8 + 2 * (h / 4) * theta + 6e-8 * band;
    std::size_t in_annulus = 0, interpolated = 0, flips = 0;
    double worst = 0;
    for (double x = -r - thickness; x < r + thickness; x += thickness / 20)
      for (double y = -r - thickness; y < r + thickness; y += thickness / 20) {
        const Vec<3> p{{x, y, 0}};
        const double de = exact->distance(p, nullptr), dg = shape->distance(p, nullptr);
        double d;
        const bool fast = grid->lookup(p, &d, nullptr) == DistanceGrid::Lookup::interpolated;
        if (de >= -h && de <= thickness + h) {
          ++in_annulus;
          interpolated += fast;
        }
        worst = std::max(worst, std::abs(dg - de));
        if ((dg >= 0 && dg <= thickness) != (de >= 0 && de <= thickness)) {
          ++flips;
          CHECK(std::min(std::abs(de), std::abs(de - thickness)) <= bound);  // only at the annulus' edges
        }
      }
    std::printf("\n%s\n  annulus points %zu, by interpolation %zu; max |grid - exact| %.3e m (bound %.3e m); %zu "
                "change side\n",
                grid->describe().c_str(), in_annulus, interpolated, worst, bound, flips);
    CHECK(interpolated == in_annulus);
    CHECK(worst <= bound);
  }
  {
    const Scene s = load_scene(std::string(IBDEM_SOURCE_DIR) + "/scenes/pneumatic_conveying_mu005.toml");
    REQUIRE(s.bodies.size() == 1);
    const BodySpec& b = s.bodies[0];
    const double h = 5 * 6.5e-6;  // 3-D: 5 x 0.1 r_min
    const auto shape = make_body_shape(s, b, 6.5e-6);
    CHECK(shape->describe().find("cropped") != std::string::npos);
    const auto exact = make_inverted(make_stl_shape(b.surface, 1.0));
    // Inside the domain (body frame: x - 3.6 mm) near the wall: the grid's
    // values (3-D bound with the 256-gon's kinks); beyond the crop (the
    // domain grown by band + 2 h, and half a block): the exact answer.
    const double R = 3e-3, band = 6 * h, theta = 2 * kPi / 256;
    const double bound = 3 * h * h / (8 * (R - band - std::sqrt(3.0) * h)) + 3 * (h / 4) * theta + 6e-8 * band;
    std::mt19937_64 rng(59);
    std::uniform_real_distribution<double> ang(0, 2 * kPi), rad(R - 0.8 * band, R - 0.05 * band);
    std::uniform_real_distribution<double> inside(s.lower[0] - b.position[0], s.upper[0] - b.position[0]);
    std::uniform_real_distribution<double> beyond(s.upper[0] - b.position[0] + band + 2 * h + 3.5 * 7 * h, 5.5e-3);
    double worst = 0;
    std::size_t same = 0;
    for (int i = 0; i < 2000; ++i) {
      const double a = ang(rng), q = rad(rng);
      const Vec<3> x{{inside(rng), q * std::cos(a), q * std::sin(a)}};
      worst = std::max(worst, std::abs(shape->distance(x, nullptr) - exact->distance(x, nullptr)));
      const Vec<3> y{{(i % 2 ? 1 : -1) * beyond(rng), q * std::cos(a), q * std::sin(a)}};
      same += shape->distance(y, nullptr) == exact->distance(y, nullptr);
    }
    std::printf("%s\n  in the domain: max |grid - exact| %.3e m (bound %.3e m); beyond the crop %zu of 2000 exact\n",
                shape->describe().c_str(), worst, bound, same);
    CHECK(worst <= bound);
    CHECK(same == 2000);
  }
}
