// Scene loading (interface.md "Scene file"): TOML -> validated Scene.
#include "ibdem/scene/loader.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ibdem/scene/resolved_text.hpp"
#include "ibdem/util/error.hpp"
#include "table_reader.hpp"

namespace ibdem {

namespace fs = std::filesystem;

int Scene::material_index(const std::string& n) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == n) return static_cast<int>(i);
  return -1;
}

const ProbeKindName& probe_kind(ProbeKind k) {
  for (const auto& n : kProbeKinds)
    if (n.kind == k) return n;
  return kProbeKinds[0];
}

const ContactSpec* Scene::contact(int a, int b) const {
  for (const auto& c : contacts)
    if ((c.a == a && c.b == b) || (c.a == b && c.b == a)) return &c;
  return nullptr;
}

int Scene::vertical_axis() const {
  int best = dimensions - 1;
  double gmax = 0;
  for (int k = 0; k < dimensions; ++k)
    if (std::abs(gravity[k]) > gmax) { gmax = std::abs(gravity[k]); best = k; }
  return best;
}

namespace {

const char* kAxis[3] = {"x", "y", "z"};
const auto& kFaces = kFaceNames;

int axis_index(const std::string& a) { return a == "x" ? 0 : a == "y" ? 1 : 2; }

Vec3d to3(const std::vector<double>& v) {
  Vec3d r{};
  for (std::size_t k = 0; k < v.size() && k < 3; ++k) r[k] = v[k];
  return r;
}

class Loader {
 public:
  Loader(const std::string& path, const std::vector<std::string>& overrides = {})
      : file_(path), overrides_(overrides) {
    dir_ = fs::path(path).parent_path();
  }

  Scene run(const toml::table& root) {
    Scene s;
    s.file = file_;
    s.overrides = overrides_;
    static const std::set<std::string> top = {"scene", "domain", "materials", "contacts", "particles",
                                              "dem", "gas", "bodies", "probes", "output", "render"};
    for (auto&& [k, v] : root) {
      if (!top.count(std::string(k.str())))
        throw InputError(at(file_, k.source()) + "unknown table or key '" +
                         std::string(k.str()) + "'; a scene has the tables [scene], [domain], "
                         "[materials.NAME], [[contacts]], [[particles]], [dem], [gas], [[bodies]], "
                         "[[probes]], [output], [render]");
    }
    read_scene(root, s);
    read_domain(root, s);
    read_materials(root, s);
    read_contacts(root, s);
    read_particles(root, s);
    read_dem(root, s);
    read_gas(root, s);
    read_bodies(root, s);
    read_probes(root, s);
    read_output(root, s);
    check_pairs(s);
    std::ostringstream o;
    o << "# Resolved scene: " << file_ << " with every default filled in.\n";
    for (const auto& ov : overrides_) o << "# --set " << ov << "\n";
    o << out_ << "\n";
    s.resolved_toml = with_shortest_floats(o.str());
    return s;
  }

 // [dem] from an empty table: the schema's defaults.
  void defaults_dem(Scene& s) { read_dem(toml::table{}, s); }
  void defaults_gas(const toml::table& root, Scene& s) { read_gas(root, s); }

 private:
  const toml::table& need_table(const toml::table& root, const char* name) {
    const toml::node* n = root.get(name);
    if (!n) throw InputError(at(file_, 0) + "missing table [" + std::string(name) + "]");
    if (!n->is_table())
      throw InputError(at(file_, static_cast<int>(n->source().begin.line)) + "'" + name + "' must be a table [" + name + "]");
    return *n->as_table();
  }
  toml::table& out_table(const char* name) {
    out_.insert_or_assign(name, toml::table{});
    return *out_.get(name)->as_table();
  }
  const toml::array* table_array(const toml::table& root, const char* name) {
    const toml::node* n = root.get(name);
    if (!n) return nullptr;
    if (!n->is_array_of_tables())
      throw InputError(at(file_, static_cast<int>(n->source().begin.line)) + "'" + name +
                       "' must be an array of tables: write [[" + name + "]] before each entry");
    return n->as_array();
  }

  void read_scene(const toml::table& root, Scene& s) {
    TableReader r(need_table(root, "scene"), schema::table("scene"), file_, "[scene]", out_table("scene"));
    s.name = r.string("name");
    if (s.name.empty() || s.name.find('/') != std::string::npos)
      r.fail("name", "must be a non-empty name without '/' (it names the output folder)");
    s.dimensions = static_cast<int>(r.integer("dimensions"));
    s.end_time = r.number("end_time");
    s.seed = static_cast<std::uint64_t>(r.integer("seed"));
  }

