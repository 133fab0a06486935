#pragma once
// [dem] as the loader resolves it; the defaults are the schema's
// (src/scene/schema.cpp, dem_defaults() in scene/loader.hpp), nowhere else.
#include "ibdem/dem/contact/contact_law.hpp"

namespace ibdem {

struct DemSettings {
  bool auto_time_step = false;   // time_step = "auto": rayleigh_fraction x the Rayleigh step
  double time_step = 0;          // s, when not auto
  double rayleigh_fraction = 0;
  double skin = 0;               // neighbor-list skin, a fraction of the smallest radius
  int sort_interval = 0;         // cell-sort every N rebuilds (0: never)
  double settle_speed = 0, settle_max_time = 0;
  double settle_damping = -1;    // >= 0: beta of every contact while settling ([[contacts]]' own after)
  double max_overlap = 0;        // fraction of the smaller radius that stops a run
  contact::ContactModel contact_model;
};

// What a run resolves from the settings and the particles.
struct DemRun {
  double dt = 0;     // s
  double skin = 0;   // m
  int threads = 1;
};

}  // namespace ibdem
