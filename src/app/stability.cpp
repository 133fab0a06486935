#include "ibdem/app/stability.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ibdem/coupling/drag/drag_law.hpp"
#include "ibdem/app/insertion.hpp"
#include "ibdem/dem/material_table.hpp"
#include "ibdem/dem/time_step.hpp"
#include "ibdem/app/body_shape.hpp"
#include "ibdem/geometry/mesh_shape.hpp"
#include "ibdem/geometry/stl_surface.hpp"
#include "ibdem/util/error.hpp"
#include "ibdem/util/number_text.hpp"

namespace ibdem {

namespace {
std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

std::vector<double> species_min_radius(const Scene& s) {
  std::vector<double> r;
  for (const auto& sp : s.species) {
    if (sp.file.empty()) {
      r.push_back(0.5 * (sp.diameter_mean - 3 * sp.diameter_std));
    } else {
      double dmin = 1e300;
      scan_particle_csv(sp.file, s.dimensions, [&](const FileParticle& fp) { dmin = std::min(dmin, fp.diameter); });
      r.push_back(0.5 * dmin);
    }
  }
  return r;
}

StepLimit rayleigh_limit(const Scene& s, const std::vector<double>& rmin) {
  StepLimit l{"dem_rayleigh", 1e300, 0, true, ""};
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    const MaterialSpec& m = s.materials[s.species[k].material];
    const double t = rayleigh_time_step(rmin[k], m.density, m.youngs_modulus, m.poisson_ratio);
    if (t < l.limit) {
      l.limit = t;
      std::ostringstream d;
      d << "Rayleigh time step of the smallest " << m.name << " particle (d = " << 2 * rmin[k] << " m)";
      l.detail = d.str();
    }
  }
  return l;
}

double resolve_time_step(const Scene& s) {
  if (s.species.empty()) {
    if (s.gas) return s.gas->time_step;  // the gas alone
    throw InputError(s.file + ": the scene has neither [[particles]] nor [gas]: nothing to simulate");
  }
  const StepLimit r = rayleigh_limit(s, species_min_radius(s));
  if (s.dem.auto_time_step) return s.dem.rayleigh_fraction * r.limit;
  if (s.dem.time_step > r.limit) {
    std::ostringstream m;
    m << s.file << ": [dem] time_step = " << s.dem.time_step << " s is above the " << r.detail << ", "
      << r.limit << " s: the contacts would be unstable. Use time_step <= " << r.limit
      << " s, or time_step = \"auto\" (rayleigh_fraction x the Rayleigh step)";
    throw InputError(m.str());
  }
  return s.dem.time_step;
}

std::vector<StepLimit> stability_limits(const Scene& s, double dt, std::vector<std::string>& warnings) {
  std::vector<StepLimit> out;
  const auto rmin = species_min_radius(s);  // reads particle files once
  if (!s.species.empty()) {
    StepLimit r = rayleigh_limit(s, rmin);
    r.used = dt;
    out.push_back(r);
  }

  // Hertz contact time of each material pair at the highest expected
  // impact speed: the free-fall speed over the domain height, or the
  // largest initial speed. Fewer than 20 steps per contact is a warning.
  const int vert = s.vertical_axis();
  const double g = std::sqrt(s.gravity[0] * s.gravity[0] + s.gravity[1] * s.gravity[1] + s.gravity[2] * s.gravity[2]);
  double v = std::sqrt(2 * g * (s.upper[vert] - s.lower[vert]));
  for (const auto& sp : s.species)
    v = std::max(v, std::sqrt(sp.velocity[0] * sp.velocity[0] + sp.velocity[1] * sp.velocity[1] +
                              sp.velocity[2] * sp.velocity[2]));
  v = std::max(v, 0.1);
  auto pair_limit = [&](std::size_t a, int mat_b, double rb, const std::string& what, double v_extra = 0.0,
                        const std::string& suffix = "") {
    const double v_imp = v + v_extra;
    const MaterialSpec& ma = s.materials[s.species[a].material];
    const MaterialSpec& mb = s.materials[mat_b];
    const ContactSpec* c = s.contact(s.species[a].material, mat_b);
    if (!c) return;
    const PairProps pp = pair_props(ma, mb, c->params);
    const double m1 = ma.density * 4.0 / 3.0 * M_PI * std::pow(rmin[a], 3);
    double m_eff = m1, r_eff = rmin[a];
    if (rb > 0) {
      const double m2 = mb.density * 4.0 / 3.0 * M_PI * rb * rb * rb;
      m_eff = m1 * m2 / (m1 + m2);
      r_eff = rmin[a] * rb / (rmin[a] + rb);
    }
    // The law's contact duration (Hertz: at the impact speed; a linear spring: at any).
    const double tc = contact::contact_time(s.dem.contact_model, {r_eff, m_eff}, pp, v_imp);
    const std::string tag = std::visit([](const auto& law) { return std::string(law.limit_tag); }, s.dem.contact_model);
    std::ostringstream d;
    d << contact::name_of(s.dem.contact_model) << " contact time / 20 of " << what << " at " << v_imp
      << " m/s (t_c = " << tc << " s)";
    StepLimit l{"dem_" + tag + "_" + ma.name + "_" + mb.name + (suffix.empty() ? (rb > 0 ? "" : "_wall") : suffix),
                tc / 20.0, dt, false, d.str()};
    if (l.violated()) warnings.push_back("time step " + num(dt) + " s gives fewer than 20 steps per " + what + " contact");
    out.push_back(l);
  };
  for (std::size_t a = 0; a < s.species.size(); ++a) {
    for (std::size_t b = a; b < s.species.size(); ++b)
      pair_limit(a, s.species[b].material, rmin[b],
                 s.materials[s.species[a].material].name + "-" + s.materials[s.species[b].material].name);
    // Flat walls: one limit per material and wall speed, the impact speed plus the wall's.
    std::vector<std::pair<int, double>> seen;
    for (int f = 0; f < 2 * s.dimensions; ++f) {
      const Scene::WallFace& w = s.walls[f];
      if (w.material < 0) continue;
      const double u = std::hypot(w.velocity[0], w.velocity[1], w.velocity[2]);
      if (std::find(seen.begin(), seen.end(), std::make_pair(w.material, u)) != seen.end()) continue;
      seen.emplace_back(w.material, u);
      const std::string pa = s.materials[s.species[a].material].name;
      if (w.material == s.wall_material && u == 0) pair_limit(a, w.material, 0.0, pa + "-wall");
      else
        pair_limit(a, w.material, 0.0, pa + "-wall " + kFaceNames[f] + " (" + s.materials[w.material].name + ")", u,
                   std::string("_wall_") + kFaceNames[f]);
    }
  }
  // Bodies: particle-body contacts at the impact speed plus the body's
  // fastest surface speed; with gas, the body's travel per gas step
  // against the cell, and cells per body diameter.
  for (const auto& b : s.bodies) {
    const BodyExtent e = body_extent(s, b);
    for (std::size_t a = 0; a < s.species.size(); ++a)
      pair_limit(a, b.material, 0.0, s.materials[s.species[a].material].name + "-body " + b.name, e.surface_speed,
                 "_body_" + b.name);
    if (s.gas) body_gas_limits(s, dt, b, e, out, warnings);
    body_outside_warning(s, b, e, warnings);
    body_units_warning(s, b, e, warnings);
    if (!e.repair.empty()) warnings.push_back("[[bodies]] \"" + b.name + "\" surface " + b.surface + ": " + e.repair);
  }
  if (s.gas) gas_limits(s, dt, rmin, out, warnings);
  return out;
}

// A surface read in metres whose box is 100 x (or more) the domain's
// largest side: most CAD exports are in millimetres.
void body_units_warning(const Scene& s, const BodySpec& b, const BodyExtent& e, std::vector<std::string>& warnings) {
  if (b.shape != ShapeKind::Surface || b.units != "m") return;
  double part = 0, domain = 0;
  for (int k = 0; k < s.dimensions; ++k) {
    const double ext = e.upper[k] - e.lower[k];
    if (ext < 1e29) part = std::max(part, ext);
    domain = std::max(domain, s.upper[k] - s.lower[k]);
  }
  if (part >= 100 * domain)
    warnings.push_back("[[bodies]] \"" + b.name + "\": its surface, read in metres, spans " + num(part) + " m, " +
                       num(part / domain) + " x the domain's " + num(domain) + " m: is the file in millimetres? Then " +
                       "set units = \"mm\"");
}

// A body whose solid never reaches the domain takes no part in the run
// (no solid fraction, no contacts): almost always a wrong position or
// units. Its box about the position, widened by the oscillation amplitude
// (Eq. 30) or, turning, by its reach, must meet the domain on every axis.
// A container (invert) is solid outside its surface: it always reaches.
void body_outside_warning(const Scene& s, const BodySpec& b, const BodyExtent& e, std::vector<std::string>& warnings) {
  if (b.invert) return;
  double reach2 = 0;
  for (int k = 0; k < s.dimensions; ++k)
    reach2 += std::pow(std::max(std::abs(e.lower[k]), std::abs(e.upper[k])), 2);
  const double reach = std::sqrt(reach2);
  for (int k = 0; k < s.dimensions; ++k) {
    if (e.upper[k] - e.lower[k] > 1e29) continue;  // unbounded along this axis
    double lo = b.position[k] + e.lower[k], hi = b.position[k] + e.upper[k];
    if (b.motion.kind == BodyMotion::Kind::Sinusoidal) {  // direction as given (not normalised by the loader)
      const Vec<3>& d = b.motion.direction;
      const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double w = b.motion.amplitude * std::abs(d[k]) / n;  // n > 0: the loader refuses a zero direction
      lo -= w;
      hi += w;
    } else if (b.motion.kind == BodyMotion::Kind::Rotating) {
      lo = b.position[k] - reach;
      hi = b.position[k] + reach;
    }
    if (hi < s.lower[k] || lo > s.upper[k]) {
      const char* ax = "xyz";
      warnings.push_back(s.file + ": [[bodies]] \"" + b.name + "\" lies entirely outside the domain along " + ax[k] +
                         " (its solid spans " + num(lo) + " ... " + num(hi) + " m, the domain " + num(s.lower[k]) +
                         " ... " + num(s.upper[k]) + " m): it takes no part; check position and units");
      return;
    }
  }
}

BodyExtent body_extent(const Scene& s, const BodySpec& b) {
  BodyExtent e;
  std::shared_ptr<const SolidShape> shape;
  try {
    if (b.shape == ShapeKind::Surface) {
      SurfaceReport report;
      shape = make_placed(make_stl_shape(b.surface,
                                         stl_unit_scale(b.units, s.file + ": [[bodies]] \"" + b.name + "\" units"),
                                         &report),
                          b.scale, {{b.rotation_axis[0], b.rotation_axis[1], b.rotation_axis[2]}}, b.rotation_angle);
      for (const auto& n : report.notes)
        if (n.rfind("repaired: ", 0) == 0) e.repair = n;
    } else {
      shape = make_body_shape(s, b, 1.0);
    }
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.rfind(s.file, 0) == 0) throw;
    throw InputError(s.file + ": [[bodies]] \"" + b.name + "\" surface: " + what);
  }
  e.description = shape->describe();
  const Vec<3> lo = shape->lower(), hi = shape->upper();
  e.lower = lo;
  e.upper = hi;
  double reach = 0, size = 1e300;
  for (int k = 0; k < s.dimensions; ++k) {
    const double ext = hi[k] - lo[k];
    if (ext < 1e29) {
      size = std::min(size, ext);
      reach += std::pow(std::max(std::abs(hi[k]), std::abs(lo[k])), 2);
    }
  }
  e.size = size < 1e299 ? size : 0.0;
  reach = std::sqrt(reach);
  const BodyMotion& m = b.motion;
  switch (m.kind) {
    case BodyMotion::Kind::Fixed: break;
    case BodyMotion::Kind::Sinusoidal: e.surface_speed = 2 * M_PI * m.frequency * m.amplitude; break;  // Eqs. 30, 33
    case BodyMotion::Kind::Rotating: e.surface_speed = std::abs(m.angular_velocity) * reach; break;
    case BodyMotion::Kind::Free: e.surface_speed = 1.0; break;  // not known before the run: 1 m/s assumed
  }
  return e;
}

