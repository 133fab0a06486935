// wall: the load the particles put on one flat domain wall
// ([domain.walls.<face>]): the force of the last DEM step and its time
// integral since t = 0. A mean wall stress over [t1, t2] is
// (impulse(t2) - impulse(t1)) / ((t2 - t1) * area), free of sampling noise.
#include "ibdem/probes/probe.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {

template <int D>
class WallProbe final : public Probe<D> {
 public:
  using Probe<D>::Probe;
  void open(const std::string& dir) override {
    std::vector<std::string> c = {"t"};
    const char* ax = "xyz";
    for (int a = 0; a < D; ++a) c.push_back(std::string("force_") + ax[a]);
    for (int a = 0; a < D; ++a) c.push_back(std::string("impulse_") + ax[a]);
    w_.open(dir + "/" + this->spec_.name + ".csv", c);
  }
  void sample(double t, const ProbeInput<D>& in) override {
    if (!in.walls || !in.wall_loads) throw RunError("probe \"" + this->spec_.name + "\": no walls to measure");
    const int axis = this->spec_.face / 2, side = this->spec_.face % 2 == 0 ? -1 : +1;
    for (std::size_t k = 0; k < in.walls->size(); ++k) {
      const FlatWall& w = (*in.walls)[k];
      if (w.axis != axis || w.side != side) continue;
      const WallLoad<Vec<D>>& l = (*in.wall_loads)[k];
      std::vector<double> row = {t};
      for (int a = 0; a < D; ++a) row.push_back(l.force[a]);
      for (int a = 0; a < D; ++a) row.push_back(l.impulse[a]);
      w_.row(row);
      return;
    }
    throw RunError("probe \"" + this->spec_.name + "\": face " + kFaceNames[this->spec_.face] + " has no wall");
  }
  void flush() override { w_.flush(); }
  Summary summary() const override { return w_.summary(); }
  void save_state(StateWriter& w, const std::string& at) const override { w_.save_state(w, at); }
  void load_state(const StateReader& r, const std::string& at) override { w_.load_state(r, at); }

 private:
  SeriesWriter w_;
};

}  // namespace

template <int D>
std::unique_ptr<Probe<D>> make_wall_probe(const ProbeSpec& spec) {
  return std::make_unique<WallProbe<D>>(spec);
}

template std::unique_ptr<Probe<2>> make_wall_probe<2>(const ProbeSpec&);
template std::unique_ptr<Probe<3>> make_wall_probe<3>(const ProbeSpec&);

}  // namespace ibdem
