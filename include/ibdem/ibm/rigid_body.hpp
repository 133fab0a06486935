#pragma once
// A large solid object (LSO): its geometry in its own frame, its pose and
// its motion law (the paper's "Motion of LSO" and procedure step 2):
// fixed, sinusoidal (Eqs. 30, 33), rotating at a constant rate, or free
// (Eqs. 28-29, driven by the gas's virtual force and the particles'
// contact forces).
//
// Pose: a body-frame point y is at x = X + R (y - c) in the world, where c
// is the body-frame pivot (the origin for prescribed motions, the centroid
// for a free body) and X its world position. 2-D scenes: the body moves in
// the x-y plane, rotates about z, and its section by z = 0 is the solid;
// its mass is that of a slab of the domain depth.
#include <array>
#include <memory>
#include <string>

#include "ibdem/geometry/solid_shape.hpp"
#include "ibdem/util/state_archive.hpp"
#include "ibdem/util/vec.hpp"

namespace ibdem {

struct BodyMotion {
  enum class Kind { Fixed, Sinusoidal, Rotating, Free } kind = Kind::Fixed;
  Vec<3> direction{{1, 0, 0}};  // unit, sinusoidal
  double amplitude = 0, frequency = 0;
  Vec<3> axis{{0, 0, 1}};       // unit, rotating
  double angular_velocity = 0;
  double density = 0;           // free
};

// The scene's name of each motion law ([[bodies]] motion).
inline const char* motion_name(BodyMotion::Kind k) {
  switch (k) {
    case BodyMotion::Kind::Fixed: return "fixed";
    case BodyMotion::Kind::Sinusoidal: return "sinusoidal";
    case BodyMotion::Kind::Rotating: return "rotating";
    case BodyMotion::Kind::Free: return "free";
  }
  return "?";
}

template <int D>
class RigidBody {
 public:
  // `position`: world position of the body frame's origin at t = 0.
  // depth: the 2-D slab depth (ignored in 3-D).
  RigidBody(std::string name, std::shared_ptr<const SolidShape> shape, BodyMotion motion, int material,
            Vec<D> position, double depth);

  const std::string& name() const { return name_; }
  int material() const { return material_; }
  const SolidShape& shape() const { return *shape_; }
  const BodyMotion& motion() const { return motion_; }
  bool moves() const { return motion_.kind != BodyMotion::Kind::Fixed; }
  bool is_free() const { return motion_.kind == BodyMotion::Kind::Free; }
  bool rotates() const;

  // Signed distance (> 0 in the fluid) and outward normal at a world point.
  double distance(const Vec<D>& x, Vec<D>* n) const {
    Vec<3> nb;
    const double d = shape_->distance(to_body(x), n ? &nb : nullptr);
    if (n) *n = to_world_direction(nb);
    return d;
  }
  // Velocity of the body's material point at x (Eq. 17's v + w x r).
  Vec<D> point_velocity(const Vec<D>& x) const { return v_ + spin_cross(w_, x - X_); }

  // 2-D: the slab depth that turns the section into a mass (free bodies).
  void set_slab_depth(double depth);
  // At rest where it stands (during set-up); set_time() resumes the law.
  void stop() {
    v_ = Vec<D>::zero();
    w_ = spin_zero<D>();
    L_ = {{0, 0, 0}};
  }
  // Prescribed motions: the pose and velocity at time t (no-op if fixed or free).
  void set_time(double t);
  // Free motion, one step of dt (semi-implicit Euler, Eqs. 28-29): force and
  // torque about the centre of mass, gravity included by the caller.
  void integrate(double dt, const Vec<D>& force, const Spin<D>& torque);