  void read_domain(const toml::table& root, Scene& s) {
    TableReader r(need_table(root, "domain"), schema::table("domain"), file_, "[domain]", out_table("domain"));
    const std::size_t D = s.dimensions;
    s.lower = to3(r.numbers("lower", D));
    s.upper = to3(r.numbers("upper", D));
    for (std::size_t k = 0; k < D; ++k)
      if (!(s.upper[k] > s.lower[k]))
        r.fail("upper", std::string("upper ") + kAxis[k] + " must be above lower " + kAxis[k]);
    for (const auto& a : r.strings("periodic")) {
      int k = axis_index(a);
      if (k >= s.dimensions) r.fail("periodic", "axis \"" + a + "\" does not exist in a 2-D scene");
      s.periodic[k] = true;
    }
    s.gravity = to3(r.numbers("gravity", D));
    s.depth = r.number_opt("depth");
    if (s.depth && s.dimensions == 3) r.fail("depth", "applies only to 2-D scenes; remove it");
    wall_material_ = r.string_opt("wall_material");
    wall_line_ = r.line("wall_material");
    read_wall_faces(r, s);
    if (root.contains("particles"))
      for (int f = 0; f < 2 * s.dimensions; ++f)
        if (!s.periodic[f / 2] && !wall_material_ && face_material_[f].empty())
          r.fail_table(std::string("the domain has walls (non-periodic faces) but no material for ") + kFaces[f] +
                       "; add wall_material = \"<material>\" (every face), or [domain.walls." + kFaces[f] +
                       "] material = \"<material>\"");
  }

  // The sub-table of face f ([gas.boundaries] or [domain.walls]), or null;
  // refuses a face the domain does not have (2-D) or a periodic one.
  // `on_periodic`: the face may lie on a periodic axis (the gas's faces
  // there, issue 21); the caller then says what it may be.
  const toml::table* face_table(TableReader& r, int f, const Scene& s, bool on_periodic = false) {
    const toml::table* face = r.table(kFaces[f]);
    if (!face) return nullptr;
    if (f / 2 >= s.dimensions) r.fail(kFaces[f], "this face does not exist in a 2-D scene");
    if (s.periodic[f / 2] && !on_periodic)
      r.fail(kFaces[f], std::string("axis ") + kAxis[f / 2] + " is periodic; it has no face here");
    return face;
  }

  // [domain.walls.<face>]: a material and an in-plane velocity per flat wall.
  void read_wall_faces(TableReader& r, Scene& s) {
    const toml::table* w = r.table("walls");
    if (!w) return;
    toml::table ow;
    TableReader rw(*w, schema::table("domain.walls"), file_, "[domain.walls]", ow);
    for (int f = 0; f < 6; ++f) {
      const toml::table* face = face_table(rw, f, s);
      if (!face) continue;
      toml::table of;
      TableReader rf(*face, schema::table("domain.walls.*"), file_, std::string("[domain.walls.") + kFaces[f] + "]", of);
      if (auto m = rf.string_opt("material")) {
        face_material_[f] = *m;
        face_line_[f] = rf.line("material");
      }
      if (auto v = rf.numbers_opt("velocity", s.dimensions)) {
        s.walls[f].velocity = to3(*v);
        face_velocity_given_[f] = true;
        face_velocity_line_[f] = rf.line("velocity");
        if (s.walls[f].velocity[f / 2] != 0)
          rf.fail("velocity", std::string("must lie in the wall's plane: its ") + kAxis[f / 2] + " component must be 0");
      }
      ow.insert_or_assign(kFaces[f], std::move(of));
    }
    r.record("walls", std::move(ow));
  }

  void read_materials(const toml::table& root, Scene& s) {
    if (!root.contains("materials") && !root.contains("particles") && !wall_material_) return;  // the gas alone
    const toml::table& mats = need_table(root, "materials");
    toml::table& out = out_table("materials");
    for (auto&& [k, v] : mats) {
      std::string name(k.str());
      if (!v.is_table())
        throw InputError(at(file_, k.source()) + "materials." + name +
                         " must be a table: write [materials." + name + "]");
      out.insert_or_assign(name, toml::table{});
      TableReader r(*v.as_table(), schema::table("materials.*"), file_, "[materials." + name + "]",
                    *out.get(name)->as_table());
      MaterialSpec m;
      m.name = name;
      m.density = r.number("density");
      m.youngs_modulus = r.number("youngs_modulus");
      m.poisson_ratio = r.number("poisson_ratio");
      s.materials.push_back(m);
    }
    if (s.materials.empty()) throw InputError(at(file_, 0) + "[materials] defines no material");
    if (wall_material_) {
      s.wall_material = s.material_index(*wall_material_);
      if (s.wall_material < 0)
        throw InputError(at(file_, wall_line_) + "[domain] wall_material = \"" + *wall_material_ +
                         "\": no such material; define [materials." + *wall_material_ + "]");
    }
    for (int f = 0; f < 2 * s.dimensions; ++f) {
      if (s.periodic[f / 2]) continue;
      s.walls[f].material = s.wall_material;
      if (face_material_[f].empty()) continue;
      s.walls[f].material = s.material_index(face_material_[f]);
      if (s.walls[f].material < 0)
        throw InputError(at(file_, face_line_[f]) + "[domain.walls." + kFaces[f] + "] material = \"" +
                         face_material_[f] + "\": no such material; define [materials." + face_material_[f] + "]");
    }
  }

  int material(TableReader& r, std::string_view key, const std::string& name, const Scene& s) {
    int m = s.material_index(name);
    if (m < 0) {
      std::string known;
      for (const auto& mm : s.materials) known += (known.empty() ? "" : ", ") + mm.name;
      r.fail(key, "no such material \"" + name + "\"; defined: " + known);
    }
    return m;
  }

