// Analytic solids with exact signed distances (> 0 in the fluid) and
// closed-form volume properties: sphere, cylinder, box, and the complement
// of any shape (a container).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "ibdem/geometry/solid_shape.hpp"

namespace ibdem {
namespace {

constexpr double kPi = 3.14159265358979323846;


// Some unit vector normal to a (for points on an axis).
Vec<3> any_normal(const Vec<3>& a) {
  const Vec<3> t = std::abs(a[0]) < 0.9 ? Vec<3>{{1, 0, 0}} : Vec<3>{{0, 1, 0}};
  return unit_or_z(cross(a, t));
}

class Sphere final : public SolidShape {
 public:
  explicit Sphere(double r) : r_(r) {}
  double distance(const Vec<3>& x, Vec<3>* n) const override {
    const double l = norm(x);
    if (n) *n = l > 0 ? x * (1 / l) : Vec<3>{{1, 0, 0}};
    return l - r_;
  }
  Vec<3> lower() const override { return {{-r_, -r_, -r_}}; }
  Vec<3> upper() const override { return {{r_, r_, r_}}; }
  MassProperties mass_properties() const override {
    MassProperties m;
    m.volume = 4.0 / 3.0 * kPi * r_ * r_ * r_;
    const double i = 0.4 * m.volume * r_ * r_;  // 2/5 m r^2
    m.inertia = {i, 0, 0, 0, i, 0, 0, 0, i};
    return m;
  }
  void surface_mesh(std::vector<Vec<3>>& P, std::vector<std::array<int, 3>>& T, int res) const override {
    P.clear();
    T.clear();
    const int nu = std::max(8, res), nv = std::max(4, res / 2);
    P.push_back({{0, 0, -r_}});
    for (int j = 1; j < nv; ++j) {
      const double th = kPi * j / nv - 0.5 * kPi;
      for (int i = 0; i < nu; ++i) {
        const double ph = 2 * kPi * i / nu;
        P.push_back({{r_ * std::cos(th) * std::cos(ph), r_ * std::cos(th) * std::sin(ph), r_ * std::sin(th)}});
      }
    }
    P.push_back({{0, 0, r_}});
    const int top = static_cast<int>(P.size()) - 1;
    auto ring = [&](int j, int i) { return 1 + (j - 1) * nu + (i % nu); };
    for (int i = 0; i < nu; ++i) {
      T.push_back({0, ring(1, i + 1), ring(1, i)});
      T.push_back({top, ring(nv - 1, i), ring(nv - 1, i + 1)});
      for (int j = 1; j + 1 < nv; ++j) {
        T.push_back({ring(j, i), ring(j, i + 1), ring(j + 1, i + 1)});
        T.push_back({ring(j, i), ring(j + 1, i + 1), ring(j + 1, i)});
      }
    }
  }
  std::string describe() const override {
    std::ostringstream s;
    s << "sphere, radius " << r_ << " m";
    return s.str();
  }

 private:
  double r_;
};

class Cylinder final : public SolidShape {
 public:
  Cylinder(double r, Vec<3> axis, double length) : r_(r), a_(unit_or_z(axis)), half_(0.5 * length) {}
  double distance(const Vec<3>& x, Vec<3>* n) const override {
    const double z = dot(x, a_);
    const Vec<3> radial = x - a_ * z;
    const double rho = norm(radial);
    const Vec<3> er = rho > 0 ? radial * (1 / rho) : any_normal(a_);
    const double dr = rho - r_;
    if (half_ <= 0) {  // infinite
      if (n) *n = er;
      return dr;
    }
    const double dz = std::abs(z) - half_;
    const Vec<3> ez = a_ * (z >= 0 ? 1.0 : -1.0);
    if (dr > 0 && dz > 0) {  // nearest point on the rim
      const double l = std::hypot(dr, dz);
      if (n) *n = (er * dr + ez * dz) * (1 / l);
      return l;
    }
    if (dr >= dz) {
      if (n) *n = er;
      return dr;
    }
    if (n) *n = ez;
    return dz;
  }
  Vec<3> lower() const override { return corner(-1); }
  Vec<3> upper() const override { return corner(1); }
  MassProperties mass_properties() const override {
    MassProperties m;
    if (half_ <= 0) return m;  // unbounded
    const double L = 2 * half_;
    m.volume = kPi * r_ * r_ * L;
    const double ia = 0.5 * m.volume * r_ * r_;                       // about the axis
    const double it = m.volume * (3 * r_ * r_ + L * L) / 12.0;          // about a diameter
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m.inertia[3 * i + j] = (i == j ? it : 0.0) + (ia - it) * a_[i] * a_[j];
    return m;
  }
  bool bounded() const override { return half_ > 0; }
  void surface_mesh(std::vector<Vec<3>>& P, std::vector<std::array<int, 3>>& T, int res) const override {
    P.clear();
    T.clear();
    const int n = std::max(8, res);
    const double h = half_ > 0 ? half_ : 10 * r_;  // an infinite cylinder is drawn 20 r long
    const Vec<3> e1 = any_normal(a_), e2 = cross(a_, e1);
    for (int side = 0; side < 2; ++side) {
      const double z = side ? h : -h;
      P.push_back(a_ * z);  // cap centre
      for (int i = 0; i < n; ++i) {
        const double ph = 2 * kPi * i / n;
        P.push_back(a_ * z + (e1 * std::cos(ph) + e2 * std::sin(ph)) * r_);
      }
    }
    const int c0 = 0, c1 = n + 1;
    for (int i = 0; i < n; ++i) {
      const int a0 = 1 + i, a1 = 1 + (i + 1) % n, b0 = c1 + 1 + i, b1 = c1 + 1 + (i + 1) % n;
      T.push_back({c0, a1, a0});
      T.push_back({c1, b0, b1});
      T.push_back({a0, a1, b1});
      T.push_back({a0, b1, b0});
    }
  }
  std::string describe() const override {
    std::ostringstream s;
    s << "cylinder, radius " << r_ << " m, axis (" << a_[0] << ", " << a_[1] << ", " << a_[2] << "), length ";
    if (half_ > 0) s << 2 * half_ << " m"; else s << "infinite";
    return s.str();
  }

