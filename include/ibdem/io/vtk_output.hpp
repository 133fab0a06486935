#pragma once
// Output for ParaView: particles as VTK XML unstructured grids (.vtu,
// binary appended, zlib-compressed) in frames/, listed with their times in
// series.pvd. The .pvd is rewritten after every frame, so a run that
// stops early still leaves a readable series.
#include <string>
#include <utility>
#include <vector>

#include "ibdem/dem/particles.hpp"

namespace ibdem {

class FrameSeries {
 public:
  explicit FrameSeries(std::string run_dir);
  // Writes frames/particles_<k>.vtu and updates series.pvd.
  template <int D>
  void write_particles(double t, const Particles<D>& p);
  std::size_t frames() const { return entries_.size(); }

 private:
  void write_pvd() const;
  std::string dir_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace ibdem
