// Probes of the large solid objects: body (pose, velocity, forces),
// annulus_void_fraction (Figs. 5, 7) and residence_index (Eqs. 31-32).
#include <algorithm>
#include <cmath>

#include "ibdem/probes/probe.hpp"
#include "ibdem/util/error.hpp"

namespace ibdem {

namespace {

constexpr double kPi = 3.14159265358979323846;

template <int D>
std::size_t body_index(const Scene& s, const ProbeSpec& ps, const std::vector<RigidBody<D>>& bodies) {
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (bodies[b].name() == ps.body) return b;
  std::string names;
  for (const auto& b : bodies) names += (names.empty() ? "" : ", ") + b.name();
  throw InputError(s.file + ": [[probes]] \"" + ps.name + "\" body: no body is named \"" + ps.body +
                   "\"; the scene's bodies are: " + (names.empty() ? "none" : names));
}

// body: t, position of the centre, velocity, gas and contact force and torque.
template <int D>
class BodyProbe final : public Probe<D> {
 public:
  BodyProbe(const ProbeSpec& spec, std::size_t b) : Probe<D>(spec), b_(b) {}
  void open(const std::string& dir) override {
    std::vector<std::string> c = {"t"};
    const char* ax = "xyz";
    auto vec = [&](const std::string& p) {
      for (int a = 0; a < D; ++a) c.push_back(p + ax[a]);
    };
    auto spin = [&](const std::string& p) {
      if (D == 2) c.push_back(p + "z"); else vec(p);
    };
    vec("");  // x, y[, z]
    vec("v");
    spin("omega_");
    vec("force_gas_");
    vec("force_contact_");
    spin("torque_gas_");
    spin("torque_contact_");
    w_.open(dir + "/" + this->spec_.name + ".csv", c);
  }
  void sample(double t, const ProbeInput<D>& in) override {
    const RigidBody<D>& b = (*in.bodies)[b_];
    std::vector<double> row = {t};
    auto vec = [&](const Vec<D>& v) {
      for (int a = 0; a < D; ++a) row.push_back(v[a]);
    };
    auto spin = [&](const Spin<D>& w) {
      if constexpr (D == 2) row.push_back(w); else vec(w);
    };
    vec(b.center());
    vec(b.velocity());
    spin(b.angular_velocity());
    vec(b.gas_force);
    vec(b.contact_force);
    spin(b.gas_torque);
    spin(b.contact_torque);
    w_.row(row);
  }
  void flush() override { w_.flush(); }
  Summary summary() const override { return w_.summary(); }
  void save_state(StateWriter& w, const std::string& at) const override { w_.save_state(w, at); }
  void load_state(const StateReader& r, const std::string& at) override { w_.load_state(r, at); }

 private:
  std::size_t b_;
  SeriesWriter w_;
};

// The annulus 0 <= distance <= thickness around a body, and in which half
// (0: top or left, 1: bottom or right) a point lies.
template <int D>
struct Annulus {
  std::size_t body;
  double thickness;
  int split_axis;  // 1 for top/bottom (the vertical axis), 0 for left/right
  bool first_is_upper;

  // -1 outside, else the half.
  int half(const RigidBody<D>& b, const PeriodicFrame<D>& f, const Vec<D>& x) const {
    const Vec<D> y = f.image_of(b, x);
    const double d = b.distance(y, nullptr);
    if (d < 0 || d > thickness) return -1;
    const bool upper = y[split_axis] >= b.center()[split_axis];
    return upper == first_is_upper ? 0 : 1;
  }
};

template <int D>
Annulus<D> make_annulus(const Scene& s, const ProbeSpec& ps, std::size_t b) {
  Annulus<D> a{b, ps.thickness, 0, false};
  if (!ps.split_left_right) {
    a.split_axis = s.vertical_axis();
    a.first_is_upper = true;  // columns top, bottom
  } else {
    a.split_axis = 0;
    a.first_is_upper = false;  // columns left, right
  }
  return a;
}

// annulus_void_fraction: t, the void fraction of each half of the annulus
// (1 - particle volume / half volume, particles counted by their centres),
// and the body's centre (its displacement, as in Figs. 5 and 7).
template <int D>
class AnnulusProbe final : public Probe<D> {
 public:
  AnnulusProbe(const ProbeSpec& spec, Annulus<D> an, double depth, const Scene& s)
      : Probe<D>(spec), an_(an), depth_(D == 2 ? depth : 1.0) {
    for (int a = 0; a < D; ++a) {
      lo_[a] = s.lower[a];
      hi_[a] = s.upper[a];
    }
  }
  void open(const std::string& dir) override {
    std::vector<std::string> c = {"t"};
    if (an_.split_axis == 0) { c.push_back("left"); c.push_back("right"); }
    else { c.push_back("top"); c.push_back("bottom"); }
    for (int a = 0; a < D; ++a) c.push_back(std::string("body_") + "xyz"[a]);
    w_.open(dir + "/" + this->spec_.name + ".csv", c);
  }
  void sample(double t, const ProbeInput<D>& in) override {
    const RigidBody<D>& b = (*in.bodies)[an_.body];
    const PeriodicFrame<D>& f = *in.frame;
    double vol[2] = {0, 0}, vp[2] = {0, 0};
    region_volume(b, f, vol);
    const auto& p = in.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int k = an_.half(b, f, p.x[i]);
      if (k >= 0) vp[k] += 4.0 / 3.0 * kPi * p.radius[i] * p.radius[i] * p.radius[i];
    }
    std::vector<double> row = {t};
    for (int k = 0; k < 2; ++k) row.push_back(vol[k] > 0 ? 1 - vp[k] / vol[k] : 1.0);
    for (int a = 0; a < D; ++a) row.push_back(b.center()[a]);
    w_.row(row);
  }
  void flush() override { w_.flush(); }
  Summary summary() const override { return w_.summary(); }
  void save_state(StateWriter& w, const std::string& at) const override { w_.save_state(w, at); }
  void load_state(const StateReader& r, const std::string& at) override { w_.load_state(r, at); }

