// Area, bounding box and volume properties of a triangle surface.
#include "ibdem/geometry/triangle_surface.hpp"

#include <algorithm>
#include <limits>

namespace ibdem {

double surface_area(const TriangleSurface& s) {
  double a = 0;
  for (const auto& t : s.triangles) {
    const Vec<3>& p = s.vertices[t[0]];
    a += 0.5 * norm(cross(s.vertices[t[1]] - p, s.vertices[t[2]] - p));
  }
  return a;
}

void surface_bounds(const TriangleSurface& s, Vec<3>& lower, Vec<3>& upper) {
  const double inf = std::numeric_limits<double>::infinity();
  lower = {{inf, inf, inf}};
  upper = {{-inf, -inf, -inf}};
  for (const Vec<3>& v : s.vertices)
    for (int k = 0; k < 3; ++k) {
      lower[k] = std::min(lower[k], v[k]);
      upper[k] = std::max(upper[k], v[k]);
    }
}

MassProperties surface_mass_properties(const TriangleSurface& s) {
  MassProperties m;
  if (s.triangles.empty()) return m;
  // Tetrahedra from a vertex of the surface, not the origin: a body far from
  // its origin would otherwise lose digits to cancellation.
  const Vec<3> p0 = s.vertices[s.triangles[0][0]];
  double volume = 0;
  Vec<3> first = Vec<3>::zero();
  std::array<double, 9> second{};  // integral of x x^T dV about p0
  for (const auto& t : s.triangles) {
    const Vec<3> a = s.vertices[t[0]] - p0, b = s.vertices[t[1]] - p0, c = s.vertices[t[2]] - p0;
    const double v = dot(a, cross(b, c)) / 6;  // signed volume of (p0, a, b, c)
    const Vec<3> sum = a + b + c;
    volume += v;
    first += sum * (v / 4);
    // Integral of x_i x_j over a tetrahedron with one vertex at the origin:
    // V/20 (sum_k a_ki a_kj + S_i S_j), S = a + b + c: the covariance form
    // of the tetrahedron inertia of Tonon, J. Math. Stat. 1 (2005) 8-11.
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        second[3 * i + j] += v / 20 * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + sum[i] * sum[j]);
  }
  m.volume = volume;
  if (volume == 0) return m;
  const Vec<3> g = first * (1 / volume);  // centroid relative to p0
  m.centroid = p0 + g;
  // Parallel-axis shift to the centroid, then I = tr(C) 1 - C.
  std::array<double, 9> cc{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cc[3 * i + j] = second[3 * i + j] - volume * g[i] * g[j];
  const double trace = cc[0] + cc[4] + cc[8];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.inertia[3 * i + j] = (i == j ? trace : 0.0) - cc[3 * i + j];
  return m;
}

}  // namespace ibdem
