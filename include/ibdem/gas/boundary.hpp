#pragma once
// Boundary conditions of the gas on the faces of the domain
// (interface.md [gas.boundaries], [gas.drive]).
#include <array>
#include <optional>
#include <string_view>

namespace ibdem {

enum class GasFace {
  Periodic,    // the axis wraps
  Wall,        // no slip: both velocity components zero (or the wall's velocity)
  Slip,        // no penetration, zero shear
  MassInflow,  // a fixed mass flux rho_0 * U, no tangential velocity
  Outflow,     // zero gradient of velocity and pressure
  Pressure,    // fixed pressure, zero gradient of velocity
};

struct GasBoundary {
  GasFace type = GasFace::Wall;
  double velocity = 0;                // MassInflow: superficial velocity into the domain, m/s
  double ramp_time = 0;               // MassInflow: the velocity rises linearly from 0 over this time, s;
                                      // Pressure: the pressure moves linearly from the initial one
  double pressure = 0;                // Pressure: Pa
  std::array<double, 3> wall_velocity{};  // Wall: tangential velocity of the wall, m/s

  // Faces whose normal mass flux is given (not solved for).
  bool fixed_flux() const { return type == GasFace::Wall || type == GasFace::Slip || type == GasFace::MassInflow; }
  // Faces through which gas may leave or enter freely.
  bool open() const { return type == GasFace::MassInflow || type == GasFace::Outflow || type == GasFace::Pressure; }
};

// The scene's name of each face type ([gas.boundaries] type), in the order
// the schema lists them; periodic faces come from [domain] periodic.
struct GasFaceName {
  const char* name;
  GasFace face;
};
inline constexpr GasFaceName kGasFaceNames[] = {
    {"mass_inflow", GasFace::MassInflow}, {"outflow", GasFace::Outflow}, {"pressure", GasFace::Pressure},
    {"wall", GasFace::Wall},              {"slip", GasFace::Slip},
};
inline std::optional<GasFace> gas_face_named(std::string_view name) {
  for (const auto& f : kGasFaceNames)
    if (name == f.name) return f.face;
  return std::nullopt;
}

}  // namespace ibdem
