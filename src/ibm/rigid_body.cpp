// Pose, prescribed motion laws and free motion (Eqs. 28-30, 33) of a body.
#include "ibdem/ibm/rigid_body.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "ibdem/util/error.hpp"

namespace ibdem {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;


Eigen::Matrix3d as_matrix(const std::array<double, 9>& a) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = a[3 * i + j];
  return m;
}

}  // namespace

template <int D>
RigidBody<D>::RigidBody(std::string name, std::shared_ptr<const SolidShape> shape, BodyMotion motion, int material,
                        Vec<D> position, double depth)
    : name_(std::move(name)), shape_(std::move(shape)), motion_(motion), material_(material) {
  if (shape_->bounded()) box_centre_ = (shape_->lower() + shape_->upper()) * 0.5;
  motion_.direction = unit_or_z(motion_.direction);
  motion_.axis = unit_or_z(motion_.axis);
  if (D == 2 && motion_.kind == BodyMotion::Kind::Rotating &&
      (std::abs(motion_.axis[0]) > 1e-12 || std::abs(motion_.axis[1]) > 1e-12))
    throw InputError("body " + name_ + ": a 2-D scene rotates bodies about z only (axis = [0, 0, 1])");
  if (is_free()) {
    if constexpr (D == 2) {
      const Vec<3> lo = shape_->lower(), hi = shape_->upper();
      const double h = std::max(hi[0] - lo[0], hi[1] - lo[1]) / 400.0;
      const SectionProperties sp = section_properties(*shape_, h);
      if (!(sp.area > 0)) throw InputError("body " + name_ + ": a free body needs a bounded solid section at z = 0");
      depth_ = depth;
      mass_ = motion_.density * sp.area * depth;
      Ib_ = {0, 0, 0, 0, 0, 0, 0, 0, motion_.density * depth * sp.polar_moment};
      c_ = sp.centroid;
      c_[2] = 0;
    } else {
      const MassProperties mp = shape_->mass_properties();
      if (!(mp.volume > 0)) throw InputError("body " + name_ + ": a free body needs a bounded solid (not an inverted shape)");
      mass_ = motion_.density * mp.volume;
      for (int k = 0; k < 9; ++k) Ib_[k] = motion_.density * mp.inertia[k];
      c_ = mp.centroid;
    }
  }
  for (int k = 0; k < D; ++k) X0_[k] = position[k] + c_[k];
  X_ = X0_;
  const Vec<3> lo = shape_->lower(), hi = shape_->upper();
  for (int i = 0; i < 8; ++i) {
    Vec<3> corner{{(i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2]}};
    if (D == 2) corner[2] = 0;
    reach_ = std::max(reach_, norm(corner - c_));
  }
  set_time(0);
}

template <int D>
void RigidBody<D>::set_slab_depth(double depth) {
  if (D != 2 || !is_free()) return;
  const double f = depth / depth_;
  mass_ *= f;
  for (double& i : Ib_) i *= f;
  depth_ = depth;
}

template <int D>
bool RigidBody<D>::rotates() const {
  return motion_.kind == BodyMotion::Kind::Free || (motion_.kind == BodyMotion::Kind::Rotating && motion_.angular_velocity != 0);
}

template <int D>
void RigidBody<D>::set_rotation_axis_angle(const Vec<3>& axis, double angle) {
  const Eigen::Matrix3d m = Eigen::AngleAxisd(angle, Eigen::Vector3d(axis[0], axis[1], axis[2])).toRotationMatrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R_[3 * i + j] = m(i, j);
}

template <int D>
void RigidBody<D>::set_time(double t) {
  switch (motion_.kind) {
    case BodyMotion::Kind::Sinusoidal: {
      const double ph = kTwoPi * motion_.frequency * t;
      for (int k = 0; k < D; ++k) {
        X_[k] = X0_[k] + motion_.direction[k] * motion_.amplitude * std::sin(ph);                      // Eqs. 30, 33
        v_[k] = motion_.direction[k] * motion_.amplitude * kTwoPi * motion_.frequency * std::cos(ph);  // their derivative
      }
      break;
    }
    case BodyMotion::Kind::Rotating: {
      set_rotation_axis_angle(motion_.axis, motion_.angular_velocity * t);
      if constexpr (D == 2)
        w_ = motion_.angular_velocity * (motion_.axis[2] >= 0 ? 1.0 : -1.0);
      else
        w_ = motion_.axis * motion_.angular_velocity;
      break;
    }
    default: break;
  }
}

