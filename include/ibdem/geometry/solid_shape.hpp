#pragma once
// A solid in its own (body) frame, queried by signed distance. One
// geometry serves the gas (alpha of Eqs. 25-27) and the particles (contact
// with the body), so both see the same surface.
//
// Sign convention of Eq. 25: the distance is POSITIVE in the fluid
// (outside the solid) and negative inside it; the normal is the outward
// unit normal of the solid (pointing into the fluid), the gradient of the
// distance. An inverted shape (a container) swaps inside and outside.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "ibdem/util/vec.hpp"

namespace ibdem {

// Volume properties at unit density, in the shape's frame.
struct MassProperties {
  double volume = 0;                 // m^3
  Vec<3> centroid{{0, 0, 0}};        // m
  std::array<double, 9> inertia{};   // about the centroid, row-major, kg m^2 per (kg/m^3)
};

class SolidShape {
 public:
  virtual ~SolidShape() = default;
  // Signed distance from x to the surface (> 0 in the fluid); if n is not
  // null, the outward unit normal of the solid at the nearest surface point.
  virtual double distance(const Vec<3>& x, Vec<3>* n) const = 0;
  // Bounding box of the surface (m).
  virtual Vec<3> lower() const = 0;
  virtual Vec<3> upper() const = 0;
  // Volume properties of the solid; volume 0 if unbounded (an inverted shape).
  virtual MassProperties mass_properties() const = 0;
  // A triangulation of the surface for display (body frame, outward);
  // `resolution`: segments around a curved shape. Empty if unknown.
  virtual void surface_mesh(std::vector<Vec<3>>& points, std::vector<std::array<int, 3>>& triangles,
                            int resolution = 64) const {
    points.clear();
    triangles.clear();
  }
  // False if the solid extends to infinity (an inverted shape, an infinite
  // cylinder): such a solid has no periodic images and no mass.
  virtual bool bounded() const { return true; }
  // One line: "sphere r = ...", "STL file.stl, 1280 triangles", ...
  virtual std::string describe() const = 0;
};

// Analytic shapes, centred on the origin (exact distances).
std::unique_ptr<SolidShape> make_sphere(double radius);
// Length 0: infinite along the axis (a 2-D disc in the plane normal to it).
std::unique_ptr<SolidShape> make_cylinder(double radius, Vec<3> axis, double length);
std::unique_ptr<SolidShape> make_box(Vec<3> half_extents);
// The complement: the solid outside the surface (a box or pipe container).
std::unique_ptr<SolidShape> make_inverted(std::unique_ptr<SolidShape> inner);
// Scaled by `scale`, then turned by `angle_degrees` about `axis` (non-zero),
// both about the shape's own origin (placed_shape.cpp); the inner shape
// itself when scale is 1 and the angle 0.
std::unique_ptr<SolidShape> make_placed(std::unique_ptr<SolidShape> inner, double scale, Vec<3> axis,
                                        double angle_degrees);

}  // namespace ibdem