  void read_contacts(const toml::table& root, Scene& s) {
    const toml::array* arr = table_array(root, "contacts");
    if (!arr) return;
    toml::array out;
    int i = 0;
    for (const auto& e : *arr) {
      ++i;
      toml::table o;
      TableReader r(*e.as_table(), schema::table("contacts[]"), file_, "[[contacts]] #" + std::to_string(i), o);
      auto pair = r.strings("pair");
      if (pair.size() != 2) r.fail("pair", "needs exactly two material names");
      ContactSpec c;
      c.a = material(r, "pair", pair[0], s);
      c.b = material(r, "pair", pair[1], s);
      if (s.contact(c.a, c.b)) r.fail("pair", "this pair already has a [[contacts]] entry");
      c.params.friction = r.number("friction");
      c.params.damping = r.number("damping");
      c.params.rolling_friction = r.number("rolling_friction");
      if (auto k = r.number_opt("normal_stiffness")) c.params.normal_stiffness = *k;
      contact_stiffness_given_.push_back(r.has("normal_stiffness"));
      s.contacts.push_back(c);
      contact_lines_.push_back(r.line());
      out.push_back(std::move(o));
    }
    out_.insert_or_assign("contacts", std::move(out));
  }

  void read_particles(const toml::table& root, Scene& s) {
    const toml::array* arr = table_array(root, "particles");
    if (!arr) return;
    toml::array out;
    int i = 0;
    const std::size_t D = s.dimensions;
    for (const auto& e : *arr) {
      ++i;
      toml::table o;
      std::string where = "[[particles]] #" + std::to_string(i);
      TableReader r(*e.as_table(), schema::table("particles[]"), file_, where, o);
      SpeciesSpec p;
      p.material = material(r, "material", r.string("material"), s);
      auto file = r.string_opt("file");
      bool insert = r.has("insert") || r.has("count");
      if (file && insert) r.fail("file", "give either file or count/insert, not both");
      if (!file && !r.has("count"))
        r.fail_table("needs either count (with diameter, and optionally insert) or file");
      if (file) {
        fs::path f(*file);
        if (f.is_relative()) f = dir_ / f;
        if (!fs::exists(f)) r.fail("file", "file not found: " + f.string());
        p.file = f.string();
        if (r.has("diameter")) r.fail("diameter", "comes from the file's diameter column; remove it");
      } else {
        p.count = static_cast<int>(r.integer("count"));
        const toml::node* d = r.node("diameter");
        if (!d) r.fail_table("missing key 'diameter': a number in m, or { mean = ..., std = ... }");
        if (d->is_number()) {
          p.diameter_mean = r.number("diameter");
        } else if (d->is_table()) {
          toml::table od;
          TableReader rd(*d->as_table(), schema::table("particles[].diameter"), file_, where + " diameter", od);
          p.diameter_mean = rd.number("mean");
          p.diameter_std = rd.number("std");
          if (p.diameter_std >= p.diameter_mean / 3.0)
            rd.fail("std", "must be below mean / 3, so that the distribution cut at 3 std stays positive");
          r.record("diameter", std::move(od));
        } else {
          r.fail("diameter", "wrong type: a number in m, or { mean = ..., std = ... }");
        }
        p.has_insert = true;
        p.insert_lower = s.lower;
        p.insert_upper = s.upper;
        if (const toml::table* in = r.table("insert")) {
          toml::table oi;
          TableReader ri(*in, schema::table("particles[].insert"), file_, where + " insert", oi);
          p.insert_lower = to3(ri.numbers("lower", D));
          p.insert_upper = to3(ri.numbers("upper", D));
          for (std::size_t k = 0; k < D; ++k) {
            if (!(p.insert_upper[k] > p.insert_lower[k]))
              ri.fail("upper", std::string("upper ") + kAxis[k] + " must be above lower " + kAxis[k]);
            const double tol = 1e-12 * (s.upper[k] - s.lower[k]);
            if (p.insert_lower[k] < s.lower[k] - tol || p.insert_upper[k] > s.upper[k] + tol)
              ri.fail(p.insert_lower[k] < s.lower[k] - tol ? "lower" : "upper",
                      std::string("the insertion region leaves the domain along ") + kAxis[k] +
                          "; keep it inside [domain] lower..upper");
          }
          r.record("insert", std::move(oi));
        }
      }
      if (auto v = r.numbers_opt("velocity", D)) p.velocity = to3(*v);
      if (auto w = r.numbers_opt("angular_velocity", s.dimensions == 2 ? 1 : 3)) {
        if (s.dimensions == 2) p.angular_velocity = {0, 0, (*w)[0]}; else p.angular_velocity = to3(*w);
      }
      p.settle = r.boolean("settle");
      s.species.push_back(p);
      out.push_back(std::move(o));
    }
    out_.insert_or_assign("particles", std::move(out));
  }