template <int D>
void RigidBody<D>::integrate(double dt, const Vec<D>& force, const Spin<D>& torque) {
  if (!is_free()) return;
  v_ += force * (dt / mass_);  // Eq. 28
  X_ += v_ * dt;
  if constexpr (D == 2) {
    w_ += dt * torque / Ib_[8];  // Eq. 29 about z
    const double th = std::atan2(R_[3], R_[0]) + dt * w_;
    R_ = {std::cos(th), -std::sin(th), 0, std::sin(th), std::cos(th), 0, 0, 0, 1};
  } else {
    // Eq. 29 as dL/dt = T for the world angular momentum L = I w, I = R I_b R^T:
    // L exact for the torque, w = I^-1 L, then the rotation by |w| dt about
    // w (exact exponential map, w taken at the half-step orientation):
    // torque-free, L is conserved to round-off, the energy to second order.
    Eigen::Matrix3d R = as_matrix(R_);
    const Eigen::Matrix3d Ib = as_matrix(Ib_);
    Eigen::Vector3d L(L_[0], L_[1], L_[2]);
    L += dt * Eigen::Vector3d(torque[0], torque[1], torque[2]);
    // Second order: the rate at the orientation half a step on.
    auto rotated = [](const Eigen::Quaterniond& q0, const Eigen::Vector3d& w, double t) {
      const double angle = w.norm() * t;
      return angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w.normalized())) * q0 : q0;
    };
    const Eigen::Quaterniond q0(q_[0], q_[1], q_[2], q_[3]);
    const Eigen::Vector3d w0 = (R * Ib * R.transpose()).ldlt().solve(L);
    const Eigen::Matrix3d Rh = rotated(q0, w0, 0.5 * dt).normalized().toRotationMatrix();
    const Eigen::Vector3d wh = (Rh * Ib * Rh.transpose()).ldlt().solve(L);
    Eigen::Quaterniond q = rotated(q0, wh, dt);
    q.normalize();
    q_ = {q.w(), q.x(), q.y(), q.z()};
    R = q.toRotationMatrix();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R_[3 * i + j] = R(i, j);
    const Eigen::Vector3d wn = (R * Ib * R.transpose()).ldlt().solve(L);
    w_ = {{wn[0], wn[1], wn[2]}};
    L_ = {{L[0], L[1], L[2]}};
  }
}

template <int D>
Vec<D> RigidBody<D>::origin() const {
  Vec<D> o = X_;
  for (int k = 0; k < D; ++k)
    for (int j = 0; j < 3; ++j) o[k] -= R_[3 * k + j] * c_[j];
  return o;
}

template <int D>
double RigidBody<D>::angle() const {
  return std::atan2(R_[3], R_[0]);
}

template <int D>
void RigidBody<D>::world_bounds(Vec<D>& lo, Vec<D>& hi) const {
  const Vec<3> bl = shape_->lower(), bh = shape_->upper();
  for (int k = 0; k < D; ++k) {
    lo[k] = 1e300;
    hi[k] = -1e300;
  }
  for (int i = 0; i < 8; ++i) {
    Vec<3> y{{(i & 1) ? bh[0] : bl[0], (i & 2) ? bh[1] : bl[1], (i & 4) ? bh[2] : bl[2]}};
    const Vec<D> x = X_ + to_world_direction(y - c_);
    for (int k = 0; k < D; ++k) {
      lo[k] = std::min(lo[k], x[k]);
      hi[k] = std::max(hi[k], x[k]);
    }
  }
}

SectionProperties section_properties(const SolidShape& shape, double h) {
  const Vec<3> lo = shape.lower(), hi = shape.upper();
  SectionProperties s;
  if (!(hi[0] - lo[0] < 1e29 && hi[1] - lo[1] < 1e29)) return s;
  const int nx = static_cast<int>(std::ceil((hi[0] - lo[0]) / h)) + 4;
  const int ny = static_cast<int>(std::ceil((hi[1] - lo[1]) / h)) + 4;
  double a = 0, sx = 0, sy = 0, sxx = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vec<3> x{{lo[0] + (i - 1.5) * h, lo[1] + (j - 1.5) * h, 0}};
      const double w = std::clamp(0.5 - shape.distance(x, nullptr) / h, 0.0, 1.0) * h * h;
      a += w;
      sx += w * x[0];
      sy += w * x[1];
      sxx += w * (x[0] * x[0] + x[1] * x[1]);
    }
  s.area = a;
  if (a > 0) {
    s.centroid = {{sx / a, sy / a, 0}};
    s.polar_moment = sxx - a * (s.centroid[0] * s.centroid[0] + s.centroid[1] * s.centroid[1]);
  }
  return s;
}

template <int D>
void RigidBody<D>::save_state(StateWriter& w, const std::string& at) const {
  w.array(at + "position", std::vector<Vec<D>>{X_});
  w.array(at + "velocity", std::vector<Vec<D>>{v_});
  w.array(at + "angular_velocity", std::vector<Spin<D>>{w_});
  w.array(at + "rotation", std::vector<double>(R_.begin(), R_.end()));
  w.array(at + "quaternion", std::vector<double>(q_.begin(), q_.end()));
  w.array(at + "angular_momentum", std::vector<Vec<3>>{L_});
  w.array(at + "forces", std::vector<Vec<D>>{gas_force, contact_force});
  w.array(at + "torques", std::vector<Spin<D>>{gas_torque, contact_torque});
}

template <int D>
void RigidBody<D>::load_state(const StateReader& r, const std::string& at) {
  std::vector<Vec<D>> x, v, f;
  std::vector<Spin<D>> om, t;
  std::vector<double> R, q;
  std::vector<Vec<3>> L;
  r.array(at + "position", x, 1);
  r.array(at + "velocity", v, 1);
  r.array(at + "angular_velocity", om, 1);
  r.array(at + "rotation", R, 9);
  r.array(at + "quaternion", q, 4);
  r.array(at + "angular_momentum", L, 1);
  r.array(at + "forces", f, 2);
  r.array(at + "torques", t, 2);
  X_ = x[0];
  v_ = v[0];
  w_ = om[0];
  std::copy(R.begin(), R.end(), R_.begin());
  std::copy(q.begin(), q.end(), q_.begin());
  L_ = L[0];
  gas_force = f[0];
  contact_force = f[1];
  gas_torque = t[0];
  contact_torque = t[1];
}

template class RigidBody<2>;
template class RigidBody<3>;

}  // namespace ibdem
