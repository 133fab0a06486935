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
#include "ibdem/coupling/coupling_at_bodies.hpp"
#include "ibdem/coupling/void_fraction_2d.hpp"
#include "ibdem/dem/dem_settings.hpp"
#include "ibdem/dem/material_table.hpp"
#include "ibdem/gas/gas_solver.hpp"
#include "ibdem/ibm/rigid_body.hpp"

namespace ibdem {

using Vec3d = std::array<double, 3>;

// The faces of the domain box, in the order of Scene::walls and GasSpec::boundaries.
inline constexpr const char* kFaceNames[6] = {"x_lower", "x_upper", "y_lower", "y_upper", "z_lower", "z_upper"};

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
  void2d::Model void_fraction_2d = void2d::Model::Slab;  // 2-D scenes only
  atbodies::Model coupling_at_bodies = atbodies::Model::Fluid;  // scenes with bodies and particles
  std::array<GasBoundary, 6> boundaries{};  // x_lower, x_upper, y_lower, ...: walls where not given
  // The gas's periodic axes: the domain's, less an axis whose two faces
  // [gas.boundaries] names (particles wrap, the gas enters and leaves; issue 21).
  std::array<bool, 3> periodic{};
  bool has_drive() const { return solver.drive_axis >= 0; }
};

enum class ShapeKind { Surface, Sphere, Cylinder, Box };  // Surface: an STL file

struct BodySpec {
  std::string name;
  int material = -1;          // -1: none (a scene of the gas alone)
  std::string surface, units;
  ShapeKind shape = ShapeKind::Surface;
  double radius = 0, length = 0;
  Vec3d axis{}, half_extents{};
  bool invert = false;
  double scale = 1;                   // about the shape's origin, before rotation and position
  Vec3d rotation_axis{0, 0, 1};
  double rotation_angle = 0;          // degrees
  Vec3d position{};
  BodyMotion motion;          // the law, its direction and axis unit vectors
};

enum class ProbeKind {
  Trace, RelativeHeight, VelocityHistogram, Body, GasPoint, PressureDrop, GasMass, AnnulusVoidFraction, ResidenceIndex,
  Wall
};
// The scene's name of each probe type, in the order the schema lists them;
// what it measures: the gas (a scene without [gas] cannot have it), the
// particles (nor one without [[particles]]).
struct ProbeKindName {
  const char* name;
  ProbeKind kind;
  bool gas, particles;
};
inline constexpr ProbeKindName kProbeKinds[] = {
    {"trace", ProbeKind::Trace, false, true},
    {"relative_height", ProbeKind::RelativeHeight, false, true},
    {"velocity_histogram", ProbeKind::VelocityHistogram, false, true},
    {"body", ProbeKind::Body, false, false},
    {"gas_point", ProbeKind::GasPoint, true, false},
    {"pressure_drop", ProbeKind::PressureDrop, true, false},
    {"gas_mass", ProbeKind::GasMass, true, false},
    {"annulus_void_fraction", ProbeKind::AnnulusVoidFraction, false, true},
    {"residence_index", ProbeKind::ResidenceIndex, false, true},
    {"wall", ProbeKind::Wall, false, true},
};
const ProbeKindName& probe_kind(ProbeKind k);

struct ProbeSpec {
  std::string name;
  ProbeKind kind = ProbeKind::Trace;
  double interval = 0;
  std::vector<std::int64_t> ids;
  std::vector<int> materials;
  int component = -1;          // velocity_histogram: the axis, or -1 for the speed |v|
  double bin_width = 0, from = 0, to = 0;
  int axis = 0;
  int face = 0;                // wall: index into kFaceNames
  std::string body;
  bool split_left_right = false;  // annulus_void_fraction: halves left/right instead of top/bottom
  double thickness = 0;
  Vec3d point{};
};

struct OutputSpec {
  double interval = 0, checkpoint_interval = 0;
  bool contact_force = false, coordination_number = false;  // optional particle-frame arrays
};

// What a run uses of [render] (`ibdem render` reads the rest from the
// resolved scene).
struct RenderSpec {
  bool frames = false;
  int bands = 0;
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
  int wall_material = -1;    // [domain] wall_material: the default of every face; -1 if not given
  // [domain.walls.<face>], by face (x_lower, x_upper, y_lower, ...): the
  // material (-1: none, the face is periodic or the scene has no particles)
  // and the in-plane velocity the particles (and a gas wall there) see.
  struct WallFace {
    int material = -1;
    Vec3d velocity{};
  };
  std::array<WallFace, 6> walls{};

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
