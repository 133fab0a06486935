#pragma once
// Probes: what a run measures (interface.md [[probes]]). Each writes
// probes/<name>.csv as it goes (flushed, so a failed run keeps its rows)
// and a summary for report.json.
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ibdem/dem/particles.hpp"
#include "ibdem/dem/walls.hpp"
#include "ibdem/gas/gas_solver.hpp"
#include "ibdem/ibm/periodic_images.hpp"
#include "ibdem/ibm/rigid_body.hpp"
#include "ibdem/scene/scene.hpp"
#include "ibdem/util/state_archive.hpp"

namespace ibdem {

using Summary = std::vector<std::pair<std::string, double>>;

// A CSV file with running final and mean values of each numeric column.
class SeriesWriter {
 public:
  // Writes the header; after load_state(), keeps the header and the rows the
  // checkpoint had counted instead, and appends after them.
  void open(const std::string& path, std::vector<std::string> columns);
  void row(const std::vector<double>& values);
  // Throws RunError naming the file if the rows could not be written.
  void flush();
  // "<column>_final" and "<column>_mean" for every column but t.
  Summary summary(const std::string& suffix = "") const;
  void save_state(StateWriter& w, const std::string& at) const;
  void load_state(const StateReader& r, const std::string& at);

 private:
  bool resumed_ = false;
  std::string path_;
  std::ofstream out_;
  std::vector<std::string> cols_;
  std::vector<double> last_, sum_;
  std::size_t rows_ = 0;
};

// Cuts a text file to its first n lines (a resumed run drops the rows
// written after its checkpoint). Throws InputError if it has fewer.
void keep_first_lines(const std::string& path, std::size_t n);

// What a probe may look at.
template <int D>
struct ProbeInput {
  const Particles<D>& particles;
  const GasSolver<D>* gas = nullptr;  // null in vacuum
  const std::vector<RigidBody<D>>* bodies = nullptr;  // null without bodies
  const PeriodicFrame<D>* frame = nullptr;
  double time_tolerance = 0;  // s: samples fall on the step nearest their time, within this
  const std::vector<FlatWall>* walls = nullptr;              // null without particles
  const std::vector<WallLoad<Vec<D>>>* wall_loads = nullptr;  // per wall, as walls
};

template <int D>
class Probe {
 public:
  Probe(const ProbeSpec& spec) : spec_(spec) {}
  virtual ~Probe() = default;
  const ProbeSpec& spec() const { return spec_; }
  // Opens probes/<name>.csv in `dir`.
  virtual void open(const std::string& dir) = 0;
  virtual void sample(double t, const ProbeInput<D>& in) = 0;
  virtual void finish(double t, const ProbeInput<D>& in) {}
  virtual Summary summary() const = 0;
  virtual void flush() {}
  // Checkpoints: what the probe has accumulated, under `at`. load_state()
  // comes before open(), which then continues the file where it was.
  virtual void save_state(StateWriter& w, const std::string& at) const = 0;
  virtual void load_state(const StateReader& r, const std::string& at) = 0;

 protected:
  ProbeSpec spec_;
};

// Builds the probes of a scene that need no gas. Throws InputError for a
// probe whose inputs do not exist (an unknown particle id, say).
template <int D>
std::vector<std::unique_ptr<Probe<D>>> make_particle_probes(const Scene& s, std::size_t n_particles);

// wall: the particles' load on one flat wall (wall_probe.cpp).
template <int D>
std::unique_ptr<Probe<D>> make_wall_probe(const ProbeSpec& spec);

// The probes that measure the gas (gas_point, pressure_drop, gas_mass).
template <int D>
std::vector<std::unique_ptr<Probe<D>>> make_gas_probes(const Scene& s, const GasSolver<D>& gas);

// The probes of bodies (body, annulus_void_fraction, residence_index).
// depth: the 2-D slab depth (annulus volumes); lower/upper: the domain.
template <int D>
std::vector<std::unique_ptr<Probe<D>>> make_body_probes(const Scene& s, const std::vector<RigidBody<D>>& bodies,
                                                        double depth);

}  // namespace ibdem
