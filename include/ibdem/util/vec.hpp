#pragma once
// Small fixed-size vectors for the particle kernels: Vec<2> in 2-D scenes,
// Vec<3> in 3-D. Spin<D> is the angular velocity: a scalar (about z) in 2-D.
#include <array>
#include <cmath>
#include <type_traits>

namespace ibdem {

template <int D>
struct Vec {
  double c[D];

  constexpr double& operator[](int k) { return c[k]; }
  constexpr double operator[](int k) const { return c[k]; }

  static constexpr Vec zero() {
    Vec v{};
    for (int k = 0; k < D; ++k) v.c[k] = 0.0;
    return v;
  }
  constexpr Vec& operator+=(const Vec& o) {
    for (int k = 0; k < D; ++k) c[k] += o.c[k];
    return *this;
  }
  constexpr Vec& operator-=(const Vec& o) {
    for (int k = 0; k < D; ++k) c[k] -= o.c[k];
    return *this;
  }
  constexpr Vec& operator*=(double s) {
    for (int k = 0; k < D; ++k) c[k] *= s;
    return *this;
  }
  friend constexpr Vec operator+(Vec a, const Vec& b) { return a += b; }
  friend constexpr Vec operator-(Vec a, const Vec& b) { return a -= b; }
  friend constexpr Vec operator*(Vec a, double s) { return a *= s; }
  friend constexpr Vec operator*(double s, Vec a) { return a *= s; }
  friend constexpr Vec operator-(Vec a) { return a *= -1.0; }
};

template <int D>
constexpr double dot(const Vec<D>& a, const Vec<D>& b) {
  double s = 0.0;
  for (int k = 0; k < D; ++k) s += a.c[k] * b.c[k];
  return s;
}
template <int D>
inline double norm(const Vec<D>& a) { return std::sqrt(dot(a, a)); }

// a / |a|; the zero vector gives +z (an axis nobody set).
inline Vec<3> unit_or_z(const Vec<3>& a) {
  const double l = norm(a);
  return l > 0 ? a * (1 / l) : Vec<3>{{0, 0, 1}};
}

// Angular quantities: 3 components in 3-D, the z component alone in 2-D.
template <int D>
using Spin = std::conditional_t<D == 3, Vec<3>, double>;

template <int D>
constexpr Spin<D> spin_zero() {
  if constexpr (D == 3) return Vec<3>::zero(); else return 0.0;
}

// a x b; in 2-D the z component of the cross product of two in-plane vectors.
inline constexpr Vec<3> cross(const Vec<3>& a, const Vec<3>& b) {
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
inline constexpr double cross(const Vec<2>& a, const Vec<2>& b) { return a[0] * b[1] - a[1] * b[0]; }

// w x r: in 2-D w is about z, so w x r = w (-r_y, r_x).
inline constexpr Vec<3> spin_cross(const Vec<3>& w, const Vec<3>& r) { return cross(w, r); }
inline constexpr Vec<2> spin_cross(double w, const Vec<2>& r) { return {{-w * r[1], w * r[0]}}; }

inline double spin_dot(const Vec<3>& a, const Vec<3>& b) { return dot(a, b); }
inline double spin_dot(double a, double b) { return a * b; }

}  // namespace ibdem