  void read_dem(const toml::table& root, Scene& s) {
    static const toml::table empty;
    const toml::table& t = root.contains("dem") ? need_table(root, "dem") : empty;
    TableReader r(t, schema::table("dem"), file_, "[dem]", out_table("dem"));
    const toml::node* ts = r.node("time_step");
    if (!ts || (ts->is_string() && ts->as_string()->get() == "auto")) {
      s.dem.auto_time_step = true;
      r.record("time_step", "auto");
    } else if (ts->is_number()) {
      s.dem.auto_time_step = false;
      s.dem.time_step = r.number("time_step");
    } else {
      r.fail("time_step", "must be \"auto\" or a time step in s");
    }
    s.dem.rayleigh_fraction = r.number("rayleigh_fraction");
    s.dem.skin = r.number("skin");
    s.dem.sort_interval = static_cast<int>(r.integer("sort_interval"));
    s.dem.settle_speed = r.number("settle_speed");
    s.dem.settle_max_time = r.number("settle_max_time");
    if (r.has("settle_damping")) s.dem.settle_damping = r.number("settle_damping");
    s.dem.max_overlap = r.number("max_overlap");
    s.dem.contact_model = contact::find_contact_law(r.string("contact_model"))->model;  // the schema lists the table
    // The linear law needs every pair's stiffness; Hertz-Mindlin takes it from the materials.
    const bool hooke = std::holds_alternative<contact::Hooke>(s.dem.contact_model);
    for (std::size_t k = 0; k < s.contacts.size(); ++k) {
      const std::string pair = "[[contacts]] #" + std::to_string(k + 1) + " (\"" + s.materials[s.contacts[k].a].name +
                               "\", \"" + s.materials[s.contacts[k].b].name + "\")";
      if (hooke && !contact_stiffness_given_[k])
        throw InputError(at(file_, contact_lines_[k]) + pair + ": [dem] contact_model = \"hooke\" needs "
                         "normal_stiffness = k_n (N/m) for every pair");
      if (!hooke && contact_stiffness_given_[k])
        throw InputError(at(file_, contact_lines_[k]) + pair + ": normal_stiffness applies only to [dem] "
                         "contact_model = \"hooke\"; remove it (Hertz-Mindlin takes its stiffness from the materials)");
    }
  }

