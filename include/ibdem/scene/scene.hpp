#pragma once
// A scene as resolved by the loader: every default filled in, names turned
// into indices, units SI. Only what the scene file holds is present: no
// [gas] table -> no gas, no [[bodies]] -> no bodies.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ibdem/coupling/drag/drag_law.hpp"
#include "ibdem/dem/dem_settings.hpp"
#include "ibdem/dem/material_table.hpp"
#include "ibdem/gas/gas_solver.hpp"

namespace ibdem {

using Vec3d = std::array<double, 3>;

struct ContactSpec {
  int a = 0, b = 0;         // material indices
  ContactParams params;
};

struct SpeciesSpec {
  int material = 0;
  int count = 0;
  double diameter_mean = 0, diameter_std = 0;
  bool has_insert = false;
  Vec3d insert_lower{}, insert_upper{};
  std::string file;          // absolute or relative to the working directory
  Vec3d velocity{};
  Vec3d angular_velocity{};
  bool settle = false;
};

struct GasSpec {
  std::vector<int> cells;
  double time_step = 0;       // requested; a run rounds it to whole DEM steps
  GasSettings solver;         // [gas] and [gas.drive] as the solver takes them (dt, gravity, threads: the run's)
  drag::DragModel drag;
  std::array<GasBoundary, 6> boundaries{};  // x_lower, x_upper, y_lower, ...: walls where not given
  bool has_drive() const { return solver.drive_axis >= 0; }
};

struct BodySpec {
  std::string name;
  int material = 0;
  std::string surface, units = "m";
  std::string shape_type;    // "" = STL surface
  double radius = 0, length = 0;
  Vec3d axis{0, 0, 1}, half_extents{};
  bool invert = false;
  Vec3d position{};
  std::string motion = "fixed";   // fixed | sinusoidal | rotating | free
  Vec3d direction{}, rotation_axis{0, 0, 1};
  double amplitude = 0, frequency = 0, angular_velocity = 0, density = 0;
};

struct ProbeSpec {
  std::string name, type;
  double interval = 1e-3;
  std::vector<std::int64_t> ids;
  std::vector<int> materials;
  std::string component = "magnitude";
  double bin_width = 0, from = 0, to = 0;
  int axis = 0;
  std::string body, split = "top_bottom";
  double thickness = 0;
  Vec3d point{};
};

struct OutputSpec {
  double interval = 1e-3, checkpoint_interval = 0.01;
  bool contact_force = false, coordination_number = false;  // optional particle-frame arrays
};

struct RenderSpec {
  bool frames = false;
  std::string color_by = "band";
  int bands = 4;
  std::string field = "void_fraction";
  int arrows = 4;
};

struct Scene {
  std::string file;          // the scene file as given
  std::string name;
  int dimensions = 3;
  double end_time = 0;
  std::uint64_t seed = 1;

  Vec3d lower{}, upper{};
  std::array<bool, 3> periodic{};
  Vec3d gravity{};
  std::optional<double> depth;
  int wall_material = -1;    // -1: no walls (all axes periodic)

  std::vector<MaterialSpec> materials;
  std::vector<ContactSpec> contacts;
  std::vector<SpeciesSpec> species;
  DemSettings dem;
  std::optional<GasSpec> gas;
  std::vector<BodySpec> bodies;
  std::vector<ProbeSpec> probes;
  OutputSpec output;
  RenderSpec render;

  std::vector<std::string> overrides;  // --set KEY=VALUE, in the order given
  std::string resolved_toml;  // the scene with every default filled in

  int material_index(const std::string& name) const;  // -1 if absent
  const ContactSpec* contact(int a, int b) const;     // nullptr if absent
  // The axis opposite to gravity (the "height" axis); the last axis without gravity.
  int vertical_axis() const;
};

}  // namespace ibdem