  Vec<D> center() const { return X_; }            // pivot in the world (centre of mass if free)
  // World position of the centre of the surface's bounding box: the point
  // periodic images are taken about (the pivot, a CAD file's origin, may
  // lie far from the part).
  Vec<D> image_center() const {
    const Vec<3> w = to_world(box_centre_);
    Vec<D> out;
    for (int k = 0; k < D; ++k) out[k] = w[k];
    return out;
  }
  Vec<D> origin() const;                          // world position of the body-frame origin
  Vec<D> velocity() const { return v_; }
  Spin<D> angular_velocity() const { return w_; }
  // Rotation: 2-D angle about z; 3-D rotation matrix, row-major.
  const std::array<double, 9>& rotation() const { return R_; }
  double angle() const;                           // 2-D: about z
  double mass() const { return mass_; }           // free bodies; 0 otherwise
  const std::array<double, 9>& body_inertia() const { return Ib_; }  // about c, body frame
  // Linear and angular momentum of a free body (world frame).
  Vec<D> momentum() const { return v_ * mass_; }

  // Largest distance from the pivot to the bounding box of the surface:
  // bounds a point's travel under rotation.
  double reach() const { return reach_; }
  // World bounding box of the surface at the current pose (a box around the
  // rotated body-frame box).
  void world_bounds(Vec<D>& lo, Vec<D>& hi) const;

  // Forces of the last gas step and contact evaluation (probes, Eqs. 28-29).
  Vec<D> gas_force = Vec<D>::zero(), contact_force = Vec<D>::zero();
  Spin<D> gas_torque = spin_zero<D>(), contact_torque = spin_zero<D>();

  // Pose, velocities, momentum and last forces, under `prefix` (checkpoints).
  void save_state(StateWriter& w, const std::string& prefix) const;
  void load_state(const StateReader& r, const std::string& prefix);

  Vec<3> to_body(const Vec<D>& x) const {
    const Vec<D> r = x - X_;
    Vec<3> y;
    for (int i = 0; i < 3; ++i) {  // R^T r + c
      double s = 0;
      for (int k = 0; k < D; ++k) s += R_[3 * k + i] * r[k];
      y[i] = s + c_[i];
    }
    return y;
  }
  // World position of a body-frame point (3 components; in 2-D the z of
  // the point is kept).
  Vec<3> to_world(const Vec<3>& y) const {
    const Vec<3> r = y - c_;
    Vec<3> x{{0, 0, y[2]}};
    for (int k = 0; k < D; ++k) x[k] = X_[k] + R_[3 * k] * r[0] + R_[3 * k + 1] * r[1] + R_[3 * k + 2] * r[2];
    return x;
  }
  Vec<D> to_world_direction(const Vec<3>& a) const {
    Vec<D> out;
    for (int k = 0; k < D; ++k) out[k] = R_[3 * k] * a[0] + R_[3 * k + 1] * a[1] + R_[3 * k + 2] * a[2];
    return out;
  }

 private:
  void set_rotation_axis_angle(const Vec<3>& axis, double angle);

  std::string name_;
  std::shared_ptr<const SolidShape> shape_;
  BodyMotion motion_;
  int material_;
  Vec<3> c_{{0, 0, 0}};          // pivot, body frame
  Vec<3> box_centre_{{0, 0, 0}};  // centre of the shape's bounding box, body frame (bounded shapes)
  Vec<D> X0_, X_, v_ = Vec<D>::zero();
  Spin<D> w_ = spin_zero<D>();
  std::array<double, 9> R_{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 4> q_{1, 0, 0, 0};  // free 3-D bodies: unit quaternion (w, x, y, z)
  Vec<3> L_{{0, 0, 0}};                  // and their world angular momentum
  double mass_ = 0;
  std::array<double, 9> Ib_{};
  double reach_ = 0;
  double depth_ = 1;
};

// 2-D section of a shape by z = 0: area, centroid and polar moment about
// the centroid, by integration on a grid of spacing h with the smoothed
// indicator clamp(0.5 - d / h, 0, 1) (second order in h).
struct SectionProperties {
  double area = 0;
  Vec<3> centroid{{0, 0, 0}};
  double polar_moment = 0;  // int r^2 dA about the centroid
};
SectionProperties section_properties(const SolidShape& shape, double h);

}  // namespace ibdem