void body_gas_limits(const Scene& s, double dem_dt, const BodySpec& b, const BodyExtent& e, std::vector<StepLimit>& out,
                     std::vector<std::string>& warnings) {
  const double dt = gas_substeps(s, dem_dt) * dem_dt;
  double h_min = 1e300, h_max = 0;
  for (int a = 0; a < s.dimensions; ++a) {
    const double h = (s.upper[a] - s.lower[a]) / s.gas->cells[a];
    h_min = std::min(h_min, h);
    h_max = std::max(h_max, h);
  }
  if (e.surface_speed > 0 && b.motion.kind != BodyMotion::Kind::Free) {
    // The solid fraction is re-evaluated once per gas step: a surface that
    // jumps more than a cell leaves gas behind inside it (hard), more than
    // a tenth of a cell smears the virtual force (soft, below).
    std::ostringstream d;
    d << "body " << b.name << " moves at up to " << e.surface_speed << " m/s: one cell (" << h_min
      << " m) per gas step";
    out.push_back({"gas_body_travel_" + b.name, h_min / e.surface_speed, dt, true, d.str()});
  }
  if (e.size > 0 && e.size / h_max < 10)
    warnings.push_back("[[bodies]] \"" + b.name + "\": " + num(e.size / h_max) + " gas cells across the body (" +
                       num(e.size) + " m); the solid fraction of Eqs. 25-27 represents its area to 1 % from 10 cells "
                       "per diameter (docs/ibm.md)");
}