 private:
  // Volume of each half inside the domain, by a midpoint rule on a grid of
  // thickness / 20 (the annulus of a moving body moves; recomputed).
  void region_volume(const RigidBody<D>& b, const PeriodicFrame<D>& f, double vol[2]) const {
    Vec<D> lo, hi;
    b.world_bounds(lo, hi);
    const double h = an_.thickness / 20;
    std::array<int, D> n{};
    std::size_t total = 1;
    for (int a = 0; a < D; ++a) {
      lo[a] = std::max(lo[a] - an_.thickness, f.periodic[a] ? -1e300 : lo_[a]);
      hi[a] = std::min(hi[a] + an_.thickness, f.periodic[a] ? 1e300 : hi_[a]);
      n[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / h)));
      total *= static_cast<std::size_t>(n[a]);
    }
    double dv = depth_;
    for (int a = 0; a < D; ++a) dv *= (hi[a] - lo[a]) / n[a];
    for (std::size_t q = 0; q < total; ++q) {
      std::size_t r = q;
      Vec<D> x;
      for (int a = 0; a < D; ++a) {
        x[a] = lo[a] + (static_cast<double>(r % n[a]) + 0.5) * (hi[a] - lo[a]) / n[a];
        r /= n[a];
      }
      const int k = an_.half(b, f, x);
      if (k >= 0) vol[k] += dv;
    }
  }

  Annulus<D> an_;
  double depth_;
  Vec<D> lo_, hi_;
  SeriesWriter w_;
};

// residence_index: the cumulative time t_i each particle's centre spends in
// the annulus; I = rms of (t_i - t_mean) / t_mean over all N particles
// (Eq. 31), t_mean their mean (Eq. 32). Rows: t, I, t_mean.
template <int D>
class ResidenceProbe final : public Probe<D> {
 public:
  ResidenceProbe(const ProbeSpec& spec, Annulus<D> an) : Probe<D>(spec), an_(an) {}
  void open(const std::string& dir) override {
    w_.open(dir + "/" + this->spec_.name + ".csv", {"t", "I", "t_mean"});
  }
  void sample(double t, const ProbeInput<D>& in) override {
    const auto& p = in.particles;
    if (ts_.empty()) ts_.assign(p.size(), 0.0);
    const double dt = started_ ? t - last_ : 0.0;  // each sample stands for the time since the last
    started_ = true;
    last_ = t;
    const RigidBody<D>& b = (*in.bodies)[an_.body];
    for (std::size_t i = 0; i < p.size(); ++i)
      if (an_.half(b, *in.frame, p.x[i]) >= 0) ts_[p.id[i]] += dt;
    compute();
    w_.row({t, index_, mean_});
  }
  void flush() override { w_.flush(); }
  Summary summary() const override {
    Summary s = {{"I", index_}, {"t_mean", mean_}};
    return s;
  }
  void save_state(StateWriter& w, const std::string& at) const override {
    w_.save_state(w, at);
    w.array(at + "residence_times", ts_);
    w.array(at + "clock", std::vector<double>{last_, index_, mean_, started_ ? 1.0 : 0.0});
  }
  void load_state(const StateReader& r, const std::string& at) override {
    w_.load_state(r, at);
    r.array(at + "residence_times", ts_);
    std::vector<double> c;
    r.array(at + "clock", c, 4);
    last_ = c[0];
    index_ = c[1];
    mean_ = c[2];
    started_ = c[3] != 0;
  }

 private:
  void compute() {
    const double n = static_cast<double>(ts_.size());
    double m = 0;
    for (double x : ts_) m += x;
    m /= n;  // Eq. 32
    double v = 0;
    if (m > 0)
      for (double x : ts_) v += (x - m) * (x - m) / (m * m);
    mean_ = m;
    index_ = m > 0 ? std::sqrt(v / n) : 0.0;  // Eq. 31
  }
  Annulus<D> an_;
  std::vector<double> ts_;
  double last_ = 0, index_ = 0, mean_ = 0;
  bool started_ = false;
  SeriesWriter w_;
};

}  // namespace

template <int D>
std::vector<std::unique_ptr<Probe<D>>> make_body_probes(const Scene& s, const std::vector<RigidBody<D>>& bodies,
                                                        double depth) {
  std::vector<std::unique_ptr<Probe<D>>> out;
  for (const auto& ps : s.probes) {
    if (ps.kind == ProbeKind::Body) {
      out.push_back(std::make_unique<BodyProbe<D>>(ps, body_index(s, ps, bodies)));
    } else if (ps.kind == ProbeKind::AnnulusVoidFraction) {
      out.push_back(std::make_unique<AnnulusProbe<D>>(ps, make_annulus<D>(s, ps, body_index(s, ps, bodies)), depth, s));
    } else if (ps.kind == ProbeKind::ResidenceIndex) {
      out.push_back(std::make_unique<ResidenceProbe<D>>(ps, make_annulus<D>(s, ps, body_index(s, ps, bodies))));
    }
  }
  return out;
}

template std::vector<std::unique_ptr<Probe<2>>> make_body_probes<2>(const Scene&, const std::vector<RigidBody<2>>&, double);
template std::vector<std::unique_ptr<Probe<3>>> make_body_probes<3>(const Scene&, const std::vector<RigidBody<3>>&, double);

}  // namespace ibdem
