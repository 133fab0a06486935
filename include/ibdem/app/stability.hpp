#pragma once
// Time-step limits of a scene (report.json "stability", `ibdem check`).
#include <string>

#include "ibdem/util/vec.hpp"
#include <vector>

#include "ibdem/scene/scene.hpp"

namespace ibdem {

struct StepLimit {
  std::string name;   // e.g. "dem_rayleigh"
  double limit = 0;   // s
  double used = 0;    // s
  bool hard = false;  // a hard limit refuses the run; a soft one warns
  std::string detail;
  bool violated() const { return used > limit; }
};

// Smallest radius of each species (inserted: mean - 3 std; file: its smallest).
std::vector<double> species_min_radius(const Scene& s);

// Rayleigh time step of the stiffest smallest particle (Li et al. 2005).
StepLimit rayleigh_limit(const Scene& s, const std::vector<double>& min_radius);

// The time step of the scene's innermost loop: with particles the DEM's
// (auto = rayleigh_fraction x Rayleigh; a given step above the Rayleigh
// step is an InputError naming the limit); for the gas alone, [gas]
// time_step. A scene with neither is an InputError.
double resolve_time_step(const Scene& s);

// Every limit, with the step used (`dt` from resolve_time_step); soft
// limits that are violated go into `warnings`.
std::vector<StepLimit> stability_limits(const Scene& s, double dt, std::vector<std::string>& warnings);

// InputError for the first hard limit the scene's steps exceed.
void enforce_hard_limits(const Scene& s, const std::vector<StepLimit>& limits);

// DEM steps per gas step: [gas] time_step rounded to a whole number of DEM steps.
int gas_substeps(const Scene& s, double dem_dt);

// The gas's limits (appended to `out`): viscous diffusion, convection,
// particle drag relaxation.
void gas_limits(const Scene& s, double dem_dt, const std::vector<double>& min_radius, std::vector<StepLimit>& out,
                std::vector<std::string>& warnings);

// What the limits need to know of a body: its smallest extent (m, 0 if
// unbounded) and its fastest surface speed (m/s) under its motion law.
struct BodyExtent {
  double size = 0, surface_speed = 0;
  std::string description;  // the shape's describe()
  Vec<3> lower{}, upper{};  // the shape's box about its origin (m; +-1e30 where unbounded)
  std::string repair;       // what the STL pipeline repaired ("" if nothing)
};
BodyExtent body_extent(const Scene& s, const BodySpec& b);
void body_gas_limits(const Scene& s, double dem_dt, const BodySpec& b, const BodyExtent& e, std::vector<StepLimit>& out,
                     std::vector<std::string>& warnings);
// Warns when a body's solid never reaches the domain (position or units).
void body_outside_warning(const Scene& s, const BodySpec& b, const BodyExtent& e, std::vector<std::string>& warnings);
// A surface read in metres 100 x (or more) larger than the domain: likely millimetres.
void body_units_warning(const Scene& s, const BodySpec& b, const BodyExtent& e, std::vector<std::string>& warnings);

}  // namespace ibdem
