// The scene schema, declared once: every key's type, unit, default, range
// and meaning. See include/ibdem/scene/schema.hpp.
#include "ibdem/scene/schema.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "ibdem/coupling/drag/drag_law.hpp"
#include "ibdem/coupling/coupling_at_bodies.hpp"
#include "ibdem/coupling/void_fraction_2d.hpp"
#include "ibdem/dem/contact/contact_law.hpp"
#include "ibdem/gas/boundary.hpp"
#include "ibdem/scene/scene.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/number_text.hpp"

namespace ibdem::schema {

std::string_view type_name(Type t) {
  switch (t) {
    case Type::Number: return "number";
    case Type::Integer: return "integer";
    case Type::Boolean: return "boolean";
    case Type::String: return "string";
    case Type::NumberArray: return "array of numbers";
    case Type::IntegerArray: return "array of integers";
    case Type::StringArray: return "array of strings";
    case Type::Table: return "table";
    case Type::NumberOrString: return "number or string";
    case Type::NumberOrTable: return "number or table";
    case Type::StringOrTable: return "string or table";
  }
  return "?";
}

bool Range::contains(double v) const {
  if (v < min || (min_open && v == min)) return false;
  if (v > max || (max_open && v == max)) return false;
  return true;
}

static std::string num(double v) { return shortest(v); }

std::string Range::describe() const {
  const bool lo = min > -kInf, hi = max < kInf;
  if (lo && hi)
    return std::string("in ") + (min_open ? "(" : "[") + num(min) + ", " + num(max) + (max_open ? ")" : "]");
  if (lo) return std::string(min_open ? "> " : ">= ") + num(min);
  if (hi) return std::string(max_open ? "< " : "<= ") + num(max);
  return "any value";
}

const Key* TableSpec::find(std::string_view name) const {
  for (const auto& k : keys)
    if (k.name == name) return &k;
  return nullptr;
}

namespace {

// The names and help texts of a model table's rows, as a key's choices.
template <typename Rows>
std::vector<std::string> table_names(const Rows& rows) {
  std::vector<std::string> v;
  for (const auto& r : rows) v.push_back(r.name);
  return v;
}
template <typename Rows>
std::vector<std::string> table_help(const Rows& rows) {
  std::vector<std::string> v;
  for (const auto& r : rows) v.push_back(r.help);
  return v;
}

std::vector<std::string> probe_kind_names() {
  std::vector<std::string> v;
  for (const auto& k : kProbeKinds) v.push_back(k.name);
  return v;
}

std::vector<std::string> gas_face_names() {
  std::vector<std::string> v;
  for (const auto& f : kGasFaceNames) v.push_back(f.name);
  return v;
}

constexpr Range positive{0.0, kInf, true, false};
constexpr Range non_negative{0.0, kInf, false, false};
constexpr Range any{};

std::vector<TableSpec> build() {
  using T = Type;
  std::vector<TableSpec> s;

  s.push_back({"scene", "What the scene is and how long it runs.", {
      {"name", T::String, "-", "", any, {}, "name of the scene; the default output folder is runs/<name>"},
      {"dimensions", T::Integer, "-", "", {2, 3}, {}, "2: particles move in the x-y plane, gas on an nx x ny grid; 3: full 3-D"},
      {"end_time", T::Number, "s", "", positive, {}, "simulated time after set-up"},
      {"seed", T::Integer, "-", "1", {0, 9.0e15}, {}, "seed of the random generator (insertion, diameters)"},
  }});

  s.push_back({"domain", "The box the particles (and the gas) live in.", {
      {"lower", T::NumberArray, "m", "", any, {}, "lower corner [x, y(, z)]"},
      {"upper", T::NumberArray, "m", "", any, {}, "upper corner [x, y(, z)], each above lower"},
      {"periodic", T::StringArray, "-", "[]", any, {"x", "y", "z"}, "axes periodic for particles and gas"},
      {"gravity", T::NumberArray, "m/s^2", "", any, {}, "gravitational acceleration [gx, gy(, gz)]"},
      {"depth", T::Number, "m", "none", positive, {}, "2-D only: slab depth for volume fractions (default: mean particle diameter)"},
      {"wall_material", T::String, "-", "none", any, {}, "material of the flat walls on non-periodic faces (required if there are any, unless every face names its own)"},
      {"walls", T::Table, "-", "none", any, {}, "material and velocity of each flat wall", "domain.walls"},
  }});
  s.push_back({"domain.walls", "Each flat wall on a non-periodic face: x_lower ... z_upper; faces not given use [domain] wall_material, at rest.", {
      {"x_lower", T::Table, "-", "none", any, {}, "", "domain.walls.*"},
      {"x_upper", T::Table, "-", "none", any, {}, "", "domain.walls.*"},
      {"y_lower", T::Table, "-", "none", any, {}, "", "domain.walls.*"},
      {"y_upper", T::Table, "-", "none", any, {}, "", "domain.walls.*"},
      {"z_lower", T::Table, "-", "none", any, {}, "", "domain.walls.*"},
      {"z_upper", T::Table, "-", "none", any, {}, "", "domain.walls.*"},
  }});
  s.push_back({"domain.walls.*", "One flat wall of the domain.", {
      {"material", T::String, "-", "none", any, {}, "material of this wall (default: [domain] wall_material); needs [[contacts]] with every particle material"},
      {"velocity", T::NumberArray, "m/s", "none", any, {}, "in-plane velocity of this wall, seen by the particles and by a gas wall on this face (default: at rest; the gas's wall_velocity may give it instead, not both differently)"},
  }});

  s.push_back({"materials.*", "A material, named by its table: [materials.glass].", {
      {"density", T::Number, "kg/m^3", "", positive, {}, "density"},
      {"youngs_modulus", T::Number, "Pa", "", positive, {}, "Young's modulus E"},
      {"poisson_ratio", T::Number, "-", "", {-1.0, 0.5, true, true}, {}, "Poisson's ratio"},
  }});

  s.push_back({"contacts[]", "Contact parameters of one material pair; every pair that can touch needs one.", {
      {"pair", T::StringArray, "-", "", any, {}, "the two materials, e.g. [\"glass\", \"steel\"]"},
      {"friction", T::Number, "-", "", non_negative, {}, "Coulomb friction coefficient mu"},
      {"damping", T::Number, "-", "0.0", {0.0, 1.0, false, true}, {}, "damping coefficient beta of Eqs. 34-35"},
      {"rolling_friction", T::Number, "-", "0.0", non_negative, {},
       "rolling resistance mu_r (Ai et al. 2011 elastic-plastic spring-dashpot: torque up to mu_r R* F_n); 0 = none"},
      {"normal_stiffness", T::Number, "N/m", "none", positive, {},
       "normal spring k_n of [dem] contact_model = \"hooke\" (required there, refused otherwise)"},
  }});

  s.push_back({"particles[]", "One particle species: inserted at random, or read from a file.", {
      {"material", T::String, "-", "", any, {}, "material name"},
      {"count", T::Integer, "-", "none", {1, 1.0e9}, {}, "number of particles to insert (with insert)"},
      {"diameter", T::NumberOrTable, "m", "none", positive, {}, "diameter, or { mean, std } (Gaussian, cut at 3 std); required with insert", "particles[].diameter"},
      {"insert", T::Table, "-", "none", any, {}, "region for random, non-overlapping insertion", "particles[].insert"},
      {"file", T::String, "-", "none", any, {}, "CSV file with columns x,y[,z],vx,vy[,vz],diameter, relative to the scene file"},
      {"velocity", T::NumberArray, "m/s", "none", any, {}, "initial velocity of every inserted particle (default: at rest)"},
      {"angular_velocity", T::NumberArray, "rad/s", "none", any, {}, "initial angular velocity of every particle ([wz] in 2-D)"},
      {"settle", T::Boolean, "-", "false", any, {}, "pluviate under gravity, gas off, until at rest, before t = 0"},
  }});
  s.push_back({"particles[].diameter", "A Gaussian diameter distribution, cut at 3 standard deviations.", {
      {"mean", T::Number, "m", "", positive, {}, "mean diameter"},
      {"std", T::Number, "m", "0.0", non_negative, {}, "standard deviation (below mean / 3)"},
  }});
  s.push_back({"particles[].insert", "Insertion region; defaults to the domain.", {
      {"lower", T::NumberArray, "m", "", any, {}, "lower corner"},
      {"upper", T::NumberArray, "m", "", any, {}, "upper corner"},
  }});

  s.push_back({"dem", "The discrete element method (Eqs. 1-2, 34-36).", {
      {"time_step", T::NumberOrString, "s", "\"auto\"", positive, {"auto"}, "\"auto\" = rayleigh_fraction x Rayleigh step, or seconds (at most the Rayleigh step)"},
      {"rayleigh_fraction", T::Number, "-", "0.2", {0.0, 1.0, true, false}, {}, "fraction of the Rayleigh time step used by \"auto\""},
      {"skin", T::Number, "-", "0.3", {0.0, 5.0, true, false}, {}, "neighbor-list skin as a fraction of the smallest particle radius"},
      {"sort_interval", T::Integer, "-", "1", {0, 1.0e9}, {}, "cell-sort particles every N neighbor-list rebuilds (0 = never)"},
      {"settle_speed", T::Number, "m/s", "0.005", positive, {}, "settling ends when the rms particle speed falls below this"},
      {"settle_max_time", T::Number, "s", "0.5", positive, {}, "settling stops (with a warning) after this simulated time"},
      {"settle_damping", T::Number, "-", "none", {0.0, 1.0, true, false}, {}, "damping beta (Eqs. 34-35) of every contact while settling, e.g. to settle a bed whose contacts are elastic; from t = 0 each contact has its [[contacts]] damping (default: that damping throughout)"},
      {"max_overlap", T::Number, "-", "0.1", {0.0, 1.0, true, false}, {}, "the run stops if an overlap exceeds this fraction of the smaller radius"},
      {"contact_model", T::String, "-", "\"hertz_mindlin\"", any, table_names(contact::contact_laws()),
       "contact law of every particle contact (Eqs. 34-36 for the paper's)", "", {}, table_help(contact::contact_laws())},
  }});

  s.push_back({"gas", "The gas (Eqs. 3-12, 18-22); absent: vacuum.", {
      {"cells", T::IntegerArray, "-", "", any, {}, "[nx, ny] or [nx, ny, nz]"},
      {"pressure", T::Number, "Pa", "101325.0", positive, {}, "initial pressure"},
      {"temperature", T::Number, "K", "293.0", positive, {}, "gas temperature (isothermal)"},
      {"molar_mass", T::Number, "kg/mol", "0.0288", positive, {}, "molar mass M_f of Eq. 12"},
      {"viscosity", T::Number, "Pa s", "1.8e-5", positive, {}, "shear viscosity"},
      {"bulk_viscosity", T::Number, "Pa s", "0.0", non_negative, {}, "bulk viscosity"},
      {"time_step", T::Number, "s", "1e-6", positive, {}, "gas time step, rounded to a whole number of DEM steps"},
      {"drag", T::String, "-", "\"di_felice\"", any, table_names(drag::drag_laws()), "drag law on the particles (Eq. 3's eps f_d)", "", {}, table_help(drag::drag_laws())},
      {"void_fraction_2d", T::String, "-", "\"slab\"", any, table_names(void2d::models()), "2-D only: how the particles' void fraction is taken (docs/gas.md)", "", {}, table_help(void2d::models())},
      {"coupling_at_bodies", T::String, "-", "\"fluid\"", any, table_names(atbodies::models()), "with bodies and particles: where particle volume and drag go in cells a body shares, and the gas velocity the particles feel (docs/gas.md)", "", {}, table_help(atbodies::models())},
      {"tolerance", T::Number, "-", "1e-6", positive, {}, "continuity residual for the SIMPLE loop"},
      {"max_iterations", T::Integer, "-", "50", {1, 1.0e6}, {}, "SIMPLE iterations per gas step at most"},
      {"divergence_residual", T::Number, "-", "1e-3", positive, {}, "a gas step ending its SIMPLE loop above this continuity residual stops the run (diverging)"},
      {"linear_solver", T::String, "-", "\"multigrid\"", any, {"multigrid", "bicgstab"},
       "pressure-correction solver: hypre's PFMG multigrid preconditioning BiCGSTAB, or BiCGSTAB with a diagonal preconditioner (0.4's)"},
      {"viscous", T::String, "-", "\"explicit\"", any, {"explicit", "implicit"},
       "viscous diffusion: explicit (limited to h^2 / (2 nu D)), or implicit at a predicted velocity (no stability limit; above the explicit limit it leaves a steady error that grows with the step, docs/gas.md)"},
      {"linear_tolerance", T::Number, "-", "0.01", {0.0, 1.0, true, false}, {},
       "the pressure solve stops at a residual, in Pa per cell (rms), of linear_tolerance x tolerance x pressure"},
      {"boundaries", T::Table, "-", "none", any, {}, "boundary condition of each non-periodic face; both faces of an axis periodic for the particles: the gas enters and leaves there while particles and bodies wrap (docs/gas.md)", "gas.boundaries"},
      {"drive", T::Table, "-", "none", any, {}, "periodic flow held at a mass flow rate", "gas.drive"},
  }});
  s.push_back({"gas.boundaries", "Each non-periodic face: x_lower ... z_upper; faces not given are walls. On an axis periodic for the particles, both faces or neither (the gas then periodic there), and neither a wall.", {
      {"x_lower", T::Table, "-", "none", any, {}, "", "gas.boundaries.*"},
      {"x_upper", T::Table, "-", "none", any, {}, "", "gas.boundaries.*"},
      {"y_lower", T::Table, "-", "none", any, {}, "", "gas.boundaries.*"},
      {"y_upper", T::Table, "-", "none", any, {}, "", "gas.boundaries.*"},
      {"z_lower", T::Table, "-", "none", any, {}, "", "gas.boundaries.*"},
      {"z_upper", T::Table, "-", "none", any, {}, "", "gas.boundaries.*"},
  }});
  s.push_back({"gas.boundaries.*", "One face of the gas domain.", {
      {"type", T::String, "-", "\"wall\"", any, gas_face_names(), "boundary type"},
      {"velocity", T::Number, "m/s", "", any, {}, "superficial velocity at the initial density", "", {"mass_inflow"}},
      {"ramp_time", T::Number, "s", "0.0", non_negative, {}, "mass_inflow: the velocity rises linearly from 0 over this time; pressure: the pressure moves linearly from [gas] pressure to its value (0: at once)", "", {"mass_inflow", "pressure"}},
      {"pressure", T::Number, "Pa", "", positive, {}, "fixed pressure", "", {"pressure"}},
      {"wall_velocity", T::NumberArray, "m/s", "none", any, {}, "velocity of a sliding wall, tangential to it (default: at rest)", "", {"wall"}},
  }});
  s.push_back({"gas.drive", "A periodic flow held at a given mass flow rate.", {
      {"axis", T::String, "-", "", any, {"x", "y", "z"}, "periodic axis of the flow"},
      {"superficial_velocity", T::Number, "m/s", "", any, {},
       "superficial velocity at the initial density, over the gas side of the section (outside immersed bodies)"},
      {"ramp_time", T::Number, "s", "0.0", non_negative, {}, "the held velocity rises linearly from 0 over this time (0: held from the first step)"},
  }});

  s.push_back({"bodies[]", "A large solid object (LSO) of the immersed boundary method.", {
      {"name", T::String, "-", "", any, {}, "name, used by probes"},
      {"material", T::String, "-", "none", any, {}, "material (for particle contacts; required with [[particles]])"},
      {"surface", T::String, "-", "none", any, {}, "closed STL file, relative to the scene file"},
      {"units", T::String, "-", "\"m\"", any, {"m", "mm"}, "scale of the STL coordinates"},
      {"shape", T::Table, "-", "none", any, {}, "analytic shape instead of an STL surface", "bodies[].shape"},
      {"invert", T::Boolean, "-", "false", any, {}, "true: the solid is outside the surface (a container)"},
      {"scale", T::Number, "-", "1.0", positive, {}, "size factor, applied about the shape's (STL file's) origin, after units, before rotation and position"},
      {"rotation", T::Table, "-", "none", any, {}, "turn about the shape's origin, after scale, before position", "bodies[].rotation"},
      {"position", T::NumberArray, "m", "", any, {}, "position of the body's origin"},
      {"motion", T::StringOrTable, "-", "\"fixed\"", any, {"fixed"}, "\"fixed\" or a motion table", "bodies[].motion"},
  }});
  s.push_back({"bodies[].rotation", "A turn of the body about its own origin (right-handed).", {
      {"axis", T::NumberArray, "-", "[0.0, 0.0, 1.0]", any, {}, "axis [x, y, z], not zero; a 2-D scene turns bodies about z only"},
      {"angle", T::Number, "deg", "0.0", any, {}, "angle in degrees"},
  }});
  s.push_back({"bodies[].shape", "Analytic shape.", {
      {"type", T::String, "-", "", any, {"sphere", "cylinder", "box"}, "shape"},
      {"radius", T::Number, "m", "", positive, {}, "radius", "", {"sphere", "cylinder"}},
      {"axis", T::NumberArray, "-", "[0.0, 0.0, 1.0]", any, {}, "cylinder axis", "", {"cylinder"}},
      {"length", T::Number, "m", "0.0", non_negative, {}, "cylinder length; 0: infinite (a 2-D disc)", "", {"cylinder"}},
      {"half_extents", T::NumberArray, "m", "", any, {}, "box half extents", "", {"box"}},
  }});
  s.push_back({"bodies[].motion", "Prescribed or free motion.", {
      {"type", T::String, "-", "", any, {"sinusoidal", "rotating", "free"}, "motion law"},
      {"direction", T::NumberArray, "-", "", any, {}, "direction of oscillation (Eqs. 30, 33)", "", {"sinusoidal"}},
      {"amplitude", T::Number, "m", "", non_negative, {}, "amplitude A", "", {"sinusoidal"}},
      {"frequency", T::Number, "Hz", "", positive, {}, "frequency f", "", {"sinusoidal"}},
      {"axis", T::NumberArray, "-", "", any, {}, "rotation axis", "", {"rotating"}},
      {"angular_velocity", T::Number, "rad/s", "", any, {}, "angular velocity", "", {"rotating"}},
      {"density", T::Number, "kg/m^3", "", positive, {}, "density (Eqs. 28-29)", "", {"free"}},
  }});

  s.push_back({"probes[]", "What the run measures; each writes probes/<name>.csv.", {
      {"name", T::String, "-", "", any, {}, "name, also the CSV file name"},
      {"type", T::String, "-", "", any,
       probe_kind_names(), "what to measure"},
      {"interval", T::Number, "s", "1e-3", non_negative, {}, "time between samples; 0 = every DEM step"},
      {"ids", T::IntegerArray, "-", "", any, {}, "particle ids", "", {"trace"}},
      {"materials", T::StringArray, "-", "", any, {}, "[first, second]: mean height of first minus second", "", {"relative_height"}},
      {"component", T::String, "-", "\"magnitude\"", any, {"x", "y", "z", "magnitude"}, "velocity component", "", {"velocity_histogram"}},
      {"bin_width", T::Number, "m/s", "", positive, {}, "bin width", "", {"velocity_histogram"}},
      {"from", T::Number, "s|m", "", any, {}, "velocity_histogram: start of the time average (s); pressure_drop: first plane (m)", "", {"velocity_histogram", "pressure_drop"}},
      {"to", T::Number, "s|m", "none", any, {}, "velocity_histogram: end of the time average (s; default: end_time); pressure_drop: second plane (m; required)", "", {"velocity_histogram", "pressure_drop"}},
      {"axis", T::String, "-", "", any, {"x", "y", "z"}, "axis of the planes", "", {"pressure_drop"}},
      {"body", T::String, "-", "", any, {}, "body name", "", {"body", "annulus_void_fraction", "residence_index"}},
      {"thickness", T::Number, "m", "", positive, {}, "annulus thickness", "", {"annulus_void_fraction", "residence_index"}},
      {"split", T::String, "-", "\"top_bottom\"", any, {"top_bottom", "left_right"}, "halves of the annulus", "", {"annulus_void_fraction"}},
      {"point", T::NumberArray, "m", "", any, {}, "sampling point", "", {"gas_point"}},
      {"face", T::String, "-", "", any, {"x_lower", "x_upper", "y_lower", "y_upper", "z_lower", "z_upper"},
       "the flat wall whose particle load is written (force and its time integral)", "", {"wall"}},
  }});

  s.push_back({"output", "What the run writes besides report.json and probes.", {
      {"interval", T::Number, "s", "1e-3", non_negative, {}, "time between VTK frames; 0 = none"},
      {"checkpoint_interval", T::Number, "s", "0.01", non_negative, {}, "time between checkpoints; 0 = only at the end"},
      {"fields", T::StringArray, "-", "[]", any, {"contact_force", "coordination_number"},
       "optional particle-frame arrays: the sum of each particle's contact forces (N), its number of contacts"},
  }});

  s.push_back({"render", "Defaults for `ibdem render`, and frames written during a run.", {
      {"frames", T::Boolean, "-", "false", any, {}, "render PNG frames during the run"},
      {"color_by", T::String, "-", "\"band\"", any, {"band", "material", "speed"}, "particle colouring"},
      {"bands", T::Integer, "-", "4", {1, 1000}, {}, "number of initial height bands"},
      {"field", T::String, "-", "\"void_fraction\"", any, {"void_fraction", "pressure", "speed", "none"}, "gas field drawn under the particles"},
      {"arrows", T::Integer, "-", "4", {0, 1000}, {}, "gas velocity arrows averaged over N x N cells; 0 = none"},
  }});
  return s;
}

}  // namespace

const std::vector<TableSpec>& tables() {
  static const std::vector<TableSpec> all = build();
  return all;
}

const TableSpec& table(std::string_view path) {
  for (const auto& t : tables())
    if (t.path == path) return t;
  throw std::logic_error("schema: no table " + std::string(path));
}

namespace {

bool inside(std::string_view path, std::string_view top) {
  if (top.empty()) return true;
  if (path.substr(0, top.size()) != top) return false;
  return path.size() == top.size() || path[top.size()] == '.' || path[top.size()] == '[';
}

std::string describe_tables(std::string_view top) {
  std::ostringstream o;
  if (top.empty())
    o << "# Scene file reference\n\nGenerated by `ibdem --help-scene` from the schema "
         "(src/scene/schema.cpp). Units are SI. A key without a default is required.\n";
  for (const auto& t : tables()) {
    if (!inside(t.path, top)) continue;
    o << "\n## [" << t.path << "]\n\n" << t.help << "\n\n";
    o << "| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n";
    for (const auto& k : t.keys) {
      std::string range = (k.type == Type::Number || k.type == Type::Integer ||
                           k.type == Type::NumberOrString || k.type == Type::NumberOrTable)
                              ? k.range.describe() : "";
      if (!k.choices.empty()) {
        std::string c;
        for (const auto& ch : k.choices) c += (c.empty() ? "" : ", ") + ("\"" + ch + "\"");
        range = range.empty() || range == "any value" ? "one of " + c : range + "; or one of " + c;
      }
      std::string help = k.help;
      if (!k.only_for.empty()) {
        std::string f;
        for (const auto& x : k.only_for) f += (f.empty() ? "" : ", ") + x;
        help += " (type = " + f + ")";
      }
      o << "| `" << k.name << "` | " << type_name(k.type) << " | " << k.unit << " | "
        << (k.required() ? "required" : k.default_ == "none" ? "-" : "`" + k.default_ + "`") << " | "
        << range << " | " << help << " |\n";
    }
    for (const auto& k : t.keys)
      if (!k.choice_help.empty()) {
        o << "\n`" << k.name << "`:\n";
        for (std::size_t c = 0; c < k.choices.size(); ++c)
          o << "- `\"" << k.choices[c] << "\"`: " << k.choice_help[c] << "\n";
      }
  }
  return o.str();
}

}  // namespace

std::string describe() { return describe_tables(""); }

std::string describe(std::string_view table) {
  std::string name(table);
  name.erase(std::remove(name.begin(), name.end(), '['), name.end());
  name.erase(std::remove(name.begin(), name.end(), ']'), name.end());
  for (const auto& t : tables())
    if (inside(t.path, name)) return describe_tables(name);
  std::string known;
  for (const auto& t : tables())
    if (t.path.find('.') == std::string::npos) known += (known.empty() ? "" : ", ") + t.path;
  throw InputError("--help-scene " + std::string(table) + ": no such table; the tables are " + known +
                   " (and the ones inside them, e.g. gas.boundaries)");
}

}  // namespace ibdem::schema