  void read_gas(const toml::table& root, Scene& s) {
    if (!root.contains("gas")) return;
    TableReader r(need_table(root, "gas"), schema::table("gas"), file_, "[gas]", out_table("gas"));
    GasSpec g;
    g.periodic = s.periodic;
    auto cells = r.integers("cells");
    if (cells.size() != static_cast<std::size_t>(s.dimensions))
      r.fail("cells", "needs " + std::to_string(s.dimensions) + " cell counts, one per axis");
    for (auto c : cells) {
      if (c < 1 || c > 100000) r.fail("cells", "each cell count must be in [1, 100000]");
      if (c < 2 && !s.periodic[g.cells.size()])
        r.fail("cells", std::string("axis ") + kAxis[g.cells.size()] + " has walls: it needs at least 2 cells");
      g.cells.push_back(static_cast<int>(c));
    }
    GasSettings& gs = g.solver;
    gs.pressure = r.number("pressure");
    gs.temperature = r.number("temperature");
    gs.molar_mass = r.number("molar_mass");
    gs.viscosity = r.number("viscosity");
    gs.bulk_viscosity = r.number("bulk_viscosity");
    g.time_step = r.number("time_step");
    g.drag = drag::find_drag_law(r.string("drag"))->model;  // the schema lists the table's names
    g.void_fraction_2d = choice_named(void2d::models(), r.string("void_fraction_2d"));  // the schema lists the names
    if (s.dimensions == 3 && g.void_fraction_2d != void2d::Model::Slab)
      r.fail("void_fraction_2d", "applies only to 2-D scenes (a 3-D bed's spheres fill their cells); remove it");
    g.coupling_at_bodies = choice_named(atbodies::models(), r.string("coupling_at_bodies"));
    gs.tolerance = r.number("tolerance");
    gs.max_iterations = static_cast<int>(r.integer("max_iterations"));
    gs.divergence_residual = r.number("divergence_residual");
    gs.linear_solver = r.string("linear_solver") == "bicgstab" ? LinearSolverKind::Bicgstab : LinearSolverKind::Multigrid;
    gs.linear_tolerance = r.number("linear_tolerance");
    gs.implicit_viscous = r.string("viscous") == "implicit";
    if (gs.divergence_residual < gs.tolerance)
      r.fail("divergence_residual", "must not be below tolerance (" + std::to_string(gs.tolerance) + ")");
    toml::table& gout = *out_.get("gas")->as_table();
    std::array<bool, 6> gas_velocity_given{};
    if (const toml::table* b = r.table("boundaries")) {
      toml::table ob;
      TableReader rb(*b, schema::table("gas.boundaries"), file_, "[gas.boundaries]", ob);
      for (int f = 0; f < 6; ++f) {
        const toml::table* face = face_table(rb, f, s, true);
        if (!face) continue;
        std::string type = "wall";
        if (auto tn = face->get("type"); tn && tn->is_string()) type = tn->as_string()->get();
        toml::table of;
        TableReader rf(*face, schema::table("gas.boundaries.*"), file_, std::string("[gas.boundaries] ") + kFaces[f], of, type);
        GasBoundary bs;
        bs.type = *gas_face_named(rf.string("type"));  // the schema lists kGasFaceNames
        if (bs.type == GasFace::MassInflow) {
          bs.velocity = rf.number("velocity");
          bs.ramp_time = rf.number("ramp_time");
        }
        if (bs.type == GasFace::Pressure) {
          bs.pressure = rf.number("pressure");
          bs.ramp_time = rf.number("ramp_time");
        }
        if (bs.type == GasFace::Wall)
          if (auto wv = rf.numbers_opt("wall_velocity", s.dimensions)) {
            bs.wall_velocity = to3(*wv);
            if (bs.wall_velocity[f / 2] != 0)
              rf.fail("wall_velocity", std::string("must be tangential to the wall: its ") + kAxis[f / 2] +
                                           " component must be 0");
            gas_velocity_given[f] = true;
            if (face_velocity_given_[f] && bs.wall_velocity != s.walls[f].velocity)
              rf.fail("wall_velocity", "differs from [domain.walls." + std::string(kFaces[f]) + "] velocity (line " +
                                           std::to_string(face_velocity_line_[f]) +
                                           "): one wall moves at one velocity; give it once, in [domain.walls." +
                                           kFaces[f] + "], and both the particles and the gas use it");
          }
        if (s.periodic[f / 2]) {  // particles wrap here; the gas must pass the face too
          if (bs.type == GasFace::Wall || bs.type == GasFace::Slip)
            rf.fail("type", std::string("axis ") + kAxis[f / 2] +
                                " is periodic for the particles, which pass this face: the gas must pass it too "
                                "(mass_inflow, outflow or pressure), or leave the face out to keep the gas periodic");
          const int other = f ^ 1;
          if (!b->get(kFaces[other]))
            rb.fail(kFaces[f], std::string("axis ") + kAxis[f / 2] + " is periodic for the particles: give the gas both of its faces (" +
                                   kFaces[f & ~1] + " and " + kFaces[f | 1] + "), or neither to keep the gas periodic");
          g.periodic[f / 2] = false;
        }
        g.boundaries[f] = bs;
        ob.insert_or_assign(kFaces[f], std::move(of));
      }
      gout.insert_or_assign("boundaries", std::move(ob));
    }
    for (int a = 0; a < s.dimensions; ++a)
      if (s.periodic[a] && !g.periodic[a] && g.cells[a] < 2)
        r.fail("cells", std::string("axis ") + kAxis[a] + " has gas inflow and outflow faces: it needs at least 2 cells");
    // One velocity per wall, given in either place: the gas wall and the particle wall share it.
    for (int f = 0; f < 2 * s.dimensions; ++f) {
      if (s.periodic[f / 2] || g.boundaries[f].type != GasFace::Wall) continue;
      if (face_velocity_given_[f]) g.boundaries[f].wall_velocity = s.walls[f].velocity;
      else if (gas_velocity_given[f]) s.walls[f].velocity = g.boundaries[f].wall_velocity;
    }
    if (const toml::table* d = r.table("drive")) {
      toml::table od;
      TableReader rd(*d, schema::table("gas.drive"), file_, "[gas.drive]", od);
      gs.drive_axis = axis_index(rd.string("axis"));
      if (gs.drive_axis >= s.dimensions || !s.periodic[gs.drive_axis])
        rd.fail("axis", "the drive axis must be a periodic axis of the domain");
      if (!g.periodic[gs.drive_axis])
        rd.fail("axis", std::string("the gas enters and leaves through [gas.boundaries] faces of axis ") +
                            kAxis[gs.drive_axis] + ": the flow is given there; drive a periodic gas axis or remove [gas.drive]");
      gs.drive_velocity = rd.number("superficial_velocity");
      gs.drive_ramp_time = rd.number("ramp_time");
      gout.insert_or_assign("drive", std::move(od));
    }
    s.gas = g;
  }

