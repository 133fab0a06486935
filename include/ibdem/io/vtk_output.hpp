#pragma once
// Output for ParaView: particles as VTK XML unstructured grids (.vtu) and
// the gas as image data (.vti, cell data), in frames/, listed with their
// times in series.pvd (particles part 0, gas part 1, bodies .vtp part 2,
// each DataSet named). The .pvd is rewritten after every frame, so a run
// that stops early still leaves a readable series.
//
// Frames are inline binary (base64 in each DataArray), zlib-compressed,
// never "appended": Debian 12's ParaView 5.11 cannot parse an
// <AppendedData> section since the libexpat security update
// (CVE-2023-52425; VTK issue 19258). docs/outputs.md lists every array.
#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "ibdem/dem/particles.hpp"
#include "ibdem/gas/gas_solver.hpp"
#include "ibdem/ibm/rigid_body.hpp"
#include "ibdem/util/state_archive.hpp"

class vtkXMLWriter;

namespace ibdem {

// What the frames carry besides the fields themselves.
struct FrameLabels {
  std::vector<std::string> materials;  // material index -> name ("material_name" arrays)
  // The domain: body surfaces are clipped to it, as `ibdem render` shows them.
  std::array<double, 3> lower{}, upper{};
  bool clip_bodies = false;
};

// Optional particle arrays ([output] fields); null: not written.
template <int D>
struct ParticleExtras {
  const std::vector<Vec<D>>* contact_force = nullptr;  // sum of contact forces per particle, N
  const std::vector<int>* coordination = nullptr;      // contacts per particle
};

class FrameSeries {
 public:
  explicit FrameSeries(std::string run_dir, FrameLabels labels = {});
  // Writes frames/particles_<k>.vtu and updates series.pvd.
  template <int D>
  void write_particles(double t, const Particles<D>& p, const ParticleExtras<D>& extras = {});
  // Writes frames/gas_<k>.vti: void_fraction, alpha, pressure, density and
  // velocity (face values averaged to the cell centre) per cell.
  // alpha: the bodies' solid fraction per cell (Eqs. 25-27), or null.
  template <int D>
  void write_gas(double t, const GasSolver<D>& gas, const std::vector<double>* alpha = nullptr);
  // Writes frames/bodies_<k>.vtp: every body's surface at its pose (3-D),
  // or its section by z = 0 as lines (2-D), with the surface velocity and
  // a body index per point.
  template <int D>
  void write_bodies(double t, const std::vector<RigidBody<D>>& bodies);
  // Frames written (each of particles, gas and bodies the scene has, at one time).
  std::size_t frames() const { return std::max({particle_frames_, gas_frames_, body_frames_}); }
  // Checkpoints: the frames listed so far. A resumed series continues the
  // numbering and the .pvd from there (later frames are overwritten).
  void save_state(StateWriter& w) const;
  void load_state(const StateReader& r);

 private:
  struct Entry {
    double t;
    std::string group;
    int part;
    std::string file;
  };
  // Writes frame k of `group` with the writer (its input set) and lists it.
  void add_frame(vtkXMLWriter* wr, double t, const std::string& group, int part, std::size_t k);
  void write_pvd() const;
  std::string dir_;
  FrameLabels labels_;
  std::vector<Entry> entries_;
  std::size_t particle_frames_ = 0, gas_frames_ = 0, body_frames_ = 0;
};

}  // namespace ibdem