void enforce_hard_limits(const Scene& s, const std::vector<StepLimit>& limits) {
  for (const auto& l : limits)
    if (l.hard && l.violated()) {
      std::ostringstream m;
      const bool gas = l.name.rfind("gas_", 0) == 0;
      m << s.file << ": " << (gas ? "[gas] time_step" : "[dem] time_step") << " = " << l.used << " s is above the "
        << l.name << " limit " << l.limit << " s (" << l.detail << "); lower it below " << l.limit << " s";
      if (l.name == "gas_viscous_diffusion") m << ", or set [gas] viscous = \"implicit\" (no stability limit, docs/gas.md)";
      throw InputError(m.str());
    }
}

int gas_substeps(const Scene& s, double dem_dt) {
  if (!s.gas) return 1;
  const double ts = s.gas->time_step, ratio = ts / dem_dt;
  // 1e9 DEM steps per gas step or more do not fit the step counts (the
  // header warns of a gas step longer than the run).
  if (!(ratio < 1e9))
    throw InputError(s.file + ": [gas] time_step = " + shortest(ts) + " s is " + num(ratio) + " DEM steps of " +
                     num(dem_dt) + " s (at most 1e9); the gas needs a step well below the run's length (typically "
                     "1e-5 to 1e-4 s, docs/gas.md)");
  return std::max(1, static_cast<int>(std::lround(ratio)));
}