  void read_bodies(const toml::table& root, Scene& s) {
    const toml::array* arr = table_array(root, "bodies");
    if (!arr) return;
    toml::array out;
    int i = 0;
    for (const auto& e : *arr) {
      ++i;
      toml::table o;
      std::string where = "[[bodies]] #" + std::to_string(i);
      TableReader r(*e.as_table(), schema::table("bodies[]"), file_, where, o);
      BodySpec b;
      b.name = r.string("name");
      for (const auto& other : s.bodies)
        if (other.name == b.name) r.fail("name", "another body has this name");
      if (auto m = r.string_opt("material")) b.material = material(r, "material", *m, s);
      else if (!s.species.empty()) r.fail_table("missing key 'material': the particles touch the body");
      else b.material = -1;  // the gas alone: no contacts
      auto surface = r.string_opt("surface");
      const toml::table* shape = r.table("shape");
      if (surface.has_value() == (shape != nullptr)) r.fail_table("give exactly one of surface (an STL file) or shape");
      if (surface) {
        fs::path f(*surface);
        if (f.is_relative()) f = dir_ / f;
        if (!fs::exists(f)) r.fail("surface", "file not found: " + f.string());
        b.surface = f.string();
        b.units = r.string("units");
      } else {
        std::string type;
        if (auto tn = shape->get("type"); tn && tn->is_string()) type = tn->as_string()->get();
        toml::table os;
        TableReader rs(*shape, schema::table("bodies[].shape"), file_, where + " shape", os, type);
        const std::string kind = rs.string("type");  // the schema's choices
        b.shape = kind == "sphere" ? ShapeKind::Sphere : kind == "cylinder" ? ShapeKind::Cylinder : ShapeKind::Box;
        if (b.shape != ShapeKind::Box) b.radius = rs.number("radius");
        if (b.shape == ShapeKind::Cylinder) {
          b.axis = to3(rs.numbers("axis", 3));
          if (b.axis[0] == 0 && b.axis[1] == 0 && b.axis[2] == 0)
            rs.fail("axis", "must not be zero: the direction of the cylinder's axis, e.g. [0.0, 0.0, 1.0]");
          b.length = rs.number("length");
        }
        if (b.shape == ShapeKind::Box) {
          b.half_extents = to3(rs.numbers("half_extents", 3));
          for (double h : b.half_extents)
            if (!(h > 0)) rs.fail("half_extents", "each half extent must be > 0 m");
        }
        r.record("shape", std::move(os));
      }
      b.invert = r.boolean("invert");
      b.scale = r.number("scale");
      if (const toml::table* rot = r.table("rotation")) {
        toml::table orot;
        TableReader rr(*rot, schema::table("bodies[].rotation"), file_, where + " rotation", orot);
        b.rotation_axis = to3(rr.numbers("axis", 3));
        b.rotation_angle = rr.number("angle");
        const Vec3d& ax = b.rotation_axis;
        if (ax[0] == 0 && ax[1] == 0 && ax[2] == 0) rr.fail("axis", "must not be zero, e.g. [0.0, 0.0, 1.0]");
        if (s.dimensions == 2 && (ax[0] != 0 || ax[1] != 0) && std::fmod(b.rotation_angle, 360.0) != 0)
          rr.fail("axis", "a 2-D scene turns bodies about z only: use [0.0, 0.0, 1.0]");
        if (!std::isfinite(b.rotation_angle)) rr.fail("angle", "must be a finite number of degrees");
        r.record("rotation", std::move(orot));
      }
      b.position = to3(r.numbers("position", s.dimensions));
      const toml::node* m = r.node("motion");
      BodyMotion& mo = b.motion;
      if (!m || m->is_string()) {
        r.string("motion");  // "fixed", the only word the schema allows
        mo.kind = BodyMotion::Kind::Fixed;
      } else if (m->is_table()) {
        std::string type;
        if (auto tn = m->as_table()->get("type"); tn && tn->is_string()) type = tn->as_string()->get();
        toml::table om;
        TableReader rm(*m->as_table(), schema::table("bodies[].motion"), file_, where + " motion", om, type);
        const std::string law = rm.string("type");  // the schema's choices
        auto vec = [](const Vec3d& v) { return Vec<3>{{v[0], v[1], v[2]}}; };
        if (law == "sinusoidal") {
          mo.kind = BodyMotion::Kind::Sinusoidal;
          const Vec3d dir = to3(rm.numbers("direction", s.dimensions));
          if (dir[0] == 0 && dir[1] == 0 && dir[2] == 0) rm.fail("direction", "must not be zero");
          mo.direction = vec(dir);
          mo.amplitude = rm.number("amplitude");
          mo.frequency = rm.number("frequency");
        } else if (law == "rotating") {
          mo.kind = BodyMotion::Kind::Rotating;
          const Vec3d ax = to3(rm.numbers("axis", 3));
          if (s.dimensions == 2 && (ax[0] != 0 || ax[1] != 0 || ax[2] == 0))
            rm.fail("axis", "a 2-D scene rotates bodies about z: use [0.0, 0.0, 1.0]");
          if (ax[0] == 0 && ax[1] == 0 && ax[2] == 0) rm.fail("axis", "must not be zero");
          mo.axis = vec(ax);
          mo.angular_velocity = rm.number("angular_velocity");
        } else {
          mo.kind = BodyMotion::Kind::Free;
          mo.density = rm.number("density");
          if (b.invert) r.fail("motion", "a container (invert = true) cannot move freely: it has no finite mass");
        }
        r.record("motion", std::move(om));
      } else {
        r.fail("motion", "must be \"fixed\" or a table { type = ..., ... }");
      }
      s.bodies.push_back(b);
      out.push_back(std::move(o));
    }
    out_.insert_or_assign("bodies", std::move(out));
  }