 private:
  Vec<3> corner(double s) const {
    Vec<3> c;
    const double big = 1e30;
    for (int k = 0; k < 3; ++k) {
      // Extent of a disc of radius r normal to a, plus the axis half-length.
      const double disc = r_ * std::sqrt(std::max(0.0, 1 - a_[k] * a_[k]));
      c[k] = s * (half_ > 0 ? disc + half_ * std::abs(a_[k]) : (std::abs(a_[k]) > 1e-12 ? big : disc));
    }
    return c;
  }
  double r_;
  Vec<3> a_;
  double half_;
};

class Box final : public SolidShape {
 public:
  explicit Box(Vec<3> h) : h_(h) {}
  double distance(const Vec<3>& x, Vec<3>* n) const override {
    Vec<3> q;
    for (int k = 0; k < 3; ++k) q[k] = std::abs(x[k]) - h_[k];
    const double inside = std::max({q[0], q[1], q[2]});
    if (inside <= 0) {  // nearest face
      const int k = q[0] == inside ? 0 : (q[1] == inside ? 1 : 2);
      if (n) {
        *n = Vec<3>::zero();
        (*n)[k] = x[k] >= 0 ? 1.0 : -1.0;
      }
      return inside;
    }
    Vec<3> out;
    for (int k = 0; k < 3; ++k) out[k] = std::max(q[k], 0.0) * (x[k] >= 0 ? 1.0 : -1.0);
    const double l = norm(out);
    if (n) *n = out * (1 / l);
    return l;
  }
  void surface_mesh(std::vector<Vec<3>>& P, std::vector<std::array<int, 3>>& T, int) const override {
    P.clear();
    T.clear();
    for (int i = 0; i < 8; ++i) P.push_back({{(i & 1) ? h_[0] : -h_[0], (i & 2) ? h_[1] : -h_[1], (i & 4) ? h_[2] : -h_[2]}});
    const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : q) {
      T.push_back({f[0], f[1], f[2]});
      T.push_back({f[0], f[2], f[3]});
    }
  }
  Vec<3> lower() const override { return -h_; }
  Vec<3> upper() const override { return h_; }
  MassProperties mass_properties() const override {
    MassProperties m;
    m.volume = 8 * h_[0] * h_[1] * h_[2];
    const double a = 2 * h_[0], b = 2 * h_[1], c = 2 * h_[2];
    m.inertia = {m.volume * (b * b + c * c) / 12, 0, 0, 0, m.volume * (a * a + c * c) / 12, 0, 0, 0,
                 m.volume * (a * a + b * b) / 12};
    return m;
  }
  std::string describe() const override {
    std::ostringstream s;
    s << "box, half extents (" << h_[0] << ", " << h_[1] << ", " << h_[2] << ") m";
    return s.str();
  }

 private:
  Vec<3> h_;
};

class Inverted final : public SolidShape {
 public:
  explicit Inverted(std::unique_ptr<SolidShape> s) : s_(std::move(s)) {}
  double distance(const Vec<3>& x, Vec<3>* n) const override {
    const double d = s_->distance(x, n);
    if (n) *n = -*n;
    return -d;
  }
  Vec<3> lower() const override { return s_->lower(); }
  Vec<3> upper() const override { return s_->upper(); }
  MassProperties mass_properties() const override { return {}; }
  bool bounded() const override { return false; }
  void surface_mesh(std::vector<Vec<3>>& P, std::vector<std::array<int, 3>>& T, int res) const override {
    s_->surface_mesh(P, T, res);
    for (auto& t : T) std::swap(t[1], t[2]);  // outward from the solid outside
  }
  std::string describe() const override { return s_->describe() + ", inverted (a container)"; }

 private:
  std::unique_ptr<SolidShape> s_;
};

}  // namespace

std::unique_ptr<SolidShape> make_sphere(double radius) { return std::make_unique<Sphere>(radius); }
std::unique_ptr<SolidShape> make_cylinder(double radius, Vec<3> axis, double length) {
  return std::make_unique<Cylinder>(radius, axis, length);
}
std::unique_ptr<SolidShape> make_box(Vec<3> half_extents) { return std::make_unique<Box>(half_extents); }
std::unique_ptr<SolidShape> make_inverted(std::unique_ptr<SolidShape> inner) {
  return std::make_unique<Inverted>(std::move(inner));
}

}  // namespace ibdem