void gas_limits(const Scene& s, double dem_dt, const std::vector<double>& rmin, std::vector<StepLimit>& out,
                std::vector<std::string>& warnings) {
  const GasSpec& gs = *s.gas;
  const double dt = gas_substeps(s, dem_dt) * dem_dt;
  const double rho0 = gs.solver.molar_mass / (8.314472 * gs.solver.temperature) * gs.solver.pressure;  // Eq. 12
  double inv_h2 = 0, h_min = 1e300;
  for (int a = 0; a < s.dimensions; ++a) {
    const double h = (s.upper[a] - s.lower[a]) / gs.cells[a];
    inv_h2 += 1 / (h * h);
    h_min = std::min(h_min, h);
  }
  // Cells smaller than the particles make Eq. 14's void fraction
  // meaningless (it can go negative where particles crowd).
  double d_max = 0;
  for (const auto& sp : s.species)
    d_max = std::max(d_max, sp.file.empty() ? sp.diameter_mean + 3 * sp.diameter_std : 0.0);
  if (d_max > h_min)
    warnings.push_back("[gas] cells: the smallest cell size " + num(h_min) + " m is below the largest particle diameter " +
                       num(d_max) + " m; the void fractions of Eq. 14 need cells larger than the particles");
  // Viscous diffusion: the normal stress diffuses with (4/3 mu + mu_b) /
  // rho. Explicit (forward Euler, central differences), its limit is hard;
  // implicit, it is an accuracy note: above it the diffusion across a cell
  // is resolved in fewer than one step (first order in time either way).
  {
    const bool implicit = gs.solver.implicit_viscous;
    const double nu = (4.0 / 3.0 * gs.solver.viscosity + gs.solver.bulk_viscosity) / rho0;
    std::ostringstream d;
    d << (implicit ? "implicit" : "explicit") << " viscous diffusion, 1 / (2 nu sum 1/h^2), nu = (4/3 mu + mu_b) / rho = "
      << nu << " m2/s" << (implicit ? " (implicit: an accuracy note, not a stability limit)" : "");
    StepLimit l{"gas_viscous_diffusion",
                viscous_diffusion_limit(gs.solver.viscosity, gs.solver.bulk_viscosity, rho0, inv_h2), dt, !implicit,
                d.str()};
    if (implicit && l.violated())
      warnings.push_back("gas time step " + num(dt) + " s is " + num(dt / l.limit) +
                         " x the viscous diffusion time across a cell (" + num(l.limit) +
                         " s): stable (implicit), but transients on the cell scale are smeared");
    out.push_back(l);
  }
  // Explicit convection (TVD): CFL <= 1 (checked every gas step as well).
  // Expected speed: the fastest boundary or drive velocity, interstitial in a packed bed.
  {
    double u = 0;
    for (const auto& b : gs.boundaries) u = std::max(u, std::abs(b.velocity));
    if (gs.has_drive()) u = std::max(u, std::abs(gs.solver.drive_velocity));
    u /= 0.4;
    std::ostringstream d;
    d << "convective CFL 1 at the expected interstitial speed " << u
      << " m/s (boundary velocity / 0.4); the run also stops if any cell exceeds CFL 1";
    StepLimit l{"gas_convection", u > 0 ? h_min / u : 1e300, dt, false, d.str()};
    if (l.violated()) warnings.push_back("gas time step " + num(dt) + " s is above the convective limit " +
                                         num(l.limit) + " s at the expected gas speed");
    out.push_back(l);
  }
  // Particle drag relaxation m / beta, as the scene's drag law gives it: the
  // drag is held over a gas step, so the step must stay below it. Worst
  // case: the smallest particle of each species in a packed bed.
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    const MaterialSpec& m = s.materials[s.species[k].material];
    const double d = 2 * rmin[k];
    const double mass = m.density * M_PI / 6 * d * d * d;
    std::ostringstream det;
    det << "particle drag relaxation m / beta of " << m.name << " d = " << d << " m in a packed bed (eps = 0.4, "
        << drag::name_of(gs.drag) << " drag)";
    out.push_back({"gas_drag_relaxation_" + m.name, drag::relaxation_time(gs.drag, mass, rho0, gs.solver.viscosity, d), dt,
                   true, det.str()});
  }
}

}  // namespace ibdem