  void read_probes(const toml::table& root, Scene& s) {
    const toml::array* arr = table_array(root, "probes");
    if (!arr) return;
    toml::array out;
    int i = 0;
    for (const auto& e : *arr) {
      ++i;
      toml::table o;
      std::string type;
      if (auto tn = e.as_table()->get("type"); tn && tn->is_string()) type = tn->as_string()->get();
      std::string where = "[[probes]] #" + std::to_string(i);
      TableReader r(*e.as_table(), schema::table("probes[]"), file_, where, o, type);
      ProbeSpec p;
      p.name = r.string("name");
      for (const auto& other : s.probes)
        if (other.name == p.name) r.fail("name", "another probe has this name");
      if (p.name.empty() || p.name.find('/') != std::string::npos) r.fail("name", "must be a file name without '/'");
      type = r.string("type");  // the schema lists kProbeKinds
      for (const auto& k : kProbeKinds)
        if (type == k.name) p.kind = k.kind;
      p.interval = r.number("interval");
      using K = ProbeKind;
      if (p.kind == K::Trace) {
        p.ids = r.integers("ids");
        if (p.ids.empty()) r.fail("ids", "needs at least one particle id");
      } else if (p.kind == K::RelativeHeight) {
        auto m = r.strings("materials");
        if (m.size() != 2) r.fail("materials", "needs exactly two material names");
        for (const auto& n : m) p.materials.push_back(material(r, "materials", n, s));
      } else if (p.kind == K::VelocityHistogram) {
        const std::string c = r.string("component");
        p.component = c == "magnitude" ? -1 : axis_index(c);
        if (p.component >= s.dimensions) r.fail("component", "this axis does not exist in a 2-D scene");
        p.bin_width = r.number("bin_width");
        p.from = r.number("from");
        if (p.from < 0 || p.from >= s.end_time) r.fail("from", "must be in [0, end_time)");
        p.to = r.number_opt("to").value_or(s.end_time);
        if (p.to <= p.from) r.fail("to", "must be later than from");
      } else if (p.kind == K::PressureDrop) {
        p.axis = axis_index(r.string("axis"));
        p.from = r.number("from");
        p.to = r.number("to");
      } else if (p.kind == K::GasPoint) {
        p.point = to3(r.numbers("point", s.dimensions));
      } else if (p.kind == K::Wall) {
        const std::string f = r.string("face");  // the schema lists kFaceNames
        for (int k = 0; k < 6; ++k)
          if (f == kFaces[k]) p.face = k;
        if (p.face / 2 >= s.dimensions) r.fail("face", "this face does not exist in a 2-D scene");
        if (s.periodic[p.face / 2])
          r.fail("face", std::string("axis ") + kAxis[p.face / 2] + " is periodic; it has no wall");
      } else if (p.kind == K::Body || p.kind == K::AnnulusVoidFraction || p.kind == K::ResidenceIndex) {
        p.body = r.string("body");
        bool known = false;
        std::string names;
        for (const auto& b : s.bodies) {
          known = known || b.name == p.body;
          names += (names.empty() ? "" : ", ") + b.name;
        }
        if (!known)
          r.fail("body", "no [[bodies]] table is named \"" + p.body + "\"; the bodies are: " +
                             (names.empty() ? "none" : names));
        if (p.kind != K::Body) p.thickness = r.number("thickness");
        if (p.kind == K::AnnulusVoidFraction) p.split_left_right = r.string("split") == "left_right";
      }
      if (probe_kind(p.kind).gas && !root.contains("gas"))
        r.fail("type", "\"" + type + "\" measures the gas, and this scene has no [gas] table");
      if (probe_kind(p.kind).particles && s.species.empty())
        r.fail("type", "\"" + type + "\" measures particles, and this scene has no [[particles]]");
      s.probes.push_back(p);
      out.push_back(std::move(o));
    }
    out_.insert_or_assign("probes", std::move(out));
  }

  void read_output(const toml::table& root, Scene& s) {
    static const toml::table empty;
    {
      const toml::table& t = root.contains("output") ? need_table(root, "output") : empty;
      TableReader r(t, schema::table("output"), file_, "[output]", out_table("output"));
      s.output.interval = r.number("interval");
      s.output.checkpoint_interval = r.number("checkpoint_interval");
      for (const auto& f : r.strings("fields")) {
        bool& on = f == "contact_force" ? s.output.contact_force : s.output.coordination_number;
        if (on) r.fail("fields", "lists \"" + f + "\" twice");
        on = true;
      }
    }
    const toml::table& t = root.contains("render") ? need_table(root, "render") : empty;
    TableReader r(t, schema::table("render"), file_, "[render]", out_table("render"));
    s.render.frames = r.boolean("frames");
    s.render.bands = static_cast<int>(r.integer("bands"));
    for (const char* k : {"color_by", "field"}) r.string(k);  // checked and resolved; `ibdem render` reads them
    r.integer("arrows");
  }

  // Every material pair that can touch needs a [[contacts]] entry.
  void check_pairs(const Scene& s) {
    std::set<int> used;
    for (const auto& p : s.species) used.insert(p.material);
    std::vector<int> others(used.begin(), used.end());
    for (const auto& w : s.walls)
      if (w.material >= 0) others.push_back(w.material);
    for (const auto& b : s.bodies) others.push_back(b.material);
    for (int a : used)
      for (int b : others)
        if (!s.contact(a, b))
          throw InputError(at(file_, 0) + "no [[contacts]] entry for the material pair (\"" +
                           s.materials[a].name + "\", \"" + s.materials[b].name +
                           "\"), which can touch in this scene; add\n  [[contacts]]\n  pair = [\"" +
                           s.materials[a].name + "\", \"" + s.materials[b].name +
                           "\"]\n  friction = ...\n  damping = ...");
  }

