// Probes of the gas: gas_point, pressure_drop, gas_mass.
#include <algorithm>
#include <cmath>

#include "ibdem/gas/stencil.hpp"
#include "ibdem/probes/probe.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {

// A probe writing one series (t, then its columns).
template <int D>
class SeriesProbe : public Probe<D> {
 public:
  SeriesProbe(const ProbeSpec& spec, std::vector<std::string> cols) : Probe<D>(spec), cols_(std::move(cols)) {}
  void open(const std::string& dir) override { w_.open(dir + "/" + this->spec_.name + ".csv", cols_); }
  void flush() override { w_.flush(); }
  Summary summary() const override { return w_.summary(); }
  void save_state(StateWriter& w, const std::string& at) const override { w_.save_state(w, at); }
  void load_state(const StateReader& r, const std::string& at) override { w_.load_state(r, at); }

 protected:
  SeriesWriter w_;
  std::vector<std::string> cols_;
};

// gas_point: t,p,rho,ux,uy[,uz],void_fraction at a fixed point.
template <int D>
class GasPointProbe final : public SeriesProbe<D> {
 public:
  GasPointProbe(const ProbeSpec& spec, const GasGrid<D>& g) : SeriesProbe<D>(spec, columns()) {
    Vec<D> x;
    for (int a = 0; a < D; ++a) x[a] = spec.point[a];
    cell_ = grid_stencil(g, x);
    for (int a = 0; a < D; ++a) face_[a] = grid_stencil(g, x, a);
  }
  void sample(double t, const ProbeInput<D>& in) override {
    const auto& gas = *in.gas;
    std::vector<double> row = {t, cell_.gather(gas.pressure()), cell_.gather(gas.density())};
    for (int a = 0; a < D; ++a) row.push_back(face_[a].gather(gas.fluid_velocity(a)));  // u_f (Eq. 16)
    row.push_back(cell_.gather(gas.void_fraction()));
    this->w_.row(row);
  }

 private:
  static std::vector<std::string> columns() {
    std::vector<std::string> c = {"t", "p", "rho", "ux", "uy"};
    if (D == 3) c.push_back("uz");
    c.push_back("void_fraction");
    return c;
  }
  Stencil<D> cell_;
  std::array<Stencil<D>, D> face_;
};

// pressure_drop: t,dp = plane-mean p at `from` minus at `to` along `axis`,
// each plane interpolated linearly between the two nearest cell layers.
template <int D>
class PressureDropProbe final : public SeriesProbe<D> {
 public:
  PressureDropProbe(const ProbeSpec& spec, const GasGrid<D>& g) : SeriesProbe<D>(spec, {"t", "dp"}), g_(g) {
    for (std::size_t c : g_.interior()) cells_.push_back({c, g_.coords(c)[spec.axis]});
  }
  void sample(double t, const ProbeInput<D>& in) override {
    const auto& p = in.gas->pressure();
    this->w_.row({t, plane_mean(p, this->spec_.from) - plane_mean(p, this->spec_.to)});
  }

 private:
  // The layer mean of p at x along the axis: linear between the two
  // nearest cell-centre layers; between the outer centres and the faces,
  // extrapolated from the two outer layers (a plane at the distributor sees
  // the pressure there, not half a cell above it, where part of the bed's
  // weight would be missed).
  double plane_mean(const std::vector<double>& p, double x) const {
    const int a = this->spec_.axis, n = g_.n[a];
    const double s = std::clamp((x - g_.lower[a]) / g_.h[a] - 0.5, -0.5, n - 0.5);
    const int j0 = std::clamp(static_cast<int>(std::floor(s)), 0, n - 2), j1 = j0 + 1;
    const double t = s - j0;  // outside [0, 1] only beyond the outer centres
    double sum = 0;
    std::size_t count = 0;
    for (const auto& [c, j] : cells_) {
      if (j == j0) sum += (1 - t) * p[c];
      if (j == j1) sum += t * p[c];
      if (j == j0) ++count;
    }
    return sum / static_cast<double>(count);
  }
  GasGrid<D> g_;
  std::vector<std::pair<std::size_t, int>> cells_;  // interior cell, its layer along the axis
};

// gas_mass: t,mass = sum eps_e rho V_cell.
template <int D>
class GasMassProbe final : public SeriesProbe<D> {
 public:
  explicit GasMassProbe(const ProbeSpec& spec) : SeriesProbe<D>(spec, {"t", "mass"}) {}
  void sample(double t, const ProbeInput<D>& in) override { this->w_.row({t, in.gas->total_mass()}); }
};

}  // namespace

template <int D>
std::vector<std::unique_ptr<Probe<D>>> make_gas_probes(const Scene& s, const GasSolver<D>& gas) {
  std::vector<std::unique_ptr<Probe<D>>> out;
  const auto& g = gas.grid();
  for (const auto& ps : s.probes) {
    if (ps.kind == ProbeKind::GasPoint) {
      for (int a = 0; a < D; ++a)
        if (ps.point[a] < s.lower[a] || ps.point[a] > s.upper[a])
          throw InputError(s.file + ": [[probes]] \"" + ps.name + "\" point: coordinate " + "xyz"[a] + " = " +
                           std::to_string(ps.point[a]) + " lies outside the domain");
      out.push_back(std::make_unique<GasPointProbe<D>>(ps, g));
    } else if (ps.kind == ProbeKind::PressureDrop) {
      const int a = ps.axis;
      for (double x : {ps.from, ps.to})
        if (x < s.lower[a] || x > s.upper[a])
          throw InputError(s.file + ": [[probes]] \"" + ps.name + "\" from/to: " + std::to_string(x) +
                           " lies outside the domain along " + "xyz"[a]);
      out.push_back(std::make_unique<PressureDropProbe<D>>(ps, g));
    } else if (ps.kind == ProbeKind::GasMass) {
      out.push_back(std::make_unique<GasMassProbe<D>>(ps));
    }
  }
  return out;
}

template std::vector<std::unique_ptr<Probe<2>>> make_gas_probes<2>(const Scene&, const GasSolver<2>&);
template std::vector<std::unique_ptr<Probe<3>>> make_gas_probes<3>(const Scene&, const GasSolver<3>&);

}  // namespace ibdem
