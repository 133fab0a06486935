// A shape scaled and rotated about its own origin ([[bodies]] scale and
// rotation, applied before position): x_world = R (s x_file).
#include <cmath>
#include <sstream>

#include "ibdem/geometry/solid_shape.hpp"

namespace ibdem {

namespace {

using Mat3 = std::array<double, 9>;  // row-major

Vec<3> mul(const Mat3& m, const Vec<3>& v) {
  return {{m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
           m[6] * v[0] + m[7] * v[1] + m[8] * v[2]}};
}
Vec<3> mul_t(const Mat3& m, const Vec<3>& v) {  // R^T v
  return {{m[0] * v[0] + m[3] * v[1] + m[6] * v[2], m[1] * v[0] + m[4] * v[1] + m[7] * v[2],
           m[2] * v[0] + m[5] * v[1] + m[8] * v[2]}};
}

// Rodrigues: R = cos a I + sin a [k]x + (1 - cos a) k k^T, k a unit axis.
Mat3 rotation(Vec<3> k, double angle) {
  const double nk = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  for (int i = 0; i < 3; ++i) k[i] /= nk;
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  return {c + t * k[0] * k[0],        t * k[0] * k[1] - s * k[2], t * k[0] * k[2] + s * k[1],
          t * k[1] * k[0] + s * k[2], c + t * k[1] * k[1],        t * k[1] * k[2] - s * k[0],
          t * k[2] * k[0] - s * k[1], t * k[2] * k[1] + s * k[0], c + t * k[2] * k[2]};
}

class Placed final : public SolidShape {
 public:
  Placed(std::unique_ptr<SolidShape> s, double scale, const Mat3& r, std::string what)
      : s_(std::move(s)), k_(scale), r_(r), what_(std::move(what)) {
    // Bounds: the eight corners of the inner box, placed.
    const Vec<3> lo = s_->lower(), hi = s_->upper();
    lo_ = {{INFINITY, INFINITY, INFINITY}};
    hi_ = {{-INFINITY, -INFINITY, -INFINITY}};
    for (int c = 0; c < 8; ++c) {
      const Vec<3> p{{c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]}};
      const Vec<3> q = mul(r_, p * k_);
      for (int a = 0; a < 3; ++a) {
        lo_[a] = std::min(lo_[a], q[a]);
        hi_[a] = std::max(hi_[a], q[a]);
      }
    }
  }
  // d(x) = s d_inner(R^T x / s); the normal turns with the shape.
  double distance(const Vec<3>& x, Vec<3>* n) const override {
    const double d = k_ * s_->distance(mul_t(r_, x) * (1 / k_), n);
    if (n) *n = mul(r_, *n);
    return d;
  }
  Vec<3> lower() const override { return lo_; }
  Vec<3> upper() const override { return hi_; }
  MassProperties mass_properties() const override {
    const MassProperties m = s_->mass_properties();
    MassProperties p;
    p.volume = m.volume * k_ * k_ * k_;
    p.centroid = mul(r_, m.centroid * k_);
    // I' = s^5 R I R^T
    const double k5 = std::pow(k_, 5);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double v = 0;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) v += r_[3 * i + a] * m.inertia[3 * a + b] * r_[3 * j + b];
        p.inertia[3 * i + j] = k5 * v;
      }
    return p;
  }
  void surface_mesh(std::vector<Vec<3>>& P, std::vector<std::array<int, 3>>& T, int res) const override {
    s_->surface_mesh(P, T, res);
    for (auto& p : P) p = mul(r_, p * k_);
  }
  bool bounded() const override { return s_->bounded(); }
  std::string describe() const override { return s_->describe() + ", " + what_; }

 private:
  std::unique_ptr<SolidShape> s_;
  double k_;
  Mat3 r_;
  std::string what_;
  Vec<3> lo_, hi_;
};

}  // namespace

std::unique_ptr<SolidShape> make_placed(std::unique_ptr<SolidShape> inner, double scale, Vec<3> axis,
                                        double angle_degrees) {
  if (scale == 1.0 && angle_degrees == 0.0) return inner;
  std::ostringstream w;
  w << "scaled by " << scale;
  if (angle_degrees != 0.0)
    w << ", turned " << angle_degrees << " deg about (" << axis[0] << ", " << axis[1] << ", " << axis[2] << ")";
  return std::make_unique<Placed>(std::move(inner), scale, rotation(axis, angle_degrees * M_PI / 180.0), w.str());
}

}  // namespace ibdem