  std::string file_;
  std::vector<std::string> overrides_;
  fs::path dir_;
  toml::table out_;
  std::optional<std::string> wall_material_;
  int wall_line_ = 0;
  std::array<std::string, 6> face_material_{};
  std::array<int, 6> face_line_{}, face_velocity_line_{};
  std::array<bool, 6> face_velocity_given_{};
  std::vector<int> contact_lines_;
  std::vector<bool> contact_stiffness_given_;
};

// --set KEY=VALUE (interface.md "Command line"): the TOML value VALUE put at
// the dotted KEY of the parsed file, before validation. Numeric segments
// index arrays (of tables, or of values) from 0; missing tables are made.
// Every node it makes carries the source "--set KEY=VALUE", so that the
// schema's messages name the option instead of a line of the file.
void apply_override(toml::table& root, const std::string& ov, const std::string& file) {
  const std::string opt = "--set " + ov;
  auto fail = [&](const std::string& what) -> void { throw InputError(file + ": " + opt + ": " + what); };
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0)
    fail("expected KEY=VALUE with a dotted KEY, e.g. --set dem.rayleigh_fraction=0.1 or --set gas.cells=[40,60]");
  const std::string key = ov.substr(0, eq), text = ov.substr(eq + 1);
  std::vector<std::string> path;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    path.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    const std::string& seg = path.back();
    if (seg.empty() || seg.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-") !=
                           std::string::npos)
      fail("the key '" + key + "' must be names (and array indices) joined by dots, e.g. bodies.0.shape.radius");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (text.empty()) fail("no value after '='; write a TOML value: 0.1, \"auto\", [40, 60], true");
  // The value as TOML; a bare word (speed, auto) is taken as a string.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text, opt);
  } catch (const toml::parse_error& e) {
    const bool word = std::isalpha(static_cast<unsigned char>(text[0])) &&
                      text.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") ==
                          std::string::npos;
    if (!word)
      fail("'" + text + "' is not a TOML value (" + std::string(e.description()) +
           "); write e.g. 0.1, 1e-6, \"auto\", [40, 60], { type = \"sphere\", radius = 1e-3 }");
    parsed = toml::parse("v = \"" + text + "\"", opt);
  }
  if (parsed.size() != 1 || !parsed.contains("v")) fail("'" + text + "' must be a single TOML value");
  toml::node& value = *parsed.get("v");
  const toml::source_region region = value.source();
  auto is_index = [](const std::string& seg) { return seg.find_first_not_of("0123456789") == std::string::npos; };
  auto describe = [](const toml::node& n) -> std::string {
    if (n.is_table()) return "a table";
    if (n.is_array_of_tables()) return "an array of tables";
    if (n.is_array()) return "an array";
    if (n.is_string()) return "a string";
    if (n.is_boolean()) return "a boolean";
    return "a number";
  };
  toml::node* here = &root;
  std::string walked;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::string& seg = path[i];
    const bool last = i + 1 == path.size();
    const std::string at_name = walked.empty() ? "the scene" : walked;
    if (toml::table* t = here->as_table()) {
      if (is_index(seg))
        fail(at_name + " is a table, not an array: '" + seg + "' is no key of it (indices apply to [[...]] arrays)");
      if (last) {
        value.visit([&](auto& v) { t->insert_or_assign(toml::key(seg, region), std::move(v)); });
        return;
      }
      toml::node* next = t->get(seg);
      if (!next) {
        if (is_index(path[i + 1]))
          fail(at_name + " has no '" + seg + "', so it has no entry " + path[i + 1] +
               " (an index needs an array the scene has)");
        toml::table made = toml::parse("v = {}", opt);  // a table whose source names the option
        made.get("v")->visit([&](auto& v) { t->insert_or_assign(toml::key(seg, region), std::move(v)); });
        next = t->get(seg);
      }
      here = next;
    } else if (toml::array* a = here->as_array()) {
      if (!is_index(seg))
        fail(at_name + " is " + describe(*here) + ": the next part of the key must be an index from 0 to " +
             std::to_string(a->size() - 1) + ", not '" + seg + "'");
      const std::size_t k = std::stoul(seg);
      if (k >= a->size())
        fail(at_name + " has " + std::to_string(a->size()) + " entr" + (a->size() == 1 ? "y" : "ies") +
             " (indices 0 to " + std::to_string(a->size() - 1) + "), so index " + seg + " does not exist");
      if (last) {
        value.visit([&](auto& v) { a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(k), std::move(v)); });
        return;
      }
      here = a->get(k);
    } else {
      fail(at_name + " is " + describe(*here) + ", so it has no '" + seg + "' inside it");
    }
    walked += (walked.empty() ? "" : ".") + seg;
  }
}

}  // namespace

GasSettings gas_defaults() {
  Scene s;
  s.dimensions = 2;
  s.periodic = {true, true, true};
  toml::table root;
  root.insert("gas", toml::table{{"cells", toml::array{2, 2}}});
  Loader("(defaults)").defaults_gas(root, s);
  GasSettings g = s.gas->solver;
  g.dt = s.gas->time_step;  // the schema's requested step, unrounded
  return g;
}

DemSettings dem_defaults() {
  Scene s;
  Loader("(defaults)").defaults_dem(s);
  return s.dem;
}

Scene load_scene_text(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(at(path, static_cast<int>(e.source().begin.line)) + "not valid TOML: " +
                     std::string(e.description()));
  }
  for (const auto& ov : overrides) apply_override(root, ov, path);
  return Loader(path, overrides).run(root);
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the scene file (does it exist?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_scene_text(ss.str(), path, overrides);
}

}  // namespace ibdem
