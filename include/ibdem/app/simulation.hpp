#pragma once
// A simulation owns small components and runs the paper's procedure step
// by step. This version has the particle part: step 1 (Eqs. 1-2); the gas
// (steps 3-9) and the bodies (step 2) plug in beside it.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ibdem/app/stability.hpp"
#include "ibdem/dem/dem_solver.hpp"
#include "ibdem/probes/probe.hpp"
#include "ibdem/scene/scene.hpp"

namespace ibdem {

struct SetupReport {
  std::uint64_t settle_steps = 0;
  double settle_time = 0, settle_wall = 0;
  bool settled = true;
};

template <int D>
class Simulation {
 public:
  Simulation(const Scene& s, int threads);

  // Pluviates the particles under gravity, gas off, until at rest.
  void settle();
  // Assigns initial height bands (render.bands) from the current positions.
  void assign_bands();

  DemSolver<D>& dem() { return *dem_; }
  const Scene& scene() const { return s_; }
  double dem_time_step() const { return dt_; }
  const SetupReport& setup() const { return setup_; }
  std::mt19937_64& rng() { return rng_; }

 private:
  const Scene& s_;
  std::mt19937_64 rng_;
  double dt_ = 0;
  std::unique_ptr<DemSolver<D>> dem_;
  SetupReport setup_;
};

// Domain walls of the non-periodic faces.
std::vector<FlatWall> domain_walls(const Scene& s);

}  // namespace ibdem
