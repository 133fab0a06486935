#pragma once
// The immersed boundary of the paper (Kajishima's method with Yuki's
// solid fraction): from the bodies' poses, the solid fraction alpha of
// every cell and every staggered face (Eqs. 15, 25-27) and the object
// velocity U_obj there (Eq. 17), inputs of the gas step, whose SIMPLE
// loop applies the virtual force f' (Eqs. 21, 23-24) and the a'' terms of
// the pressure correction (Eqs. A4-A20). After the gas step, minus the
// integral of f' over each body is its gas force and torque (Eqs. 28-29):
// the same f' acts on the gas and on the body, so momentum is conserved.
#include <vector>

#include "ibdem/gas/gas_solver.hpp"
#include "ibdem/ibm/periodic_images.hpp"
#include "ibdem/ibm/rigid_body.hpp"

namespace ibdem {

template <int D>
class ImmersedBoundary {
 public:
  // `periodic`: the domain's periodic axes, along which the bodies repeat
  // (the particles' periodicity; an axis the gas crosses with an inflow and
  // an outflow face stays periodic for the bodies); null: the grid's.
  ImmersedBoundary(const GasGrid<D>& grid, std::array<double, D> domain_upper, int threads,
                   const std::array<bool, D>* periodic = nullptr);

  // Eqs. 15, 17, 25-27 at the bodies' current poses: face_alpha() and
  // face_object_velocity(). Bodies that do not move are evaluated once.
  void update(const std::vector<RigidBody<D>>& bodies);
  // Per face of each component, every storage index (ghosts and face n of
  // periodic axes included): alpha (Eqs. 15, 25-27) and U_obj (Eq. 17).
  const FaceFields<D>& face_alpha() const { return alpha_; }
  const FaceFields<D>& face_object_velocity() const { return uobj_; }

  // After the gas step: gas_force and gas_torque of every body, minus the
  // integral of f' over the faces each body owns (Eqs. 28-29).
  void collect_forces(std::vector<RigidBody<D>>& bodies, const GasSolver<D>& gas) const;

  // alpha at the cell centres (storage index space), for Eq. 20 and output.
  const std::vector<double>& cell_alpha() const { return cell_alpha_; }
  // Signed distance from a world point to the nearest body (periodic images
  // of bounded bodies included) and that body's index (-1 if none).
  enum class Which { All, Fixed, Moving };
  double distance(const std::vector<RigidBody<D>>& bodies, const Vec<D>& x, Vec<D>* n, int* owner,
                  Which which = Which::All) const;
  const PeriodicFrame<D>& frame() const { return frame_; }

  double update_seconds() const { return seconds_; }

 private:
  // alpha, owner and U_obj at one location.
  void evaluate(const std::vector<RigidBody<D>>& bodies, const Vec<D>& x, int comp, double& alpha, double& uobj,
                int& owner, Which which) const;

  GasGrid<D> g_;
  PeriodicFrame<D> frame_;
  int threads_ = 1;
  double d_cell_ = 0;  // Eq. 25's cell size: (prod h)^(1/D)
  std::vector<double> cell_alpha_;
  FaceFields<D> alpha_, uobj_;
  std::array<std::vector<int>, D> owner_;
  // The bodies that never move, evaluated once.
  std::vector<double> fixed_cell_;
  std::array<std::vector<double>, D> fixed_face_;
  std::array<std::vector<int>, D> fixed_owner_;
  bool evaluated_ = false;
  double seconds_ = 0;
};

}  // namespace ibdem
